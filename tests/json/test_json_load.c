/* The JSON loader on valid models: stored items, defaults, expressions,
 * parameters and their overrides, warnings, the weight's g.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <string.h>

#include "json_helpers.h"
#include "test_util.h"

#define PI 3.14159265358979323846

static eom_system *build_string(const char *json, int flags)
{
    eom_json_model *m = eom_json_model_create();
    eom_system *sys = NULL;
    CHECK(m);
    int st = eom_json_model_load_string(m, json, "t.json", flags);
    CHECK_MSG(st == EOM_OK, "%s", eom_json_errmsg(m));
    if (st == EOM_OK)
        CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    eom_json_model_free(m);
    return sys;
}

static void check_smd_items(const eom_system *sys, double k)
{
    CHECK(eom_system_item_count(sys) == 7);
    const eom_body_desc *b = item_of(sys, 0, EOM_ITEM_BODY);
    CHECK(b);
    if (b) {
        CHECK(strcmp(b->name, "block") == 0);
        CHECK(b->group == NULL);
        CHECK(b->mass == 1.0);
        CHECK(b->location[0] == 0 && b->location[1] == 0 && b->location[2] == 1);
        CHECK(b->momentsofinertia[0] == 0 && b->velocity[2] == 0); /* defaults */
    }
    const eom_rigid_point_desc *rp = item_of(sys, 1, EOM_ITEM_RIGID_POINT);
    CHECK(rp);
    if (rp) {
        CHECK(strcmp(rp->body1, "block") == 0 && strcmp(rp->body2, "ground") == 0);
        CHECK(rp->forces == 2 && rp->moments == 3);
        CHECK(rp->axis[2] == 1);
        CHECK(isnan(rp->rolling_axis[0])); /* unset */
    }
    const eom_flex_point_desc *fp = item_of(sys, 2, EOM_ITEM_FLEX_POINT);
    CHECK(fp);
    if (fp) {
        CHECK(fp->stiffness[0] == k && fp->stiffness[1] == 0);
        CHECK(fp->damping[0] == 0.1 && fp->damping[1] == 0);
        CHECK(fp->forces == 1 && fp->moments == 0);
    }
    const eom_actuator_desc *a = item_of(sys, 3, EOM_ITEM_ACTUATOR);
    CHECK(a);
    if (a) {
        CHECK(a->gain == 1 && a->rategain == 0 && a->twist == 0);
        CHECK(a->units && strcmp(a->units, "N") == 0);
    }
    const eom_sensor_desc *s = item_of(sys, 5, EOM_ITEM_SENSOR);
    CHECK(s);
    if (s) {
        CHECK(strcmp(s->name, "z dot") == 0);
        CHECK(s->order == 2 && s->frame == 1 && s->gain == 1 && s->actuator == NULL);
    }
    s = item_of(sys, 6, EOM_ITEM_SENSOR);
    CHECK(s);
    if (s)
        CHECK(s->gain == k);
}

static void test_smd(void)
{
    eom_json_model *m = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_file(m, data_path("smd.json"), 0), EOM_OK);
    CHECK(strcmp(eom_json_model_name(m), "Spring Mass Damper") == 0);
    CHECK(eom_json_model_parameter_count(m) == 3);
    CHECK(strcmp(eom_json_model_parameter_name(m, 1), "k") == 0);
    CHECK(eom_json_model_parameter_value(m, 1) == 10.0);
    CHECK(eom_json_model_parameter_name(m, 3) == NULL);
    CHECK(isnan(eom_json_model_parameter_value(m, -1)));

    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    CHECK(sys && strcmp(eom_system_name(sys), "Spring Mass Damper") == 0);
    CHECK(eom_warning_count(sys) == 0);
    if (sys)
        check_smd_items(sys, 10.0);
    eom_system_free(sys);

    /* An override changes every field that uses it, in a new build. */
    CHECK_STATUS(eom_json_model_set_parameter(m, "k", 20.0), EOM_OK);
    CHECK(eom_json_model_parameter_value(m, 1) == 20.0);
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    if (sys)
        check_smd_items(sys, 20.0);
    eom_system_free(sys);

    CHECK_STATUS(eom_json_model_set_parameter(m, "kk", 1.0), EOM_ERR_UNKNOWN_PARAMETER);
    CHECK_CONTAINS(eom_json_errmsg(m), "unknown parameter 'kk'");
    CHECK_CONTAINS(eom_json_errmsg(m), "smd.json: ");
    eom_json_model_free(m);
}

static void test_bicycle(void)
{
    eom_json_model *m = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_file(m, data_path("bicycle.json"), 0), EOM_OK);
    CHECK(fabs(eom_json_model_parameter_value(m, 2) - PI / 10) < 1e-15);
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    CHECK(eom_system_item_count(sys) == 19); /* one item per JSON item, weights too */

    const eom_weight_desc *w = item_of(sys, 1, EOM_ITEM_WEIGHT);
    CHECK(w);
    if (w) {
        CHECK(strcmp(w->body, "frame") == 0);
        CHECK(w->g[0] == 0 && w->g[1] == 0 && w->g[2] == 9.81); /* scalar -9.81: (0, 0, 9.81) */
    }
    const eom_rigid_point_desc *head = item_of(sys, 8, EOM_ITEM_RIGID_POINT);
    CHECK(head);
    if (head) {
        CHECK(strcmp(head->name, "head") == 0);
        CHECK_CLOSE(head->location[0], 1.1 - 0.8 * sin(PI / 10), 1e-15, 0);
        CHECK(head->location[1] == 0);
        CHECK_CLOSE(head->location[2], -0.8 * cos(PI / 10), 1e-15, 0);
        CHECK_CLOSE(head->axis[0], sin(PI / 10), 1e-15, 0);
    }
    const eom_body_desc *fw = item_of(sys, 4, EOM_ITEM_BODY);
    CHECK(fw);
    if (fw) {
        CHECK(fw->velocity[0] == 5.0);
        CHECK_CLOSE(fw->angular_velocity[1], -5.0 / 0.35, 1e-15, 0);
    }
    eom_system_free(sys);

    /* Override v and rake: the expressions follow. */
    CHECK_STATUS(eom_json_model_set_parameter(m, "v", 3.0), EOM_OK);
    CHECK_STATUS(eom_json_model_set_parameter(m, "rake", 0.2), EOM_OK);
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    const eom_body_desc *rw = item_of(sys, 6, EOM_ITEM_BODY);
    CHECK(rw);
    if (rw)
        CHECK_CLOSE(rw->angular_velocity[1], -3.0 / 0.3, 1e-15, 0);
    head = item_of(sys, 8, EOM_ITEM_RIGID_POINT);
    if (head)
        CHECK_CLOSE(head->location[0], 1.1 - 0.8 * sin(0.2), 1e-15, 0);
    const eom_actuator_desc *a = item_of(sys, 16, EOM_ITEM_ACTUATOR);
    CHECK(a);
    if (a) {
        CHECK(a->twist == 1);
        CHECK_CLOSE(a->location2[2], -0.55 * cos(0.2), 1e-15, 0);
    }
    eom_system_free(sys);
    eom_json_model_free(m);
}

static void test_dependent_parameters(void)
{
    eom_json_model *m = eom_json_model_create();
    const char *json =
        "{\"parameters\": {\"a\": 2, \"b\": \"a*3\", \"c\": \"b+1\", \"d\": \"2^-1\"},"
        " \"items\": [{\"type\": \"body\", \"name\": \"x\", \"mass\": \"c\"}]}";
    CHECK_STATUS(eom_json_model_load_string(m, json, NULL, 0), EOM_OK);
    CHECK(eom_json_model_parameter_value(m, 1) == 6 && eom_json_model_parameter_value(m, 2) == 7);
    CHECK(eom_json_model_parameter_value(m, 3) == 0.5);
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", 1), EOM_OK);
    CHECK(eom_json_model_parameter_value(m, 1) == 3 && eom_json_model_parameter_value(m, 2) == 4);
    /* An overridden parameter keeps its value; those after it follow it. */
    CHECK_STATUS(eom_json_model_set_parameter(m, "b", 10), EOM_OK);
    CHECK(eom_json_model_parameter_value(m, 2) == 11);
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", 5), EOM_OK);
    CHECK(eom_json_model_parameter_value(m, 1) == 10 && eom_json_model_parameter_value(m, 2) == 11);
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    const eom_body_desc *b = item_of(sys, 0, EOM_ITEM_BODY);
    CHECK(b && b->mass == 11);
    CHECK(strcmp(eom_system_name(sys), "Unnamed System") == 0);
    eom_system_free(sys);

    /* A later override that would make a dependent parameter non-finite is
     * refused and changes nothing. */
    const char *json2 = "{\"parameters\": {\"a\": 1, \"b\": \"1/a\"}, \"items\": []}";
    CHECK_STATUS(eom_json_model_load_string(m, json2, NULL, 0), EOM_OK);
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", 0), EOM_ERR_NOT_FINITE);
    CHECK_CONTAINS(eom_json_errmsg(m), "parameter 'b'");
    CHECK_CONTAINS(eom_json_errmsg(m), "'1/a'");
    CHECK(eom_json_model_parameter_value(m, 0) == 1 && eom_json_model_parameter_value(m, 1) == 1);
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", NAN), EOM_ERR_NOT_FINITE);
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", 4), EOM_OK);
    CHECK(eom_json_model_parameter_value(m, 1) == 0.25);
    eom_json_model_free(m);
}

static void test_weight_g(void)
{
    const char *json =
        "{\"parameters\": {\"g\": 9.81},"
        " \"items\": [{\"type\": \"body\", \"name\": \"b\", \"mass\": 2},"
        "  {\"type\": \"weight\", \"body\": \"b\"},"
        "  {\"type\": \"weight\", \"body\": \"b\", \"g\": \"g/6\"},"
        "  {\"type\": \"weight\", \"body\": \"b\", \"g\": [1, \"-g\", 0], \"name\": \"side\"},"
        "  {\"type\": \"weight\", \"body\": \"b\", \"g\": 0}]}";
    eom_system *sys = build_string(json, 0);
    CHECK(eom_system_item_count(sys) == 5);
    const eom_weight_desc *w = item_of(sys, 1, EOM_ITEM_WEIGHT);
    CHECK(w && isnan(w->g[0]) && isnan(w->g[2])); /* unset: the core's default */
    w = item_of(sys, 2, EOM_ITEM_WEIGHT);
    CHECK(w && w->g[0] == 0 && w->g[1] == 0 && w->g[2] == -9.81 / 6);
    w = item_of(sys, 3, EOM_ITEM_WEIGHT);
    CHECK(w && w->g[0] == 1 && w->g[1] == -9.81 && w->g[2] == 0);
    CHECK(w && strcmp(w->name, "side") == 0);
    w = item_of(sys, 4, EOM_ITEM_WEIGHT);
    CHECK(w && w->g[2] == 0 && !signbit(w->g[2]));
    eom_system_free(sys);
}

static void test_fields(void)
{
    /* Expressions in INT fields, integral numbers, groups, strings. */
    const char *json =
        "{\"name\": \"fields\", \"parameters\": {\"n\": 3},"
        " \"items\": [{\"type\": \"body\", \"name\": \"b\", \"group\": \"chassis\","
        "   \"momentsofinertia\": [\"1e-3\", 2.5E1, \"n\"]},"
        "  {\"type\": \"rigid_point\", \"body1\": \"b\", \"body2\": \"ground\","
        "   \"location\": [0, 0, 0], \"forces\": \"n\", \"moments\": 2.0, \"axis\": [0, 0, 1]},"
        "  {\"type\": \"sensor\", \"name\": \"s\", \"body1\": \"b\", \"body2\": \"ground\","
        "   \"location1\": [0, 0, 0], \"location2\": [1, 0, 0], \"frame\": 0,"
        "   \"actuator\": \"act\", \"units\": \"m\"},"
        "  {\"type\": \"triangle_5\", \"body1\": \"b\", \"body2\": \"ground\", \"body3\": "
        "\"ground\","
        "   \"location1\": [0, 0, 0], \"location2\": [1, 0, 0], \"location3\": [0, 1, 0],"
        "   \"modulus\": \"2e11\", \"name\": \"\"}]}";
    eom_system *sys = build_string(json, 0);
    CHECK(sys && strcmp(eom_system_name(sys), "fields") == 0);
    const eom_body_desc *b = item_of(sys, 0, EOM_ITEM_BODY);
    CHECK(b && b->group && strcmp(b->group, "chassis") == 0);
    CHECK(b && b->momentsofinertia[0] == 1e-3 && b->momentsofinertia[1] == 25 &&
          b->momentsofinertia[2] == 3);
    const eom_rigid_point_desc *rp = item_of(sys, 1, EOM_ITEM_RIGID_POINT);
    CHECK(rp && rp->forces == 3 && rp->moments == 2 && rp->name == NULL);
    const eom_sensor_desc *s = item_of(sys, 2, EOM_ITEM_SENSOR);
    CHECK(s && s->frame == 0 && strcmp(s->actuator, "act") == 0 && strcmp(s->units, "m") == 0);
    const eom_triangle_5_desc *t = item_of(sys, 3, EOM_ITEM_TRIANGLE_5);
    CHECK(t && t->modulus == 2e11 && t->thickness == 1 && t->psn_ratio == 0.5);
    eom_system_free(sys);
}

static void test_warnings(void)
{
    const char *json = "{\"items\": [{\"type\": \"body\", \"name\": \"x\", \"colour\": \"red\"},"
                       " {\"type\": \"spring\", \"stifness\": 3}], \"comment\": \"hi\"}";
    eom_json_model *m = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_string(m, json, "w.json", EOM_JSON_LENIENT), EOM_OK);
    for (int round = 0; round < 2; round++) { /* every build gets them */
        eom_system *sys = NULL;
        CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
        CHECK(eom_system_item_count(sys) == 2); /* the items are still used */
        CHECK(eom_warning_count(sys) == 3);
        if (eom_warning_count(sys) == 3) {
            CHECK_CONTAINS(eom_warning(sys, 0), "top-level key 'comment'");
            CHECK_CONTAINS(eom_warning(sys, 1), "w.json: item 'x' (body): field 'colour'");
            CHECK_CONTAINS(eom_warning(sys, 1), "unknown field");
            CHECK_CONTAINS(eom_warning(sys, 2), "item #1 (spring): field 'stifness'");
            CHECK_CONTAINS(eom_warning(sys, 2), "ignored; did you mean 'stiffness'?");
        }
        eom_system_free(sys);
    }
    CHECK_STATUS(eom_json_model_load_string(m, json, "w.json", 0), EOM_ERR_UNKNOWN_FIELD);
    CHECK_CONTAINS(eom_json_errmsg(m), "w.json: unknown top-level key 'comment'");
    eom_json_model_free(m);
}

static void test_convenience(void)
{
    const char *names[] = {"k", "m"};
    const double values[] = {40, 2};
    eom_system *sys = NULL;
    char err[256] = "untouched";
    CHECK_STATUS(
        eom_json_load_file(data_path("smd.json"), 0, 2, names, values, &sys, err, sizeof err),
        EOM_OK);
    const eom_flex_point_desc *fp = item_of(sys, 2, EOM_ITEM_FLEX_POINT);
    CHECK(fp && fp->stiffness[0] == 40);
    const eom_body_desc *b = item_of(sys, 0, EOM_ITEM_BODY);
    CHECK(b && b->mass == 2);
    eom_system_free(sys);

    const char *bad[] = {"q"};
    CHECK_STATUS(
        eom_json_load_file(data_path("smd.json"), 0, 1, bad, values, &sys, err, sizeof err),
        EOM_ERR_UNKNOWN_PARAMETER);
    CHECK(sys == NULL);
    CHECK_CONTAINS(err, "unknown parameter 'q'");
    char small[8];
    CHECK_STATUS(
        eom_json_load_file("no-such-file.json", 0, 0, NULL, NULL, &sys, small, sizeof small),
        EOM_ERR_IO);
    CHECK(strlen(small) == 7); /* truncated, terminated */
    CHECK_STATUS(eom_json_load_file("x", 0, 1, NULL, NULL, &sys, NULL, 0), EOM_ERR_ARGUMENT);
}

static void test_handles(void)
{
    eom_json_model_free(NULL);
    CHECK(eom_json_errmsg(NULL) != NULL);
    CHECK(strcmp(eom_json_model_name(NULL), "Unnamed System") == 0);
    CHECK(eom_json_model_parameter_count(NULL) == 0);
    eom_system *sys = (eom_system *)1;
    CHECK_STATUS(eom_json_model_build(NULL, &sys), EOM_ERR_ARGUMENT);
    CHECK(sys == NULL);
    CHECK_STATUS(eom_json_model_load_string(NULL, "{}", NULL, 0), EOM_ERR_ARGUMENT);

    /* A model not loaded yet builds an empty system; a load replaces. */
    eom_json_model *m = eom_json_model_create();
    CHECK(strcmp(eom_json_errmsg(m), "") == 0);
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    CHECK(eom_system_item_count(sys) == 0);
    eom_system_free(sys);
    CHECK_STATUS(eom_json_model_load_file(m, data_path("smd.json"), 0), EOM_OK);
    CHECK_STATUS(eom_json_model_load_file(m, data_path("bicycle.json"), 0), EOM_OK);
    CHECK(strcmp(eom_json_model_name(m), "Rigid Rider Bicycle") == 0);
    CHECK(eom_json_model_parameter_count(m) == 3);
    /* Two builds are independent systems. */
    eom_system *s1 = NULL, *s2 = NULL;
    CHECK_STATUS(eom_json_model_build(m, &s1), EOM_OK);
    CHECK_STATUS(eom_json_model_build(m, &s2), EOM_OK);
    CHECK(s1 && s2 && s1 != s2 && eom_system_item_count(s2) == 19);
    eom_system_free(s1);
    eom_system_free(s2);
    CHECK_STATUS(eom_json_model_load_string(m, "{}", NULL, 4), EOM_ERR_ARGUMENT); /* bad flags */
    eom_json_model_free(m);
}

int main(void)
{
    test_smd();
    test_bicycle();
    test_dependent_parameters();
    test_weight_g();
    test_fields();
    test_warnings();
    test_convenience();
    test_handles();
    return test_summary("json_load");
}

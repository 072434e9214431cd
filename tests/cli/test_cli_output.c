/* The JSON that `eom linearise` prints: keys in order, types, matrix
 * shapes, parameters after overrides, preload keys, warnings.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "cli_run.h"

#include <cjson/cJSON.h>

#include "test_util.h"

static const char *const keys[] = {
    "name", "parameters", "states", "inputs",    "outputs",     "input_names", "output_names",
    "state_names", "A",   "B",      "C",         "D",           "E",           "phys",
    "preloads",    "deflections",   "warnings"};
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

/* Runs eom linearise with args and parses its output (NULL on failure). */
static cJSON *linearise(const char *args)
{
    char cmd[8400];
    snprintf(cmd, sizeof cmd, "linearise %s", args);
    int code = cli_run("output", cmd);
    CHECK_MSG(code == 0, "eom %s exited %d: %s", cmd, code, cli_err);
    if (code != 0)
        return NULL;
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(cli_out, strlen(cli_out) + 1, &end, 1);
    CHECK_MSG(root != NULL, "output is not one JSON value (near '%.20s')", end ? end : "");
    return root;
}

static int int_of(const cJSON *root, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, key);
    CHECK(cJSON_IsNumber(v));
    return cJSON_IsNumber(v) ? (int)v->valuedouble : -1;
}

/* An array of rows x cols numbers (or null); [] when either is 0. */
static void check_matrix(const cJSON *root, const char *key, int rows, int cols)
{
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(root, key);
    CHECK_MSG(cJSON_IsArray(m), "%s is not an array", key);
    if (!cJSON_IsArray(m))
        return;
    int expect_rows = rows > 0 && cols > 0 ? rows : 0;
    CHECK_MSG(cJSON_GetArraySize(m) == expect_rows, "%s has %d rows, expected %d", key,
              cJSON_GetArraySize(m), expect_rows);
    const cJSON *row;
    cJSON_ArrayForEach(row, m)
    {
        CHECK_MSG(cJSON_IsArray(row) && cJSON_GetArraySize(row) == cols,
                  "%s: a row of %d, expected %d", key, cJSON_GetArraySize(row), cols);
        const cJSON *x;
        cJSON_ArrayForEach(x, row) CHECK(cJSON_IsNumber(x) || cJSON_IsNull(x));
    }
}

static void check_strings(const cJSON *arr, int n)
{
    CHECK(cJSON_IsArray(arr) && cJSON_GetArraySize(arr) == n);
    const cJSON *s;
    cJSON_ArrayForEach(s, arr) CHECK(cJSON_IsString(s));
}

/* Keys, types and shapes common to every output.  Returns the state count. */
static int check_layout(const cJSON *root, int nbodies)
{
    int i = 0;
    const cJSON *v;
    CHECK(cJSON_IsObject(root));
    cJSON_ArrayForEach(v, root)
    {
        CHECK_MSG(i < NKEYS && strcmp(v->string, keys[i]) == 0, "key %d is '%s', expected '%s'", i,
                  v->string, i < NKEYS ? keys[i] : "(none)");
        i++;
    }
    CHECK(i == NKEYS);
    CHECK(cJSON_IsString(cJSON_GetObjectItemCaseSensitive(root, "name")));
    CHECK(cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(root, "parameters")));
    int ns = int_of(root, "states"), ni = int_of(root, "inputs"), no = int_of(root, "outputs");
    check_strings(cJSON_GetObjectItemCaseSensitive(root, "input_names"), ni);
    check_strings(cJSON_GetObjectItemCaseSensitive(root, "output_names"), no);
    check_strings(cJSON_GetObjectItemCaseSensitive(root, "state_names"), ns);
    check_matrix(root, "A", ns, ns);
    check_matrix(root, "B", ns, ni);
    check_matrix(root, "C", no, ns);
    check_matrix(root, "D", no, ni);
    check_matrix(root, "E", ns, ns);
    check_matrix(root, "phys", 6 * nbodies, ns);
    const cJSON *pre = cJSON_GetObjectItemCaseSensitive(root, "preloads");
    CHECK(cJSON_IsObject(pre));
    cJSON_ArrayForEach(v, pre) { CHECK(cJSON_IsArray(v) && cJSON_GetArraySize(v) > 0); }
    const cJSON *def = cJSON_GetObjectItemCaseSensitive(root, "deflections");
    CHECK(cJSON_IsObject(def) && cJSON_GetArraySize(def) == nbodies);
    cJSON_ArrayForEach(v, def) { CHECK(cJSON_IsArray(v) && cJSON_GetArraySize(v) == 6); }
    check_strings(cJSON_GetObjectItemCaseSensitive(root, "warnings"),
                  cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "warnings")));
    return ns;
}

static double param(const cJSON *root, const char *name)
{
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(root, "parameters");
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(p, name);
    CHECK_MSG(cJSON_IsNumber(v), "parameter %s missing", name);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void test_smd(void)
{
    char args[4200];
    snprintf(args, sizeof args, "'%s' --set k=20", cli_data("smd.json"));
    cJSON *root = linearise(args);
    if (!root)
        return;
    int ns = check_layout(root, 1);
    CHECK(ns > 0);
    CHECK(strcmp(cJSON_GetObjectItemCaseSensitive(root, "name")->valuestring,
                 "Spring Mass Damper") == 0);
    CHECK(param(root, "k") == 20);
    CHECK(param(root, "c") == 0.1); /* %.17g reads back to the same double */
    CHECK(int_of(root, "inputs") == 1 && int_of(root, "outputs") == 3);
    const cJSON *names = cJSON_GetObjectItemCaseSensitive(root, "output_names");
    CHECK(strcmp(cJSON_GetArrayItem(names, 1)->valuestring, "z dot") == 0);
    names = cJSON_GetObjectItemCaseSensitive(root, "input_names");
    CHECK(strcmp(cJSON_GetArrayItem(names, 0)->valuestring, "f") == 0);
    CHECK(cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(root, "deflections"),
                                           "block") != NULL);
    CHECK(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "warnings")) == 0);
    cJSON_Delete(root);
}

static void test_bicycle(void)
{
    char args[4200];
    snprintf(args, sizeof args, "'%s' --set v=3 --set=rake=0.3", cli_data("bicycle.json"));
    cJSON *root = linearise(args);
    if (!root)
        return;
    CHECK(check_layout(root, 4) > 0);
    CHECK(param(root, "v") == 3 && param(root, "rake") == 0.3 && param(root, "g") == -9.81);
    CHECK(int_of(root, "inputs") == 1 && int_of(root, "outputs") == 2);
    cJSON_Delete(root);
}

/* Unnamed items are keyed "#INDEX"; loader warnings reach the output and
 * stderr. */
static void test_unnamed_and_warnings(void)
{
    cli_write("cli_output_model.json",
              "{\"name\": \"unnamed \\\"spring\\\"\", \"parameters\": {\"k\": 10},\n"
              " \"items\": [\n"
              "  {\"type\": \"body\", \"name\": \"block\", \"mass\": 1, \"location\": [0, 0, 1],"
              "   \"colour\": \"red\"},\n"
              "  {\"type\": \"rigid_point\", \"name\": \"slider\", \"body1\": \"block\","
              "   \"body2\": \"ground\", \"location\": [0, 0, 1], \"forces\": 2, \"moments\": 3,"
              "   \"axis\": [0, 0, 1]},\n"
              "  {\"type\": \"flex_point\", \"body1\": \"block\", \"body2\": \"ground\","
              "   \"location\": [0, 0, 0.5], \"forces\": 1, \"moments\": 0, \"axis\": [0, 0, 1],"
              "   \"stiffness\": [\"k\", 0]}]}\n");
    cJSON *root = linearise("--lenient cli_output_model.json");
    remove("cli_output_model.json");
    if (!root)
        return;
    check_layout(root, 1);
    CHECK(strcmp(cJSON_GetObjectItemCaseSensitive(root, "name")->valuestring,
                 "unnamed \"spring\"") == 0);
    const cJSON *pre = cJSON_GetObjectItemCaseSensitive(root, "preloads");
    CHECK(cJSON_GetObjectItemCaseSensitive(pre, "#2") != NULL);
    CHECK(cJSON_GetObjectItemCaseSensitive(pre, "slider") != NULL);
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(root, "warnings");
    CHECK(cJSON_GetArraySize(w) >= 1);
    if (cJSON_GetArraySize(w) >= 1)
        CHECK_CONTAINS(cJSON_GetArrayItem(w, 0)->valuestring,
                       "item 'block' (body): field 'colour': unknown field");
    CHECK_CONTAINS(cli_err, "eom: warning: cli_output_model.json: item 'block' (body)");
    cJSON_Delete(root);
}

static void test_linearise_error(void)
{
    cli_write("cli_output_bad.json",
              "{\"items\": [{\"type\": \"body\", \"name\": \"b\", \"mass\": 1},\n"
              " {\"type\": \"spring\", \"body1\": \"b\", \"body2\": \"nobody\","
              " \"location1\": [0, 0, 0], \"location2\": [0, 0, 1]}]}\n");
    CHECK(cli_run("output", "linearise cli_output_bad.json") == 1);
    CHECK_CONTAINS(cli_err, "eom: cli_output_bad.json: item #1 (spring)");
    CHECK(cli_out[0] == '\0');
    remove("cli_output_bad.json");
}

int main(void)
{
    test_smd();
    test_bicycle();
    test_unnamed_and_warnings();
    test_linearise_error();
    free(cli_out);
    free(cli_err);
    return test_summary("cli_linearise_output");
}

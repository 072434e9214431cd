/* The JSON loader on broken models: every error kind, its status and the
 * text of its message (file, item, field, line:column).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "json_helpers.h"
#include "test_util.h"

/* The models below are written with ' for " to stay readable. */
static char *dequote(const char *s)
{
    char *c = malloc(strlen(s) + 1);
    strcpy(c, s);
    for (char *p = c; *p; p++)
        if (*p == '\'')
            *p = '"';
    return c;
}

static void expect_at(int line, const char *model, int flags, int status,
                      const char *const *needles)
{
    char *json = dequote(model);
    eom_json_model *m = eom_json_model_create();
    int st = eom_json_model_load_string(m, json, "t.json", flags);
    const char *msg = eom_json_errmsg(m);
    test_checks++;
    if (st != status) {
        test_failures++;
        fprintf(stderr, "line %d: status %d, expected %d; message: %s\n", line, st, status, msg);
    }
    for (int i = 0; needles[i]; i++) {
        test_checks++;
        if (!strstr(msg, needles[i])) {
            test_failures++;
            fprintf(stderr, "line %d: '%s' does not contain '%s'\n", line, msg, needles[i]);
        }
    }
    test_checks++;
    if (strncmp(msg, "t.json:", 7) != 0) {
        test_failures++;
        fprintf(stderr, "line %d: '%s' does not start with the file name\n", line, msg);
    }
    /* A failed load leaves nothing behind. */
    CHECK(eom_json_model_parameter_count(m) == 0);
    eom_json_model_free(m);
    free(json);
}

#define EXPECT(model, flags, status, ...)              \
    do {                                               \
        const char *n_[] = {__VA_ARGS__, NULL};        \
        expect_at(__LINE__, model, flags, status, n_); \
    } while (0)

/* A model of one body with the given extra fields. */
#define BODY(fields) "{'items': [{'type': 'body', 'name': 'b'" fields "}]}"
#define SPRING(fields)                                                                      \
    "{'parameters': {'k': 2}, 'items': [{'type': 'body', 'name': 'b'}, {'type': 'spring', " \
    "'body1': 'b', 'body2': 'ground', 'location1': [0, 0, 0], 'location2': [0, 0, 1]" fields "}]}"

static void test_syntax(void)
{
    EXPECT("{\n  'items': [\n    {'type': 'body' 'name': 'x'}\n  ]\n}", 0, EOM_ERR_PARSE,
           "t.json:3:21: malformed JSON", "near '\"name\"");
    EXPECT("{'items': []} x", 0, EOM_ERR_PARSE, "t.json:1:15: malformed JSON");
    EXPECT("{'items': [", 0, EOM_ERR_PARSE, "t.json:1:", "malformed JSON");
    EXPECT("", 0, EOM_ERR_PARSE, "t.json:1:1: malformed JSON");
    EXPECT("{'items': [1,]}\n", 0, EOM_ERR_PARSE, "t.json:1:", "malformed JSON");
}

static void test_structure(void)
{
    EXPECT("[]", 0, EOM_ERR_TYPE, "must be a JSON object");
    EXPECT("{'name': 'x'}", 0, EOM_ERR_MISSING_FIELD, "key 'items'");
    EXPECT("{'items': {}}", 0, EOM_ERR_TYPE, "key 'items'");
    EXPECT("{'name': 3, 'items': []}", 0, EOM_ERR_TYPE, "key 'name'");
    EXPECT("{'parameters': [], 'items': []}", 0, EOM_ERR_TYPE, "key 'parameters'");
    EXPECT("{'items': [], 'items': []}", 0, EOM_ERR_DUPLICATE_NAME, "key 'items' given twice");
    EXPECT("{'items': [{'type': 'body', 'name': 'a'}, 7]}", 0, EOM_ERR_TYPE,
           "t.json: item #1: expected a JSON object");
}

static void test_item_heads(void)
{
    EXPECT("{'items': [{'name': 'x', 'mass': 1}]}", 0, EOM_ERR_MISSING_FIELD,
           "t.json: item 'x': field 'type'");
    EXPECT("{'items': [{'type': 'body', 'name': 'b'}, {'mass': 1}]}", 0, EOM_ERR_MISSING_FIELD,
           "t.json: item #1: field 'type'");
    EXPECT("{'items': [{'type': 3}]}", 0, EOM_ERR_TYPE, "item #0: field 'type'");
    EXPECT("{'items': [{'type': 'sprung', 'name': 's'}]}", 0, EOM_ERR_UNKNOWN_TYPE,
           "t.json: item 's': field 'type': unknown item type 'sprung'");
    EXPECT("{'items': [{'type': 'body', 'name': 4}]}", 0, EOM_ERR_TYPE, "item #0: field 'name'");
    EXPECT(BODY(", 'mass': 1, 'mass': 2"), 0, EOM_ERR_DUPLICATE_NAME,
           "item 'b' (body): field 'mass' given twice");
}

static void test_field_types(void)
{
    EXPECT(BODY(", 'mass': true"), 0, EOM_ERR_TYPE,
           "t.json: item 'b' (body): field 'mass': expected a number or an expression");
    EXPECT(BODY(", 'group': 1"), 0, EOM_ERR_TYPE,
           "item 'b' (body): field 'group': expected a string");
    EXPECT(BODY(", 'location': 1"), 0, EOM_ERR_TYPE, "field 'location': expected an array of 3");
    EXPECT(BODY(", 'location': [1, 2]"), 0, EOM_ERR_TYPE,
           "item 'b' (body): field 'location': expected an array of 3 numbers, got 2");
    EXPECT(BODY(", 'velocity': [1, null, 2]"), 0, EOM_ERR_TYPE,
           "field 'velocity', element 1: expected a number");
    EXPECT("{'items': [{'type': 'spring', 'body2': 5}]}", 0, EOM_ERR_TYPE,
           "item #0 (spring): field 'body2': expected a string naming a body");
    EXPECT(SPRING(", 'twist': 0.5"), 0, EOM_ERR_TYPE,
           "item #1 (spring): field 'twist': expected an integer, not 0.5");
    EXPECT(SPRING(", 'twist': 'k/4'"), 0, EOM_ERR_TYPE, "field 'twist': expected an integer",
           "'k/4'");
    EXPECT(SPRING(", 'twist': 1e12"), 0, EOM_ERR_TYPE, "field 'twist'");
    EXPECT("{'items': [{'type': 'flex_point', 'name': 'f', 'stiffness': [1, 2, 3]}]}", 0,
           EOM_ERR_TYPE,
           "item 'f' (flex_point): field 'stiffness': expected an array of 2 numbers, got 3");
    EXPECT("{'items': [{'type': 'weight', 'body': 'b', 'g': [0, 9.81]}]}", 0, EOM_ERR_TYPE,
           "item #0 (weight): field 'g': expected an array of 3 numbers, got 2");
    EXPECT("{'items': [{'type': 'weight', 'body': 'b', 'g': false}]}", 0, EOM_ERR_TYPE,
           "field 'g': expected a number or an array of 3 numbers");
    /* Only weight.g may be a scalar. */
    EXPECT("{'items': [{'type': 'load', 'body': 'ground', 'force': 3}]}", 0, EOM_ERR_TYPE,
           "item #0 (load): field 'force': expected an array of 3 numbers");
}

static void test_expressions(void)
{
    EXPECT(BODY(", 'mass': '2*'"), 0, EOM_ERR_EXPRESSION,
           "t.json: item 'b' (body): field 'mass': ", "'2*'");
    EXPECT(BODY(", 'mass': 'mm'"), 0, EOM_ERR_UNKNOWN_PARAMETER,
           "item 'b' (body): field 'mass': unknown name 'mm'", "expression 'mm'");
    EXPECT(BODY(", 'location': [0, '1+sinn(2)', 0]"), 0, EOM_ERR_EXPRESSION,
           "item 'b' (body): field 'location', element 1: unknown function 'sinn'", "'1+sinn(2)'");
    EXPECT(BODY(", 'mass': '(1'"), 0, EOM_ERR_EXPRESSION, "field 'mass'", "'(1'");
    EXPECT(BODY(", 'mass': ''"), 0, EOM_ERR_EXPRESSION, "field 'mass': empty expression");
    EXPECT(SPRING(", 'stiffness': 'k*kk'"), 0, EOM_ERR_UNKNOWN_PARAMETER,
           "item #1 (spring): field 'stiffness'", "'kk'");
    EXPECT(BODY(", 'mass': 'atan2(1)'"), 0, EOM_ERR_EXPRESSION, "field 'mass'", "atan2");
}

static void test_not_finite(void)
{
    EXPECT(BODY(", 'mass': '1/0'"), 0, EOM_ERR_NOT_FINITE,
           "item 'b' (body): field 'mass': expression '1/0' is not finite");
    EXPECT(BODY(", 'mass': 1e999"), 0, EOM_ERR_NOT_FINITE, "item 'b' (body): field 'mass'");
    EXPECT(BODY(", 'location': [0, 0, 'sqrt(-1)']"), 0, EOM_ERR_NOT_FINITE,
           "field 'location', element 2", "'sqrt(-1)'");
    EXPECT("{'parameters': {'z': 0}, 'items': [{'type': 'body', 'name': 'b', 'mass': 'log(z)'}]}",
           0, EOM_ERR_NOT_FINITE, "field 'mass'", "'log(z)'");
}

static void test_parameters(void)
{
    EXPECT("{'parameters': {'a': 'b', 'b': 1}, 'items': []}", 0, EOM_ERR_UNKNOWN_PARAMETER,
           "t.json: parameter 'a': parameter 'b' used before it is defined");
    EXPECT("{'parameters': {'a': 'q+1'}, 'items': []}", 0, EOM_ERR_UNKNOWN_PARAMETER,
           "parameter 'a': unknown name 'q'");
    EXPECT("{'parameters': {'a': true}, 'items': []}", 0, EOM_ERR_TYPE, "parameter 'a'");
    EXPECT("{'parameters': {'a': [1]}, 'items': []}", 0, EOM_ERR_TYPE, "parameter 'a'");
    EXPECT("{'parameters': {'a': '1/0'}, 'items': []}", 0, EOM_ERR_NOT_FINITE, "parameter 'a'",
           "not finite");
    EXPECT("{'parameters': {'a': 1, 'a': 2}, 'items': []}", 0, EOM_ERR_DUPLICATE_NAME,
           "parameter 'a' defined twice");
    EXPECT("{'parameters': {'pi': 3}, 'items': []}", 0, EOM_ERR_DUPLICATE_NAME, "parameter 'pi'");
    EXPECT("{'parameters': {'a': '1+'}, 'items': []}", 0, EOM_ERR_EXPRESSION, "parameter 'a'",
           "'1+'");
}

/* Unknown names are errors by default, with the nearest valid names; the
 * lenient flag makes them warnings. */
static void test_strict(void)
{
    EXPECT(BODY(", 'colour': 'red'"), 0, EOM_ERR_UNKNOWN_FIELD,
           "t.json: item 'b' (body): field 'colour': unknown field");
    EXPECT(BODY(", 'colour': 'red'"), EOM_JSON_STRICT, EOM_ERR_UNKNOWN_FIELD, "'colour'");
    EXPECT("{'items': [], 'author': 'me'}", 0, EOM_ERR_UNKNOWN_FIELD,
           "unknown top-level key 'author'");
    /* the misspellings of the issue, each with its nearest valid name */
    EXPECT(BODY(", 'mas': 1"), 0, EOM_ERR_UNKNOWN_FIELD,
           "field 'mas': unknown field; did you mean 'mass'?");
    EXPECT(SPRING(", 'stifness': 3"), 0, EOM_ERR_UNKNOWN_FIELD,
           "item #1 (spring): field 'stifness': unknown field; did you mean 'stiffness'?");
    EXPECT("{'item': []}", 0, EOM_ERR_UNKNOWN_FIELD, "did you mean 'items'?");
    EXPECT(BODY(", 'colour': 'red'"), 0, EOM_ERR_UNKNOWN_FIELD, "unknown field");
    /* nothing near 'colour': no suggestion */
    eom_json_model *m = eom_json_model_create();
    char *json = dequote(BODY(", 'colour': 'red'"));
    CHECK_STATUS(eom_json_model_load_string(m, json, NULL, 0), EOM_ERR_UNKNOWN_FIELD);
    CHECK(strstr(eom_json_errmsg(m), "did you mean") == NULL);
    /* lenient: the same model loads */
    CHECK_STATUS(eom_json_model_load_string(m, json, NULL, EOM_JSON_LENIENT), EOM_OK);
    CHECK_STATUS(eom_json_model_load_string(m, json, NULL, EOM_JSON_LENIENT | EOM_JSON_STRICT),
                 EOM_ERR_ARGUMENT);
    free(json);
    eom_json_model_free(m);
}

/* An unknown item type: the nearest types and the list of all of them;
 * lenient: a warning, and the item is left out. */
static void test_unknown_type(void)
{
    EXPECT("{'items': [{'type': 'sprng', 'name': 's'}]}", 0, EOM_ERR_UNKNOWN_TYPE,
           "item 's': field 'type': unknown item type 'sprng'; did you mean 'spring'?",
           "(valid types: body, ", ", sensor, tyre, coordinate)");
    eom_json_model *m = eom_json_model_create();
    char *json = dequote("{'items': [{'type': 'body', 'name': 'a', 'mass': 1}, "
                         "{'type': 'sprng', 'name': 's', 'stiffness': 1}, "
                         "{'type': 'body', 'name': 'c', 'mass': 2}]}");
    CHECK_STATUS(eom_json_model_load_string(m, json, "u.json", EOM_JSON_LENIENT), EOM_OK);
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    CHECK(eom_system_item_count(sys) == 2);
    CHECK(eom_warning_count(sys) == 1);
    if (eom_warning_count(sys) == 1)
        CHECK_CONTAINS(eom_warning(sys, 0),
                       "u.json: item 's': field 'type': unknown item type 'sprng', the item, "
                       "ignored; did you mean 'spring'?");
    eom_system_free(sys);
    free(json);
    eom_json_model_free(m);
}

/* Values fine in the file but not after an override are reported by the
 * build, naming item, field and expression. */
static void test_build_errors(void)
{
    eom_json_model *m = eom_json_model_create();
    char *json = dequote("{'parameters': {'a': 1, 'n': 2}, 'items': [{'type': 'body', 'name': 'b',"
                         " 'mass': '1/a'}, {'type': 'rigid_point', 'forces': 'n'}]}");
    CHECK_STATUS(eom_json_model_load_string(m, json, "o.json", 0), EOM_OK);
    free(json);
    eom_system *sys = (eom_system *)1;
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", 0), EOM_OK);
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_ERR_NOT_FINITE);
    CHECK(sys == NULL);
    CHECK_CONTAINS(eom_json_errmsg(m), "o.json: item 'b' (body): field 'mass': expression '1/a'");
    CHECK_STATUS(eom_json_model_set_parameter(m, "a", 2), EOM_OK);
    CHECK_STATUS(eom_json_model_set_parameter(m, "n", 1.5), EOM_OK);
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_ERR_TYPE);
    CHECK_CONTAINS(eom_json_errmsg(m),
                   "o.json: item #1 (rigid_point): field 'forces': expected an integer");
    CHECK_STATUS(eom_json_model_set_parameter(m, "n", 3), EOM_OK);
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    eom_system_free(sys);
    eom_json_model_free(m);
}

static void test_files(void)
{
    eom_json_model *m = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_file(m, "no/such/model.json", 0), EOM_ERR_IO);
    CHECK_CONTAINS(eom_json_errmsg(m), "no/such/model.json: cannot open");
    CHECK_STATUS(eom_json_model_load_file(
                     m, getenv("EOM_TEST_DATA") ? getenv("EOM_TEST_DATA") : EOM_TEST_DATA, 0),
                 EOM_ERR_IO); /* a directory */
    CHECK_STATUS(eom_json_model_load_file(m, NULL, 0), EOM_ERR_ARGUMENT);

    /* A syntax error in a file names the file, line and column.  The file
     * is written in the test's own (build) directory. */
    const char *path = "json_errors_bad.json";
    FILE *fp = fopen(path, "w");
    CHECK(fp);
    if (fp) {
        fputs("{\n  \"items\": [\n    {\"type\": \"body\",, }\n  ]\n}\n", fp);
        fclose(fp);
        CHECK_STATUS(eom_json_model_load_file(m, path, 0), EOM_ERR_PARSE);
        CHECK_CONTAINS(eom_json_errmsg(m), "json_errors_bad.json:3:");
        CHECK_CONTAINS(eom_json_errmsg(m), "malformed JSON");
        remove(path);
    }
    /* An embedded NUL is not silently taken as the end. */
    fp = fopen(path, "wb");
    if (fp) {
        fwrite("{\"items\": []}\0junk", 1, 18, fp);
        fclose(fp);
        CHECK_STATUS(eom_json_model_load_file(m, path, 0), EOM_ERR_PARSE);
        CHECK_CONTAINS(eom_json_errmsg(m), "NUL");
        remove(path);
    }
    eom_json_model_free(m);
}

/* Physics is checked by eom_linearise, which names items by the same
 * index: each JSON item is one item of the system. */
static void test_linearise_labels(void)
{
    eom_json_model *m = eom_json_model_create();
    char *json = dequote("{'items': [{'type': 'body', 'name': 'b', 'mass': 1},"
                         " {'type': 'weight', 'body': 'b'},"
                         " {'type': 'spring', 'body1': 'b', 'body2': 'nobody',"
                         "  'location1': [0, 0, 0], 'location2': [0, 0, 1]}]}");
    CHECK_STATUS(eom_json_model_load_string(m, json, "p.json", 0), EOM_OK);
    free(json);
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    CHECK(eom_system_item_count(sys) == 3);
    int type = -1;
    CHECK(eom_system_item(sys, 2, &type) && type == EOM_ITEM_SPRING);
    eom_result *res = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_ERR_UNKNOWN_BODY);
    CHECK_CONTAINS(eom_errmsg(sys), "item #2 (spring)");
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(m);
}

int main(void)
{
    test_syntax();
    test_structure();
    test_item_heads();
    test_field_types();
    test_expressions();
    test_not_finite();
    test_parameters();
    test_strict();
    test_unknown_type();
    test_build_errors();
    test_files();
    test_linearise_labels();
    return test_summary("json_errors");
}

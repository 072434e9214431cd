/* The eom program: help, version, usage errors, error messages.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "cli_run.h"

#include "eom/eom.h"
#include "test_util.h"

static void test_help_and_version(void)
{
    CHECK(cli_run("basic", "--help") == 0);
    CHECK_CONTAINS(cli_out, "usage: eom");
    CHECK_CONTAINS(cli_out, "linearise");
    CHECK(cli_run("basic", "--version") == 0);
    CHECK_CONTAINS(cli_out, eom_version_string());
    CHECK_CONTAINS(cli_out, EOM_VERSION_STRING);
    CHECK(cli_run("basic", "linearise --help") == 0);
    CHECK_CONTAINS(cli_out, "usage: eom linearise MODEL.json");
    CHECK_CONTAINS(cli_out, "--set NAME=VALUE");
    CHECK_CONTAINS(cli_out, "--lenient");
    CHECK(cli_err[0] == '\0');
}

static void test_usage_errors(void)
{
    static const char *const cases[] = {
        "",           /* no command */
        "frobnicate", /* unknown command */
        "linearise",  /* no model */
        "linearise a.json b.json",
        "linearise --bogus a.json",
        "linearise a.json --set",
        "linearise a.json --set k",
        "linearise a.json --set =1",
        "linearise a.json --set k=",
        "linearise a.json --set k=abc",
        "linearise a.json --set k=1x",
        "linearise a.json --set=k=",
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int code = cli_run("basic", cases[i]);
        CHECK_MSG(code == 2, "'eom %s' exited %d", cases[i], code);
        CHECK_CONTAINS(cli_err, "usage: eom");
        CHECK(cli_out[0] == '\0');
    }
    /* run: a missing model is a usage error, a missing file an error */
    CHECK(cli_run("basic", "run") == 2);
    CHECK_CONTAINS(cli_err, "usage: eom run");
    CHECK(cli_run("basic", "run x.json") == 1);
    CHECK_CONTAINS(cli_err, "eom: x.json: cannot open");
}

static void test_error_reports(void)
{
    /* A missing file: "eom: FILE: message", the file named once. */
    CHECK(cli_run("basic", "linearise no-such-dir/model.json") == 1);
    CHECK(strcmp(cli_err,
                 "eom: no-such-dir/model.json: cannot open: No such file or directory\n") == 0);
    CHECK(cli_out[0] == '\0');

    cli_write("cli_basic_bad.json",
              "{\n  \"items\": [\n    {\"type\": \"body\" \"name\": \"x\"}\n  ]\n}\n");
    CHECK(cli_run("basic", "linearise cli_basic_bad.json") == 1);
    CHECK_CONTAINS(cli_err, "eom: cli_basic_bad.json:3:21: malformed JSON");
    CHECK(count_of(cli_err, "cli_basic_bad.json") == 1);
    remove("cli_basic_bad.json");

    char args[4200];
    snprintf(args, sizeof args, "linearise '%s' --set kk=2", cli_data("smd.json"));
    CHECK(cli_run("basic", args) == 1);
    CHECK_CONTAINS(cli_err, "unknown parameter 'kk'");
    CHECK(count_of(cli_err, "smd.json") == 1);
    CHECK(strncmp(cli_err, "eom: ", 5) == 0);

    cli_write("cli_basic_strict.json",
              "{\"items\": [{\"type\": \"body\", \"name\": \"b\", \"mass\": 1, \"colour\": 3}]}");
    CHECK(cli_run("basic", "linearise cli_basic_strict.json") == 1); /* the default */
    CHECK(strcmp(cli_err, "eom: cli_basic_strict.json: item 'b' (body): field 'colour': "
                          "unknown field\n") == 0);
    CHECK(cli_run("basic", "linearise --strict cli_basic_strict.json") == 1); /* old spelling */
    CHECK(cli_run("basic", "linearise --lenient cli_basic_strict.json") == 0);
    CHECK_CONTAINS(cli_err, "eom: warning: cli_basic_strict.json: item 'b' (body): field "
                            "'colour': unknown field, ignored");
    cli_write("cli_basic_strict.json",
              "{\"items\": [{\"type\": \"body\", \"name\": \"b\", \"mas\": 1}]}");
    CHECK(cli_run("basic", "linearise cli_basic_strict.json") == 1);
    CHECK_CONTAINS(cli_err, "field 'mas': unknown field; did you mean 'mass'?");
    /* lenient: the massless free body left by the misspelling is named */
    CHECK(cli_run("basic", "linearise --lenient cli_basic_strict.json") == 0);
    CHECK_CONTAINS(cli_err, "eom: warning: item 'b' (body) has no mass and no inertia, and no "
                            "stiffness or constraint holds it");
    remove("cli_basic_strict.json");

    cli_write("cli_basic_expr.json",
              "{\"items\": [{\"type\": \"body\", \"name\": \"b\", \"mass\": \"2*q\"}]}");
    CHECK(cli_run("basic", "linearise cli_basic_expr.json") == 1);
    CHECK_CONTAINS(cli_err,
                   "eom: cli_basic_expr.json: item 'b' (body): field 'mass': unknown name 'q'");
    remove("cli_basic_expr.json");
}

int main(void)
{
    test_help_and_version();
    test_usage_errors();
    test_error_reports();
    free(cli_out);
    free(cli_err);
    return test_summary("cli_basic");
}

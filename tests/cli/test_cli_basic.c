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

/* The GNU conventions of issue 18: help, --version, the long spellings,
 * "-" for standard input, expressions in --set, the caret under a syntax
 * error. */
static void test_conventions(void)
{
    static const struct {
        const char *args;
        int code;
        const char *needles[5]; /* in stdout for status 0, else in stderr */
    } runs[] = {
        {"help", 0, {"usage: eom COMMAND"}},
        {"help run", 0, {"usage: eom run MODEL.json", "--no-report", "--no-animate",
                         "EOM_PDFLATEX_TIMEOUT"}},
        {"help frobnicate", 2, {"unknown command 'frobnicate'"}},
        {"--version", 0, {"cJSON 1.", "LAPACK ", "SLICOT ", "SuiteSparse "}},
    };
    for (size_t r = 0; r < sizeof runs / sizeof runs[0]; r++) {
        CHECK(cli_run("basic", runs[r].args) == runs[r].code);
        for (int k = 0; k < 5 && runs[r].needles[k]; k++)
            CHECK_CONTAINS(runs[r].code ? cli_err : cli_out, runs[r].needles[k]);
    }

    char args[6000];
    /* standard input, named <stdin> in messages */
    snprintf(args, sizeof args, "linearise - --set 'k=2*pi' < '%s'", cli_data("smd.json"));
    CHECK(cli_run("basic", args) == 0);
    CHECK_CONTAINS(cli_out, "\"k\": 6.283185307179586");
    snprintf(args, sizeof args, "linearise - --set 'k=m*3' < '%s'", cli_data("smd.json"));
    CHECK(cli_run("basic", args) == 0);
    CHECK_CONTAINS(cli_out, "\"k\": 3,");
    snprintf(args, sizeof args, "linearise - --set k=1x < '%s'", cli_data("smd.json"));
    CHECK(cli_run("basic", args) == 1);
    CHECK_CONTAINS(cli_err, "eom: <stdin>: parameter 'k': ");
    CHECK_CONTAINS(cli_err, "'1x'");

    cli_write("cli_basic_caret.json", "{\n  \"items\": [\n    {\"type\": \"body\" \"name\": \"x\"}\n  ]\n}\n");
    CHECK(cli_run("basic", "linearise - < cli_basic_caret.json") == 1);
    CHECK(strcmp(cli_err, "eom: <stdin>:3:21: malformed JSON near '\"name\": \"x\"}'\n"
                          "        {\"type\": \"body\" \"name\": \"x\"}\n"
                          "                        ^\n") == 0);
    remove("cli_basic_caret.json");
    /* an unknown item type lists the valid ones */
    cli_write("cli_basic_type.json", "{\"items\": [{\"type\": \"sprng\"}]}");
    CHECK(cli_run("basic", "linearise cli_basic_type.json") == 1);
    CHECK_CONTAINS(cli_err, "unknown item type 'sprng'; did you mean 'spring'? (valid types: body,");
    remove("cli_basic_type.json");

    /* the long spellings and the old ones: no report.tex, no vrml/ */
    const char *const spellings[] = {"--no-report --no-animate", "--noreport --noanimate"};
    for (int i = 0; i < 2; i++) {
        snprintf(args, sizeof args,
                 "run '%s' --out cli_basic_run %s >/dev/null && { ls -R cli_basic_run; "
                 "rm -rf cli_basic_run; }", cli_data("smd.json"), spellings[i]);
        CHECK(cli_run("basic", args) == 0);
        CHECK_CONTAINS(cli_out, "results.json");
        CHECK(strstr(cli_out, "report.tex") == NULL && strstr(cli_out, "vrml") == NULL);
    }
#ifdef EOM_TEST_HAVE_REPORT
    /* a report wanted and no pdflatex: one line says so (an eom built
     * without libeom-report says that instead: tests/cli/no_modules.sh) */
    snprintf(args, sizeof args,
             "--version >/dev/null; { PATH=/nonexistent '%s' run '%s' --out cli_basic_run "
             "--no-animate >/dev/null; rm -rf cli_basic_run; }", EOM_CLI, cli_data("smd.json"));
    cli_run("basic", args);
    CHECK_CONTAINS(cli_err, "pdflatex is not on the PATH");
    CHECK(count_of(cli_err, "\n") == 1);
#endif
}

int main(void)
{
    test_help_and_version();
    test_usage_errors();
    test_error_reports();
    test_conventions();
    free(cli_out);
    free(cli_err);
    return test_summary("cli_basic");
}

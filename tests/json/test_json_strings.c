/* The loader's strings and cJSON's failures (issue 14):
 * - "\u0000" in any string (a name, a body reference, a key, the system
 *   name) is an error naming the item and field, not a name cut short;
 *   "\\u0000" (an escaped backslash) is plain text; a \u escape without
 *   four hex digits (which cJSON reads as U+0000) is a syntax error;
 * - a string that is not UTF-8 is an error naming where it is; UTF-8
 *   text, raw or escaped, is kept byte for byte;
 * - a failed cJSON allocation is EOM_ERR_NOMEM, not "malformed JSON"
 *   (cJSON's allocations fail one by one through its hooks);
 * - the allocation-free check that tells the two apart (src/json/syntax.c,
 *   compiled in) accepts exactly what cJSON accepts: crafted cases, and
 *   mutations of every example model.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dir_files.h"
#include "json/syntax.h"
#include "json_helpers.h"
#include "test_util.h"

/* A body "block" held by a spring to ground: NAME, REF, UNITS and KEY are
 * pasted in (KEY: the name of the mass field). */
static char *model_text(const char *name, const char *ref, const char *key)
{
    static char buf[4096];
    snprintf(buf, sizeof buf,
             "{\"name\": \"t\", \"parameters\": {\"m\": 1},\n"
             " \"items\": [{\"type\": \"body\", \"name\": \"%s\", \"%s\": \"m\", \"location\": [0,0,1]},\n"
             "  {\"type\": \"flex_point\", \"name\": \"s\", \"body1\": \"%s\", \"body2\": \"ground\",\n"
             "   \"location\": [0,0,0], \"forces\": 3, \"moments\": 3, \"stiffness\": [1,1]}]}",
             name, key, ref);
    return buf;
}

/* Loads text; checks the status and that the message holds each of the
 * NULL-terminated needles. */
static void expect(const char *text, int status, const char *const *needles, const char *what)
{
    eom_json_model *m = eom_json_model_create();
    int st = eom_json_model_load_string(m, text, "t.json", 0);
    CHECK_MSG(st == status, "%s: status %d (%s), expected %d", what, st, eom_json_errmsg(m),
              status);
    for (int i = 0; needles && needles[i]; i++)
        CHECK_MSG(strstr(eom_json_errmsg(m), needles[i]) != NULL, "%s: message '%s' lacks '%s'",
                  what, eom_json_errmsg(m), needles[i]);
    eom_json_model_free(m);
}

static void nul_escapes(void)
{
    /* Two bodies that differ only after the NUL: once "block" twice. */
    const char *two = "{\"items\": [{\"type\": \"body\", \"name\": \"block\\u0000A\", \"mass\": 1,"
                      " \"location\": [0,0,0]}, {\"type\": \"body\", \"name\": \"block\\u0000B\","
                      " \"mass\": 1, \"location\": [0,0,1]}]}";
    expect(two, EOM_ERR_INVALID_VALUE,
           (const char *const[]){"item #0: field 'name'", "\\u0000", NULL}, "two names");
    /* Once taken for ground. */
    expect(model_text("b", "ground\\u0000 or not", "mass"), EOM_ERR_INVALID_VALUE,
           (const char *const[]){"item #1: field 'body1'", "NUL", NULL}, "ground or not");
    expect("{\"name\": \"sys\\u0000tem\", \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"key 'name'", "\\u0000", NULL}, "system name");
    expect("{\"parameters\": {\"m\\u0000x\": 1}, \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"key 'parameters'", "parameter name", NULL}, "parameter name");
    expect(model_text("b", "b", "mass\\u0000"), EOM_ERR_INVALID_VALUE,
           (const char *const[]){"item #0", "field name", NULL}, "field name");
    expect("{\"parameters\": {\"m\": \"1+\\u0000\"}, \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"parameter 'm'", NULL}, "expression");
    /* A \u escape whose characters are not hex digits: cJSON would read
     * U+0000 and cut the name. */
    expect(model_text("bl\\u00zzock", "bl", "mass"), EOM_ERR_PARSE,
           (const char *const[]){"t.json:2:", "malformed JSON", "four hex digits", NULL},
           "bad \\u escape");
    /* An escaped backslash before u0000 is six characters of text. */
    eom_json_model *m = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_string(m, model_text("a\\\\u0000b", "a\\\\u0000b", "mass"),
                                            "t.json", 0),
                 EOM_OK);
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    int type;
    const eom_body_desc *b = eom_system_item(sys, 0, &type);
    CHECK(b && strcmp(b->name, "a\\u0000b") == 0);
    eom_system_free(sys);
    eom_json_model_free(m);
}

static void utf8(void)
{
    static const struct {
        const char *bytes, *what;
    } bad[] = {{"\xff", "0xff"},           {"b\xc3(", "cut short"},   {"\xc0\xaf", "overlong"},
               {"\xed\xa0\x80", "surrogate"}, {"\xf4\x90\x80\x80", "beyond U+10FFFF"},
               {"\xe2\x82", "cut at the end"}, {"\x80", "stray continuation"}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char name[32];
        snprintf(name, sizeof name, "x%s", bad[k].bytes);
        expect(model_text(name, "b", "mass"), EOM_ERR_INVALID_VALUE,
               (const char *const[]){"item #0: field 'name'", "not valid UTF-8", NULL}, bad[k].what);
        expect(model_text("b", name, "mass"), EOM_ERR_INVALID_VALUE,
               (const char *const[]){"item #1: field 'body1'", "UTF-8", NULL}, bad[k].what);
    }
    expect("{\"parameters\": {\"m\xff\": 1}, \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"parameter name", "UTF-8", NULL}, "parameter name");
    expect("{\"parameters\": {\"m\": \"2*\xc3\"}, \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"parameter 'm'", "UTF-8", NULL}, "expression");
    expect("{\"na\xffme\": 1, \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"top-level key", "UTF-8", NULL}, "top-level key");
    expect("{\"x\": {\"deep\": [\"\xff\"]}, \"items\": []}", EOM_ERR_INVALID_VALUE,
           (const char *const[]){"key 'x'", "UTF-8", NULL}, "an unknown key's value");
    /* Good UTF-8, raw and as escapes (a surrogate pair), is kept. */
    const char *good = "Zweir\xc3\xa4" "der \xe2\x82\xac \xf0\x9d\x84\x9e";
    char text[256];
    snprintf(text, sizeof text, "%s\\ud834\\udd1e", good);
    eom_json_model *m = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_string(m, model_text(text, text, "mass"), "t.json", 0), EOM_OK);
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    int type;
    const eom_body_desc *b = eom_system_item(sys, 0, &type);
    char want[256];
    snprintf(want, sizeof want, "%s\xf0\x9d\x84\x9e", good);
    CHECK(b && strcmp(b->name, want) == 0);
    eom_system_free(sys);
    eom_json_model_free(m);
}

/* ---- cJSON's allocations, failing one at a time ---- */

static long cjson_calls, cjson_fail_at;
static int cjson_failed;

static void *failing_malloc(size_t n)
{
    if (++cjson_calls == cjson_fail_at) {
        cjson_failed = 1;
        return NULL;
    }
    return malloc(n);
}

static void cjson_nomem(void)
{
    char *text = test_read_text(data_path("bicycle.json"));
    CHECK(text != NULL);
    if (!text)
        return;
    cJSON_Hooks hooks = {failing_malloc, free};
    cJSON_InitHooks(&hooks);
    long walked = 0;
    for (long k = 1;; k++) {
        cjson_calls = 0;
        cjson_fail_at = k;
        cjson_failed = 0;
        eom_json_model *m = eom_json_model_create();
        int st = eom_json_model_load_string(m, text, "bicycle.json", 0);
        if (!cjson_failed) {
            CHECK_MSG(st == EOM_OK, "no failure: %s", eom_json_errmsg(m));
            eom_json_model_free(m);
            break;
        }
        walked++;
        CHECK_MSG(st == EOM_ERR_NOMEM && strstr(eom_json_errmsg(m), "out of memory"),
                  "cJSON allocation %ld failed: status %d (%s), expected EOM_ERR_NOMEM", k, st,
                  eom_json_errmsg(m));
        eom_json_model_free(m);
    }
    cJSON_InitHooks(NULL);
    printf("cJSON allocation failures walked: %ld\n", walked);
    CHECK(walked > 100);
    free(text);
}

/* ---- eomj_json_valid against cJSON ---- */

static long compared, disagreed, bad_escapes;

/* The one difference by design: a \u escape without four hex digits,
 * which cJSON reads as U+0000, is refused by the check (the loader
 * refuses such text before cJSON parses it, eomj_scan_escapes, so the
 * check is never asked about it).  Excused only when it is the whole
 * difference: the text with the four characters after each such \u
 * made "0000" (as cJSON reads them) must pass the check. */
static int lax_escapes_only(const char *text, size_t len)
{
    size_t nuls, bad;
    if (eomj_scan_escapes(text, len, &nuls, &bad) == 0)
        return 0;
    char *copy = malloc(len + 1);
    if (!copy)
        return 0;
    memcpy(copy, text, len);
    copy[len] = '\0';
    int patched = 1; /* each patch moves the first bad \u further on */
    while (patched && eomj_scan_escapes(copy, len, &nuls, &bad) != 0) {
        patched = bad + 6 <= len;
        if (patched)
            memcpy(copy + bad + 2, "0000", 4);
    }
    int excused = patched && eomj_json_valid(copy, len);
    free(copy);
    return excused;
}

static void compare(const char *text, size_t len, const char *what)
{
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, &end, 1);
    int theirs = root != NULL, ours = eomj_json_valid(text, len);
    cJSON_Delete(root);
    compared++;
    if (theirs && !ours && lax_escapes_only(text, len)) {
        bad_escapes++;
        return;
    }
    if (theirs != ours && disagreed++ < 10)
        CHECK_MSG(0, "%s: cJSON %s, eomj_json_valid %s: '%.80s'", what,
                  theirs ? "accepts" : "refuses", ours ? "accepts" : "refuses", text);
}

static void compare_str(const char *text) { compare(text, strlen(text), "crafted"); }

static void nested(int depth)
{
    char *s = malloc(2 * (size_t)depth + 1);
    for (int i = 0; i < depth; i++) {
        s[i] = '[';
        s[2 * depth - 1 - i] = ']';
    }
    s[2 * depth] = '\0';
    compare_str(s);
    free(s);
}

static void crafted(void)
{
    static const char *cases[] = {
        "", " ", "0", "01", "-0", "1.", "-.5", ".5", "1e", "1e5", "1e+", "1E-2", "[1e]", "[1.e5]",
        "+1", "--1", "-", "1-2", "[1-2]", "0x10", "null", "nul", "nullx", "true", "tru", "false",
        "[]", "[1,]", "[,1]", "{}", "{\"a\"}", "{\"a\":}", "{\"a\":1,}", "{\"a\":1 \"b\":2}",
        "{1:2}", "\"abc", "\"a\\x\"", "\"a\\u12\"", "\"\\ud800\"", "\"\\udc00\"",
        "\"\\ud800\\u0041\"", "\"\\ud834\\udd1e\"", "\"\\ud800\\", "\"raw\ttab\"",
        "\"\x01\"", "\x01[1]\x1f", "\xef\xbb\xbf{}", "\xef\xbb{}", "[1] x", "[1]\n", "\"\\/\"",
        "[\"\\b\\f\\n\\r\\t\\\"\\\\\"]", "{\"a\":[{\"b\":null}]}", "1 2", "[1 2]", "[\"a\" \"b\"]",
        "\xff", "\"\xff\xfe\"", "[1]]", "[[1]", "{\"a\":1}}", "123456789012345678901234567890"
        "123456789012345678901234567890123", "1234567890123456789012345678901234567890"
        "123456789012345678901234",
        "-1234567890123456789012345678901234567890123456789012345678901.5",
        "-1234567890123456789012345678901234567890123456789012345678901.55"};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        compare_str(cases[k]);
    /* the difference by design (compare): cJSON reads "\u12zz" as U+0000,
     * the check refuses it (were cJSON to refuse it too, the excuse in
     * compare would be moot and this fails) */
    const char *bad_hex = "[\"a\\u12zz\"]";
    cJSON *lenient = cJSON_Parse(bad_hex);
    CHECK_MSG(lenient != NULL, "cJSON refuses %s", bad_hex);
    cJSON_Delete(lenient);
    CHECK(!eomj_json_valid(bad_hex, strlen(bad_hex)));
    nested(999);
    nested(1000);
    nested(1001);
}

static unsigned long long rng = 88172645463325252ULL;
static unsigned next_random(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (unsigned)(rng >> 11);
}

/* Each model: deleted, replaced and inserted bytes (JSON's own characters
 * mostly, where a change matters), a few at a time. */
static void mutate(const char *text, size_t len)
{
    static const char alphabet[] = "{}[]\",:\\u0123456789eE.+-tfn \t\n\x01\xff";
    char *buf = malloc(len + 8);
    for (int round = 0; round < 300; round++) {
        size_t n = len;
        memcpy(buf, text, len);
        int edits = 1 + (int)(next_random() % 3);
        for (int e = 0; e < edits && n > 0; e++) {
            size_t at = next_random() % n;
            char c = alphabet[next_random() % (sizeof alphabet - 1)];
            switch (next_random() % 3) {
            case 0: memmove(buf + at, buf + at + 1, n - at - 1), n--; break;
            case 1: buf[at] = c; break;
            default: memmove(buf + at + 1, buf + at, n - at), buf[at] = c, n++;
            }
        }
        buf[n] = '\0';
        if (strlen(buf) == n)
            compare(buf, n, "mutation");
    }
    free(buf);
}

static void mutations(void)
{
    char folder[4096];
    snprintf(folder, sizeof folder, "%s", data_path("models"));
    char *names[256];
    int nn = test_dir_files(folder, ".json", names, 256);
    CHECK(nn > 0);
    for (int i = 0; i < nn; i++) {
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", folder, names[i]);
        FILE *fp = fopen(path, "rb");
        if (!fp)
            continue;
        static char text[1 << 20];
        size_t n = fread(text, 1, sizeof text - 1, fp);
        fclose(fp);
        text[n] = '\0';
        compare(text, n, names[i]);
        mutate(text, n);
    }
    test_dir_files_free(names, nn);
    printf("syntax check compared with cJSON on %ld texts, %ld disagreements, %ld \\u escapes "
           "without four hex digits (refused by the check only, by design)\n",
           compared, disagreed, bad_escapes);
}

int main(void)
{
    nul_escapes();
    utf8();
    cjson_nomem();
    crafted();
    mutations();
    return test_summary("json_strings");
}

/* The loader on damaged input: every truncation and many byte mutations of
 * the test models must give a status (never a crash, leak or hang), and a
 * message that starts with the file name.  Run under AddressSanitizer.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdlib.h>
#include <string.h>

#include "json_helpers.h"
#include "test_util.h"

/* Loads text; if it loads, builds and linearises it too.  Returns 1 if
 * the load succeeded. */
static int try_load(eom_json_model *m, const char *text)
{
    int st = eom_json_model_load_string(m, text, "r.json", 0);
    if (st != EOM_OK) {
        CHECK(st < 0);
        CHECK(strncmp(eom_json_errmsg(m), "r.json", 6) == 0);
        return 0;
    }
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_build(m, &sys), EOM_OK);
    eom_result *res = NULL;
    eom_linearise(sys, &res); /* any status: physics may be broken now */
    eom_result_free(res);
    eom_system_free(sys);
    return 1;
}

static unsigned next(unsigned *state)
{
    *state = *state * 1103515245u + 12345u;
    return (*state >> 16) & 0x7fff;
}

static void damage(const char *name, unsigned seed)
{
    char *text = test_read_text(data_path(name));
    CHECK(text);
    if (!text)
        return;
    size_t len = strlen(text);
    eom_json_model *m = eom_json_model_create();
    CHECK(try_load(m, text) == 1);
    char *copy = malloc(len + 1);
    for (size_t cut = 0; cut < len; cut++) { /* truncations */
        memcpy(copy, text, cut);
        copy[cut] = '\0';
        try_load(m, copy);
    }
    static const char bytes[] = "{}[]\",:0123456789.e-+*/^()abcxyz \n\\";
    int loaded = 0;
    for (int round = 0; round < 1500; round++) { /* 1 to 3 bytes changed */
        memcpy(copy, text, len + 1);
        int changes = 1 + (int)(next(&seed) % 3);
        for (int k = 0; k < changes; k++)
            copy[next(&seed) % len] = bytes[next(&seed) % (sizeof bytes - 1)];
        loaded += try_load(m, copy);
    }
    printf("%s: %d of 1500 mutations loaded\n", name, loaded);
    free(copy);
    free(text);
    eom_json_model_free(m);
}

int main(void)
{
    damage("smd.json", 1);
    damage("bicycle.json", 2);
    return test_summary("json_robust");
}

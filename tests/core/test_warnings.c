/* Warnings per attempt (issue 16.2): eom_linearise holds an attempt's
 * warnings back and commits them when the call ends; an attempt that falls
 * back to the dense path is rewound, so each warning reaches the list, the
 * callback and the result exactly once.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <string.h>

#include "core/equations.h"
#include "phys_util.h"

static int calls;
static void count_call(void *user, const char *message)
{
    (void)user;
    (void)message;
    calls++;
}

/* The mechanism: a rewound warning is neither listed nor called back. */
static void test_rewind(void)
{
    eom_system *s = eom_system_create("w");
    eom_set_warning_callback(s, count_call, NULL);
    calls = 0;
    eomi_warnings_begin(s);
    CHECK(eomi_warn(s, "kept") == EOM_OK);
    int before = 1;
    CHECK(eomi_warn(s, "discarded") == EOM_OK);
    CHECK(calls == 0 && eom_warning_count(s) == 0);
    eomi_warnings_rewind(s, before);
    CHECK(eomi_warnings_commit(s) == EOM_OK);
    CHECK_MSG(eom_warning_count(s) == 1 && calls == 1, "%d listed, %d calls",
              eom_warning_count(s), calls);
    CHECK(eom_warning(s, 0) && strcmp(eom_warning(s, 0), "kept") == 0);
    /* outside eom_linearise warnings go straight through */
    CHECK(eom_add_warning(s, "direct") == EOM_OK);
    CHECK(eom_warning_count(s) == 2 && calls == 2);
    eom_system_free(s);
}

/* A redundant pair of joints asked of the structured path: it falls back,
 * and every warning of the dense attempt arrives once (a regression guard:
 * the structured stages fall back before they warn today). */
static void test_fallback_once(void)
{
    eom_system *s = eom_system_create("redundant");
    p_body(s, "b", 1, 0, 0, 0, 1, 1, 1);
    p_rigid(s, "hinge", "b", "ground", 0, 0, 0, 3, 3, 0, 0, 1);
    p_rigid(s, "again", "b", "ground", 0, 0, 0, 3, 3, 0, 0, 1);
    eom_set_warning_callback(s, count_call, NULL);
    calls = 0;
    eom_result *r = NULL;
    int used = -1;
    int st = eomi_linearise_used(s, EOMI_PATH_SPARSE, &r, &used);
    CHECK_MSG(st == EOM_OK, "%s", eom_errmsg(s));
    CHECK(used == 0);
    int n = eom_warning_count(s), redundant = 0;
    CHECK_MSG(calls == n && eom_result_warning_count(r) == n, "%d listed, %d calls, %d in the result",
              n, calls, eom_result_warning_count(r));
    for (int i = 0; i < n; i++) {
        redundant += strstr(eom_warning(s, i), "redundant constraints") != NULL;
        for (int j = 0; j < i; j++)
            CHECK_MSG(strcmp(eom_warning(s, i), eom_warning(s, j)) != 0, "doubled: %s",
                      eom_warning(s, i));
    }
    CHECK(redundant == 1);
    eom_result_free(r);
    eom_system_free(s);
}

/* A chain of nb bodies (enough for the structured path from 24 on), each
 * held to ground by a rigid joint; the first also by two lateral supports
 * 1e-10 apart, nearly redundant with each other. */
static eom_system *near_redundant_chain(int nb)
{
    eom_system *s = eom_system_create("near");
    p_welded_chain(s, nb, 1);
    p_rigid(s, "support", "b0", "ground", 0, 0, 0, 1, 0, 0, 1, 0);
    p_rigid(s, "support 2", "b0", "ground", 1e-10, 0, 0, 1, 0, 0, 1, 0);
    return s;
}

/* Both storages give the same warnings, the near-dependence among them:
 * before, the structured path (24 bodies) did not see it. */
static void test_near_redundant_both_paths(void)
{
    eom_system *s = near_redundant_chain(24);
    eom_result *r[2] = {NULL, NULL};
    CHECK_MSG(eomi_linearise_path(s, EOMI_PATH_DENSE, &r[0]) == EOM_OK, "%s", eom_errmsg(s));
    CHECK_MSG(eomi_linearise_path(s, EOMI_PATH_SPARSE, &r[1]) == EOM_OK, "%s", eom_errmsg(s));
    if (r[0] && r[1]) {
        int n = eom_result_warning_count(r[0]);
        CHECK_MSG(n == eom_result_warning_count(r[1]), "dense %d warnings, structured %d", n,
                  eom_result_warning_count(r[1]));
        int near = 0;
        for (int i = 0; i < n; i++) {
            near += strstr(eom_result_warning(r[0], i), "nearly redundant") != NULL;
            const char *w1 = eom_result_warning(r[1], i);
            CHECK(w1 && strcmp(eom_result_warning(r[0], i), w1) == 0);
        }
        CHECK(near == 1);
    }
    eom_result_free(r[0]);
    eom_result_free(r[1]);
    eom_system_free(s);
}

int main(void)
{
    test_near_redundant_both_paths();
    test_rewind();
    test_fallback_once();
    return test_summary("core_warnings");
}

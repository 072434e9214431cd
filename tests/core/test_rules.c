/* The rules table (issue 16.1): every item type of EOM_ITEM_TYPES has a
 * rules object (else libeom does not link: the table names
 * eomi_<type>_rules), and every rules object has the hooks its row set
 * needs (checked here, so a forgotten hook fails this test instead of
 * being skipped silently at run time).  A dummy rules object with a
 * missing hook shows that the check finds it.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "core/model.h"
#include "test_util.h"

static int dummy_compile(eomi_model *m, citem *ci)
{
    (void)m;
    (void)ci;
    return EOM_OK;
}

static void dummy_elastic(const citem *ci, double *Ks, double *Cs, double *Is, int ld)
{
    (void)ci, (void)Ks, (void)Cs, (void)Is, (void)ld;
}

int main(void)
{
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++) {
        const char *missing = eomi_rules_missing(t);
        CHECK_MSG(missing == NULL, "type '%s' lacks its %s hook", eom_item_type_name(t),
                  missing);
        CHECK(eomi_rules(t) != NULL);
    }
    CHECK(eomi_rules(EOM_ITEM_TYPE_COUNT) == NULL);
    CHECK(eomi_rules(-1) == NULL);
    /* a deflection type without its tangent and preload hooks */
    item_rules dummy = {.set = ROWS_DEFLECTION, .compile = dummy_compile,
                        .elastic = dummy_elastic};
    const char *missing = eomi_rules_lack(&dummy, 0);
    CHECK(missing && strcmp(missing, "preload") == 0);
    dummy.preload = eomi_point_preload;
    missing = eomi_rules_lack(&dummy, 0);
    CHECK(missing && strcmp(missing, "tangent") == 0);
    dummy.tangent = eomi_no_tangent;
    CHECK(eomi_rules_lack(&dummy, 0) == NULL);
    dummy.compile = NULL;
    CHECK(eomi_rules_lack(&dummy, 0) != NULL);
    CHECK(eomi_rules_lack(&dummy, 1) == NULL);
    item_rules constraint = {.set = ROWS_CONSTRAINT, .compile = dummy_compile};
    CHECK(eomi_rules_lack(&constraint, 0) != NULL);
    item_rules sensor = {.set = ROWS_SENSOR, .compile = dummy_compile};
    CHECK(eomi_rules_lack(&sensor, 0) == NULL);
    return test_summary("rules");
}

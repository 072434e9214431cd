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

/* Does type have a field called name of kind? */
static int has_field(int type, const char *name, eom_field_kind kind)
{
    for (int i = 0; i < eom_item_field_count(type); i++) {
        const eom_field_info *f = eom_item_field(type, i);
        if (strcmp(f->name, name) == 0)
            return f->kind == kind;
    }
    return 0;
}

/* The public shape class of every type (written out here, independently
 * of the rules table), and the fields each class promises (eom.h). */
static void check_shape_classes(void)
{
    static const struct {
        int type;
        eom_shape_class shape;
    } expected[] = {
        {EOM_ITEM_BODY, EOM_SHAPE_BODY},           {EOM_ITEM_LOAD, EOM_SHAPE_LOAD},
        {EOM_ITEM_WEIGHT, EOM_SHAPE_LOAD},         {EOM_ITEM_SPRING, EOM_SHAPE_LINE},
        {EOM_ITEM_LINK, EOM_SHAPE_LINE},           {EOM_ITEM_RIGID_POINT, EOM_SHAPE_POINT},
        {EOM_ITEM_FLEX_POINT, EOM_SHAPE_POINT},    {EOM_ITEM_NH_POINT, EOM_SHAPE_POINT},
        {EOM_ITEM_BEAM, EOM_SHAPE_LINE},           {EOM_ITEM_TRIANGLE_3, EOM_SHAPE_TRIANGLE},
        {EOM_ITEM_TRIANGLE_5, EOM_SHAPE_TRIANGLE}, {EOM_ITEM_ACTUATOR, EOM_SHAPE_LINE},
        {EOM_ITEM_SENSOR, EOM_SHAPE_MEASUREMENT},  {EOM_ITEM_TYRE, EOM_SHAPE_POINT},
        {EOM_ITEM_COORDINATE, EOM_SHAPE_MEASUREMENT},
    };
    CHECK(sizeof expected / sizeof *expected == EOM_ITEM_TYPE_COUNT);
    for (size_t i = 0; i < sizeof expected / sizeof *expected; i++) {
        int t = expected[i].type;
        eom_shape_class c = eom_item_class(t);
        CHECK_MSG(c == expected[i].shape, "type '%s': shape class %d, not %d",
                  eom_item_type_name(t), (int)c, (int)expected[i].shape);
        static const char *const two[] = {"body1", "body2", NULL};
        static const char *const three[] = {"body1", "body2", "body3", NULL};
        static const char *const ends[] = {"location1", "location2", NULL};
        static const char *const corners[] = {"location1", "location2", "location3", NULL};
        static const char *const one[] = {"body", NULL}, *const at[] = {"location", NULL};
        const char *const *bodies = c == EOM_SHAPE_TRIANGLE ? three : c == EOM_SHAPE_LOAD ? one
                                    : c == EOM_SHAPE_BODY ? NULL : two;
        const char *const *places = c == EOM_SHAPE_TRIANGLE ? corners
                                    : c == EOM_SHAPE_POINT || c == EOM_SHAPE_BODY ? at
                                    : c == EOM_SHAPE_LOAD ? NULL : ends;
        for (int k = 0; bodies && bodies[k]; k++)
            CHECK_MSG(has_field(t, bodies[k], EOM_FIELD_BODY), "type '%s' lacks %s",
                      eom_item_type_name(t), bodies[k]);
        for (int k = 0; places && places[k]; k++)
            CHECK_MSG(has_field(t, places[k], EOM_FIELD_VEC3), "type '%s' lacks %s",
                      eom_item_type_name(t), places[k]);
    }
    CHECK(eom_item_class(-1) == EOM_SHAPE_NONE);
    CHECK(eom_item_class(EOM_ITEM_TYPE_COUNT) == EOM_SHAPE_NONE);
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
    item_rules dummy = {.set = ROWS_DEFLECTION, .shape = EOM_SHAPE_LINE,
                        .compile = dummy_compile, .elastic = dummy_elastic};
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
    item_rules constraint = {.set = ROWS_CONSTRAINT, .shape = EOM_SHAPE_POINT,
                             .compile = dummy_compile};
    CHECK(eomi_rules_lack(&constraint, 0) != NULL);
    item_rules sensor = {.set = ROWS_SENSOR, .shape = EOM_SHAPE_MEASUREMENT,
                         .compile = dummy_compile};
    CHECK(eomi_rules_lack(&sensor, 0) == NULL);
    /* a type without a shape class is found too */
    sensor.shape = EOM_SHAPE_NONE;
    missing = eomi_rules_lack(&sensor, 0);
    CHECK(missing && strcmp(missing, "shape") == 0);
    check_shape_classes();
    return test_summary("rules");
}

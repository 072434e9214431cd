/* ABI: descriptor structs only grow at the end, and a caller compiled
 * against an older, shorter struct keeps working.  A copy of a descriptor
 * truncated to an older layout, followed by garbage, is passed with its own
 * (smaller) struct_size; the stored item (eom_system_item) must hold the
 * caller's fields and the defaults for the missing ones.  Also: the field
 * table that bindings read (eom_item_field) matches the compiled structs,
 * and the layouts of this release are prefixes of the current ones.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>
#include <eom/eom_analysis.h>

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "test_util.h"

#define GARBAGE 0xA5

/* eom_spring_desc of a release without `preload` and `twist`. */
typedef struct spring_v0 {
    size_t struct_size;
    const char *name, *group;
    const char *body1, *body2;
    double location1[3], location2[3];
    double stiffness, damping, inertia;
} spring_v0;
_Static_assert(sizeof(spring_v0) == offsetof(eom_spring_desc, preload),
               "spring_v0 is a prefix of eom_spring_desc");
_Static_assert(offsetof(spring_v0, inertia) == offsetof(eom_spring_desc, inertia),
               "same offsets");

/* eom_sensor_desc of a release without twist, order, frame, actuator, units. */
typedef struct sensor_v0 {
    size_t struct_size;
    const char *name, *group;
    const char *body1, *body2;
    double location1[3], location2[3];
    double gain;
} sensor_v0;
_Static_assert(sizeof(sensor_v0) == offsetof(eom_sensor_desc, twist), "prefix");

/* eom_triangle_3_desc without thickness and psn_ratio. */
typedef struct triangle_v0 {
    size_t struct_size;
    const char *name, *group;
    const char *body1, *body2, *body3;
    double location1[3], location2[3], location3[3];
    double modulus;
} triangle_v0;
_Static_assert(sizeof(triangle_v0) == offsetof(eom_triangle_3_desc, thickness), "prefix");

/* eom_analysis_options without the frequency and time settings. */
typedef struct analysis_options_v0 {
    size_t struct_size;
    unsigned flags;
    double rank_tol, minimal_tol, deflation_tol;
    int max_structural;
} analysis_options_v0;
_Static_assert(offsetof(analysis_options_v0, max_structural) ==
                   offsetof(eom_analysis_options, max_structural), "prefix");

static void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

/* An old struct followed by garbage that must never be read. */
#define OLD_BUFFER(T)                                                          \
    struct {                                                                   \
        T d;                                                                   \
        unsigned char after[256];                                              \
    }

static void test_spring(void)
{
    eom_system *sys = eom_system_create("abi");
    OLD_BUFFER(spring_v0) buf;
    memset(&buf, GARBAGE, sizeof buf);
    buf.d.struct_size = sizeof buf.d;
    char b1[] = "block", b2[] = "ground", nm[] = "old spring";
    buf.d.name = nm;
    buf.d.group = NULL;
    buf.d.body1 = b1;
    buf.d.body2 = b2;
    set3(buf.d.location1, 0, 0, 1);
    set3(buf.d.location2, 0, 0, 0);
    buf.d.stiffness = 10;
    buf.d.damping = 0.5;
    buf.d.inertia = 0;
    CHECK_STATUS(eom_add_spring(sys, (const eom_spring_desc *)(const void *)&buf.d), EOM_OK);
    /* the strings were copied */
    memcpy(b1, "xxxxx", 5);
    memcpy(nm, "xxx", 3);

    int type = -1;
    const eom_spring_desc *s = eom_system_item(sys, 0, &type);
    CHECK(type == EOM_ITEM_SPRING);
    CHECK(s != NULL);
    if (s) {
        CHECK(s->struct_size == sizeof(eom_spring_desc));
        CHECK(s->name && strcmp(s->name, "old spring") == 0);
        CHECK(s->group == NULL);
        CHECK(s->body1 && strcmp(s->body1, "block") == 0);
        CHECK(s->body2 && strcmp(s->body2, "ground") == 0);
        CHECK(s->location1[2] == 1 && s->location2[2] == 0);
        CHECK(s->stiffness == 10 && s->damping == 0.5 && s->inertia == 0);
        /* the missing fields took their defaults */
        CHECK_MSG(isnan(s->preload), "preload %g (default: unset)", s->preload);
        CHECK_MSG(s->twist == 0, "twist %d (default 0)", s->twist);
    }
    eom_system_free(sys);
}

static void test_sensor(void)
{
    eom_system *sys = eom_system_create("abi");
    OLD_BUFFER(sensor_v0) buf;
    memset(&buf, GARBAGE, sizeof buf);
    buf.d.struct_size = sizeof buf.d;
    buf.d.name = "z";
    buf.d.group = "sensors";
    buf.d.body1 = "block";
    buf.d.body2 = "ground";
    set3(buf.d.location1, 0, 0, 1);
    set3(buf.d.location2, 0, 0, 0);
    buf.d.gain = 2;
    CHECK_STATUS(eom_add_item(sys, EOM_ITEM_SENSOR, &buf.d), EOM_OK);
    int type = -1;
    const eom_sensor_desc *s = eom_system_item(sys, 0, &type);
    CHECK(type == EOM_ITEM_SENSOR && s);
    if (s) {
        CHECK(s->gain == 2);
        CHECK(s->group && strcmp(s->group, "sensors") == 0);
        CHECK_MSG(s->twist == 0, "twist %d", s->twist);
        CHECK_MSG(s->order == 1, "order %d (default 1)", s->order);
        CHECK_MSG(s->frame == 1, "frame %d (default 1)", s->frame);
        CHECK(s->actuator == NULL && s->units == NULL);
    }
    eom_system_free(sys);
}

static void test_triangle(void)
{
    eom_system *sys = eom_system_create("abi");
    OLD_BUFFER(triangle_v0) buf;
    memset(&buf, GARBAGE, sizeof buf);
    buf.d.struct_size = sizeof buf.d;
    buf.d.name = "plate";
    buf.d.group = NULL;
    buf.d.body1 = "a";
    buf.d.body2 = "b";
    buf.d.body3 = "c";
    set3(buf.d.location1, 0, 0, 0);
    set3(buf.d.location2, 1, 0, 0);
    set3(buf.d.location3, 0, 1, 0);
    buf.d.modulus = 2e11;
    CHECK_STATUS(eom_add_triangle_3(sys, (const eom_triangle_3_desc *)(const void *)&buf.d),
                 EOM_OK);
    const eom_triangle_3_desc *t = eom_system_item(sys, 0, NULL);
    CHECK(t != NULL);
    if (t) {
        CHECK(t->modulus == 2e11);
        CHECK_MSG(t->thickness == 1, "thickness %g (default 1)", t->thickness);
        CHECK_MSG(t->psn_ratio == 0.5, "psn_ratio %g (default 0.5)", t->psn_ratio);
    }
    eom_system_free(sys);
}

/* Too small to hold even the name: refused.  Larger than this library
 * knows (a caller built against a newer header): accepted when the bytes
 * this library does not know are zero (the newer fields left unset),
 * refused, naming the struct, when one is set. */
static void test_sizes(void)
{
    eom_system *sys = eom_system_create("abi");
    eom_link_desc l;
    eom_link_init(&l);
    CHECK(l.struct_size == sizeof l);
    CHECK(eom_item_desc_size(EOM_ITEM_LINK) == sizeof l);
    l.struct_size = 0;
    CHECK_STATUS(eom_add_link(sys, &l), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(eom_errmsg(sys), "struct_size");
    l.struct_size = sizeof(size_t);
    CHECK_STATUS(eom_add_link(sys, &l), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(eom_errmsg(sys), "eom_link_desc");

    struct {
        eom_link_desc d;
        double newer_field;
    } big;
    memset(&big, GARBAGE, sizeof big);
    CHECK_STATUS(eom_link_init_size(&big.d, sizeof big), EOM_OK);
    CHECK(big.d.struct_size == sizeof big);
    CHECK_MSG(big.newer_field == 0, "the unknown tail is zeroed by init");
    big.d.name = "l";
    big.d.body1 = "a";
    big.d.body2 = "ground";
    set3(big.d.location1, 0, 0, 0);
    set3(big.d.location2, 1, 0, 0);
    big.d.twist = 1;
    CHECK_STATUS(eom_add_link(sys, &big.d), EOM_OK);
    const eom_link_desc *s = eom_system_item(sys, eom_system_item_count(sys) - 1, NULL);
    CHECK(s && s->struct_size == sizeof(eom_link_desc) && s->twist == 1);

    int count = eom_system_item_count(sys);
    big.newer_field = 42; /* a field this library cannot honour */
    CHECK_STATUS(eom_add_link(sys, &big.d), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(eom_errmsg(sys), "eom_link_desc");
    CHECK_CONTAINS(eom_errmsg(sys), "struct_size");
    CHECK(eom_system_item_count(sys) == count);
    eom_system_free(sys);
}

/* Bytes p[from..to) all still GARBAGE. */
static int untouched(const unsigned char *p, size_t from, size_t to)
{
    for (size_t i = from; i < to; i++)
        if (p[i] != GARBAGE)
            return 0;
    return 1;
}

/* A program compiled against an older, shorter header calls
 * eom_<type>_init_size with its own sizeof: only that many bytes are
 * written (the canary after the struct survives), with the defaults. */
static void test_init_shorter(void)
{
    OLD_BUFFER(spring_v0) sp;
    memset(&sp, GARBAGE, sizeof sp);
    CHECK_STATUS(eom_spring_init_size((eom_spring_desc *)(void *)&sp.d, sizeof sp.d), EOM_OK);
    CHECK_MSG(untouched(sp.after, 0, sizeof sp.after), "eom_spring_init_size wrote past %zu bytes",
              sizeof sp.d);
    CHECK(sp.d.struct_size == sizeof sp.d);
    CHECK(sp.d.name == NULL && sp.d.body1 == NULL && isnan(sp.d.location1[0]));
    CHECK(sp.d.stiffness == 0 && sp.d.damping == 0 && sp.d.inertia == 0);

    OLD_BUFFER(sensor_v0) se;
    memset(&se, GARBAGE, sizeof se);
    CHECK_STATUS(eom_sensor_init_size((eom_sensor_desc *)(void *)&se.d, sizeof se.d), EOM_OK);
    CHECK(untouched(se.after, 0, sizeof se.after));
    CHECK(se.d.struct_size == sizeof se.d && se.d.gain == 1);

    OLD_BUFFER(triangle_v0) tr;
    memset(&tr, GARBAGE, sizeof tr);
    CHECK_STATUS(eom_item_init_size(EOM_ITEM_TRIANGLE_3, &tr.d, sizeof tr.d), EOM_OK);
    CHECK(untouched(tr.after, 0, sizeof tr.after));
    CHECK(tr.d.struct_size == sizeof tr.d && tr.d.modulus == 0);

    /* The old struct so filled is read back with the defaults of the rest. */
    eom_system *sys = eom_system_create("abi");
    sp.d.body1 = "a";
    sp.d.body2 = "ground";
    set3(sp.d.location1, 0, 0, 1);
    set3(sp.d.location2, 0, 0, 0);
    CHECK_STATUS(eom_add_spring(sys, (const eom_spring_desc *)(const void *)&sp.d), EOM_OK);
    const eom_spring_desc *s = eom_system_item(sys, 0, NULL);
    CHECK(s && isnan(s->preload) && s->twist == 0);
    eom_system_free(sys);
}

/* Every type, every size from the smallest layout to beyond the library's:
 * exactly size bytes written, the library's defaults in the known part,
 * zero past it; below the smallest layout nothing is written. */
static void test_init_every_size(void)
{
    const size_t smallest = offsetof(eom_body_desc, name) + sizeof(const char *);
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++) {
        size_t own = eom_item_desc_size(t);
        unsigned char full[512], buf[512 + 64];
        CHECK(own + 64 <= sizeof full);
        CHECK_STATUS(eom_item_init(t, full), EOM_OK);
        int bad = 0;
        for (size_t size = 0; size <= own + 64; size++) {
            memset(buf, GARBAGE, sizeof buf);
            int st = eom_item_init_size(t, buf, size);
            if (size < smallest) {
                bad += st != EOM_ERR_ARGUMENT || !untouched(buf, 0, sizeof buf);
                continue;
            }
            size_t known = size < own ? size : own, got;
            memcpy(&got, buf, sizeof got);
            bad += st != EOM_OK || got != size || !untouched(buf, size, sizeof buf) ||
                   memcmp(buf + sizeof(size_t), full + sizeof(size_t), known - sizeof(size_t));
            for (size_t i = own; i < size; i++)
                bad += buf[i] != 0;
        }
        CHECK_MSG(bad == 0, "%s: eom_item_init_size wrong for %d sizes", eom_item_type_name(t),
                  bad);
    }
    CHECK_STATUS(eom_item_init_size(EOM_ITEM_TYPE_COUNT, NULL, 64), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_body_init_size(NULL, sizeof(eom_body_desc)), EOM_ERR_ARGUMENT);
}

/* eom_<type>_init(&d) is the macro passing the caller's sizeof; the
 * function of that name (for programs compiled before the macro) fills the
 * layout of 0.1.0, no more. */
#define STR_(x) #x
#define EXPANDED(x) STR_(x)
#define MACRO_CHECK(E, lower, LIST)                                            \
    {                                                                          \
        CHECK_MSG(strstr(EXPANDED(eom_##lower##_init(&d_)), "_init_size") != NULL, \
                  "eom_%s_init is not the sized macro", #lower);               \
        struct {                                                               \
            eom_##lower##_desc d;                                              \
            unsigned char after[64];                                           \
        } b_;                                                                  \
        memset(&b_, GARBAGE, sizeof b_);                                       \
        (eom_##lower##_init)(&b_.d);                                           \
        CHECK_MSG(b_.d.struct_size <= sizeof b_.d &&                           \
                      untouched((const unsigned char *)&b_, b_.d.struct_size, sizeof b_), \
                  "eom_%s_init (the function) wrote past its struct_size %zu", #lower, \
                  b_.d.struct_size);                                           \
        if (i_ < NRELEASED) {                                                  \
            CHECK(released[i_].type == EOM_ITEM_##E);                          \
            CHECK_MSG(sizeof(void *) != 8 || b_.d.struct_size == released[i_].size, \
                      "eom_%s_init (the function) fills %zu bytes, not 0.1.0's %zu", #lower, \
                      b_.d.struct_size, released[i_].size);                    \
        } else {                                                               \
            /* a type added after 0.1.0: its function fills all of it */       \
            CHECK_MSG(b_.d.struct_size == sizeof b_.d,                         \
                      "eom_%s_init (the function) fills %zu bytes, not %zu", #lower, \
                      b_.d.struct_size, sizeof b_.d);                          \
        }                                                                      \
        i_++;                                                                  \
    }

/* eom_analysis_options of an older layout: the frequency and time settings
 * (a garbage pointer among them) must not be read. */
static void test_analysis_options(void)
{
    eom_system *sys = eom_system_create("smd");
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "block";
    b.mass = 1;
    eom_add_body(sys, &b);
    eom_rigid_point_desc p;
    eom_rigid_point_init(&p);
    p.body1 = "block";
    p.body2 = "ground";
    set3(p.location, 0, 0, 0);
    p.forces = 2;
    p.moments = 3;
    set3(p.axis, 0, 0, 1);
    eom_add_rigid_point(sys, &p);
    eom_spring_desc s;
    eom_spring_init(&s);
    s.body1 = "block";
    s.body2 = "ground";
    set3(s.location1, 0, 0, 0);
    set3(s.location2, 0, 0, -1);
    s.stiffness = 4;
    eom_add_spring(sys, &s);
    eom_actuator_desc a;
    eom_actuator_init(&a);
    a.name = "f";
    a.body1 = "block";
    a.body2 = "ground";
    set3(a.location1, 0, 0, 0);
    set3(a.location2, 0, 0, -1);
    eom_add_actuator(sys, &a);
    eom_sensor_desc z;
    eom_sensor_init(&z);
    z.name = "z";
    z.body1 = "block";
    z.body2 = "ground";
    set3(z.location1, 0, 0, 0);
    set3(z.location2, 0, 0, -1);
    eom_add_sensor(sys, &z);

    eom_result *res = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    OLD_BUFFER(analysis_options_v0) buf;
    memset(&buf, GARBAGE, sizeof buf);
    buf.d.struct_size = sizeof buf.d;
    buf.d.flags = EOM_ANALYSE_FREQUENCY;
    buf.d.rank_tol = 0;
    buf.d.minimal_tol = 0;
    buf.d.deflation_tol = 1e-11;
    buf.d.max_structural = -1;
    eom_analysis *an = NULL;
    if (res)
        CHECK_STATUS(eom_analyse_result(res, (const eom_analysis_options *)(const void *)&buf.d,
                                        &an),
                     EOM_OK);
    if (an) {
        CHECK(eom_analysis_eigen_count(an) == 2);
        /* nfreq, freq_hz, fmin/fmax took their defaults: a chosen grid */
        CHECK_MSG(eom_analysis_freq_count(an) > 10, "%d frequencies",
                  eom_analysis_freq_count(an));
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
}

/* The run-time field table (what bindings and loaders use) matches the
 * compiled structs: names, offsets, count, in list order. */
#define FIELD_CHECK(K_, M_, DFLT_, FLAGS_, DOC_)                                 \
    {                                                                          \
        const eom_field_info *f_ = eom_item_field(type_, i_);                  \
        CHECK_MSG(f_ && strcmp(f_->name, #M_) == 0, "type %d field %d: %s vs %s", type_, i_, \
                  f_ ? f_->name : "(null)", #M_);                               \
        CHECK_MSG(f_ && f_->offset == offsetof(desc_, M_), "%s.%s: offset %zu vs %zu", \
                  eom_item_type_name(type_), #M_, f_ ? f_->offset : 0, offsetof(desc_, M_)); \
        CHECK_MSG(f_ && f_->kind == EOM_FIELD_##K_, "%s.%s: kind",           \
                  eom_item_type_name(type_), #M_);                              \
        i_++;                                                                  \
    }
#define TYPE_CHECK(E, lower, LIST)                                             \
    {                                                                          \
        typedef eom_##lower##_desc desc_;                                      \
        int type_ = EOM_ITEM_##E, i_ = 0;                                      \
        CHECK(strcmp(eom_item_type_name(type_), #lower) == 0);                 \
        CHECK(eom_item_type_from_name(#lower) == type_);                       \
        CHECK(eom_item_desc_size(type_) == sizeof(desc_));                     \
        CHECK(offsetof(desc_, struct_size) == 0);                              \
        EOM_COMMON_FIELDS(FIELD_CHECK)                                         \
        LIST(FIELD_CHECK)                                                      \
        CHECK_MSG(eom_item_field_count(type_) == i_, "%s: %d fields vs %d",    \
                  #lower, eom_item_field_count(type_), i_);                    \
        desc_ d_;                                                              \
        memset(&d_, GARBAGE, sizeof d_);                                       \
        eom_##lower##_init(&d_);                                               \
        CHECK(d_.struct_size == sizeof d_);                                    \
    }

static void test_field_table(void)
{
    EOM_ITEM_TYPES(TYPE_CHECK)
    CHECK(eom_item_type_name(EOM_ITEM_TYPE_COUNT) == NULL);
    CHECK(eom_item_type_name(-1) == NULL);
    CHECK(eom_item_type_from_name("no such type") == -1);
    CHECK(eom_item_desc_size(-1) == 0);
}

/* The layouts of release 0.1.0 (LP64): sizeof and number of fields, common
 * fields included.  A later release may only append fields, and the first
 * new field must start at or after the old sizeof: an old caller's struct
 * ends in padding that its struct_size covers, so a new field placed in
 * that padding would be read from garbage.  (If this check fails after
 * appending an int to a list ending in an int, append a second field or a
 * reserved one so that the new fields start after the old padding.) */
static const struct {
    int type;
    size_t size;
    int nfields;
} released[] = {
    {EOM_ITEM_BODY, 152, 8},        {EOM_ITEM_LOAD, 112, 7},
    {EOM_ITEM_WEIGHT, 56, 4},       {EOM_ITEM_SPRING, 128, 11},
    {EOM_ITEM_LINK, 96, 7},         {EOM_ITEM_RIGID_POINT, 120, 9},
    {EOM_ITEM_FLEX_POINT, 152, 11}, {EOM_ITEM_NH_POINT, 96, 8},
    {EOM_ITEM_BEAM, 96, 7},         {EOM_ITEM_TRIANGLE_3, 144, 11},
    {EOM_ITEM_TRIANGLE_5, 144, 11}, {EOM_ITEM_ACTUATOR, 120, 10},
    {EOM_ITEM_SENSOR, 128, 12},
};
#define NRELEASED (sizeof released / sizeof released[0])

static void test_init_macros(void)
{
    size_t i_ = 0;
    EOM_ITEM_TYPES(MACRO_CHECK)
    CHECK(i_ == EOM_ITEM_TYPE_COUNT && NRELEASED <= EOM_ITEM_TYPE_COUNT);
}

static void test_released_layouts(void)
{
    if (sizeof(void *) != 8 || sizeof(int) != 4 || sizeof(size_t) != 8 ||
        offsetof(eom_body_desc, location) != 24) {
        printf("released layouts: not an LP64 platform, skipped\n");
        return;
    }
    for (size_t i = 0; i < sizeof released / sizeof released[0]; i++) {
        int t = released[i].type, n = eom_item_field_count(t);
        const char *name = eom_item_type_name(t);
        CHECK_MSG(eom_item_desc_size(t) >= released[i].size, "%s shrank: %zu < %zu", name,
                  eom_item_desc_size(t), released[i].size);
        CHECK_MSG(n >= released[i].nfields, "%s lost fields: %d < %d", name, n,
                  released[i].nfields);
        if (n > released[i].nfields) {
            const eom_field_info *f = eom_item_field(t, released[i].nfields);
            CHECK_MSG(f && f->offset >= released[i].size,
                      "%s.%s starts at %zu, inside the old struct (sizeof %zu)", name,
                      f ? f->name : "?", f ? f->offset : 0, released[i].size);
        } else {
            CHECK_MSG(eom_item_desc_size(t) == released[i].size, "%s: size changed", name);
        }
    }
}

int main(void)
{
    test_spring();
    test_sensor();
    test_triangle();
    test_sizes();
    test_init_shorter();
    test_init_every_size();
    test_init_macros();
    test_analysis_options();
    test_field_table();
    test_released_layouts();
    return test_summary("packaging_abi_struct_size");
}

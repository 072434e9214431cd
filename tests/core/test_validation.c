/* Validation: every faulty model gives its own status code and a message
 * that names the item ("item 'NAME' (TYPE)", or "item #INDEX (TYPE)" with
 * the 0-based index of eom_system_item when it has no name) and the field
 * ("field 'FIELD'"); eom_linearise leaves *out NULL.  Each case starts from
 * a valid model (checked) and adds one fault.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

/* A valid base: a block on a vertical slider held by a spring. */
static eom_system *base(void)
{
    eom_system *s = eom_system_create("base");
    p_body(s, "block", 1.0, 0, 0, 1, 0.1, 0.1, 0.1);
    p_rigid(s, "slider", "block", "ground", 0, 0, 1, 2, 3, 0, 0, 1);
    const double l1[3] = {0, 0, 1}, l2[3] = {0, 0, 2};
    p_spring(s, "spring", "block", l1, "ground", l2, 10, 0.1, 0);
    p_weight(s, "block", 0, 0, -9.81);
    return s;
}

static void expect_fail(eom_system *s, int status, const char *label, const char *field,
                        const char *what)
{
    eom_result *r = (eom_result *)&r; /* must be reset to NULL */
    int st = eom_linearise(s, &r);
    const char *msg = eom_errmsg(s);
    CHECK_MSG(st == status, "%s: status %d (%s), expected %d (%s); message: %s", what, st,
              eom_strerror(st), status, eom_strerror(status), msg);
    CHECK_MSG(r == NULL, "%s: *out not NULL on failure", what);
    if (st == EOM_OK)
        eom_result_free(r);
    if (label)
        CHECK_MSG(strstr(msg, label) != NULL, "%s: message '%s' does not name %s", what, msg,
                  label);
    if (field) {
        char f[80];
        snprintf(f, sizeof f, "field '%s'", field);
        CHECK_MSG(strstr(msg, f) != NULL, "%s: message '%s' does not name %s", what, msg, f);
    }
    eom_system_free(s);
}

static void expect_ok(eom_system *s, const char *what)
{
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%s: %s", what, eom_errmsg(s));
    eom_result_free(r);
    eom_system_free(s);
}

static eom_spring_desc spring_desc(const char *name, const char *b1, const char *b2)
{
    eom_spring_desc d;
    eom_spring_init(&d);
    d.name = name;
    d.body1 = b1;
    d.body2 = b2;
    pv3(d.location1, 0, 0, 1);
    pv3(d.location2, 0, 0, 0);
    d.stiffness = 5;
    return d;
}

static eom_rigid_point_desc point_desc(const char *name, int forces, int moments)
{
    eom_rigid_point_desc d;
    eom_rigid_point_init(&d);
    d.name = name;
    d.body1 = "block";
    d.body2 = "ground";
    pv3(d.location, 0, 0, 1);
    d.forces = forces;
    d.moments = moments;
    pv3(d.axis, 0, 0, 1);
    return d;
}

static eom_sensor_desc sensor_desc(const char *name)
{
    eom_sensor_desc d;
    eom_sensor_init(&d);
    d.name = name;
    d.body1 = "block";
    d.body2 = "ground";
    pv3(d.location1, 0, 0, 1);
    pv3(d.location2, 0, 0, 0);
    return d;
}

int main(void)
{
    expect_ok(base(), "base model");

    /* unknown body, named and unnamed items */
    {
        eom_system *s = base();
        eom_spring_desc d = spring_desc("bad", "block", "nobody");
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_UNKNOWN_BODY, "item 'bad' (spring)", "body2", "unknown body");
    }
    {
        eom_system *s = base();
        eom_spring_desc d = spring_desc(NULL, "nobody", "block");
        eom_add_spring(s, &d);
        char label[64];
        snprintf(label, sizeof label, "item #%d (spring)", eom_system_item_count(s) - 1);
        expect_fail(s, EOM_ERR_UNKNOWN_BODY, label, "body1", "unknown body, unnamed item");
    }
    {
        eom_system *s = base();
        eom_weight_desc w;
        eom_weight_init(&w);
        w.name = "w";
        w.body = "blok";
        eom_add_weight(s, &w);
        expect_fail(s, EOM_ERR_UNKNOWN_BODY, "item 'w' (weight)", "body", "weight, unknown body");
    }
    /* duplicate body name */
    {
        eom_system *s = base();
        p_body(s, "block", 2.0, 1, 0, 0, 0.1, 0.1, 0.1);
        expect_fail(s, EOM_ERR_DUPLICATE_NAME, "item 'block' (body)", "name", "duplicate body");
    }
    /* a body named ground */
    {
        eom_system *s = base();
        p_body(s, "ground", 2.0, 1, 0, 0, 0.1, 0.1, 0.1);
        expect_fail(s, EOM_ERR_GROUND_REDEFINED, "item 'ground' (body)", "name", "ground body");
    }
    /* forces / moments out of range */
    {
        const int bad[2] = {4, -1};
        for (int i = 0; i < 2; i++) {
            eom_system *s = base();
            eom_rigid_point_desc d = point_desc("pf", bad[i], 0);
            eom_add_rigid_point(s, &d);
            expect_fail(s, EOM_ERR_COUNT, "item 'pf' (rigid_point)", "forces", "forces");
            s = base();
            d = point_desc("pm", 0, bad[i]);
            eom_add_rigid_point(s, &d);
            expect_fail(s, EOM_ERR_COUNT, "item 'pm' (rigid_point)", "moments", "moments");
            s = base();
            eom_flex_point_desc f;
            eom_flex_point_init(&f);
            f.name = "fp";
            f.body1 = "block";
            f.body2 = "ground";
            pv3(f.location, 0, 0, 1);
            f.forces = bad[i];
            eom_add_flex_point(s, &f);
            expect_fail(s, EOM_ERR_COUNT, "item 'fp' (flex_point)", "forces", "flex forces");
            s = base();
            eom_nh_point_desc n;
            eom_nh_point_init(&n);
            n.name = "nh";
            n.body1 = "block";
            n.body2 = "ground";
            pv3(n.location, 0, 0, 1);
            n.moments = bad[i];
            eom_add_nh_point(s, &n);
            expect_fail(s, EOM_ERR_COUNT, "item 'nh' (nh_point)", "moments", "nh moments");
        }
    }
    /* axis missing or zero where needed (forces or moments 1 or 2) */
    {
        const int fm[4][2] = {{1, 0}, {2, 0}, {0, 1}, {3, 2}};
        for (int i = 0; i < 4; i++) {
            eom_system *s = base();
            eom_rigid_point_desc d = point_desc("ax", fm[i][0], fm[i][1]);
            pv3(d.axis, EOM_UNSET, EOM_UNSET, EOM_UNSET);
            eom_add_rigid_point(s, &d);
            expect_fail(s, EOM_ERR_AXIS, "item 'ax' (rigid_point)", "axis", "missing axis");
            s = base();
            d = point_desc("ax0", fm[i][0], fm[i][1]);
            pv3(d.axis, 0, 0, 0);
            eom_add_rigid_point(s, &d);
            expect_fail(s, EOM_ERR_AXIS, "item 'ax0' (rigid_point)", "axis", "zero axis");
        }
        /* not needed: forces 3, moments 3 (or 0) without an axis is fine */
        eom_system *s = base();
        eom_rigid_point_desc d = point_desc("free", 0, 0);
        pv3(d.axis, EOM_UNSET, EOM_UNSET, EOM_UNSET);
        eom_add_rigid_point(s, &d);
        expect_ok(s, "no axis needed");
        /* a zero rolling axis */
        s = base();
        d = point_desc("roll", 2, 0);
        pv3(d.rolling_axis, 0, 0, 0);
        eom_add_rigid_point(s, &d);
        expect_fail(s, EOM_ERR_AXIS, "item 'roll' (rigid_point)", "rolling_axis", "zero rolling axis");
    }
    /* zero-length two-point items */
    {
        eom_system *s = base();
        eom_spring_desc d = spring_desc("zl", "block", "ground");
        pv3(d.location2, 0, 0, 1);
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_ZERO_LENGTH, "item 'zl' (spring)", NULL, "zero-length spring");
        s = base();
        eom_link_desc k;
        eom_link_init(&k);
        k.name = "zlink";
        k.body1 = "block";
        k.body2 = "ground";
        pv3(k.location1, 0.5, 0.5, 0.5);
        pv3(k.location2, 0.5, 0.5, 0.5);
        eom_add_link(s, &k);
        expect_fail(s, EOM_ERR_ZERO_LENGTH, "item 'zlink' (link)", NULL, "zero-length link");
        s = base();
        eom_sensor_desc q = sensor_desc("zs");
        pv3(q.location2, 0, 0, 1);
        eom_add_sensor(s, &q);
        expect_fail(s, EOM_ERR_ZERO_LENGTH, "item 'zs' (sensor)", NULL, "zero-length sensor");
    }
    /* an item joining a body to itself */
    {
        eom_system *s = base();
        eom_spring_desc d = spring_desc("self", "block", "block");
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_SELF_JOINED, "item 'self' (spring)", NULL, "self-joined spring");
        s = base();
        eom_rigid_point_desc p = point_desc("selfp", 3, 0);
        p.body2 = "block";
        eom_add_rigid_point(s, &p);
        expect_fail(s, EOM_ERR_SELF_JOINED, "item 'selfp' (rigid_point)", NULL, "self-joined point");
        s = base();
        eom_spring_desc g = spring_desc("gg", "ground", "ground");
        eom_add_spring(s, &g);
        expect_fail(s, EOM_ERR_SELF_JOINED, "item 'gg' (spring)", NULL, "ground to ground");
    }
    /* a load without a location */
    {
        eom_system *s = base();
        eom_load_desc ld;
        eom_load_init(&ld);
        ld.name = "push";
        ld.body = "block";
        pv3(ld.force, 0, 0, 1);
        eom_add_load(s, &ld);
        expect_fail(s, EOM_ERR_MISSING_FIELD, "item 'push' (load)", "location", "load location");
        /* a spring without its second end */
        s = base();
        eom_spring_desc d = spring_desc("half", "block", "ground");
        pv3(d.location2, EOM_UNSET, EOM_UNSET, EOM_UNSET);
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_MISSING_FIELD, "item 'half' (spring)", "location2", "spring end");
        /* a spring without body1 */
        s = base();
        d = spring_desc("nob", NULL, "ground");
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_MISSING_FIELD, "item 'nob' (spring)", "body1", "spring body1");
    }
    /* NaN or Inf in a field */
    {
        eom_system *s = base();
        eom_spring_desc d = spring_desc("nan", "block", "ground");
        d.stiffness = NAN;
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_NOT_FINITE, "item 'nan' (spring)", "stiffness", "NaN stiffness");
        s = base();
        d = spring_desc("inf", "block", "ground");
        d.location1[1] = INFINITY;
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_NOT_FINITE, "item 'inf' (spring)", "location1", "Inf location");
        s = base();
        d = spring_desc("halfnan", "block", "ground");
        d.location2[2] = NAN; /* one component unset, the others given */
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_NOT_FINITE, "item 'halfnan' (spring)", "location2", "NaN component");
        s = base();
        p_body(s, "heavy", INFINITY, 3, 0, 0, 1, 1, 1);
        expect_fail(s, EOM_ERR_NOT_FINITE, "item 'heavy' (body)", "mass", "Inf mass");
        s = base();
        eom_rigid_point_desc p = point_desc("nanaxis", 1, 0);
        p.axis[0] = -INFINITY;
        eom_add_rigid_point(s, &p);
        expect_fail(s, EOM_ERR_NOT_FINITE, "item 'nanaxis' (rigid_point)", "axis", "Inf axis");
    }
    /* spin off a principal axis */
    {
        eom_system *s = base();
        eom_body_desc b;
        eom_body_init(&b);
        b.name = "wobble";
        b.mass = 1;
        pv3(b.location, 3, 0, 0);
        pv3(b.momentsofinertia, 1, 2, 3);
        pv3(b.angular_velocity, 1, 1, 0);
        eom_add_body(s, &b);
        expect_fail(s, EOM_ERR_OFF_AXIS_SPIN, "item 'wobble' (body)", "angular_velocity",
                    "off-axis spin");
        /* a product of inertia makes z non-principal */
        s = base();
        pv3(b.momentsofinertia, 1, 2, 3);
        pv3(b.productsofinertia, 0, 0.1, 0);
        pv3(b.angular_velocity, 0, 0, 5);
        eom_add_body(s, &b);
        expect_fail(s, EOM_ERR_OFF_AXIS_SPIN, "item 'wobble' (body)", "angular_velocity",
                    "off-axis spin (product)");
        /* controls: a symmetric body spins about any transverse axis; spin
         * about a principal axis with products elsewhere */
        s = base();
        pv3(b.momentsofinertia, 2, 2, 3);
        pv3(b.productsofinertia, 0, 0, 0);
        pv3(b.angular_velocity, 1, 1, 0);
        eom_add_body(s, &b);
        const double l1[3] = {3, 0, 0};
        eom_flex_point_desc f;
        eom_flex_point_init(&f);
        f.name = "hold";
        f.body1 = "wobble";
        f.body2 = "ground";
        memcpy(f.location, l1, sizeof f.location);
        f.forces = 3;
        f.moments = 3;
        f.stiffness[0] = 100;
        f.stiffness[1] = 100;
        eom_add_flex_point(s, &f);
        expect_ok(s, "spin about a principal axis of a symmetric body");
    }
    /* not in equilibrium: the body with the largest residual is named */
    {
        eom_system *s = base();
        p_body(s, "faller", 3.0, 2, 0, 0, 1, 1, 1);
        p_weight(s, "faller", 0, 0, -9.81);
        expect_fail(s, EOM_ERR_NOT_EQUILIBRIUM, "body 'faller'", NULL, "not in equilibrium");
    }
    /* a position sensor in the local frame */
    {
        eom_system *s = base();
        eom_sensor_desc q = sensor_desc("local");
        q.frame = 0;
        eom_add_sensor(s, &q);
        expect_fail(s, EOM_ERR_UNDEFINED_OUTPUT, "item 'local' (sensor)", "frame",
                    "local position");
        /* a local velocity is defined */
        s = base();
        q.order = 2;
        eom_add_sensor(s, &q);
        expect_ok(s, "local velocity sensor");
    }
    /* a sensor paired with an unknown actuator */
    {
        eom_system *s = base();
        eom_actuator_desc a;
        eom_actuator_init(&a);
        a.name = "push";
        a.body1 = "block";
        a.body2 = "ground";
        pv3(a.location1, 0, 0, 1);
        pv3(a.location2, 0, 0, 0);
        eom_add_actuator(s, &a);
        eom_sensor_desc q = sensor_desc("paired");
        q.actuator = "pull";
        eom_add_sensor(s, &q);
        expect_fail(s, EOM_ERR_UNKNOWN_ACTUATOR, "item 'paired' (sensor)", "actuator",
                    "unknown actuator");
        /* the right name works, and gives D = -gain */
        s = base();
        eom_add_actuator(s, &a);
        q.actuator = "push";
        q.gain = 2.5;
        eom_add_sensor(s, &q);
        eom_result *r = NULL;
        int st = eom_linearise(s, &r);
        CHECK_MSG(st == EOM_OK, "paired sensor: %s", eom_errmsg(s));
        if (!st) {
            int ny, nu;
            const double *D = eom_result_matrix(r, EOM_D, &ny, &nu);
            CHECK(ny == 1 && nu == 1 && D && D[0] == -2.5);
        }
        eom_result_free(r);
        eom_system_free(s);
    }
    /* no bodies */
    {
        eom_system *s = eom_system_create("empty");
        expect_fail(s, EOM_ERR_EMPTY, NULL, NULL, "empty system");
        /* items but no bodies */
        s = eom_system_create("no bodies");
        eom_spring_desc d = spring_desc("s", "ground", "ground");
        eom_add_spring(s, &d);
        eom_result *r = NULL;
        int st = eom_linearise(s, &r);
        CHECK_MSG(st == EOM_ERR_EMPTY || st == EOM_ERR_SELF_JOINED,
                  "items, no bodies: %d %s", st, eom_errmsg(s));
        eom_result_free(r);
        eom_system_free(s);
    }
    /* twist 2 */
    {
        eom_system *s = base();
        eom_spring_desc d = spring_desc("tw", "block", "ground");
        d.twist = 2;
        eom_add_spring(s, &d);
        expect_fail(s, EOM_ERR_INVALID_VALUE, "item 'tw' (spring)", "twist", "twist 2");
        s = base();
        eom_sensor_desc q = sensor_desc("tws");
        q.twist = -1;
        eom_add_sensor(s, &q);
        expect_fail(s, EOM_ERR_INVALID_VALUE, "item 'tws' (sensor)", "twist", "sensor twist -1");
        s = base();
        q = sensor_desc("ord");
        q.order = 4;
        eom_add_sensor(s, &q);
        expect_fail(s, EOM_ERR_INVALID_VALUE, "item 'ord' (sensor)", "order", "order 4");
    }
    /* the status codes used above are distinct */
    {
        const int codes[] = {EOM_ERR_UNKNOWN_BODY, EOM_ERR_DUPLICATE_NAME, EOM_ERR_GROUND_REDEFINED,
                             EOM_ERR_COUNT, EOM_ERR_AXIS, EOM_ERR_ZERO_LENGTH, EOM_ERR_SELF_JOINED,
                             EOM_ERR_MISSING_FIELD, EOM_ERR_NOT_FINITE, EOM_ERR_OFF_AXIS_SPIN,
                             EOM_ERR_NOT_EQUILIBRIUM, EOM_ERR_UNDEFINED_OUTPUT,
                             EOM_ERR_UNKNOWN_ACTUATOR, EOM_ERR_EMPTY, EOM_ERR_INVALID_VALUE};
        int n = (int)(sizeof codes / sizeof codes[0]);
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++)
                CHECK(codes[i] != codes[j]);
        for (int i = 0; i < n; i++)
            CHECK(strcmp(eom_strerror(codes[i]), "unknown status") != 0);
    }
    return test_summary("validation");
}

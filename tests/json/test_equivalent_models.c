/* Models that are the same system written another way must have the same
 * eigenvalues: every model of examples/models, in both states, changed in
 * five ways that cannot move its roots, compared with the file as written
 * (variant_compare).
 *  1. A constraint written twice: every link, rigid_point with forces or
 *     moments and nh_point repeated under a new name.  The redundancy
 *     warning must name both, and the pair's preloads must sum to the
 *     original's (the tangent terms are linear in the preload).
 *  2. An elastic item split into two halves on the same line: a spring's
 *     stiffness, damping, inertance and given preload, a flex_point's
 *     stiffness and damping, a load's force and moment, a weight's g, a
 *     beam's stiffness.
 *  3. The mirror image through each coordinate plane: points, axes and
 *     velocities P x (P = I - 2 e e^T), angular velocities and moments
 *     -P w (pseudovectors), inertia P I P (a product with one index on e
 *     changes sign), gravity P g (the z = 0 mirror turns it up), a given
 *     twist preload (a moment about the mirrored line) negated.
 *  4. The origin moved: every point + c, c 10 and 1e4 times the model's
 *     extent along a skew direction.
 *  5. Neutral items added: a spring of no stiffness and no damping, a
 *     sensor, an actuator: an output, or an input and its state, more,
 *     and A and E the same between the states the models share (by name;
 *     measured 1.4e-15 of their largest: the structured storage's
 *     round-off).
 * A variant that adds a preload unknown to a model whose preloads are
 * indeterminate (the warning "some preloads cannot be found uniquely")
 * changes the minimum-norm best guess: for those the status and the
 * eigenvalue count only are compared (as in test_split_body.c; measured,
 * only ex_9b's repeated links differ, by up to 5.5e-2).
 * Measured on all 39 models, of the largest root: repeats 3.2e-14 (their
 * preloads' sums 6.5e-15 of the largest preload), splits 3.4e-15,
 * mirrors 1.7e-14, 10 extents 9.1e-15, neutral items 3.7e-15 (checked:
 * 1e-12); 1e4 extents 2.1e-12 (checked: 1e-10; the shifted input costs
 * about 10 eps per extent).  It found docs/reliability.md finding 24:
 * cook_2's triangle_5 lost digits as the square of the distance from
 * the origin, 1.1e-8 at 1e4 extents.  Each sweep fails when broken on
 * purpose: one entry pair of skew3 with its sign changed (mirror,
 * origin, repeats), line items' arms taken from the origin (origin), no
 * redundancy warning or the indeterminate solve's last constraint row
 * dropped (repeats), the damping not halved (splits), the
 * zero spring given 1e-3 N/m (neutral), the products or the angular
 * velocity not mirrored (mirror).
 */
#include <cjson/cJSON.h>
#include <stdio.h>

#include "dir_files.h"
#include "test_util.h"
#include "variant_compare.h"

#define INDETERMINATE "some preloads cannot be found uniquely"
#define REDUNDANT "redundant constraints"

/* f v + add for a number (exact when f is a power of two and add 0) or an
 * expression string. */
static cJSON *affine(const cJSON *v, double f, double add)
{
    if (cJSON_IsNumber(v))
        return cJSON_CreateNumber(f * v->valuedouble + add);
    if (!cJSON_IsString(v))
        return cJSON_Duplicate(v, 1);
    size_t len = strlen(v->valuestring) + 64;
    char *e = malloc(len);
    cJSON *out = NULL;
    if (e) {
        snprintf(e, len, "(%.17g)*(%s)+(%.17g)", f, v->valuestring, add);
        out = cJSON_CreateString(e);
        free(e);
    }
    return out;
}

/* Field key of item mapped in place: a scalar (comp ignored), or the
 * components of a vector whose bit is set in mask, each by f v + add[j]. */
static void map_field(cJSON *item, const char *key, int mask, double f, const double add[3])
{
    cJSON *v = cJSON_GetObjectItem(item, key);
    if (!v)
        return;
    if (!cJSON_IsArray(v)) {
        cJSON_ReplaceItemInObject(item, key, affine(v, f, add[0]));
        return;
    }
    cJSON *out = cJSON_CreateArray();
    int j = 0;
    for (cJSON *e = v->child; out && e; e = e->next, j++)
        cJSON_AddItemToArray(out, mask >> j & 1 ? affine(e, f, add[j < 3 ? j : 0])
                                                : cJSON_Duplicate(e, 1));
    cJSON_ReplaceItemInObject(item, key, out);
}

static const double no_shift[3] = {0, 0, 0};

static void halve(cJSON *item, const char *key)
{
    map_field(item, key, 7, 0.5, no_shift);
}

static int is_type(const cJSON *item, const char *type)
{
    const cJSON *t = cJSON_GetObjectItem(item, "type");
    return cJSON_IsString(t) && strcmp(t->valuestring, type) == 0;
}

/* A number field, unset if absent or an expression. */
static double number(const cJSON *item, const char *key, double unset)
{
    const cJSON *v = cJSON_GetObjectItem(item, key);
    return cJSON_IsNumber(v) ? v->valuedouble : unset;
}

/* The item's name, given one (item<index>) when it has none. */
static const char *ensure_name(cJSON *item, int index)
{
    const cJSON *n = cJSON_GetObjectItem(item, "name");
    if (!cJSON_IsString(n)) {
        char name[64];
        snprintf(name, sizeof name, "item%d", index);
        cJSON_DeleteItemFromObject(item, "name");
        n = cJSON_AddStringToObject(item, "name", name);
    }
    return n->valuestring;
}

/* A copy of item named "<name> twin", added to items. */
static cJSON *add_twin(cJSON *items, cJSON *item, int index)
{
    char name[512];
    snprintf(name, sizeof name, "%s twin", ensure_name(item, index));
    cJSON *twin = cJSON_Duplicate(item, 1);
    cJSON_ReplaceItemInObject(twin, "name", cJSON_CreateString(name));
    cJSON_AddItemToArray(items, twin);
    return twin;
}

/* What a sweep does to item index of the model, a fresh copy of it: what
 * it did, named (NULL: nothing, not one of its items).  A whole-model
 * change is applied once per index it knows (a plane, an added item). */
typedef const char *(*change_fn)(cJSON *items, cJSON *item, int index);

static const char *item_name(const cJSON *item)
{
    const cJSON *n = cJSON_GetObjectItem(item, "name");
    return cJSON_IsString(n) ? n->valuestring : "(unnamed)";
}

/* The model text changed by the k-th change that applies (NULL when there
 * are fewer; cJSON's, malloc'd); what: that change, index: the item. */
static char *changed(const char *text, change_fn change, int k, char *what, size_t size,
                     int *index)
{
    char *out = NULL;
    for (int i = 0, seen = 0; !out; i++) {
        cJSON *root = cJSON_Parse(text), *items = cJSON_GetObjectItem(root, "items");
        cJSON *it = cJSON_GetArrayItem(items, i);
        const char *did = it ? change(items, it, i) : NULL;
        if (did && seen++ == k) {
            snprintf(what, size, "%s", did);
            out = cJSON_PrintUnformatted(root);
            *index = i;
        }
        cJSON_Delete(root);
        if (!it)
            break;
    }
    return out;
}

/* ---- 1. a constraint written twice ----------------------------------- */

static const char *duplicate_constraint(cJSON *items, cJSON *item, int index)
{
    int point = is_type(item, "rigid_point");
    if (!(point || is_type(item, "link") || is_type(item, "nh_point")))
        return NULL;
    if (point && number(item, "forces", 1) + number(item, "moments", 1) <= 0)
        return NULL;
    add_twin(items, item, index);
    return item_name(item);
}

/* ---- 2. an elastic item split in halves ------------------------------ */

static const char *split_elastic(cJSON *items, cJSON *item, int index)
{
    static const char *fields[] = {"stiffness", "damping", "inertia", "preload",
                                   "force", "moment", "g"};
    if (!(is_type(item, "spring") || is_type(item, "flex_point") || is_type(item, "load") ||
          is_type(item, "weight") || is_type(item, "beam")))
        return NULL;
    if (is_type(item, "weight") && !cJSON_GetObjectItem(item, "g"))
        cJSON_AddNumberToObject(item, "g", 9.81);
    for (size_t f = 0; f < sizeof fields / sizeof *fields; f++)
        halve(item, fields[f]);
    add_twin(items, item, index);
    return item_name(item);
}

/* ---- 3. the mirror image through a coordinate plane ------------------ */

/* Item mirrored through the plane normal to axis a (P = I - 2 e_a e_a^T). */
static void mirror_item(cJSON *item, int a)
{
    static const char *polar[] = {"location", "location1", "location2", "location3",
                                  "velocity", "axis",      "rolling_axis", "force"};
    int normal = 1 << a, in_plane = 7 ^ normal;
    for (size_t f = 0; f < sizeof polar / sizeof *polar; f++)
        map_field(item, polar[f], normal, -1, no_shift);
    /* pseudovectors, -P w: the components in the plane change sign */
    map_field(item, "angular_velocity", in_plane, -1, no_shift);
    map_field(item, "moment", in_plane, -1, no_shift);
    /* P I P: a product (xy, yz, zx) with one index a changes sign */
    map_field(item, "productsofinertia", (a != 2) | (a != 0) << 1 | (a != 1) << 2, -1,
              no_shift);
    if (is_type(item, "weight")) {
        /* gravity is a polar vector; a scalar g acts along -z */
        const cJSON *g = cJSON_GetObjectItem(item, "g");
        if (!cJSON_IsArray(g) && a == 2) {
            cJSON *vec = cJSON_CreateArray();
            cJSON_AddItemToArray(vec, cJSON_CreateNumber(0));
            cJSON_AddItemToArray(vec, cJSON_CreateNumber(0));
            cJSON_AddItemToArray(vec, g ? cJSON_Duplicate(g, 1) : cJSON_CreateNumber(9.81));
            cJSON_DeleteItemFromObject(item, "g");
            cJSON_AddItemToObject(item, "g", vec);
        } else if (cJSON_IsArray(g))
            map_field(item, "g", normal, -1, no_shift);
    }
    /* a twist preload is a moment about the (mirrored) line */
    if (number(item, "twist", 0) != 0)
        map_field(item, "preload", 1, -1, no_shift);
}

static const char *mirror(cJSON *items, cJSON *item, int index)
{
    static const char *planes[] = {"mirrored through x = 0", "mirrored through y = 0",
                                   "mirrored through z = 0"};
    (void)item;
    if (index >= 3)
        return NULL;
    for (cJSON *it = items->child; it; it = it->next)
        mirror_item(it, index);
    return planes[index];
}

/* ---- 4. the origin moved --------------------------------------------- */

static const char *points[] = {"location", "location1", "location2", "location3"};

/* The largest coordinate of any point of the model (1 when all are 0). */
static double extent(const cJSON *items)
{
    double big = 0;
    for (const cJSON *it = items->child; it; it = it->next)
        for (size_t f = 0; f < sizeof points / sizeof *points; f++) {
            const cJSON *v = cJSON_GetObjectItem(it, points[f]);
            for (const cJSON *e = v ? v->child : NULL; e; e = e->next)
                big = fmax(big, cJSON_IsNumber(e) ? fabs(e->valuedouble) : 0);
        }
    return big > 0 ? big : 1;
}

/* Every point moved by far model extents along a skew direction (not
 * along an axis, not by a power of two: the sums round), once (index 0);
 * what: the label. */
static const char *shift_by(cJSON *items, int index, double far, const char *what)
{
    if (index != 0)
        return NULL;
    double ext = far * extent(items), c[3] = {0.8 * ext, -0.5 * ext, 0.33 * ext};
    for (cJSON *it = items->child; it; it = it->next)
        for (size_t f = 0; f < sizeof points / sizeof *points; f++)
            map_field(it, points[f], 7, 1, c);
    return what;
}

static const char *shift(cJSON *items, cJSON *item, int index)
{
    (void)item;
    return shift_by(items, index, 10, "origin moved by 10 extents");
}

static const char *shift_far(cJSON *items, cJSON *item, int index)
{
    (void)item;
    return shift_by(items, index, 1e4, "origin moved by 1e4 extents");
}

/* ---- 5. neutral items ------------------------------------------------ */

/* A two-point item of type between the model's first body and its second
 * (or ground), from the first's mass centre to a point beside it. */
static cJSON *between_bodies(cJSON *items, const char *type)
{
    const char *b[2] = {NULL, "ground"};
    double p[3] = {0, 0, 0};
    int nb = 0;
    for (cJSON *it = items->child; it && nb < 2; it = it->next)
        if (is_type(it, "body")) {
            const cJSON *loc = cJSON_GetObjectItem(it, "location");
            for (int j = 0; nb == 0 && j < 3 && cJSON_IsArray(loc); j++) {
                const cJSON *e = cJSON_GetArrayItem(loc, j);
                p[j] = cJSON_IsNumber(e) ? e->valuedouble : 0;
            }
            b[nb++] = cJSON_GetObjectItem(it, "name")->valuestring;
        }
    double ext = extent(items), q[3] = {p[0] + 0.3 * ext, p[1] + 0.2 * ext, p[2] + 0.1 * ext};
    cJSON *n = cJSON_CreateObject();
    cJSON_AddStringToObject(n, "type", type);
    cJSON_AddStringToObject(n, "name", "neutral");
    cJSON_AddStringToObject(n, "body1", b[0]);
    cJSON_AddStringToObject(n, "body2", b[1]);
    cJSON_AddItemToObject(n, "location1", cJSON_CreateDoubleArray(p, 3));
    cJSON_AddItemToObject(n, "location2", cJSON_CreateDoubleArray(q, 3));
    cJSON_AddItemToArray(items, n);
    return n;
}

static const char *neutral(cJSON *items, cJSON *item, int index)
{
    (void)item;
    static const char *types[] = {"spring", "sensor", "actuator"};
    if (index >= 3)
        return NULL;
    between_bodies(items, types[index]);
    return types[index];
}

/* ---- the sweeps ------------------------------------------------------ */

typedef struct sweep {
    const char *name;
    change_fn change;
    double tol;
    int least; /* variants compared, at least (fewer: the sweep lost its items) */
    int compared, loose;
    double worst, worst_preload; /* neutral items: the worst change of A and E */
} sweep;

/* A model text loaded, built and linearised in physical states (r NULL
 * when it fails). */
typedef struct linearised {
    eom_json_model *model;
    eom_system *s;
    eom_result *r;
} linearised;

static linearised linearise_text(const char *text, const char *name)
{
    linearised l = {eom_json_model_create(), NULL, NULL};
    if (!eom_json_model_load_string(l.model, text, name, 0) &&
        !eom_json_model_build(l.model, &l.s) &&
        eom_system_set_coordinates(l.s, EOM_COORDINATES_PHYSICAL) == EOM_OK &&
        eom_linearise(l.s, &l.r) != EOM_OK)
        l.r = NULL;
    return l;
}

static void linearised_free(linearised *l)
{
    eom_result_free(l->r);
    eom_system_free(l->s);
    eom_json_model_free(l->model);
}

/* The preload of item index (the model's items become the system's in
 * their order), checked to carry the item's name; NULL when it has none. */
static const eom_preload *preload_of(const eom_result *r, int index, const char *name)
{
    for (int i = 0; r && i < eom_result_preload_count(r); i++) {
        const eom_preload *p = eom_result_preload(r, i);
        if (p->item == index) {
            CHECK_MSG(strcmp(p->name, name) == 0, "item %d: preload of '%s', not '%s'", index,
                      p->name, name);
            return p;
        }
    }
    return NULL;
}

/* The largest preload value of r (1 when all are 0). */
static double largest_preload(const eom_result *r)
{
    double big = 0;
    for (int i = 0; r && i < eom_result_preload_count(r); i++)
        for (int j = 0; j < eom_result_preload(r, i)->count; j++)
            big = fmax(big, fabs(eom_result_preload(r, i)->values[j]));
    return big > 0 ? big : 1;
}

/* The repeated constraint item (named item, its twin last in variant):
 * the redundancy warning names both (unless the list is cut short), and,
 * when the model's preloads are determinate, the pair's preloads sum to
 * those of the model with the twin taken out; the largest difference,
 * relative to the largest preload. */
static double check_twins(const char *file, const char *variant, const char *item, int index,
                          int determinate)
{
    char twin[600], name[800];
    snprintf(twin, sizeof twin, "%s twin", item);
    snprintf(name, sizeof name, "%s, %s repeated", file, item);
    cJSON *root = cJSON_Parse(variant), *items = cJSON_GetObjectItem(root, "items");
    int last = cJSON_GetArraySize(items) - 1;
    cJSON_DeleteItemFromArray(items, last);
    char *single = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    linearised one = linearise_text(single, name), two = linearise_text(variant, name);
    free(single);
    const char *warning = NULL;
    for (int i = 0; two.s && i < eom_warning_count(two.s); i++)
        if (strncmp(eom_warning(two.s, i), REDUNDANT, strlen(REDUNDANT)) == 0)
            warning = eom_warning(two.s, i);
    CHECK_MSG(warning != NULL, "%s: no redundancy warning", name);
    char quoted[2][640]; /* as the list names them: item 'NAME' (type) */
    snprintf(quoted[0], sizeof quoted[0], "'%s'", item);
    snprintf(quoted[1], sizeof quoted[1], "'%s'", twin);
    if (warning && !strstr(warning, " more"))
        CHECK_MSG(strstr(warning, quoted[0]) && strstr(warning, quoted[1]),
                  "%s: the warning '%s'", name, warning);
    const eom_preload *p = preload_of(one.r, index, item), *p1 = preload_of(two.r, index, item),
                      *p2 = preload_of(two.r, last, twin);
    double worst = 0, big = largest_preload(one.r);
    /* all three, or none (an nh_point carries no preload) */
    CHECK_MSG(p ? p1 && p2 && p->count == p1->count && p->count == p2->count : !p1 && !p2,
              "%s: the preloads", name);
    for (int j = 0; determinate && p && p1 && p2 && j < p->count; j++) {
        double d = fabs(p1->values[j] + p2->values[j] - p->values[j]) / big;
        worst = fmax(worst, d);
        CHECK_MSG(d <= 1e-12, "%s: preload %d sums to %.15g, %.15g alone (%.3g)", name, j,
                  p1->values[j] + p2->values[j], p->values[j], d);
    }
    linearised_free(&one);
    linearised_free(&two);
    return worst;
}

/* The largest difference between matrix which of r1 (n x n, states) and
 * the same states' entries in r2's (found by name), relative to r1's
 * largest entry; -1 when a state of r1 is not in r2. */
static double state_difference(const eom_result *r1, const eom_result *r2, eom_matrix which)
{
    int n = eom_result_dimension(r1, EOM_DIM_STATES), n2 = eom_result_dimension(r2, EOM_DIM_STATES);
    const double *m1 = eom_result_matrix(r1, which, NULL, NULL);
    const double *m2 = eom_result_matrix(r2, which, NULL, NULL);
    int *at = malloc((size_t)(n + 1) * sizeof *at);
    double big = 0, d = 0;
    for (int i = 0; at && i < n; i++) {
        at[i] = -1;
        for (int k = 0; k < n2 && at[i] < 0; k++)
            if (strcmp(eom_result_state_name(r1, i), eom_result_state_name(r2, k)) == 0)
                at[i] = k;
        if (at[i] < 0)
            d = -1;
    }
    for (int j = 0; at && m1 && m2 && d >= 0 && j < n; j++)
        for (int i = 0; i < n; i++) {
            big = fmax(big, fabs(m1[i + (size_t)j * n]));
            d = fmax(d, fabs(m2[at[i] + (size_t)at[j] * n2] - m1[i + (size_t)j * n]));
        }
    free(at);
    return big > 0 && d > 0 ? d / big : d;
}

/* A neutral item (what: its type) adds nothing (spring), an output
 * (sensor), or an input and its state (actuator, docs/method.md "Names");
 * A and E keep their entries between the states they share, by name
 * (physical states); the largest difference, relative. */
static double check_neutral(const char *file, const char *text, const char *variant,
                            const char *what)
{
    char name[600];
    snprintf(name, sizeof name, "%s, a neutral %s", file, what);
    linearised one = linearise_text(text, name), two = linearise_text(variant, name);
    double worst = 0;
    if (one.r) {
        int more_in = strcmp(what, "actuator") == 0, more_out = strcmp(what, "sensor") == 0;
        CHECK_MSG(two.r != NULL, "%s: refused (%s)", name, eom_errmsg(two.s));
        for (int d = EOM_DIM_STATES; two.r && d <= EOM_DIM_OUTPUTS; d++) {
            int extra = d == EOM_DIM_OUTPUTS ? more_out : more_in;
            CHECK_MSG(eom_result_dimension(two.r, d) == eom_result_dimension(one.r, d) + extra,
                      "%s: dimension %d is %d, %d as written", name, d,
                      eom_result_dimension(two.r, d), eom_result_dimension(one.r, d));
        }
        static const eom_matrix shared[] = {EOM_A, EOM_E};
        for (int k = 0; two.r && k < 2; k++) {
            double d = state_difference(one.r, two.r, shared[k]);
            worst = fmax(worst, d);
            CHECK_MSG(d >= 0 && d <= 1e-12,
                      "%s: %s moved by %.3g of its largest (-1: a state lost)", name,
                      k ? "E" : "A", d);
        }
    }
    linearised_free(&one);
    linearised_free(&two);
    return worst;
}

/* How many items of the model text have a preload the equilibrium has to
 * find (constraints, elastic items without a given preload): a variant
 * with more, of a model whose preloads are indeterminate, changes the
 * minimum-norm best guess. */
static int preload_unknowns(const char *text)
{
    static const char *types[] = {"link",  "rigid_point", "flex_point", "nh_point",
                                  "beam",  "triangle_3",  "triangle_5", "spring"};
    cJSON *root = cJSON_Parse(text), *items = cJSON_GetObjectItem(root, "items");
    int count = 0;
    for (const cJSON *it = items ? items->child : NULL; it; it = it->next)
        for (size_t t = 0; t < sizeof types / sizeof *types; t++)
            count += is_type(it, types[t]) &&
                     !(t == sizeof types / sizeof *types - 1 && cJSON_GetObjectItem(it, "preload"));
    cJSON_Delete(root);
    return count;
}

static void run(sweep *sw, const char *file, const char *text)
{
    for (int c = 0; c < 2; c++) {
        int coords = c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL;
        variant_eigs ref = variant_eigenvalues(text, file, coords, INDETERMINATE);
        char what[256], name[800];
        for (int k = 0; k < 200; k++) {
            int index = -1;
            char *variant = changed(text, sw->change, k, what, sizeof what, &index);
            if (!variant)
                break;
            snprintf(name, sizeof name, "%s: %s, %s%s", sw->name, file, what,
                     c ? " (orthonormal)" : "");
            variant_eigs v = variant_eigenvalues(variant, name, coords, NULL);
            int loose = ref.warned && preload_unknowns(variant) > preload_unknowns(text);
            double d = variant_compare(name, &ref, &v, loose ? INFINITY : sw->tol);
            sw->worst = loose ? sw->worst : fmax(sw->worst, d);
            loose ? sw->loose++ : sw->compared++;
            if (sw->change == neutral && !c)
                sw->worst_preload =
                    fmax(sw->worst_preload, check_neutral(file, text, variant, what));
            if (sw->change == duplicate_constraint && !c)
                sw->worst_preload =
                    fmax(sw->worst_preload, check_twins(file, variant, what, index, !ref.warned));
            free(v.lambda);
            free(variant);
        }
        free(ref.lambda);
    }
}

int main(void)
{
    char *names[256], path[4096];
    int count = test_dir_files(EOM_EXAMPLE_MODELS, ".json", names, 256);
    sweep sweeps[] = {
        {"constraint repeated", duplicate_constraint, 1e-12, 330, 0, 0, 0, 0},
        {"elastic item split", split_elastic, 1e-12, 220, 0, 0, 0, 0},
        {"mirror image", mirror, 1e-12, 234, 0, 0, 0, 0},
        {"origin moved", shift, 1e-12, 78, 0, 0, 0, 0},
        {"origin moved far", shift_far, 1e-10, 78, 0, 0, 0, 0},
        {"neutral item", neutral, 1e-12, 220, 0, 0, 0, 0},
    };
    int ns = (int)(sizeof sweeps / sizeof *sweeps);
    CHECK_MSG(count >= 30, "%d example models", count);
    for (int f = 0; f < count; f++) {
        snprintf(path, sizeof path, "%s/%s", EOM_EXAMPLE_MODELS, names[f]);
        char *text = test_read_file(path, NULL);
        CHECK_MSG(text != NULL, "%s: cannot be read", path);
        for (int s = 0; text && s < ns; s++)
            run(&sweeps[s], names[f], text);
        free(text);
    }
    test_dir_files_free(names, count);
    for (int s = 0; s < ns; s++)
        printf("%s: %d variants compared, %d by status and count only; worst %.3g of the "
               "largest\n",
               sweeps[s].name, sweeps[s].compared, sweeps[s].loose, sweeps[s].worst);
    for (int s = 0; s < ns; s++)
        CHECK_MSG(sweeps[s].compared >= sweeps[s].least && sweeps[s].loose <= 30,
                  "%s: %d variants compared, %d by status and count only", sweeps[s].name,
                  sweeps[s].compared, sweeps[s].loose);
    printf("repeated constraints' preloads: worst sum %.3g of the largest preload\n",
           sweeps[0].worst_preload);
    printf("neutral items: A and E moved by %.3g of their largest at most\n",
           sweeps[ns - 1].worst_preload);
    return test_summary("json_equivalent_models");
}

/* A body cut in two and welded back is the same body: every body of every
 * model of examples/models (up to six a model) replaced by two halves, each
 * with half its mass and half its inertia at its mass centre, moving as it
 * moves, welded by a rigid_point of three forces and three moments at that
 * centre (the body's weights doubled onto both halves), gives the model's
 * eigenvalues, in both states.  Twice: with every item kept on the first
 * half, and with every other reference to the body moved to the second, so
 * that the weld carries the loads between them.  A tangent-stiffness term
 * of a preloaded constraint with the wrong sign or missing, an inertia not
 * summed as the mass matrix sums it, or a weld's reactions entering a
 * verdict would show here: the weld's preload is the internal force of the
 * body cut, and its geometric stiffness has to cancel exactly what the cut
 * adds.  Measured on all 39 models: within 2.2e-14 of the largest (the
 * check: 1e-12).  A model whose preloads are indeterminate (the warning
 * "some preloads cannot be found uniquely": ex_9b's four parallel links,
 * ex_20, full_car) has a minimum-norm best guess that the weld's
 * reactions take part in, so its second variant is not the same problem:
 * only its status and eigenvalue count are compared (ex_9b's roots move
 * by 0.1).  It found docs/reliability.md finding 20: freqdamp's massless
 * body split, in orthonormal states, had the eigenvalues 0, 0 and
 * -4.5e14 in place of -47.9 and -2.04 +- 10.0i.
 */
#include <cjson/cJSON.h>
#include <stdio.h>

#include "dir_files.h"
#include "test_util.h"
#include "variant_compare.h"

#define INDETERMINATE "some preloads cannot be found uniquely"

/* v / 2 for a number (exact) or an expression string. */
static cJSON *halved(const cJSON *v)
{
    if (cJSON_IsNumber(v))
        return cJSON_CreateNumber(v->valuedouble / 2);
    if (cJSON_IsString(v)) {
        size_t len = strlen(v->valuestring) + 8;
        char *e = malloc(len);
        cJSON *out = NULL;
        if (e) {
            snprintf(e, len, "(%s)/2", v->valuestring);
            out = cJSON_CreateString(e);
            free(e);
        }
        return out;
    }
    return cJSON_Duplicate(v, 1);
}

/* Field key of item (a scalar or a vector) halved in place. */
static void halve_field(cJSON *item, const char *key)
{
    cJSON *v = cJSON_GetObjectItem(item, key);
    if (!v)
        return;
    if (!cJSON_IsArray(v)) {
        cJSON_ReplaceItemInObject(item, key, halved(v));
        return;
    }
    cJSON *out = cJSON_CreateArray();
    for (cJSON *e = v->child; out && e; e = e->next)
        cJSON_AddItemToArray(out, halved(e));
    cJSON_ReplaceItemInObject(item, key, out);
}

static int names_body(const cJSON *item, const char *key, const char *body)
{
    const cJSON *v = cJSON_GetObjectItem(item, key);
    return cJSON_IsString(v) && strcmp(v->valuestring, body) == 0;
}

static int has_type(const cJSON *item, const char *type)
{
    return names_body(item, "type", type);
}

/* The weld of body (named name) and its twin at the body's location. */
static cJSON *weld(const cJSON *body, const char *name, const char *twin)
{
    cJSON *w = cJSON_CreateObject();
    char wname[300];
    snprintf(wname, sizeof wname, "%s weld", name);
    cJSON_AddStringToObject(w, "type", "rigid_point");
    cJSON_AddStringToObject(w, "name", wname);
    cJSON_AddStringToObject(w, "body1", name);
    cJSON_AddStringToObject(w, "body2", twin);
    const cJSON *loc = cJSON_GetObjectItem(body, "location");
    if (loc)
        cJSON_AddItemToObject(w, "location", cJSON_Duplicate(loc, 1));
    else {
        const double zero[3] = {0, 0, 0};
        cJSON_AddItemToObject(w, "location", cJSON_CreateDoubleArray(zero, 3));
    }
    cJSON_AddNumberToObject(w, "forces", 3);
    cJSON_AddNumberToObject(w, "moments", 3);
    return w;
}

/* A weight item of body given to the twin as well (its name, if any,
 * made unique). */
static cJSON *twin_weight(const cJSON *weight, const char *twin)
{
    cJSON *w = cJSON_Duplicate(weight, 1);
    cJSON_ReplaceItemInObject(w, "body", cJSON_CreateString(twin));
    const cJSON *n = cJSON_GetObjectItem(w, "name");
    if (cJSON_IsString(n)) {
        char wname[640];
        snprintf(wname, sizeof wname, "%s (%s)", n->valuestring, twin);
        cJSON_ReplaceItemInObject(w, "name", cJSON_CreateString(wname));
    }
    return w;
}

/* Every other reference to body among the items (body, body1 .. body3 of
 * items that are neither bodies nor weights nor the weld) moved to twin. */
static void move_references(cJSON *items, const char *body, const char *twin, const cJSON *w)
{
    static const char *keys[] = {"body", "body1", "body2", "body3"};
    int count = 0;
    for (cJSON *it = items->child; it; it = it->next) {
        if (it == w || has_type(it, "body") || has_type(it, "weight"))
            continue;
        for (int k = 0; k < 4; k++)
            if (names_body(it, keys[k], body) && count++ % 2 == 1)
                cJSON_ReplaceItemInObject(it, keys[k], cJSON_CreateString(twin));
    }
}

/* The model text with body number b split (NULL when it has fewer bodies;
 * cJSON_Print's, malloc'd). */
static char *split(const char *text, int b, int move)
{
    cJSON *root = cJSON_Parse(text), *items = cJSON_GetObjectItem(root, "items"), *body = NULL;
    char *out = NULL;
    int seen = 0;
    for (cJSON *it = items ? items->child : NULL; it && !body; it = it->next)
        if (has_type(it, "body") && seen++ == b)
            body = it;
    const cJSON *bn = body ? cJSON_GetObjectItem(body, "name") : NULL;
    if (cJSON_IsString(bn)) {
        char name[256], twin[300];
        snprintf(name, sizeof name, "%s", bn->valuestring);
        snprintf(twin, sizeof twin, "%s twin", name);
        halve_field(body, "mass");
        halve_field(body, "momentsofinertia");
        halve_field(body, "productsofinertia");
        cJSON *copy = cJSON_Duplicate(body, 1), *w = weld(body, name, twin);
        cJSON_ReplaceItemInObject(copy, "name", cJSON_CreateString(twin));
        for (cJSON *it = items->child; it; it = it->next)
            if (has_type(it, "weight") && names_body(it, "body", name))
                cJSON_AddItemToArray(items, twin_weight(it, twin));
        cJSON_AddItemToArray(items, copy);
        cJSON_AddItemToArray(items, w);
        if (move)
            move_references(items, name, twin, w);
        out = cJSON_PrintUnformatted(root);
    }
    cJSON_Delete(root);
    return out;
}

/* ---- the halves apart, through the C builder ----------------------------
 * The same cut with the halves at c + d and c - d along a body axis, each
 * of half the mass and of the inertia that sums to the body's about c
 * (I/2 less the half mass's parallel-axis terms), moving as the body
 * moves (v + w x d and v - w x d), welded at c: the weld's reactions now
 * have arms, so the preloads' tangent stiffness and the gyroscopic terms
 * of the halves' motion must add up to the body's.  The model's items are
 * read back as numbers (eom_system_item) and given again through
 * eom_add_item, field by field (eom_item_field).  Only offsets along a
 * body's spin axis are a steady motion (halves off the axis would move on
 * circles): a body spinning about a tilted axis is left out, and the
 * offsets normal to a spin are checked to be refused as not steady.
 * Bodies that roll (body1 of a rolling_axis point) are left out: the axle
 * passes through body1's mass centre (docs/manual.md); so are bodies held
 * at speed by a point at their mass centre (EoM's idiom, tied to it).  Measured: within
 * 3.5e-14 of the largest on the models that have such bodies. */

typedef struct cut {
    int body, axis, move;
    double frac;
} cut;

static const char **body_field(int type, void *desc, int f)
{
    const eom_field_info *fi = eom_item_field(type, f);
    return fi && fi->kind == EOM_FIELD_BODY ? (const char **)((char *)desc + fi->offset) : NULL;
}

/* 1 when body b of s (by index among the bodies) is the rolling body of a
 * rolling contact. */
static int rolls(const eom_system *s, const char *name)
{
    for (int i = 0; i < eom_system_item_count(s); i++) {
        int t;
        const void *d = eom_system_item(s, i, &t);
        if (t == EOM_ITEM_RIGID_POINT || t == EOM_ITEM_FLEX_POINT) {
            const eom_rigid_point_desc *p = d; /* flex points share the layout */
            if (!isnan(p->rolling_axis[0]) && p->body1 && strcmp(p->body1, name) == 0)
                return 1;
        }
    }
    return 0;
}

/* 1 when body d is held at a steady speed by a point at its mass centre
 * (EoM's "speed" idiom, docs/method.md): cut, the point is off both
 * halves' centres and no longer such a holder. */
static int holds_speed(const eom_system *s, const eom_body_desc *body)
{
    for (int i = 0; i < eom_system_item_count(s); i++) {
        int t;
        const void *d = eom_system_item(s, i, &t);
        if (t == EOM_ITEM_RIGID_POINT || t == EOM_ITEM_NH_POINT) {
            const eom_rigid_point_desc *p = d; /* nh points share the leading layout */
            if (p->body1 && strcmp(p->body1, body->name) == 0 &&
                memcmp(p->location, body->location, sizeof p->location) == 0)
                return 1;
        }
    }
    return 0;
}

/* The halves of body d cut along axis k at frac of its radius of gyration
 * about the other axes, into h[0] (named as d) and h[1] (twin); 0 when
 * the body has no mass or no such radius, or the halves' inertia would
 * not be positive definite. */
static int halves(const eom_body_desc *d, int k, double frac, const char *twin,
                  eom_body_desc h[2])
{
    double m = d->mass, r2 = INFINITY;
    for (int j = 0; j < 3; j++)
        if (j != k)
            r2 = fmin(r2, d->momentsofinertia[j] / m);
    if (!(m > 0) || !(r2 > 0))
        return 0;
    double dist = frac * sqrt(r2), off[3] = {0, 0, 0}, wd[3];
    off[k] = dist;
    const double *w = d->angular_velocity;
    wd[0] = w[1] * off[2] - w[2] * off[1];
    wd[1] = w[2] * off[0] - w[0] * off[2];
    wd[2] = w[0] * off[1] - w[1] * off[0];
    for (int s = 0; s < 2; s++) {
        double sign = s ? -1 : 1;
        h[s] = *d;
        h[s].name = s ? twin : d->name;
        h[s].mass = m / 2;
        for (int j = 0; j < 3; j++) {
            h[s].momentsofinertia[j] = d->momentsofinertia[j] / 2 - (j != k ? m / 2 * dist * dist : 0);
            h[s].productsofinertia[j] = d->productsofinertia[j] / 2;
            h[s].location[j] = d->location[j] + sign * off[j];
            h[s].velocity[j] = d->velocity[j] + sign * wd[j];
        }
    }
    /* Sylvester's criterion on the half's inertia matrix (products with
     * the sign changed, xy, yz, zx) */
    const double *I = h[0].momentsofinertia, *P = h[0].productsofinertia;
    double m2 = I[0] * I[1] - P[0] * P[0];
    double m3 = I[0] * (I[1] * I[2] - P[1] * P[1]) - P[0] * (P[0] * I[2] + P[1] * P[2]) -
                P[2] * (P[0] * P[1] + I[1] * P[2]);
    return I[0] > 0 && m2 > 0 && m3 > 0;
}

/* Whether body d's angular velocity has a part normal to axis k. */
static int spins_off(const eom_body_desc *d, int k)
{
    for (int j = 0; j < 3; j++)
        if (j != k && d->angular_velocity[j] != 0)
            return 1;
    return 0;
}

/* s with cut c applied, as a new system (NULL when the body cannot be
 * cut so); *off: the halves' offset is normal to the body's spin. */
static eom_system *cut_system(const eom_system *s, cut c, int *off)
{
    char twin[300], wname[300];
    int nb = 0, ok = 1, moved = 0;
    eom_body_desc h[2];
    const eom_body_desc *body = NULL;
    for (int i = 0; i < eom_system_item_count(s) && !body; i++) {
        int t;
        const void *d = eom_system_item(s, i, &t);
        if (t == EOM_ITEM_BODY && nb++ == c.body)
            body = d;
    }
    if (!body || rolls(s, body->name) || holds_speed(s, body))
        return NULL;
    snprintf(twin, sizeof twin, "%s twin", body->name);
    snprintf(wname, sizeof wname, "%s weld", body->name);
    if (!halves(body, c.axis, c.frac, twin, h))
        return NULL;
    *off = spins_off(body, c.axis);
    eom_system *out = eom_system_create("cut");
    unsigned char buf[4096];
    for (int i = 0; ok && i < eom_system_item_count(s); i++) {
        int t;
        const void *d = eom_system_item(s, i, &t);
        if (d == (const void *)body) {
            eom_rigid_point_desc weld;
            eom_rigid_point_init(&weld);
            weld.name = wname;
            weld.body1 = body->name;
            weld.body2 = twin;
            memcpy(weld.location, body->location, sizeof weld.location);
            weld.forces = 3;
            weld.moments = 3;
            ok = !eom_add_body(out, &h[0]) && !eom_add_body(out, &h[1]) &&
                 !eom_add_rigid_point(out, &weld);
            continue;
        }
        size_t size = eom_item_desc_size(t);
        ok = size <= sizeof buf;
        if (!ok)
            break;
        memcpy(buf, d, size);
        for (int f = 0; f < eom_item_field_count(t); f++) {
            const char **b = body_field(t, buf, f);
            if (b && *b && strcmp(*b, body->name) == 0 && t != EOM_ITEM_WEIGHT && c.move &&
                moved++ % 2 == 1)
                *b = twin;
        }
        ok = !eom_add_item(out, t, buf);
        if (ok && t == EOM_ITEM_WEIGHT && strcmp(((eom_weight_desc *)buf)->body, body->name) == 0) {
            eom_weight_desc *w = (eom_weight_desc *)buf;
            w->body = twin;
            w->name = NULL;
            ok = !eom_add_item(out, t, buf);
        }
    }
    CHECK_MSG(ok, "the cut of body '%s' could not be built: %s", body->name, eom_errmsg(out));
    return out;
}

/* Every model's bodies cut apart along each axis; the count compared. */
static int offset_cuts(const char *file, const char *text, double *worst, int *refused)
{
    eom_json_model *model = eom_json_model_create();
    eom_system *s = NULL;
    int compared = 0;
    if (eom_json_model_load_string(model, text, file, 0) || eom_json_model_build(model, &s)) {
        eom_json_model_free(model);
        return 0;
    }
    for (int co = 0; co < 2; co++) {
        int coords = co ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL;
        variant_eigs ref = variant_system_eigenvalues(s, coords, INDETERMINATE);
        for (int b = 0; !ref.status && b < 8; b++)
            for (int k = 0; k < 3; k++)
                for (int move = 0; move < 2; move++) {
                    int off = 0;
                    eom_system *v = cut_system(s, (cut){b, k, move, 0.5}, &off);
                    if (!v)
                        continue;
                    char name[512];
                    snprintf(name, sizeof name, "%s, body %d cut along axis %d%s%s", file, b, k,
                             move ? ", references moved" : "", co ? " (orthonormal)" : "");
                    variant_eigs e = variant_system_eigenvalues(v, coords, NULL);
                    *refused += off;
                    if (off) /* not a steady motion: refused, naming it */
                        CHECK_MSG(e.status == EOM_ERR_INVALID_VALUE &&
                                      strstr(eom_errmsg(v), "is not steady"),
                                  "%s: status %d (%s)", name, e.status, eom_errmsg(v));
                    else {
                        int loose = move && ref.warned;
                        double dd = variant_compare(name, &ref, &e, loose ? INFINITY : 1e-12);
                        *worst = loose ? *worst : fmax(*worst, dd);
                        compared++;
                    }
                    free(e.lambda);
                    eom_system_free(v);
                }
        free(ref.lambda);
    }
    eom_system_free(s);
    eom_json_model_free(model);
    return compared;
}

int main(void)
{
    char *names[256], path[4096];
    int count = test_dir_files(EOM_EXAMPLE_MODELS, ".json", names, 256), skipped = 0, splits = 0;
    double worst = 0, worst_offset = 0;
    int offsets = 0, refused = 0;
    CHECK_MSG(count >= 30, "%d example models", count);
    for (int f = 0; f < count; f++) {
        snprintf(path, sizeof path, "%s/%s", EOM_EXAMPLE_MODELS, names[f]);
        char *text = test_read_file(path, NULL);
        CHECK_MSG(text != NULL, "%s: cannot be read", path);
        offsets += text ? offset_cuts(names[f], text, &worst_offset, &refused) : 0;
        for (int c = 0; text && c < 2; c++) {
            int coords = c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL;
            variant_eigs ref = variant_eigenvalues(text, names[f], coords, INDETERMINATE);
            for (int b = 0; b < 6; b++)
                for (int move = 0; move < 2; move++) {
                    char *variant = split(text, b, move), name[512];
                    if (!variant)
                        break;
                    snprintf(name, sizeof name, "%s, body %d split%s%s", names[f], b,
                             move ? ", references moved" : "", c ? " (orthonormal)" : "");
                    /* indeterminate: the status and the count only */
                    int loose = move && ref.warned;
                    variant_eigs v = variant_eigenvalues(variant, name, coords, NULL);
                    double d = variant_compare(name, &ref, &v, loose ? INFINITY : 1e-12);
                    worst = loose ? worst : fmax(worst, d);
                    free(v.lambda);
                    loose ? skipped++ : splits++;
                    free(variant);
                }
            free(ref.lambda);
        }
        free(text);
    }
    test_dir_files_free(names, count);
    printf("%d splits compared, %d by status and count only (indeterminate preloads); worst "
           "%.3g of the largest\n", splits, skipped, worst);
    printf("%d cuts apart compared, worst %.3g; %d refused as not steady\n", offsets,
           worst_offset, refused);
    CHECK_MSG(refused >= 8, "only %d cuts normal to a spin", refused);
    CHECK_MSG(splits >= 300, "only %d splits compared", splits);
    CHECK_MSG(offsets >= 300, "only %d cuts apart compared", offsets);
    /* ex_9b, ex_20 and full_car warn: 18 variants */
    CHECK_MSG(skipped <= 18, "%d variants compared by status and count only", skipped);
    return test_summary("json_split_body");
}

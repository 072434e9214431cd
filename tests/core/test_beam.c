/* Beams and bushings against statics and independent matrices:
 * - a cantilever (beam of EI/L = k from ground to a tip body) under a tip
 *   force (0, Q, -P) and a tip moment (0, Ty, 0): the tip deflects by the
 *   Euler-Bernoulli values z = -P L^3/(3EI) - Ty L^2/(2EI),
 *   theta_y = P L^2/(2EI) + Ty L/EI, y = Q L^3/(3EI), theta_z = Q L^2/(2EI)
 *   (small rotations theta move a point at r by theta x r, so a tip bent
 *   down has theta_y > 0); the beam's preload (shear and moment on the beam
 *   at each end) follows from the statics of the beam;
 * - a flex_point bushing (forces 3, moments 3) gives the eigenvalues of
 *   three translational springs along x, y, z and three twist springs at
 *   the same point, and of the matrices K = G^T diag(kt, kr) G,
 *   C = G^T diag(ct, cr) G, G = [I, -[r]x; 0, I], built here.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

/* offset: the tip body's mass centre sits at (L + offset, 0, 0). */
static void cantilever(double L, double EI, double P, double Q, double Ty, double offset)
{
    eom_system *s = eom_system_create("cantilever");
    p_body(s, "tip", 0.1, L + offset, 0, 0, 1e-3, 1e-3, 1e-3);
    eom_beam_desc b;
    eom_beam_init(&b);
    b.name = "beam";
    b.body1 = "ground";
    b.body2 = "tip";
    pv3(b.location1, 0, 0, 0);
    pv3(b.location2, L, 0, 0);
    b.stiffness = EI / L;
    eom_add_beam(s, &b);
    /* the beam has no axial or torsional stiffness: hold those motions */
    p_rigid(s, "guide", "tip", "ground", L, 0, 0, 1, 1, 1, 0, 0);
    eom_load_desc ld;
    eom_load_init(&ld);
    ld.name = "tip load";
    ld.body = "tip";
    pv3(ld.location, L, 0, 0);
    pv3(ld.force, 0, Q, -P);
    pv3(ld.moment, 0, Ty, 0);
    eom_add_load(s, &ld);
    eom_result *r = p_linearised(s, "cantilever");
    if (!r)
        return;
    /* end deflection, then carried to the mass centre: + theta x (offset,0,0) */
    double z = -P * L * L * L / (3 * EI) - Ty * L * L / (2 * EI);
    double ty = P * L * L / (2 * EI) + Ty * L / EI;
    double y = Q * L * L * L / (3 * EI), tz = Q * L * L / (2 * EI);
    double expect[6] = {0, y + tz * offset, z - ty * offset, 0, ty, tz};
    const double *d = eom_result_deflection(r, 0);
    double scale = fabs(z) + fabs(y) + fabs(ty) + fabs(tz);
    CHECK(d != NULL);
    if (d)
        for (int i = 0; i < 6; i++)
            CHECK_MSG(fabs(d[i] - expect[i]) <= 1e-10 * scale,
                      "deflection[%d] = %.15g, expected %.15g", i, d[i], expect[i]);
    /* preload: the loads the beam exerts on its bodies (eom.h), the
     * negatives of those acting on the beam.  On the beam: at end 2 the tip
     * applies (0, Q, -P) and (0, Ty, 0) (the load passes straight through
     * the tip body), at end 1 the ground balances them:
     * f1 = (0, -Q, P), m1 = -(L x f2) - (0, Ty, 0) = (0, -P L - Ty, -Q L). */
    const eom_preload *p = p_preload(r, "beam");
    CHECK(p && p->kind == EOM_PRELOAD_BEAM && p->count == 12);
    if (p && p->count == 12) {
        double on_beam[12] = {0, -Q, P, 0, -P * L - Ty, -Q * L, 0, Q, -P, 0, Ty, 0}, want[12];
        for (int i = 0; i < 12; i++)
            want[i] = -on_beam[i];
        double fs = fabs(P) + fabs(Q) + (fabs(Ty) + (fabs(P) + fabs(Q)) * L);
        for (int i = 0; i < 12; i++)
            CHECK_MSG(fabs(p->values[i] - want[i]) <= 1e-10 * fs,
                      "beam preload[%d] = %.15g, expected %.15g", i, p->values[i], want[i]);
    }
    /* the guide carries nothing */
    const eom_preload *gp = p_preload(r, "guide");
    CHECK(gp != NULL);
    if (gp)
        for (int i = 0; i < gp->count; i++)
            CHECK_MSG(fabs(gp->values[i]) <= 1e-10 * (fabs(P) + fabs(Q) + fabs(Ty)),
                      "guide preload[%d] = %g", i, gp->values[i]);
    eom_result_free(r);
    eom_system_free(s);
}

/* ---- bushing ------------------------------------------------------------ */

static const double bc[3] = {0.1, 0.2, 0.3}, bp[3] = {0.5, -0.2, 0.1};
static const double bm = 2.0, bI[3] = {0.3, 0.5, 0.7};

static eom_system *bushing_system(int as_springs, double kt, double kr, double ct, double cr)
{
    eom_system *s = eom_system_create("bushing");
    p_body(s, "b", bm, bc[0], bc[1], bc[2], bI[0], bI[1], bI[2]);
    if (!as_springs) {
        eom_flex_point_desc f;
        eom_flex_point_init(&f);
        f.name = "bush";
        f.body1 = "b";
        f.body2 = "ground";
        memcpy(f.location, bp, sizeof f.location);
        f.forces = 3;
        f.moments = 3;
        f.stiffness[0] = kt;
        f.stiffness[1] = kr;
        f.damping[0] = ct;
        f.damping[1] = cr;
        eom_add_flex_point(s, &f);
    } else {
        static const char *names[6] = {"kx", "ky", "kz", "rx", "ry", "rz"};
        for (int i = 0; i < 6; i++) {
            double l2[3] = {bp[0], bp[1], bp[2]};
            l2[i % 3] += i < 3 ? 0.7 : -1.3; /* any length, either direction */
            p_spring(s, names[i], "b", bp, "ground", l2, i < 3 ? kt : kr, i < 3 ? ct : cr,
                     i >= 3);
        }
    }
    return s;
}

static int sorted_eigs(eom_system *s, test_eig *ev)
{
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%s", eom_errmsg(s));
    if (!st)
        test_eigenvalues(r, 0, ev);
    eom_result_free(r);
    return st;
}

static void bushing(double kt, double kr, double ct, double cr)
{
    /* independent: first-order form of M q'' + C q' + K q = 0 */
    double G[36] = {0}, Kb[36] = {0}, Cb[36] = {0};
    double r[3] = {bp[0] - bc[0], bp[1] - bc[1], bp[2] - bc[2]};
    for (int i = 0; i < 6; i++)
        G[i + 6 * i] = 1;
    /* -[r]x in rows 0..2, columns 3..5 */
    double S[9] = {0, r[2], -r[1], -r[2], 0, r[0], r[1], -r[0], 0}; /* [r]x col-major */
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++)
            G[i + 6 * (3 + j)] = -S[i + 3 * j];
    for (int j = 0; j < 6; j++)
        for (int i = 0; i < 6; i++)
            for (int k = 0; k < 6; k++) {
                double w = G[k + 6 * i] * G[k + 6 * j];
                Kb[i + 6 * j] += (k < 3 ? kt : kr) * w;
                Cb[i + 6 * j] += (k < 3 ? ct : cr) * w;
            }
    double Mi[6] = {1 / bm, 1 / bm, 1 / bm, 1 / bI[0], 1 / bI[1], 1 / bI[2]};
    double A[144] = {0};
    for (int i = 0; i < 6; i++) {
        A[i + 12 * (6 + i)] = 1;
        for (int j = 0; j < 6; j++) {
            A[6 + i + 12 * j] = -Mi[i] * Kb[i + 6 * j];
            A[6 + i + 12 * (6 + j)] = -Mi[i] * Cb[i + 6 * j];
        }
    }
    double wr[12], wi[12];
    CHECK(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', 12, A, 12, wr, wi, NULL, 1, NULL, 1) == 0);
    double big = 0;
    for (int i = 0; i < 12; i++)
        big = fmax(big, hypot(wr[i], wi[i]));

    test_eig e1, e2;
    eom_system *s1 = bushing_system(0, kt, kr, ct, cr), *s2 = bushing_system(1, kt, kr, ct, cr);
    if (!sorted_eigs(s1, &e1) && !sorted_eigs(s2, &e2)) {
        CHECK_MSG(e1.n == 12 && e2.n == 12, "%d and %d eigenvalues", e1.n, e2.n);
        for (int i = 0; i < 12; i++) {
            CHECK_EIG(&e1, wr[i], wi[i], 1e-9, 1e-12 * big);
            CHECK_EIG(&e2, wr[i], wi[i], 1e-9, 1e-12 * big);
        }
        for (int i = 0; i < e1.n && i < e2.n; i++)
            CHECK_MSG(hypot(e1.re[i] - e2.re[i], e1.im[i] - e2.im[i]) <= 1e-10 * big,
                      "bushing %.15g%+.15gi vs springs %.15g%+.15gi", e1.re[i], e1.im[i],
                      e2.re[i], e2.im[i]);
    }
    eom_system_free(s1);
    eom_system_free(s2);
}

int main(void)
{
    cantilever(1.0, 100.0, 2.0, 0, 0, 0);
    cantilever(2.5, 3e4, 150.0, 0, 0, 0);
    cantilever(0.8, 50.0, -1.0, 3.0, 0, 0);
    cantilever(1.2, 200.0, 4.0, -2.0, 5.0, 0);
    cantilever(1.2, 200.0, 4.0, -2.0, 5.0, 0.15); /* mass centre beyond the end */
    bushing(1000.0, 50.0, 0, 0);
    bushing(1000.0, 50.0, 3.0, 0.2);
    bushing(20.0, 400.0, 1.0, 5.0);
    return test_summary("beam");
}

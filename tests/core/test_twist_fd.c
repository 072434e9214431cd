/* Tangent stiffness of preloaded springs by finite differences
 * (method.md 6): one body joined to ground by a spring of given preload
 * (twist 1: a moment M about the spring's axis; twist 0: a tension P),
 * balanced by an applied load fixed in the ground's axes, and held by three
 * translational springs at its mass centre (one of them optionally in
 * tension T0, balanced by a force load).  No constraints, so
 * the reduced basis is the identity (checked through PHI and E) and
 * K = -A(w rows, q columns).  The exact generalised force on the body,
 * Q(q) = [R^T f; R^T m] (forces seen in the body's rotated axes, moments
 * about its moved mass centre, R = exp([theta]x)), is computed here for
 * small displacements of each of the 6 coordinates, and -dQ/dq by central
 * differences must equal K to 1e-6 relative.
 *   twist 1: the spring's axis u' runs from its ground end l1 to the moved
 *   body end; the moment on the body (body2) is -(M + k phi) u', phi the
 *   twist u . theta (a positive preload puts +M u on body1, -M u on body2:
 *   H^T lambda); the load is the moment +M u.
 *   twist 0: the force on the body is -(P + k (|l2' - l1| - L)) u'; the
 *   load is the force +P u at the moved point l2'.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

static const double cg[3] = {0.1, 0.2, 0.3};     /* mass centre */
static const double l1g[3] = {-0.4, 0.1, -0.2};  /* spring end on ground */
static const double l2b[3] = {0.6, 0.5, 0.9};    /* spring end on the body */
static const double kt = 500.0;                   /* translational springs */

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* R = exp([t]x), row-major R[i][j] */
static void rotation(const double t[3], double R[3][3])
{
    double th = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    double K[3][3] = {{0, -t[2], t[1]}, {t[2], 0, -t[0]}, {-t[1], t[0], 0}};
    double a = th > 0 ? sin(th) / th : 1, b = th > 0 ? (1 - cos(th)) / (th * th) : 0.5;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double k2 = 0;
            for (int m = 0; m < 3; m++)
                k2 += K[i][m] * K[m][j];
            R[i][j] = (i == j) + a * K[i][j] + b * k2;
        }
}

/* The exact generalised force on the body at q = (x, theta). */
static void gen_force(int twist, double pre, double k, double T0, const double q[6], double Q[6])
{
    double R[3][3];
    rotation(q + 3, R);
    double c[3], p2[3], d[3], r2[3];
    for (int i = 0; i < 3; i++)
        c[i] = cg[i] + q[i];
    for (int i = 0; i < 3; i++) {
        r2[i] = 0;
        for (int j = 0; j < 3; j++)
            r2[i] += R[i][j] * (l2b[j] - cg[j]);
        p2[i] = c[i] + r2[i];
    }
    double d0[3], L0 = 0, L = 0;
    for (int i = 0; i < 3; i++) {
        d0[i] = l2b[i] - l1g[i];
        d[i] = p2[i] - l1g[i];
        L0 += d0[i] * d0[i];
        L += d[i] * d[i];
    }
    L0 = sqrt(L0);
    L = sqrt(L);
    double u0[3], u[3];
    for (int i = 0; i < 3; i++) {
        u0[i] = d0[i] / L0;
        u[i] = d[i] / L;
    }
    double f[3] = {0, 0, 0}, m[3] = {0, 0, 0};
    /* the three translational springs from the mass centre to ground points
     * c + e_i; the first in tension T0 (force (T0 + kt stretch) along the
     * moved spring axis on the body), balanced by a ground-fixed load
     * -T0 e_x at the mass centre */
    for (int i = 0; i < 3; i++) {
        double di[3] = {-q[0], -q[1], -q[2]};
        di[i] += 1.0;
        double li = sqrt(di[0] * di[0] + di[1] * di[1] + di[2] * di[2]);
        double t = (i == 0 ? T0 : 0) + kt * (li - 1.0);
        for (int j = 0; j < 3; j++)
            f[j] += t * di[j] / li;
    }
    f[0] -= T0;
    if (twist) {
        double phi = u0[0] * q[3] + u0[1] * q[4] + u0[2] * q[5];
        for (int i = 0; i < 3; i++)
            m[i] += -(pre + k * phi) * u[i] + pre * u0[i];
    } else {
        double fs[3], mm[3];
        for (int i = 0; i < 3; i++) {
            fs[i] = -(pre + k * (L - L0)) * u[i] + pre * u0[i];
            f[i] += fs[i];
        }
        cross(r2, fs, mm);
        for (int i = 0; i < 3; i++)
            m[i] += mm[i];
    }
    for (int i = 0; i < 3; i++) {
        Q[i] = Q[i + 3] = 0;
        for (int j = 0; j < 3; j++) {
            Q[i] += R[j][i] * f[j];
            Q[i + 3] += R[j][i] * m[j];
        }
    }
}

static void check_case(int twist, double pre, double k, double T0)
{
    eom_system *s = eom_system_create("twist fd");
    p_body(s, "b", 1.0, cg[0], cg[1], cg[2], 0.3, 0.4, 0.5);
    eom_spring_desc d;
    eom_spring_init(&d);
    d.name = "spring";
    d.body1 = "ground";
    d.body2 = "b";
    memcpy(d.location1, l1g, sizeof d.location1);
    memcpy(d.location2, l2b, sizeof d.location2);
    d.stiffness = k;
    d.preload = pre;
    d.twist = twist;
    eom_add_spring(s, &d);
    for (int i = 0; i < 3; i++) {
        double e[3] = {cg[0], cg[1], cg[2]};
        e[i] += 1.0;
        char name[8];
        snprintf(name, sizeof name, "t%d", i);
        p_spring(s, name, "b", cg, "ground", e, kt, 0, 0);
    }
    double L0 = 0, u0[3];
    for (int i = 0; i < 3; i++)
        L0 += (l2b[i] - l1g[i]) * (l2b[i] - l1g[i]);
    L0 = sqrt(L0);
    for (int i = 0; i < 3; i++)
        u0[i] = (l2b[i] - l1g[i]) / L0;
    eom_load_desc ld;
    eom_load_init(&ld);
    ld.name = "balance";
    ld.body = "b";
    memcpy(ld.location, l2b, sizeof ld.location);
    for (int i = 0; i < 3; i++) {
        ld.force[i] = twist ? 0 : pre * u0[i];
        ld.moment[i] = twist ? pre * u0[i] : 0;
    }
    eom_add_load(s, &ld);
    if (T0 != 0) {
        eom_load_desc l2;
        eom_load_init(&l2);
        l2.name = "pull";
        l2.body = "b";
        memcpy(l2.location, cg, sizeof l2.location);
        l2.force[0] = -T0;
        eom_add_load(s, &l2);
    }
    eom_result *r = p_linearised(s, "twist %d pre %g k %g T0 %g", twist, pre, k, T0);
    if (!r)
        return;
    const eom_preload *pl = p_preload(r, "spring");
    CHECK(pl && fabs(pl->values[0] - pre) <= 1e-12 * fabs(pre));
    int n, np;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    const double *PHI = eom_result_matrix(r, EOM_PHI, &np, NULL);
    CHECK_MSG(n == 12 && np == 6, "states %d, phi rows %d", n, np);
    if (n != 12 || np != 6) {
        eom_result_free(r);
        eom_system_free(s);
        return;
    }
    /* the basis is the identity: PHI = [I 0], E = diag(I, M) */
    int ident = 1;
    for (int j = 0; j < 12; j++)
        for (int i = 0; i < 6; i++)
            ident &= PHI[i + 6 * j] == (i == j ? 1.0 : 0.0);
    const double Md[6] = {1, 1, 1, 0.3, 0.4, 0.5};
    for (int j = 0; j < 12; j++)
        for (int i = 0; i < 12; i++) {
            double want = i != j ? 0 : i < 6 ? 1 : Md[i - 6];
            ident &= fabs(E[i + 12 * j] - want) <= 1e-14;
        }
    CHECK_MSG(ident, "twist %d: the reduced basis is not the identity", twist);
    if (!ident) {
        eom_result_free(r);
        eom_system_free(s);
        return;
    }
    double Kfd[36], Ke[36], big = 0;
    const double h = 1e-6;
    for (int j = 0; j < 6; j++) {
        double qp[6] = {0}, qm[6] = {0}, Qp[6], Qm[6];
        qp[j] = h;
        qm[j] = -h;
        gen_force(twist, pre, k, T0, qp, Qp);
        gen_force(twist, pre, k, T0, qm, Qm);
        for (int i = 0; i < 6; i++) {
            Kfd[i + 6 * j] = -(Qp[i] - Qm[i]) / (2 * h);
            Ke[i + 6 * j] = -A[(6 + i) + 12 * j];
            big = fmax(big, fabs(Kfd[i + 6 * j]));
        }
    }
    /* the configuration-independent part (translational springs, kt) is
     * large; judge against the preload terms too */
    int bad = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double dd = fabs(Kfd[i + 6 * j] - Ke[i + 6 * j]);
            if (dd > 1e-6 * big) {
                bad++;
                fprintf(stderr, "twist %d, pre %g: K[%d][%d] engine %.12g, finite differences %.12g (diff %.3g)\n",
                        twist, pre, i, j, Ke[i + 6 * j], Kfd[i + 6 * j], Ke[i + 6 * j] - Kfd[i + 6 * j]);
            }
        }
    CHECK_MSG(bad == 0, "twist %d pre %g k %g: %d entries of K differ", twist, pre, k, bad);
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    /* balanced by a pure moment: the force rows carry only round-off */
    check_case(1, 40.0, 300.0, 0);
    check_case(1, -25.0, 10.0, 0);
    check_case(1, 40.0, 0.0, 0);
    /* the same with a tension in one translational spring */
    check_case(1, 40.0, 300.0, 30.0);
    check_case(1, -25.0, 10.0, -15.0);
    check_case(1, 40.0, 0.0, 30.0);
    check_case(0, 40.0, 300.0, 0);
    check_case(0, -25.0, 10.0, 0);
    check_case(0, 40.0, 300.0, 30.0);
    return test_summary("twist_fd");
}

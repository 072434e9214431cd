/* A preloaded slider on a moving body (method.md section 6): the carried
 * force of a slider (forces 1 or 2) keeps its direction in body2 whatever
 * its moments.  A horizontal arm hinged about y with a torsion spring k_t
 * carries a bead on a slider along the arm (2 forces, 3 moments), held by
 * a spring k_s along the arm, under gravity.  In (theta, s) the potential
 * is 1/2 k_t theta^2 + 1/2 k_s s^2 - m_b g (L + s) sin(theta) + ..., so
 *     K = [[k_t, -m_b g], [-m_b g, k_s]],  M = diag(J, m_b),
 * J = I_arm + m_a L_a^2 + I_bead + m_b L^2 (about the hinge).  With the
 * force fixed in ground (EoM's rule for 2 or 3 moments) the coupling is
 * lost and K comes out diagonal: the frequencies below would then be
 * sqrt(k_t/J) and sqrt(k_s/m_b).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

static void bead_on_arm(double m_a, double L_a, double I_a, double m_b, double L, double I_b,
                        double k_t, double k_s, double g)
{
    eom_system *s = eom_system_create("bead on arm");
    p_body(s, "arm", m_a, L_a, 0, 0, 0.05, I_a, I_a);
    p_body(s, "bead", m_b, L, 0, 0, I_b, I_b, I_b);
    p_weight(s, "arm", 0, 0, -g);
    p_weight(s, "bead", 0, 0, -g);
    p_rigid(s, "hinge", "arm", "ground", 0, 0, 0, 3, 2, 0, 1, 0);
    double a1[3] = {0, 0.1, 0}, a2[3] = {0, -0.1, 0};
    p_spring(s, "torsion", "arm", a1, "ground", a2, k_t, 0, 1);
    p_rigid(s, "slider", "bead", "arm", L, 0, 0, 2, 3, 1, 0, 0);
    double b1[3] = {L, 0, 0}, b2[3] = {L + 0.3, 0, 0};
    p_spring(s, "holder", "bead", b1, "arm", b2, k_s, 0, 0);
    eom_result *r = p_linearised(s, "bead on arm");
    if (!r)
        return;
    CHECK(eom_result_dimension(r, EOM_DIM_DOF) == 2);
    double J = I_a + m_a * L_a * L_a + I_b + m_b * L * L;
    /* det(K - w^2 M) = 0: J m_b w^4 - (k_t m_b + k_s J) w^2 + k_t k_s - (m_b g)^2 = 0 */
    double qa = J * m_b, qb = -(k_t * m_b + k_s * J), qc = k_t * k_s - m_b * g * m_b * g;
    double disc = sqrt(qb * qb - 4 * qa * qc);
    double w2lo = 2 * qc / (-qb + disc), w2hi = (-qb + disc) / (2 * qa);
    test_eig ev;
    test_eigenvalues(r, 0, &ev);
    CHECK_MSG(ev.n == 4, "%d eigenvalues", ev.n);
    CHECK_EIG(&ev, 0, sqrt(w2lo), 1e-10, 0);
    CHECK_EIG(&ev, 0, -sqrt(w2lo), 1e-10, 0);
    CHECK_EIG(&ev, 0, sqrt(w2hi), 1e-10, 0);
    CHECK_EIG(&ev, 0, -sqrt(w2hi), 1e-10, 0);
    /* the slider carries the bead's weight */
    const eom_preload *p = p_preload(r, "slider");
    CHECK(p && p->kind == EOM_PRELOAD_POINT && p->count == 6);
    if (p)
        CHECK_CLOSE(p->values[2], m_b * g, 1e-12, 0);
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    bead_on_arm(3.0, 0.5, 0.1, 2.0, 1.0, 0.01, 100.0, 200.0, 9.81);
    bead_on_arm(0.5, 0.2, 0.004, 0.3, 0.4, 0.001, 7.0, 40.0, 9.81);
    return test_summary("slider");
}

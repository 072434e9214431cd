/* eom-bench --peers: the chain of tests/core/chain_model.h rebuilt in
 * MuJoCo (docs/performance.md, "Peers").  Compiled with MuJoCo when CMake
 * found it (EOM_BENCH_MUJOCO); otherwise every call says it was not.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_BENCH_PEER_MUJOCO_H
#define EOM_BENCH_PEER_MUJOCO_H

#include <stddef.h>

/* The chain's physics, as chain_build(n, l, m, k) under gravity g (-z). */
typedef struct peer_chain_params {
    int n;    /* links */
    double l; /* link length (m) */
    double m; /* link mass (kg) */
    double k; /* torsion spring stiffness of each hinge (N m/rad) */
    double g; /* gravity (m/s^2), along -z */
} peer_chain_params;

typedef struct peer_chain peer_chain;

/* 1 when eom-bench was built with MuJoCo. */
int peer_mujoco_built(void);
/* MuJoCo's version as 100 major + 10 minor + patch (mj_version), 0 without. */
int peer_mujoco_version(void);

/* The MuJoCo model of the chain at its reference state (straight, at
 * rest, in equilibrium: each spring's reference angle carries the weight
 * outboard of its hinge).  NULL on failure, with the reason in err. */
peer_chain *peer_chain_create(const peer_chain_params *p, char *err, size_t errsz);
void peer_chain_free(peer_chain *c);

/* One mjd_transitionFD (centred differences of step eps) at the reference
 * state: what the benchmark times. */
void peer_chain_transition(peer_chain *c, double eps);

/* The continuous-time eigenvalues of the last transition's A: 2 * states
 * doubles (re, im) into eig; returns the count, or -1 with err set. */
int peer_chain_eigenvalues(peer_chain *c, double *eig, char *err, size_t errsz);

/* Number of states (2 nv). */
int peer_chain_states(const peer_chain *c);

/* The net generalised force at the reference state (springs, gravity),
 * largest |entry| relative to the largest spring torque: zero up to
 * round-off in equilibrium, so it checks the springs' reference angles. */
double peer_chain_residual(const peer_chain *c);

/* The default step of the differences (eom-bench --peers-eps). */
#define PEER_FD_EPS 1e-6

#endif

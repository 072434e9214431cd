/* A chain of N rigid links along x, joined to each other and to the ground
 * by hinges about y with torsion springs, under gravity (-z): a cantilever
 * whose springs carry the weight.  Used by tests and by eom-bench.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_CHAIN_MODEL_H
#define EOM_TEST_CHAIN_MODEL_H

#include <stdio.h>

#include "eom/eom.h"

/* names must hold n entries of 24 bytes; they must outlive the system only
 * until the items are added (descriptors are copied). */
/* The chain with each link's mass centre at `centre` times its middle's x
 * (1: the middle; the links' inertia, hinges and springs as chain_build's). */
/* unit: the lengths' unit is 1/unit m (unit 1e3: mm); l, k and g are
 * given in metres and scaled here (k, a moment per radian, by unit^2). */
static inline eom_system *chain_build_scaled(int n, double l, double m, double k, double centre,
                                             double unit)
{
    l *= unit;
    k *= unit * unit;
    eom_system *s = eom_system_create("chain");
    char name[32], prev[32];
    for (int i = 0; i < n; i++) {
        snprintf(name, sizeof name, "link%d", i);
        eom_body_desc b;
        eom_body_init(&b);
        b.name = name;
        b.mass = m;
        b.location[0] = centre * (i + 0.5) * l;
        b.location[1] = 0;
        b.location[2] = 0;
        b.momentsofinertia[0] = m * l * l / 100;
        b.momentsofinertia[1] = m * l * l / 12;
        b.momentsofinertia[2] = m * l * l / 12;
        eom_add_body(s, &b);
        eom_weight_desc w;
        eom_weight_init(&w);
        for (int d = 0; d < 3; d++)
            w.g[d] *= unit;
        w.body = name;
        eom_add_weight(s, &w);
        const char *other = i == 0 ? "ground" : prev;
        eom_rigid_point_desc h;
        eom_rigid_point_init(&h);
        h.name = NULL;
        h.body1 = name;
        h.body2 = other;
        h.location[0] = i * l;
        h.location[1] = 0;
        h.location[2] = 0;
        h.forces = 3;
        h.moments = 2;
        h.axis[0] = 0;
        h.axis[1] = 1;
        h.axis[2] = 0;
        eom_add_rigid_point(s, &h);
        eom_spring_desc t;
        eom_spring_init(&t);
        t.body1 = name;
        t.body2 = other;
        t.twist = 1;
        t.stiffness = k;
        t.location1[0] = t.location2[0] = i * l;
        t.location1[1] = 0;
        t.location2[1] = 0.1 * l;
        t.location1[2] = t.location2[2] = 0;
        eom_add_spring(s, &t);
        snprintf(prev, sizeof prev, "%s", name);
    }
    return s;
}

static inline eom_system *chain_build_centres(int n, double l, double m, double k, double centre)
{
    return chain_build_scaled(n, l, m, k, centre, 1.0);
}

/* chain_build with lengths in units of 1/unit m. */
static inline eom_system *chain_build_units(int n, double l, double m, double k, double unit)
{
    return chain_build_scaled(n, l, m, k, 1.0, unit);
}

static inline eom_system *chain_build(int n, double l, double m, double k)
{
    return chain_build_centres(n, l, m, k, 1.0);
}

#endif

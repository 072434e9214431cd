/* The models the VRML tests draw: the spring-mass-damper, the bicycle at
 * 5 m/s (rolling wheels), the Cook membrane (triangles), a frame of
 * springs, links and beams built with the C API, the full car (ride modes
 * whose wheel arms turn far more than the body moves) and the yaw-plane
 * vehicle on tyres.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_VRML_MODELS_H
#define EOM_VRML_MODELS_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "eom/eom_vrml.h"

typedef struct vm_model {
    const char *tag; /* output folder name */
    eom_system *sys;
    eom_result *res;
    eom_analysis *an;
} vm_model;

static void vm_free(vm_model *m)
{
    eom_analysis_free(m->an);
    eom_result_free(m->res);
    eom_system_free(m->sys);
    memset(m, 0, sizeof *m);
}

static int vm_finish(vm_model *m)
{
    if (eom_linearise(m->sys, &m->res) != EOM_OK) {
        fprintf(stderr, "%s: %s\n", m->tag, eom_errmsg(m->sys));
        return -1;
    }
    eom_analysis_options ao;
    eom_analysis_options_init(&ao);
    ao.flags = EOM_ANALYSE_MODES;
    if (eom_analyse_result(m->res, &ao, &m->an) != EOM_OK) {
        fprintf(stderr, "%s: analysis failed\n", m->tag);
        return -1;
    }
    return 0;
}

/* file relative to EOM_TEST_DATA; name/value: one parameter override or NULL. */
static int vm_load(vm_model *m, const char *tag, const char *file, const char *name, double value)
{
    char path[1024], err[512];
    memset(m, 0, sizeof *m);
    m->tag = tag;
    snprintf(path, sizeof path, "%s/%s", EOM_TEST_DATA, file);
    const char *names[1] = {name};
    if (eom_json_load_file(path, 0, name ? 1 : 0, names, &value, &m->sys, err, sizeof err) !=
        EOM_OK) {
        fprintf(stderr, "%s: %s\n", tag, err);
        return -1;
    }
    return vm_finish(m);
}

static void vm_body(eom_system *s, const char *name, double x, double z, double m, double I)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m;
    b.location[0] = x;
    b.location[2] = z;
    b.momentsofinertia[0] = b.momentsofinertia[1] = b.momentsofinertia[2] = I;
    eom_add_body(s, &b);
}

/* Two masses on a cantilever of two beams, a spring and a damper to the
 * ground, a link beside the upper beam, an actuator and a sensor. */
static int vm_frame(vm_model *m)
{
    memset(m, 0, sizeof *m);
    m->tag = "frame";
    m->sys = eom_system_create("Beam and spring frame");
    if (!m->sys)
        return -1;
    vm_body(m->sys, "lower", 0, 1, 2, 0.2);
    vm_body(m->sys, "upper", 0.8, 1.2, 1, 0.1);
    eom_beam_desc bm;
    eom_beam_init(&bm);
    bm.name = "post";
    bm.body1 = "lower", bm.body2 = "ground";
    bm.location1[0] = 0, bm.location1[1] = 0, bm.location1[2] = 1;
    bm.location2[0] = 0, bm.location2[1] = 0, bm.location2[2] = 0;
    bm.stiffness = 800;
    eom_add_beam(m->sys, &bm);
    bm.name = "arm";
    bm.body1 = "upper", bm.body2 = "lower";
    bm.location1[0] = 0.8, bm.location1[1] = 0, bm.location1[2] = 1.2;
    bm.location2[0] = 0, bm.location2[1] = 0, bm.location2[2] = 1;
    bm.stiffness = 300;
    eom_add_beam(m->sys, &bm);
    eom_spring_desc sp;
    eom_spring_init(&sp);
    sp.name = "support";
    sp.body1 = "upper", sp.body2 = "ground";
    sp.location1[0] = 0.8, sp.location1[1] = 0, sp.location1[2] = 1.2;
    sp.location2[0] = 0.9, sp.location2[1] = 0, sp.location2[2] = 0;
    sp.stiffness = 2000, sp.damping = 5;
    eom_add_spring(m->sys, &sp);
    sp.name = "axial";
    sp.body1 = "lower", sp.body2 = "ground";
    sp.location1[0] = 0, sp.location1[1] = 0.15, sp.location1[2] = 1;
    sp.location2[0] = 0, sp.location2[1] = 0.15, sp.location2[2] = 0;
    sp.stiffness = 5000, sp.damping = 3;
    eom_add_spring(m->sys, &sp);
    sp.name = "torsion";
    sp.twist = 1;
    sp.location1[0] = 0, sp.location1[1] = -0.15, sp.location1[2] = 1;
    sp.location2[0] = 0, sp.location2[1] = -0.15, sp.location2[2] = 0;
    sp.stiffness = 400, sp.damping = 1;
    eom_add_spring(m->sys, &sp);
    eom_link_desc ln;
    eom_link_init(&ln);
    ln.name = "tie";
    ln.body1 = "upper", ln.body2 = "lower";
    ln.location1[0] = 0.8, ln.location1[1] = 0.2, ln.location1[2] = 1.2;
    ln.location2[0] = 0, ln.location2[1] = 0.2, ln.location2[2] = 1;
    eom_add_link(m->sys, &ln);
    eom_actuator_desc ac;
    eom_actuator_init(&ac);
    ac.name = "push";
    ac.body1 = "upper", ac.body2 = "ground";
    ac.location1[0] = 0.8, ac.location1[1] = 0, ac.location1[2] = 1.2;
    ac.location2[0] = 1.6, ac.location2[1] = 0, ac.location2[2] = 1.2;
    eom_add_actuator(m->sys, &ac);
    eom_sensor_desc se;
    eom_sensor_init(&se);
    se.name = "tip";
    se.body1 = "upper", se.body2 = "ground";
    se.location1[0] = 0.8, se.location1[1] = 0, se.location1[2] = 1.2;
    se.location2[0] = 0.8, se.location2[1] = -0.6, se.location2[2] = 1.2;
    eom_add_sensor(m->sys, &se);
    return vm_finish(m);
}

/* Loads model i of the test set (0..VM_COUNT - 1); -1 on failure. */
static int vm_get(vm_model *m, int i)
{
    switch (i) {
    case 0:
        return vm_load(m, "smd", "smd.json", NULL, 0);
    case 1:
        return vm_load(m, "bicycle", "bicycle.json", "v", 5);
    case 2:
        return vm_load(m, "cook", "models/cook.json", NULL, 0);
    case 3:
        return vm_frame(m);
    case 4:
        return vm_load(m, "full_car", "models/full_car.json", NULL, 0);
    default:
        return vm_load(m, "yaw_plane_tyre", "models/yaw_plane_tyre.json", NULL, 0);
    }
}
#define VM_COUNT 6
#define VM_SMD 0
#define VM_BICYCLE 1
#define VM_FULL_CAR 4
#define VM_TYRES 5

#endif

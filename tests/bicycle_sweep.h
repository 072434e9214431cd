/* The benchmark bicycle (tests/data/bicycle.json) built at speed v for
 * eom_sweep_run: one loaded model, whose parameter is set and the system
 * built under a lock, since the sweep's threads share it.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_BICYCLE_SWEEP_H
#define EOM_TEST_BICYCLE_SWEEP_H

#include <pthread.h>

#include "eom/eom_json.h"

typedef struct bicycle_sweep {
    eom_json_model *model;
    pthread_mutex_t lock;
} bicycle_sweep;

/* An eom_sweep_builder: user is a bicycle_sweep. */
static inline int bicycle_sweep_build(void *user, double v, eom_system **out)
{
    bicycle_sweep *b = user;
    pthread_mutex_lock(&b->lock);
    int st = eom_json_model_set_parameter(b->model, "v", v);
    if (!st)
        st = eom_json_model_build(b->model, out);
    pthread_mutex_unlock(&b->lock);
    return st;
}

#endif

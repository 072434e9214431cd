/* libeom base layer: one piece of work shared by a few threads
 * (threads.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <pthread.h>

#include "base/threads.h"

int eomb_threads_run(int jobs, void *(*fn)(void *), void *arg)
{
    pthread_t th[EOMB_THREADS_MAX - 1];
    int want = jobs < 1 ? 1 : jobs > EOMB_THREADS_MAX ? EOMB_THREADS_MAX : jobs, started = 0;
    while (started < want - 1 && pthread_create(&th[started], NULL, fn, arg) == 0)
        started++; /* a refusal: the rest of the work runs in these */
    fn(arg);
    for (int i = 0; i < started; i++)
        pthread_join(th[i], NULL);
    return started + 1;
}

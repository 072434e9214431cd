/* libeom base layer: a pool that keeps freed blocks for reuse.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A system keeps one pool.  While eom_linearise runs, the system's
 * allocator is the pool's (eomi_pool_allocator): a block freed during the
 * call is kept, and a later request of the same size takes it back, so a
 * repeated linearisation of the same shape asks the caller's allocator for
 * nothing once the first call has filled the pool.  Every block is a plain
 * block of the caller's allocator (no header), so blocks that leave the
 * call (the result, the warnings) are freed by that allocator directly.
 *
 * Requests are rounded up to EOMI_POOL_MIN bytes, whose first 16 bytes
 * hold the free-list link and the call number while the block is kept.
 * After each call (eomi_pool_end) the blocks kept from earlier calls that
 * this call did not reuse are given back: the pool holds at most the blocks
 * that one call freed.
 */
#ifndef EOM_BASE_POOL_H
#define EOM_BASE_POOL_H

#include "base/alloc.h"

#define EOMI_POOL_MIN 16

typedef struct eomi_pool eomi_pool;

/* A new, empty pool over raw (copied), or NULL when out of memory. */
eomi_pool *eomi_pool_create(const eomi_allocator *raw);
/* Gives every kept block back to the caller's allocator. */
void eomi_pool_free(eomi_pool *p);
/* Starts a call: *out becomes the allocator that goes through the pool. */
void eomi_pool_begin(eomi_pool *p, eomi_allocator *out);
/* Ends a call: the blocks still lent out leave the pool's books (they now
 * belong to whoever holds them), and the kept blocks this call did not
 * reuse are given back. */
void eomi_pool_end(eomi_pool *p);
/* The caller's allocator the pool draws on. */
const eomi_allocator *eomi_pool_owner(const eomi_pool *p);
/* The size requested for block ptr lent out in this call, or 0. */
size_t eomi_pool_size(const eomi_pool *p, const void *ptr);
/* Makes room to adopt blocks: EOM_OK or EOM_ERR_NOMEM. */
int eomi_pool_reserve(eomi_pool *p, size_t blocks);
/* Takes in block ptr of the caller's allocator, allocated through a pool
 * (EOMI_POOL_MIN bytes at least) with request size, for reuse in this call
 * only: given back at its end when not reused (and at once when its size
 * is unknown or no room was reserved). */
void eomi_pool_adopt(eomi_pool *p, void *ptr, size_t size);

#endif

/* libeom base layer: a pool that keeps freed blocks for reuse (pool.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Two open-addressing tables with linear probing: the blocks lent out
 * (address -> requested size) and the kept blocks (requested size -> a
 * list threaded through the blocks themselves).  Both grow only when a
 * block is handed out, so giving one back never allocates.
 */
#include <stdint.h>
#include <string.h>

#include "base/pool.h"

typedef struct lent_slot {
    void *ptr; /* NULL: empty */
    size_t size;
} lent_slot;

typedef struct size_slot {
    size_t size; /* 0: empty (requests are at least 1 byte) */
    void *head;  /* kept blocks of this size, linked through kept_block */
} size_slot;

/* The first bytes of a kept block. */
typedef struct kept_block {
    void *next;
    unsigned long call; /* the call that gave it back */
} kept_block;

struct eomi_pool {
    eomi_allocator raw;
    lent_slot *lent;
    size_t lent_cap, lent_count, lent_peak; /* peak: most lent at once this call */
    size_slot *sizes;
    size_t size_cap, size_count;
    size_t kept, stale; /* kept blocks; those stamped by an earlier call */
    unsigned long call;
};

_Static_assert(sizeof(kept_block) <= EOMI_POOL_MIN, "a kept block holds its link");

#define MIN_SLOTS 64

static size_t hash_word(uintptr_t x, size_t cap)
{
    /* Fibonacci hashing; cap is a power of two */
    return (size_t)(((uint64_t)x * UINT64_C(0x9E3779B97F4A7C15)) >> 32) & (cap - 1);
}

static size_t lent_find(const eomi_pool *p, const void *ptr)
{
    size_t i = hash_word((uintptr_t)ptr >> 4, p->lent_cap);
    while (p->lent[i].ptr && p->lent[i].ptr != ptr)
        i = (i + 1) & (p->lent_cap - 1);
    return i;
}

static size_t size_find(const eomi_pool *p, size_t size)
{
    size_t i = hash_word(size, p->size_cap);
    while (p->sizes[i].size && p->sizes[i].size != size)
        i = (i + 1) & (p->size_cap - 1);
    return i;
}

/* Removes slot i of a linear-probing table (backward shift: no tombstones). */
#define TABLE_REMOVE(tab, cap, i, key, hashof)                                                    \
    do {                                                                                          \
        size_t hole_ = (i), j_ = (i);                                                            \
        for (;;) {                                                                                \
            j_ = (j_ + 1) & ((cap) - 1);                                                          \
            if (!(tab)[j_].key)                                                                   \
                break;                                                                            \
            size_t home_ = hashof((tab)[j_]);                                                     \
            /* move j_ into the hole unless its home lies cyclically in (hole_, j_] */            \
            if (((j_ - home_) & ((cap) - 1)) >= ((j_ - hole_) & ((cap) - 1))) {                  \
                (tab)[hole_] = (tab)[j_];                                                         \
                hole_ = j_;                                                                       \
            }                                                                                     \
        }                                                                                         \
        memset(&(tab)[hole_], 0, sizeof (tab)[hole_]);                                            \
    } while (0)

#define LENT_HOME(s) hash_word((uintptr_t)(s).ptr >> 4, p->lent_cap)
#define SIZE_HOME(s) hash_word((s).size, p->size_cap)

static void rehash_lent(eomi_pool *p, const void *slot)
{
    const lent_slot *s = slot;
    if (s->ptr)
        p->lent[lent_find(p, s->ptr)] = *s;
}

static void rehash_size(eomi_pool *p, const void *slot)
{
    const size_slot *s = slot;
    if (s->size)
        p->sizes[size_find(p, s->size)] = *s;
}

/* Makes table *tab (*cap slots of slot bytes) hold need entries at half
 * load: a new table, into which rehash puts each old slot. */
static int grow_table(eomi_pool *p, void **tab, size_t *cap, size_t need, size_t slot,
                      void (*rehash)(eomi_pool *, const void *))
{
    if (2 * need <= *cap)
        return 0;
    size_t old_cap = *cap, grown = old_cap ? 2 * old_cap : MIN_SLOTS;
    while (2 * need > grown)
        grown *= 2;
    char *old = *tab, *fresh = eomi_alloc(&p->raw, grown * slot);
    if (!fresh)
        return -1;
    *tab = fresh;
    *cap = grown;
    for (size_t i = 0; i < old_cap; i++)
        rehash(p, old + i * slot);
    eomi_free(&p->raw, old);
    return 0;
}

static int grow_lent(eomi_pool *p, size_t need)
{
    return grow_table(p, (void **)&p->lent, &p->lent_cap, need, sizeof *p->lent, rehash_lent);
}

static int grow_sizes(eomi_pool *p, size_t need)
{
    return grow_table(p, (void **)&p->sizes, &p->size_cap, need, sizeof *p->sizes, rehash_size);
}

/* Keeps block ptr (requested size), stamped with call; the size table
 * has room. */
static void keep(eomi_pool *p, void *ptr, size_t size, unsigned long call)
{
    size_t i = size_find(p, size);
    if (!p->sizes[i].size) {
        p->sizes[i].size = size;
        p->size_count++;
    }
    kept_block *k = ptr;
    k->next = p->sizes[i].head;
    k->call = call;
    p->sizes[i].head = ptr;
    p->kept++;
    p->stale += call != p->call;
}

/* How lend prepares a block: as it comes, zeroed, or zeroed only when
 * fresh from the caller's zalloc_fn (lazy: *zeroed tells). */
enum { LEND_RAW, LEND_ZERO, LEND_LAZY };

/* A block of size bytes prepared as how says, lent out; *zeroed (may be
 * NULL unless LEND_LAZY) is 1 when it is zeroed. */
static void *lend(eomi_pool *p, size_t size, int how, int *zeroed)
{
    /* room for this block, and for a new size when it comes back */
    if (grow_lent(p, p->lent_count + 1) || grow_sizes(p, p->size_count + p->lent_count + 1))
        return NULL;
    size_t i = size_find(p, size);
    void *ptr = p->sizes[i].head;
    int zero = how == LEND_ZERO;
    if (ptr) {
        const kept_block *k = ptr;
        p->sizes[i].head = k->next;
        p->kept--;
        p->stale -= k->call != p->call;
        if (zero)
            memset(ptr, 0, size);
    } else {
        size_t bytes = size < EOMI_POOL_MIN ? EOMI_POOL_MIN : size;
        if (how == LEND_LAZY)
            ptr = eomi_alloc_lazy(&p->raw, bytes, &zero);
        else
            ptr = zero ? eomi_alloc(&p->raw, bytes) : eomi_realloc(&p->raw, NULL, bytes);
        if (!ptr)
            return NULL;
    }
    if (zeroed)
        *zeroed = zero;
    p->lent[lent_find(p, ptr)] = (lent_slot){ptr, size};
    p->lent_count++;
    p->lent_peak = p->lent_count > p->lent_peak ? p->lent_count : p->lent_peak;
    return ptr;
}

/* Takes back a lent block; 0 when ptr is not one. */
static size_t take_back(eomi_pool *p, void *ptr)
{
    if (!p->lent_cap)
        return 0;
    size_t i = lent_find(p, ptr);
    size_t size = p->lent[i].size;
    if (!p->lent[i].ptr)
        return 0;
    TABLE_REMOVE(p->lent, p->lent_cap, i, ptr, LENT_HOME);
    p->lent_count--;
    keep(p, ptr, size, p->call);
    return size;
}

static void *pool_zalloc(void *user, size_t size) { return lend(user, size, LEND_ZERO, NULL); }

static void *pool_lazy(void *user, size_t size, int *zeroed)
{
    return lend(user, size, LEND_LAZY, zeroed);
}

static void pool_free(void *user, void *ptr)
{
    eomi_pool *p = user;
    if (ptr && !take_back(p, ptr))
        eomi_free(&p->raw, ptr); /* not from this call: the caller's block */
}

static void *pool_realloc(void *user, void *ptr, size_t size)
{
    eomi_pool *p = user;
    if (!ptr)
        return lend(p, size, LEND_RAW, NULL);
    size_t old = eomi_pool_size(p, ptr);
    if (!old)
        return eomi_realloc(&p->raw, ptr, size);
    void *moved = lend(p, size, LEND_RAW, NULL);
    if (!moved)
        return NULL;
    memcpy(moved, ptr, old < size ? old : size);
    take_back(p, ptr);
    return moved;
}

eomi_pool *eomi_pool_create(const eomi_allocator *raw)
{
    eomi_pool *p = eomi_alloc(raw, sizeof *p);
    if (p)
        p->raw = *raw;
    return p;
}

static void give_back_old(eomi_pool *p, size_slot *s, int all)
{
    void **link = &s->head;
    while (*link) {
        kept_block *k = *link;
        if (all || k->call != p->call) {
            *link = k->next;
            p->kept--;
            p->stale -= k->call != p->call;
            eomi_free(&p->raw, k);
        } else {
            link = &k->next;
        }
    }
}

void eomi_pool_free(eomi_pool *p)
{
    if (!p)
        return;
    for (size_t i = 0; i < p->size_cap; i++)
        give_back_old(p, &p->sizes[i], 1);
    eomi_allocator raw = p->raw;
    eomi_free(&raw, p->lent);
    eomi_free(&raw, p->sizes);
    eomi_free(&raw, p);
}

void eomi_pool_begin(eomi_pool *p, eomi_allocator *out)
{
    p->call++;
    p->stale = p->kept;
    *out = (eomi_allocator){pool_realloc, pool_free, p, pool_zalloc, pool_lazy};
}

void eomi_pool_end(eomi_pool *p)
{
    /* with every kept block from this call (the same shape again) there
     * is nothing to give back, and sizes not kept now return next call */
    size_t slots = p->stale ? p->size_cap : 0;
    for (size_t i = 0; i < slots; i++) {
        /* sizes no longer kept leave the table; the backward shift may
         * refill slot i, which is then examined again */
        for (;;) {
            give_back_old(p, &p->sizes[i], 0);
            if (!p->sizes[i].size || p->sizes[i].head)
                break;
            TABLE_REMOVE(p->sizes, p->size_cap, i, size, SIZE_HOME);
            p->size_count--;
        }
    }
    /* After a change of shape (sizes were pruned), the next call of this
     * shape adopts the blocks still lent out (the result's, with sizes the
     * table may not hold: state names) and lends as many as this one:
     * room for both now, so that it asks for nothing.  Failing, that call
     * grows the table itself. */
    if (slots)
        (void)grow_sizes(p, p->size_count + p->lent_count + p->lent_peak);
    p->lent_peak = 0;
    if (p->lent_count)
        memset(p->lent, 0, p->lent_cap * sizeof *p->lent);
    p->lent_count = 0;
}

const eomi_allocator *eomi_pool_owner(const eomi_pool *p) { return &p->raw; }

size_t eomi_pool_size(const eomi_pool *p, const void *ptr)
{
    if (!p || !p->lent_cap || !ptr)
        return 0;
    return p->lent[lent_find(p, ptr)].size;
}

int eomi_pool_reserve(eomi_pool *p, size_t blocks)
{
    return grow_sizes(p, p->size_count + p->lent_count + blocks) ? EOM_ERR_NOMEM : EOM_OK;
}

void eomi_pool_adopt(eomi_pool *p, void *ptr, size_t size)
{
    if (!ptr || take_back(p, ptr))
        return;
    if (!size || 2 * (p->size_count + p->lent_count + 1) > p->size_cap)
        eomi_free(&p->raw, ptr); /* size unknown, or no room reserved */
    else
        keep(p, ptr, size, p->call - 1); /* offered to this call only */
}

#include "name_set.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* FNV-1a over the three strings, each closed by a byte no name holds in practice (a clash
   only costs a string comparison) */
static uint64_t triple_hash(const char *a, const char *b, const char *c)
{
    const char *part[3] = {a, b, c};
    uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) {
        for (const unsigned char *p = (const unsigned char *)part[k]; *p; ++p) h = (h ^ *p) * 1099511628211ull;
        h = (h ^ 0xffu) * 1099511628211ull;
    }
    return h;
}

static int same(const rt_name_slot *s, const char *a, const char *b, const char *c)
{
    return !strcmp(s->a, a) && !strcmp(s->b, b) && !strcmp(s->c, c);
}

/* the slot holding (a, b, c), or the empty slot where it would go (linear probing) */
static rt_name_slot *slot_of(rt_name_slot *slots, size_t cap, const char *a, const char *b, const char *c)
{
    size_t i = (size_t)triple_hash(a, b, c) & (cap - 1);
    while (slots[i].a && !same(&slots[i], a, b, c)) i = (i + 1) & (cap - 1);
    return &slots[i];
}

void rt_name_set_init(rt_name_set *s) { memset(s, 0, sizeof *s); }

void rt_name_set_free(rt_name_set *s)
{
    free(s->slots);
    rt_name_set_init(s);
}

int rt_name_set_find(const rt_name_set *s, const char *a, const char *b, const char *c)
{
    if (!s->cap) return -1;
    const rt_name_slot *q = slot_of(s->slots, s->cap, a, b, c);
    return q->a ? q->value : -1;
}

static int rehash(rt_name_set *s, size_t cap)
{
    rt_name_slot *slots = calloc(cap, sizeof *slots);
    if (!slots) return -1;
    for (size_t i = 0; i < s->cap; ++i)
        if (s->slots[i].a) *slot_of(slots, cap, s->slots[i].a, s->slots[i].b, s->slots[i].c) = s->slots[i];
    free(s->slots);
    s->slots = slots, s->cap = cap;
    return 0;
}

int rt_name_set_add(rt_name_set *s, const char *a, const char *b, const char *c, int value)
{
    if (2 * (s->n + 1) > s->cap && rehash(s, s->cap ? 2 * s->cap : 64)) return -1;
    rt_name_slot *q = slot_of(s->slots, s->cap, a, b, c);
    *q = (rt_name_slot){a, b, c, value};
    ++s->n;
    return 0;
}

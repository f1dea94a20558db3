/*
 * A hash set of name triples (block, sub-block, name) with an int each, for the readers'
 * duplicate checks: comparing every key with every earlier one made a file of 100 000 keys
 * take 15 s (issue 21). The strings are not copied: they must outlive the set.
 */
#ifndef RT_NAME_SET_H
#define RT_NAME_SET_H

#include <stddef.h>

typedef struct rt_name_slot {
    const char *a, *b, *c; /* a NULL: empty slot */
    int value;
} rt_name_slot;

typedef struct rt_name_set {
    rt_name_slot *slots;
    size_t cap, n; /* cap a power of two, at most half full */
} rt_name_set;

void rt_name_set_init(rt_name_set *s);
void rt_name_set_free(rt_name_set *s);

/** The value stored with (a, b, c), or -1 when the triple is not in the set. */
int rt_name_set_find(const rt_name_set *s, const char *a, const char *b, const char *c);

/** Add (a, b, c) with value (>= 0); the caller has checked that it is not there. -1: out of memory. */
int rt_name_set_add(rt_name_set *s, const char *a, const char *b, const char *c, int value);

#endif

/*
** idmap.h: a map from vehicle id strings to small integers (open addressing, linear
** probing, FNV-1a). Sized once for the largest fleet; no allocation after creation.
*/
#ifndef CP_IDMAP_H
#define CP_IDMAP_H

#include <stddef.h>

typedef struct cp_idmap {
    size_t cap;        /* power of two, at least twice the entries */
    char (*keys)[64];  /* "" = empty */
    int *values;
    size_t count;
} cp_idmap;

/* Creates a map for up to max_entries ids. Returns CP_OK or CP_ENOMEM. */
int cp_idmap_init(cp_idmap *m, size_t max_entries);

/* Frees the map; accepts a zeroed map. */
void cp_idmap_free(cp_idmap *m);

/* Inserts or replaces id -> value. Returns CP_OK, CP_ERANGE (full) or CP_EINVAL (id too
** long). */
int cp_idmap_put(cp_idmap *m, const char *id, int value);

/* Doubles the capacity (the entries kept). Returns CP_OK or CP_ENOMEM (m unchanged). */
int cp_idmap_grow(cp_idmap *m);

/* The value of id, or -1. */
int cp_idmap_get(const cp_idmap *m, const char *id);

#endif

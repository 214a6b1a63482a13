/* idmap.c: id -> int map (see idmap.h). Entries are never removed: a fleet only grows. */
#include "idmap.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cp_err.h"

static uint64_t fnv1a(const char *s) {
    uint64_t h = 1469598103934665603ULL;
    for (; *s != '\0'; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211ULL;
    }
    return h;
}

int cp_idmap_init(cp_idmap *m, size_t max_entries) {
    memset(m, 0, sizeof *m);
    size_t cap = 16;
    while (cap < 2 * max_entries + 2) {
        cap *= 2;
    }
    m->keys = calloc(cap, sizeof *m->keys);
    m->values = calloc(cap, sizeof *m->values);
    if (m->keys == NULL || m->values == NULL) {
        cp_idmap_free(m);
        return CP_ENOMEM;
    }
    m->cap = cap;
    return CP_OK;
}

void cp_idmap_free(cp_idmap *m) {
    free(m->keys);
    free(m->values);
    memset(m, 0, sizeof *m);
}

int cp_idmap_put(cp_idmap *m, const char *id, int value) {
    size_t len = strlen(id);
    if (len == 0 || len >= sizeof m->keys[0]) {
        return CP_EINVAL;
    }
    size_t i = (size_t)fnv1a(id) & (m->cap - 1);
    while (m->keys[i][0] != '\0') {
        if (strcmp(m->keys[i], id) == 0) {
            m->values[i] = value;
            return CP_OK;
        }
        i = (i + 1) & (m->cap - 1);
    }
    if (2 * (m->count + 1) > m->cap) {
        return CP_ERANGE;
    }
    memcpy(m->keys[i], id, len + 1);
    m->values[i] = value;
    m->count++;
    return CP_OK;
}

int cp_idmap_grow(cp_idmap *m) {
    cp_idmap bigger;
    if (cp_idmap_init(&bigger, m->cap - 1) != CP_OK) { /* a table of 2 cap slots */
        return CP_ENOMEM;
    }
    for (size_t i = 0; i < m->cap; i++) {
        if (m->keys[i][0] != '\0') {
            cp_idmap_put(&bigger, m->keys[i], m->values[i]);
        }
    }
    cp_idmap_free(m);
    *m = bigger;
    return CP_OK;
}

int cp_idmap_get(const cp_idmap *m, const char *id) {
    if (m->cap == 0 || id[0] == '\0') {
        return -1;
    }
    size_t i = (size_t)fnv1a(id) & (m->cap - 1);
    while (m->keys[i][0] != '\0') {
        if (strcmp(m->keys[i], id) == 0) {
            return m->values[i];
        }
        i = (i + 1) & (m->cap - 1);
    }
    return -1;
}

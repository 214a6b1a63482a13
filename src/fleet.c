/* fleet.c: composition draw (see fleet.h). */
#include "fleet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cp_fleet_counts(int n, double cav_share, double chv_share, int *n_auto, int *n_chv) {
    *n_auto = (int)floor(cav_share * n + 0.5);
    *n_chv = (int)floor(chv_share * n + 0.5);
    if (*n_auto + *n_chv > n) {
        *n_chv = n - *n_auto;
    }
}

void cp_fleet_shuffle(int *a, int n, cp_rng *r) {
    for (int i = n - 1; i > 0; i--) {
        int j = (int)(cp_rng_u01(r) * (i + 1));
        int t = a[i];
        a[i] = a[j];
        a[j] = t;
    }
}

int cp_fleet_draw(cp_kind *kinds, int n, double cav_share, double chv_share, uint64_t seed) {
    if (n < 0 || cav_share < 0 || chv_share < 0 || cav_share + chv_share > 1.0 + 1e-12) {
        return CP_EINVAL;
    }
    int n_auto, n_chv;
    cp_fleet_counts(n, cav_share, chv_share, &n_auto, &n_chv);
    int *tmp = malloc((size_t)(n > 0 ? n : 1) * sizeof *tmp);
    if (tmp == NULL) {
        return CP_ENOMEM;
    }
    for (int i = 0; i < n; i++) {
        tmp[i] = i < n_auto ? CP_KIND_AUTO : i < n_auto + n_chv ? CP_KIND_CHV : CP_KIND_THV;
    }
    cp_rng r;
    cp_rng_seed(&r, seed, cp_rng_stream(CP_RNG_COMPOSITION, 0));
    cp_fleet_shuffle(tmp, n, &r);
    for (int i = 0; i < n; i++) {
        kinds[i] = (cp_kind)tmp[i];
    }
    free(tmp);
    return CP_OK;
}

int cp_fleet_from_pattern(cp_kind *kinds, int n, const char *pattern) {
    if ((int)strlen(pattern) != n) {
        return CP_EINVAL;
    }
    for (int i = 0; i < n; i++) {
        switch (pattern[i]) {
        case 'A':
            kinds[i] = CP_KIND_AUTO;
            break;
        case 'C':
            kinds[i] = CP_KIND_CHV;
            break;
        case 'T':
            kinds[i] = CP_KIND_THV;
            break;
        case '.':
            kinds[i] = CP_KIND_NONE;
            break;
        default:
            return CP_EINVAL;
        }
    }
    return CP_OK;
}

const char *const cp_role_names[] = {"THV", "CHV", "AV", "CAV", "CAVu", "CAVu-LC", "draw",
                                     NULL};

int cp_role_of(cp_kind kind, int func) {
    switch (kind) {
    case CP_KIND_THV:
        return CP_ROLE_THV;
    case CP_KIND_CHV:
        return CP_ROLE_CHV;
    case CP_KIND_AUTO:
        return CP_ROLE_AV + func;
    case CP_KIND_LEAD:
    case CP_KIND_NONE:
        break;
    }
    return -1;
}

const cp_vtype_entry *cp_vtypes_find(const cp_vtypes *m, const char *type) {
    for (int i = 0; i < m->n; i++) {
        if (strcmp(m->e[i].id, type) == 0) {
            return &m->e[i];
        }
    }
    return NULL;
}

/* Our vTypes a route file may use and their rule (CP_ROLE_DRAW: drawn). */
static const struct {
    const char *id;
    int role;
    int ramp;
} ours[] = {
    {"THV", CP_ROLE_DRAW, 0},     {"THV_RAMP", CP_ROLE_DRAW, 1}, {"CHV", CP_ROLE_CHV, 0},
    {"CHV_RAMP", CP_ROLE_CHV, 1}, {"AV", CP_ROLE_AV, 0},         {"CAV", CP_ROLE_CAV, 0},
    {"CAVu", CP_ROLE_CAVU, 0},    {"CAVu-LC", CP_ROLE_CAVU_LC, 0},
};

static int our_index(const char *type) {
    for (size_t i = 0; i < sizeof ours / sizeof ours[0]; i++) {
        if (strcmp(ours[i].id, type) == 0) {
            return (int)i;
        }
    }
    return -1;
}

int cp_vtype_is_ours(const char *type) {
    return our_index(type) >= 0;
}

int cp_fleet_entry(const cp_vtypes *m, const char *type, double u, double cav_share,
                   double chv_share, int draw_func, cp_entry *out) {
    memset(out, 0, sizeof *out);
    const cp_vtype_entry *e = cp_vtypes_find(m, type);
    int k = our_index(type);
    if (e == NULL && k < 0) {
        return CP_EINVAL;
    }
    int role = e != NULL ? e->role : ours[k].role;
    out->mapped = e != NULL;
    out->own_type = k < 0;
    out->ramp = k >= 0 && ours[k].ramp;
    if (role == CP_ROLE_DRAW) {
        /* as the corridor's draw: one uniform against the shares; a ramp vehicle is never
        ** automated (it then stays THV, as before [vtypes]) */
        role = u < cav_share                           ? (out->ramp ? CP_ROLE_THV : -1)
               : u < cav_share + chv_share             ? CP_ROLE_CHV
                                                       : CP_ROLE_THV;
        if (role < 0) {
            out->kind = CP_KIND_AUTO;
            out->func = draw_func;
            return CP_OK;
        }
    }
    if (role == CP_ROLE_THV || role == CP_ROLE_CHV) {
        out->kind = role == CP_ROLE_THV ? CP_KIND_THV : CP_KIND_CHV;
        out->func = 0;
    } else {
        out->kind = CP_KIND_AUTO;
        out->func = role - CP_ROLE_AV;
    }
    return CP_OK;
}

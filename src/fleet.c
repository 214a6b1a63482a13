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

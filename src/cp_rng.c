/* cp_rng.c: xoshiro256** with splitmix64 seeding (see cp_rng.h). */
#include "cp_rng.h"

#include <math.h>

uint64_t cp_rng_mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

uint64_t cp_rng_stream(int purpose, uint64_t index) {
    return ((uint64_t)(unsigned)purpose << 48) ^ index;
}

void cp_rng_seed(cp_rng *r, uint64_t seed, uint64_t stream) {
    /* Chain splitmix64 over (seed, stream) so that nearby seeds and streams decorrelate. */
    uint64_t x = cp_rng_mix64(seed) ^ cp_rng_mix64(stream ^ 0x5851f42d4c957f2dULL);
    for (int i = 0; i < 4; i++) {
        x = cp_rng_mix64(x + (uint64_t)i);
        r->s[i] = x;
    }
    if ((r->s[0] | r->s[1] | r->s[2] | r->s[3]) == 0) {
        r->s[0] = 1; /* the all-zero state is the one fixed point of xoshiro */
    }
    r->has_spare = 0;
    r->spare = 0.0;
}

static uint64_t rotl(uint64_t x, int k) {
    return (x << k) | (x >> (64 - k));
}

uint64_t cp_rng_u64(cp_rng *r) {
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double cp_rng_u01(cp_rng *r) {
    return (double)(cp_rng_u64(r) >> 11) * 0x1.0p-53;
}

double cp_rng_uniform(cp_rng *r, double lo, double hi) {
    return lo + (hi - lo) * cp_rng_u01(r);
}

double cp_rng_normal(cp_rng *r) {
    if (r->has_spare) {
        r->has_spare = 0;
        return r->spare;
    }
    double u, v, s;
    do {
        u = 2.0 * cp_rng_u01(r) - 1.0;
        v = 2.0 * cp_rng_u01(r) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    double f = sqrt(-2.0 * log(s) / s);
    r->spare = v * f;
    r->has_spare = 1;
    return u * f;
}

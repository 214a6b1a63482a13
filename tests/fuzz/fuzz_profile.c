/*
** fuzz_profile.c: libFuzzer target for the lane-leader speed-profile CSV reader
** (profile.h; issue 11 item 3c).
**
** Each input is read with cp_profile_load; a profile that loads is sampled before, inside
** and after its time span (cp_profile_speed's binary search and interpolation). Rejected
** inputs are fine; a crash, leak or undefined behaviour is not.
*/
#include <stdint.h>

#include "fuzz_util.h"
#include "profile.h"

#define PROBES 16 /* speed look-ups per loaded profile */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = cp_fuzz_tmpfile(data, size);
    if (path == NULL) {
        return 0;
    }
    cp_profile p;
    cp_diag d;
    cp_diag_clear(&d);
    if (cp_profile_load(&p, path, &d) != CP_OK) {
        return 0;
    }
    double span_s = cp_profile_duration(&p);
    volatile double sum = 0.0; /* keeps the reads */
    for (int i = 0; i < PROBES; i++) {
        /* from -10 % to +110 % of the span, including both ends */
        double t_s = span_s * (-0.1 + 1.2 * (double)i / (PROBES - 1));
        sum += cp_profile_speed(&p, t_s);
    }
    for (size_t k = 0; k < p.n; k++) {
        sum += cp_profile_speed(&p, p.t_s[k]);
    }
    (void)sum;
    cp_profile_free(&p);
    return 0;
}

/*
** fuzz_ngsim.c: libFuzzer target for the NGSIM lane-vehicles CSV reader (ngsim.h; issue 11
** item 3b).
**
** Each input is read with cp_ngsim_load; a file that loads is walked lane by lane and every
** sample is read, so a vehicle whose arrays are shorter than its count shows up under
** AddressSanitizer. Rejected inputs are fine; a crash, leak or undefined behaviour is not.
*/
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_util.h"
#include "ngsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = cp_fuzz_tmpfile(data, size);
    if (path == NULL) {
        return 0;
    }
    cp_ngsim_data nd;
    cp_diag d;
    cp_diag_clear(&d);
    if (cp_ngsim_load(&nd, path, &d) != CP_OK) {
        return 0;
    }
    volatile double sum = 0.0; /* keeps the reads */
    for (int lane = 1; lane <= CP_NGSIM_LANES; lane++) {
        size_t n = cp_ngsim_lane_vehicles(&nd, lane, NULL, 0);
        const cp_ngsim_vehicle **v = calloc(n ? n : 1, sizeof *v);
        if (v == NULL) {
            break;
        }
        cp_ngsim_lane_vehicles(&nd, lane, v, n);
        for (size_t i = 0; i < n; i++) {
            for (size_t k = 0; k < v[i]->n; k++) {
                sum += v[i]->v_mps[k] + v[i]->a_mps2[k];
            }
        }
        free(v);
    }
    (void)sum;
    cp_ngsim_free(&nd);
    return 0;
}

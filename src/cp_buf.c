/* cp_buf.c: paired sample arrays (see cp_buf.h). */
#include "cp_buf.h"

#include <stdlib.h>

#include "cp_err.h"

int cp_buf_push2(double **a, double **b, size_t *n, size_t *cap, size_t first, double x,
                 double y) {
    if (*n == *cap) {
        size_t nc = *cap ? *cap * 2 : first;
        double *na = realloc(*a, nc * sizeof *na);
        if (na == NULL) {
            return CP_ENOMEM;
        }
        *a = na;
        double *nb = realloc(*b, nc * sizeof *nb);
        if (nb == NULL) {
            return CP_ENOMEM;
        }
        *b = nb;
        *cap = nc;
    }
    (*a)[*n] = x;
    (*b)[*n] = y;
    (*n)++;
    return CP_OK;
}

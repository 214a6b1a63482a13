/*
** cp_buf.h: growth of paired sample arrays (two doubles per sample, e.g. time and speed),
** shared by the CSV readers (profile.c, ngsim.c).
*/
#ifndef CP_BUF_H
#define CP_BUF_H

#include <stddef.h>

/* Appends (x, y) to the arrays *a and *b holding *n samples in room for *cap, doubling the
** room (from `first`) when full. On CP_ENOMEM nothing is appended and the arrays stay
** valid (the caller still owns and frees them). */
int cp_buf_push2(double **a, double **b, size_t *n, size_t *cap, size_t first, double x,
                 double y);

#endif

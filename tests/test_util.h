/* test_util.h: helpers shared by the cmocka unit tests. */
#ifndef CP_TEST_UTIL_H
#define CP_TEST_UTIL_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

/* cmocka 1.1's assert_float_equal casts to float; this compares doubles. */
#define assert_near(actual, expected, tol)                                                \
    do {                                                                                  \
        double a_ = (double)(actual), e_ = (double)(expected), t_ = (double)(tol);        \
        if (!(fabs(a_ - e_) <= t_)) {                                                     \
            fail_msg("%s = %.12g, expected %.12g +- %.3g (line %d)", #actual, a_, e_, t_, \
                     __LINE__);                                                           \
        }                                                                                 \
    } while (0)

/* Writes text to a fresh temporary file and returns its path (static buffer per call site
** is not enough for two files, so the caller passes one). */
static inline const char *write_temp(char *path, size_t cap, const char *text) {
    snprintf(path, cap, "/tmp/cp_test_XXXXXX");
    int fd = mkstemp(path);
    if (fd < 0) {
        return NULL;
    }
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

#endif

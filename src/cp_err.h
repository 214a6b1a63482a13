/*
** cp_err.h: status codes and diagnostics shared by every module of cavplatoon.
**
** A function that can fail returns an int status (CP_OK or a negative CP_E* code) with its
** outputs first. The human-readable reason goes into a caller-owned cp_diag, which also
** carries the file and line of the input that caused it. Nothing in the library prints,
** exits or aborts: the CLI turns a diag into one line on stderr.
*/
#ifndef CP_ERR_H
#define CP_ERR_H

#include <stddef.h>

/* The status codes (CP_STATUS_LIST, cp_status) are the public API's: one list, in
** cavplatoon.h. */
#include "cavplatoon.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Returns a static, human-readable name for a status code. Never NULL. */
const char *cp_strerror(int status);

/* Where a failure came from: the input file and line (0 when there is none) and why. */
typedef struct cp_diag {
    char file[256];
    int line;
    char msg[512];
} cp_diag;

/* Clears a diag. Accepts NULL. */
void cp_diag_clear(cp_diag *d);

/* Fills d (when not NULL) with file, line and a printf-style message; returns status so a
** caller can write `return cp_diag_set(d, CP_EINVAL, path, 12, "...")`. */
int cp_diag_set(cp_diag *d, int status, const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Formats a diag as one line, "file:line: msg", "file: msg" or "msg". */
void cp_diag_format(const cp_diag *d, char *buf, size_t cap);

#ifdef __cplusplus
}
#endif
#endif

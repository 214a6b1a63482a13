/* cp_err.c: status names and diagnostics (see cp_err.h). */
#include "cp_err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *cp_strerror(int status) {
    switch (status) {
#define CP_STATUS_CASE(name, value, text) \
    case value:                           \
        return text;
        CP_STATUS_LIST(CP_STATUS_CASE)
#undef CP_STATUS_CASE
    default:
        return "unknown status";
    }
}

void cp_diag_clear(cp_diag *d) {
    if (d != NULL) {
        memset(d, 0, sizeof *d);
    }
}

int cp_diag_set(cp_diag *d, int status, const char *file, int line, const char *fmt, ...) {
    if (d == NULL) {
        return status;
    }
    snprintf(d->file, sizeof d->file, "%s", file != NULL ? file : "");
    d->line = line;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->msg, sizeof d->msg, fmt, ap);
    va_end(ap);
    return status;
}

void cp_diag_format(const cp_diag *d, char *buf, size_t cap) {
    if (d->file[0] != '\0' && d->line > 0) {
        snprintf(buf, cap, "%s:%d: %s", d->file, d->line, d->msg);
    } else if (d->file[0] != '\0') {
        snprintf(buf, cap, "%s: %s", d->file, d->msg);
    } else {
        snprintf(buf, cap, "%s", d->msg);
    }
}

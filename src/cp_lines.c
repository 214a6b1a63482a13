/* cp_lines.c: a text file read line by line (see cp_lines.h). */
#include "cp_lines.h"

#include <errno.h>
#include <string.h>

int cp_lines_open(cp_lines *r, const char *path, cp_diag *d) {
    memset(r, 0, sizeof *r);
    r->path = path;
    r->f = fopen(path, "r");
    if (r->f == NULL) {
        return cp_diag_set(d, CP_EIO, path, 0, "cannot read: %s", strerror(errno));
    }
    return CP_OK;
}

int cp_lines_next(cp_lines *r, cp_diag *d) {
    if (fgets(r->buf, sizeof r->buf, r->f) == NULL) {
        /* The end of the file or a failure; a failure is reported at the last line read. */
        if (ferror(r->f)) {
            return cp_diag_set(d, CP_EIO, r->path, r->line, "read error");
        }
        return 0;
    }
    r->line++;
    if (strchr(r->buf, '\n') == NULL && !feof(r->f)) {
        return cp_diag_set(d, CP_EINVAL, r->path, r->line, "line too long");
    }
    return 1;
}

void cp_lines_close(cp_lines *r) {
    fclose(r->f);
    r->f = NULL;
}

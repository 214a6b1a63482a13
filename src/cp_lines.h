/*
** cp_lines.h: a text file read line by line, shared by the CSV readers (profile.c,
** ngsim.c): the line number for diagnostics and the failures every reader reports alike
** (unreadable file, line too long, read error).
*/
#ifndef CP_LINES_H
#define CP_LINES_H

#include <stdio.h>

#include "cp_err.h"

/* The longest line a reader takes, with its '\n' and NUL [bytes]. */
#define CP_LINES_MAX 512

/* A reader: caller-owned, opened by cp_lines_open, closed by cp_lines_close. */
typedef struct cp_lines {
    FILE *f;
    const char *path; /* borrowed, for diagnostics */
    int line;         /* number of the line in buf (1 for the first), 0 before it */
    char buf[CP_LINES_MAX];
} cp_lines;

/* Opens path for reading. Returns CP_OK, or CP_EIO with "cannot read: <reason>" in d
** (line 0); r needs no close then. */
int cp_lines_open(cp_lines *r, const char *path, cp_diag *d);

/* Reads the next line into r->buf (with its '\n', when the file has one) and counts it in
** r->line. Returns 1 with a line, 0 at the end of the file, or with d set: CP_EINVAL "line
** too long" (CP_LINES_MAX - 1 bytes without its end), CP_EIO "read error". */
int cp_lines_next(cp_lines *r, cp_diag *d);

/* Closes the file of an opened reader. */
void cp_lines_close(cp_lines *r);

#endif

/* cp_csv.c: one text field of a CSV row (cp_csv.h). */
#include "cp_csv.h"

#include <string.h>

int cp_csv_field(FILE *f, const char *s) {
    if (s == NULL) {
        return 0;
    }
    if (strpbrk(s, ",\"\r\n") == NULL) {
        return fputs(s, f) < 0 ? -1 : 0;
    }
    int bad = fputc('"', f) == EOF;
    for (const char *p = s; *p != '\0'; p++) {
        if (*p == '"') {
            bad |= fputc('"', f) == EOF;
        }
        bad |= fputc(*p, f) == EOF;
    }
    bad |= fputc('"', f) == EOF;
    return bad ? -1 : 0;
}

/*
** fuzz_config.c: libFuzzer target for the configuration reader (config.h; issue 11 item 3a).
**
** Each input is read twice: once as an INI file through cp_config_load (libinih plus the
** schema), and once line by line as --set overrides through cp_config_set. A configuration
** that loads is then validated and written back, so the writer sees every accepted value.
** Any crash, leak or undefined behaviour is a finding; rejected inputs are fine.
*/
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "fuzz_util.h"

#define LINE_MAX_BYTES 4096 /* longest --set line tried; longer lines are cut here */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static FILE *sink = NULL;
    if (sink == NULL) {
        sink = fopen("/dev/null", "w");
    }
    cp_config c;
    cp_diag d;
    cp_diag_clear(&d);
    cp_config_defaults(&c);
    const char *path = cp_fuzz_tmpfile(data, size);
    if (path != NULL && cp_config_load(&c, path, &d) == CP_OK &&
        cp_config_validate(&c, &d) == CP_OK && sink != NULL) {
        cp_config_write(&c, sink);
    }

    /* The same bytes as --set lines: NUL-terminated copies of each line. */
    cp_config_defaults(&c);
    char line[LINE_MAX_BYTES + 1];
    size_t start = 0;
    while (start < size) {
        size_t end = start;
        while (end < size && data[end] != '\n') {
            end++;
        }
        size_t n = end - start;
        if (n > LINE_MAX_BYTES) {
            n = LINE_MAX_BYTES;
        }
        memcpy(line, data + start, n);
        line[n] = '\0';
        cp_diag_clear(&d);
        cp_config_set(&c, line, &d);
        start = end + 1;
    }
    if (cp_config_validate(&c, &d) == CP_OK && sink != NULL) {
        cp_config_write(&c, sink);
    }
    return 0;
}

/*
** fuzz_util.h: shared helper of the libFuzzer targets in tests/fuzz/ (issue 11 item 3).
**
** The readers under test take a path, so each target writes the input bytes to one
** private temporary file per process and hands that path over. Header-only: every target
** is one translation unit with LLVMFuzzerTestOneInput.
*/
#ifndef CP_FUZZ_UTIL_H
#define CP_FUZZ_UTIL_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Writes data[0 .. size-1] to this process's temporary file and returns its path, or NULL
** when the file cannot be written (the target then skips the input). The path names a
** file in $TMPDIR (default /tmp) that is created on first use and removed at exit. */
static const char *cp_fuzz_tmpfile(const uint8_t *data, size_t size);

static char cp_fuzz_path_[4096];

static void cp_fuzz_cleanup_(void) {
    if (cp_fuzz_path_[0] != '\0') {
        unlink(cp_fuzz_path_);
    }
}

static const char *cp_fuzz_tmpfile(const uint8_t *data, size_t size) {
    if (cp_fuzz_path_[0] == '\0') {
        const char *dir = getenv("TMPDIR");
        snprintf(cp_fuzz_path_, sizeof cp_fuzz_path_, "%s/cp-fuzz-XXXXXX",
                 (dir != NULL && dir[0] != '\0') ? dir : "/tmp");
        int fd = mkstemp(cp_fuzz_path_);
        if (fd < 0) {
            cp_fuzz_path_[0] = '\0';
            return NULL;
        }
        close(fd);
        atexit(cp_fuzz_cleanup_);
    }
    FILE *f = fopen(cp_fuzz_path_, "wb");
    if (f == NULL) {
        return NULL;
    }
    size_t put = size ? fwrite(data, 1, size, f) : 0;
    if (fclose(f) != 0 || put != size) {
        return NULL;
    }
    return cp_fuzz_path_;
}

#endif

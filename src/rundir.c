/*
** rundir.c: the output folder of `cavplatoon run` (see rundir.h and README "Outputs").
*/
#define _GNU_SOURCE /* renameat2 (RENAME_NOREPLACE, RENAME_EXCHANGE), glibc >= 2.28 */
#include "rundir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "cp_gz.h"

#define RUNDIR_MAX_NAMES 64
#define RUNDIR_NAME_MAX 256

/* What a run wrote before the marker existed (folders of earlier versions of cavplatoon,
** recognised by their summary.json and these names only). */
static const char *const legacy_names[] = {"config.ini",      "fcd.xml",  "summary.json",
                                           "vehicles.csv",    "sumo.log", "sumo-console.log",
                                           "svis_events.csv", "trace_automated.csv"};

typedef struct name_list {
    int n;
    char name[RUNDIR_MAX_NAMES][RUNDIR_NAME_MAX];
} name_list;

/* dir/name into buf; 0, or -1 when it does not fit (then buf holds "") */
static int join(char *buf, size_t cap, const char *dir, const char *name) {
    int n = snprintf(buf, cap, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= cap) {
        buf[0] = '\0';
        return -1;
    }
    return 0;
}

static void copy_name(char *dst, const char *src) {
    size_t n = strlen(src);
    n = n < RUNDIR_NAME_MAX - 1 ? n : RUNDIR_NAME_MAX - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

static int refuse(cp_diag *d, const char *dir, const char *fmt, const char *arg) {
    char why[512];
    snprintf(why, sizeof why, fmt, arg);
    return cp_diag_set(d, CP_EINVAL, dir, 0,
                       "refused as the output folder: %s; nothing was written", why);
}

static int is_inside(const char *root, const char *p) {
    size_t n = strlen(root);
    return strncmp(p, root, n) == 0 && (p[n] == '/' || p[n] == '\0');
}

static int listed(const name_list *l, const char *name) {
    for (int i = 0; i < l->n; i++) {
        if (strcmp(l->name[i], name) == 0) {
            return 1;
        }
    }
    return 0;
}

/* Reads the marker's names (lines not starting with '#'). Returns 1 when the marker is a
** regular file and was read, 0 when it is absent, -1 when it is something else. */
static int read_marker(const char *dir, name_list *l) {
    char path[PATH_MAX + 64];
    join(path, sizeof path, dir, CP_RUNDIR_MARKER);
    struct stat st;
    if (lstat(path, &st) != 0) {
        return errno == ENOENT ? 0 : -1;
    }
    if (!S_ISREG(st.st_mode)) {
        return -1;
    }
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return -1;
    }
    char line[RUNDIR_NAME_MAX + 2];
    l->n = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        line[strcspn(line, "\n")] = '\0';
        if (line[0] == '#' || line[0] == '\0' || strchr(line, '/') != NULL ||
            strcmp(line, ".") == 0 || strcmp(line, "..") == 0) {
            continue;
        }
        if (l->n < RUNDIR_MAX_NAMES) {
            copy_name(l->name[l->n++], line);
        }
    }
    fclose(f);
    return 1;
}

/* plots/ of tools/plot-fcd: a folder holding only regular .png files. */
static int plots_ok(const char *path) {
    DIR *dp = opendir(path);
    if (dp == NULL) {
        return 0;
    }
    int ok = 1;
    struct dirent *e;
    while (ok && (e = readdir(dp)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        size_t n = strlen(e->d_name);
        char p[PATH_MAX + RUNDIR_NAME_MAX];
        join(p, sizeof p, path, e->d_name);
        struct stat st;
        ok = n > 4 && strcmp(e->d_name + n - 4, ".png") == 0 && lstat(p, &st) == 0 &&
             S_ISREG(st.st_mode);
    }
    closedir(dp);
    return ok;
}

static int summary_complete(const char *dir) {
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_t *j = json_load_file(path, 0, NULL);
    const char *status = json_string_value(json_object_get(j, "status"));
    int complete = status != NULL && strcmp(status, "complete") == 0;
    json_decref(j);
    return complete;
}

int cp_rundir_check(const char *dir, const char *config_path, cp_rundir_state *st,
                    cp_diag *d) {
    memset(st, 0, sizeof *st);
    if (dir[0] == '\0') {
        return cp_diag_set(d, CP_EINVAL, NULL, 0,
                           "--out '': refused as the output folder: the name is empty");
    }
    const char *slash = strrchr(dir, '/');
    const char *base = slash != NULL ? slash + 1 : dir;
    if (strcmp(dir, "/") == 0) {
        return refuse(d, dir, "%s", "it is the root folder");
    }
    if (strcmp(base, ".") == 0 || strcmp(base, "..") == 0) {
        return refuse(d, dir, "it ends in '%s': name the run folder itself", base);
    }
    struct stat ls;
    if (lstat(dir, &ls) != 0) {
        if (errno == ENOENT) {
            return CP_OK; /* a new folder */
        }
        return refuse(d, dir, "%s", strerror(errno));
    }
    if (S_ISLNK(ls.st_mode)) {
        return refuse(d, dir, "%s", "it is a symbolic link");
    }
    if (!S_ISDIR(ls.st_mode)) {
        return refuse(d, dir, "%s",
                      S_ISREG(ls.st_mode) ? "it is a regular file" : "it is not a folder");
    }
    char real[PATH_MAX], other[PATH_MAX + 8];
    if (realpath(dir, real) == NULL) {
        return refuse(d, dir, "%s", strerror(errno));
    }
    if (strcmp(real, "/") == 0) {
        return refuse(d, dir, "%s", "it is the root folder");
    }
    snprintf(other, sizeof other, "%s/..", real);
    struct stat ps;
    if (stat(other, &ps) != 0 || ps.st_dev != ls.st_dev || ps.st_ino == ls.st_ino) {
        return refuse(d, dir, "%s", "it is a mount point");
    }
    if (getcwd(other, sizeof other) != NULL) {
        char cwd[PATH_MAX];
        if (realpath(other, cwd) != NULL && is_inside(real, cwd)) {
            return refuse(d, dir, "%s", "it holds the working directory");
        }
    }
    if (config_path != NULL && realpath(config_path, other) != NULL && is_inside(real, other)) {
        return refuse(d, dir, "it holds the configuration file %s", config_path);
    }
    name_list *names = malloc(sizeof *names);
    if (names == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    names->n = 0;
    int mk = read_marker(dir, names);
    int rc = CP_OK;
    if (mk < 0) {
        rc = refuse(d, dir, "%s", CP_RUNDIR_MARKER " in it is not a readable file");
    } else if (mk == 0) {
        /* no marker: a folder of an earlier cavplatoon (summary.json and its names only) */
        snprintf(other, sizeof other, "%s/summary.json", dir);
        struct stat ss;
        if (lstat(other, &ss) != 0 || !S_ISREG(ss.st_mode)) {
            rc = refuse(d, dir, "%s",
                        "it is a folder that cavplatoon run did not write (no " CP_RUNDIR_MARKER
                        " in it)");
        }
        for (size_t i = 0; i < sizeof legacy_names / sizeof legacy_names[0]; i++) {
            copy_name(names->name[names->n++], legacy_names[i]);
        }
    }
    DIR *dp = rc == CP_OK ? opendir(dir) : NULL;
    if (rc == CP_OK && dp == NULL) {
        rc = refuse(d, dir, "%s", strerror(errno));
    }
    int plots = 0, replay = 0;
    struct dirent *e;
    while (rc == CP_OK && (e = readdir(dp)) != NULL) {
        const char *n = e->d_name;
        if (strcmp(n, ".") == 0 || strcmp(n, "..") == 0) {
            continue;
        }
        char p[PATH_MAX + RUNDIR_NAME_MAX];
        join(p, sizeof p, dir, n);
        struct stat es;
        if (lstat(p, &es) != 0) {
            rc = refuse(d, dir, "%s", strerror(errno));
        } else if (strcmp(n, CP_RUNDIR_MARKER) == 0 || listed(names, n)) {
            if (!S_ISREG(es.st_mode)) {
                rc = refuse(d, dir, "its %s is not the file the run wrote", n);
            }
        } else if (S_ISREG(es.st_mode) &&
                   (strcmp(n, "replay.html") == 0 ||
                    (strncmp(n, ".replay.html.", 13) == 0 && strlen(n) > 18 &&
                     strcmp(n + strlen(n) - 5, ".html") == 0))) {
            /* tools/replay's page, or the temporary file of a replay that was killed
            ** (tools/cp_io.py writes .replay.html.XXXXXX.html and renames it) */
            replay = 1;
        } else if (strcmp(n, "plots") == 0 && S_ISDIR(es.st_mode) && plots_ok(p)) {
            plots = 1;
        } else {
            rc = refuse(d, dir, "it holds %s, which cavplatoon run did not write", n);
        }
    }
    if (dp != NULL) {
        closedir(dp);
    }
    free(names);
    if (rc != CP_OK) {
        return rc;
    }
    st->exists = 1;
    st->complete = summary_complete(dir);
    snprintf(st->tools, sizeof st->tools, "%s%s%s", plots ? "plots/" : "",
             plots && replay ? " and " : "", replay ? "replay.html" : "");
    return CP_OK;
}

static int cmp_names(const void *a, const void *b) {
    return strcmp((const char *)a, (const char *)b);
}

int cp_rundir_write_marker(const char *dir, cp_diag *d) {
    name_list *l = malloc(sizeof *l);
    if (l == NULL) {
        return cp_diag_set(d, CP_ENOMEM, NULL, 0, "out of memory");
    }
    l->n = 0;
    DIR *dp = opendir(dir);
    if (dp == NULL) {
        free(l);
        return cp_diag_set(d, CP_ERR, dir, 0, "cannot list: %s", strerror(errno));
    }
    struct dirent *e;
    while ((e = readdir(dp)) != NULL && l->n < RUNDIR_MAX_NAMES) {
        char p[PATH_MAX + RUNDIR_NAME_MAX];
        join(p, sizeof p, dir, e->d_name);
        struct stat st;
        if (strcmp(e->d_name, CP_RUNDIR_MARKER) != 0 && lstat(p, &st) == 0 &&
            S_ISREG(st.st_mode)) {
            copy_name(l->name[l->n++], e->d_name);
        }
    }
    closedir(dp);
    qsort(l->name, (size_t)l->n, RUNDIR_NAME_MAX, cmp_names); /* the same bytes every run */
    char path[PATH_MAX + 64];
    join(path, sizeof path, dir, CP_RUNDIR_MARKER);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        free(l);
        return cp_diag_set(d, CP_ERR, path, 0, "cannot write: %s", strerror(errno));
    }
    fprintf(f, "# A run folder written by cavplatoon run: the files below are its outputs.\n"
               "# cavplatoon run --out replaces this folder only while it holds nothing\n"
               "# else (besides plots/ and replay.html of tools/plot-fcd and tools/replay).\n");
    for (int i = 0; i < l->n; i++) {
        fprintf(f, "%s\n", l->name[i]);
    }
    free(l);
    return cp_rundir_close(f, path, d);
}

int cp_rundir_close(FILE *f, const char *path, cp_diag *d) {
    if (f == NULL) {
        return CP_OK;
    }
    int failed = ferror(f) != 0;
    errno = 0;
    if (fclose(f) != 0) {
        return cp_diag_set(d, CP_ERR, path, 0, "cannot write: %s", strerror(errno));
    }
    if (failed) {
        return cp_diag_set(d, CP_ERR, path, 0,
                           "cannot write: a write failed (disk full or I/O error)");
    }
    return CP_OK;
}

int cp_rundir_write_json(const json_t *j, const char *path, size_t flags, cp_diag *d) {
    char *s = json_dumps(j, flags);
    if (s == NULL) {
        return cp_diag_set(d, CP_ENOMEM, path, 0, "cannot format");
    }
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        free(s);
        return cp_diag_set(d, CP_ERR, path, 0, "cannot write: %s", strerror(errno));
    }
    size_t n = strlen(s);
    size_t w = fwrite(s, 1, n, f);
    free(s);
    int rc = cp_rundir_close(f, path, d);
    if (rc == CP_OK && w != n) {
        rc = cp_diag_set(d, CP_ERR, path, 0, "cannot write: short write");
    }
    return rc;
}

/* The FCD check reads lines of any length (a line is one XML element), through zlib so that
** fcd.xml and SUMO's fcd.xml.gz are read alike (gzopen reads a plain file as it is). A .gz
** cut anywhere, even after a whole row or inside its CRC trailer, or corrupt, fails to read
** (cp_gz.h) and so is incomplete too. */
int cp_rundir_verify_fcd(const char *path, long steps, double step_s, long every, double end_s,
                         cp_diag *d) {
    FILE *probe = fopen(path, "rb");
    if (probe == NULL) {
        return cp_diag_set(d, CP_ERR, path, 0, "SUMO's FCD is missing: %s", strerror(errno));
    }
    fclose(probe);
    gzFile f = gzopen(path, "rb");
    if (f == NULL) {
        return cp_diag_set(d, CP_ERR, path, 0, "cannot read SUMO's FCD: %s", strerror(errno));
    }
    every = every > 1 ? every : 1;
    const double period_s = (double)every * step_s;
    /* two roundings to SUMO's 3 time decimals, plus the binary error of a sum */
    const double tol_s = 1.1e-3;
    char *line = NULL;
    size_t cap = 0;
    long len;
    long count = 0, lineno = 0;
    double prev_t = NAN;
    int in_body = 0, closed = 0, bad = 0, ts_open = 0;
    char why[160] = "";
    while (!bad && (len = cp_gz_getline(f, &line, &cap)) > 0) {
        lineno++;
        if (line[len - 1] != '\n') {
            bad = 1;
            snprintf(why, sizeof why, "its last line is cut (line %ld)", lineno);
            break;
        }
        line[--len] = '\0';
        if ((long)strlen(line) != len) {
            bad = 1;
            snprintf(why, sizeof why, "line %ld holds a NUL byte", lineno);
            break;
        }
        const char *p = line + strspn(line, " \t");
        if (*p == '\0') {
            continue;
        }
        if (closed) {
            bad = 1;
            snprintf(why, sizeof why, "line %ld follows </fcd-export>", lineno);
        } else if (strncmp(p, "<timestep time=\"", 16) == 0) {
            char *end;
            double t = strtod(p + 16, &end);
            if (end == p + 16 || *end != '"' || ts_open ||
                (count > 0 && fabs(t - prev_t - period_s) > tol_s)) {
                bad = 1;
                snprintf(why, sizeof why, "timestep %.3f at line %ld does not follow %.3f",
                         t, lineno, prev_t);
            }
            ts_open = len < 2 || strcmp(line + len - 2, "/>") != 0;
            prev_t = t;
            count++;
            in_body = 1;
        } else if (strcmp(p, "</timestep>") == 0) {
            bad = !ts_open;
            ts_open = 0;
        } else if (strcmp(p, "</fcd-export>") == 0) {
            closed = 1;
            bad = ts_open;
        } else if (in_body && (p[0] != '<' || line[len - 1] != '>' ||
                               strchr(p + 1, '<') != NULL || !ts_open)) {
            bad = 1;
        }
        if (bad && why[0] == '\0') {
            snprintf(why, sizeof why, "line %ld is not a complete element", lineno);
        }
    }
    int zerr = Z_OK;
    if (!bad && len < 0) {
        gzerror(f, &zerr);
    }
    free(line);
    gzclose(f);
    if (zerr == Z_ERRNO || zerr == Z_MEM_ERROR) {
        return cp_diag_set(d, CP_ERR, path, 0, "cannot read SUMO's FCD%s",
                           zerr == Z_MEM_ERROR ? ": out of memory" : "");
    }
    if (!bad && zerr != Z_OK) {
        bad = 1;
        snprintf(why, sizeof why, "its gzip stream is cut or corrupt after line %ld", lineno);
    }
    if (!bad && !closed) {
        bad = 1;
        snprintf(why, sizeof why, "it does not end with </fcd-export>");
    }
    /* SUMO writes the steps at 0, every, 2 every, ... below steps */
    long want = steps > 0 ? (steps + every - 1) / every : 0;
    if (!bad && count != want) {
        bad = 1;
        if (every > 1) {
            snprintf(why, sizeof why, "it holds %ld timesteps, the run made %ld steps: %ld "
                     "timesteps of every %ld", count, steps, want, every);
        } else {
            snprintf(why, sizeof why, "it holds %ld timesteps, the run made %ld", count, steps);
        }
    }
    double last_s = end_s - step_s - (double)((steps - 1) % every) * step_s;
    if (!bad && count > 0 && fabs(prev_t - last_s) > tol_s) {
        bad = 1;
        snprintf(why, sizeof why, "its last timestep is %.3f s, the run ended at %.3f s",
                 prev_t, end_s);
    }
    if (bad) {
        return cp_diag_set(d, CP_ERR, path, 0,
                           "SUMO's FCD is incomplete (%s; disk full?): the run is not kept",
                           why);
    }
    return CP_OK;
}

int cp_rundir_verify_log(const char *path, cp_diag *d) {
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return cp_diag_set(d, CP_ERR, path, 0, "SUMO's log is missing: %s", strerror(errno));
    }
    char buf[4097];
    size_t n = 0;
    if (fseek(f, 0, SEEK_END) == 0) {
        long size = ftell(f);
        if (size > 0 && fseek(f, size > 4096 ? size - 4096 : 0, SEEK_SET) == 0) {
            n = fread(buf, 1, sizeof buf - 1, f);
        }
    }
    fclose(f);
    buf[n] = '\0';
    if (n == 0 || buf[n - 1] != '\n' || strstr(buf, "Simulation ended at time: ") == NULL) {
        return cp_diag_set(d, CP_ERR, path, 0,
                           "SUMO's log is incomplete (no \"Simulation ended\" line; disk full?): "
                           "the run is not kept");
    }
    return CP_OK;
}

static int rename_noreplace(const char *from, const char *to) {
    if (renameat2(AT_FDCWD, from, AT_FDCWD, to, RENAME_NOREPLACE) == 0) {
        return 0;
    }
    if (errno != EINVAL && errno != ENOSYS) {
        return -1;
    }
    /* a file system without renameat2 flags: an empty folder of our own as the target,
    ** which mkdir creates only when nothing is there */
    if (mkdir(to, 0700) != 0) {
        return -1;
    }
    if (rename(from, to) != 0) {
        int e = errno;
        rmdir(to);
        errno = e;
        return -1;
    }
    return 0;
}

int cp_rundir_place(const char *partial, const char *dir, int replace, cp_diag *d) {
    if (!replace) {
        if (rename_noreplace(partial, dir) != 0) {
            return cp_diag_set(d, CP_ERR, dir, 0, "cannot create the output folder: %s",
                               errno == EEXIST || errno == ENOTEMPTY
                                   ? "something appeared there during the run"
                                   : strerror(errno));
        }
        return CP_OK;
    }
    if (renameat2(AT_FDCWD, partial, AT_FDCWD, dir, RENAME_EXCHANGE) == 0) {
        cp_rundir_remove(partial); /* now the earlier run */
        return CP_OK;
    }
    if (errno != EINVAL && errno != ENOSYS) {
        return cp_diag_set(d, CP_ERR, dir, 0, "cannot replace: %s", strerror(errno));
    }
    /* no RENAME_EXCHANGE: the earlier run moves to a fresh name first */
    char old[PATH_MAX + 64];
    snprintf(old, sizeof old, "%s.old-%ld-XXXXXX", dir, (long)getpid());
    if (mkdtemp(old) == NULL || rename(dir, old) != 0) {
        return cp_diag_set(d, CP_ERR, dir, 0, "cannot replace: %s", strerror(errno));
    }
    if (rename(partial, dir) != 0) {
        int e = errno;
        rename(old, dir);
        return cp_diag_set(d, CP_ERR, dir, 0, "cannot replace: %s", strerror(e));
    }
    cp_rundir_remove(old);
    return CP_OK;
}

int cp_rundir_place_beside(const char *partial, const char *dir, char *out, size_t cap,
                           cp_diag *d) {
    for (int n = 1; n < 10000; n++) {
        snprintf(out, cap, "%s.interrupted-%d", dir, n);
        if (rename_noreplace(partial, out) == 0) {
            return CP_OK;
        }
        if (errno != EEXIST && errno != ENOTEMPTY) {
            break;
        }
    }
    return cp_diag_set(d, CP_ERR, out, 0, "cannot keep the interrupted run: %s",
                       strerror(errno));
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw) {
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

void cp_rundir_remove(const char *path) {
    nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

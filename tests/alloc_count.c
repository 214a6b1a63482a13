/*
** alloc_count.c: an LD_PRELOAD library that counts heap allocations made by the program's
** own code, for tests/itest_no_alloc.sh (issue 10: the step loop makes no heap allocation
** after start-up). Not part of cp_core; the test builds it with cc.
**
** It wraps malloc, calloc, realloc and the C++ operator new (plain and array; the shim is
** C++ inside the executable). Every call is counted in `total`. A call counts as "ours" when
** the first frame of its call stack that lies outside the C and C++ runtime (this library,
** libc, libstdc++, libgcc_s, libm, ld.so) lies in the executable's own mapping: so a qsort,
** fopen or strdup that allocates on behalf of our C code counts, a std::string built by
** libstdc++ for the shim counts, and everything libsumo (or xerces, ...) allocates for itself
** does not, even while it serves a call from our code. Call stacks come from glibc's
** backtrace() (the .eh_frame unwinder, so no frame pointers are needed), 12 frames deep.
** Operator new calls malloc in turn; that inner malloc is not counted a second time.
**
** At exit each process appends to the file named by $ALLOC_COUNT_OUT (stderr when unset):
**   pid P              the process (cavplatoon run forks and runs the simulation in a
**                      child; the child starts from zero counts, see ac_atfork_child)
**   total N            every allocation call
**   ours M             allocation calls attributed to the executable
**   site OFFSET COUNT  per call site in the executable (the first executable frame, as an
**                      offset from its load base, for addr2line -e EXE), at most 512 sites
** so a reader sums the blocks of all processes.
** The counting itself allocates nothing (fixed tables; write(2) for the output).
*/
#define _GNU_SOURCE
#include <dlfcn.h>
#include <execinfo.h>
#include <fcntl.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* glibc's own entry points, so the wrappers need no dlsym for the C allocator */
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t n);

#define AC_DEPTH 12
#define AC_MAX_RANGES 4096
#define AC_MAX_SITES 512

enum { AC_OTHER = 0, AC_EXE = 1, AC_RUNTIME = 2 };

typedef struct ac_range {
    uintptr_t lo, hi;
    int kind;
} ac_range;

static ac_range ranges[AC_MAX_RANGES];
static int nranges;
static uintptr_t exe_base;
static int ready;
static volatile long total_calls, our_calls;
static uintptr_t site_addr[AC_MAX_SITES];
static long site_count[AC_MAX_SITES];
static volatile int site_lock;
static __thread int in_hook;

typedef void *(*new_fn)(size_t);
static new_fn real_new, real_new_array;

/* The real operator new: resolved on first use, since the static constructors of libsumo and
** libstdc++ may call operator new before this library's constructor runs. Call with in_hook
** set (dlsym may allocate). */
static new_fn resolve(new_fn *slot, const char *name) {
    if (*slot == NULL) {
        *slot = (new_fn)dlsym(RTLD_NEXT, name);
        if (*slot == NULL) {
            static const char msg[] = "alloc_count: no operator new after this library\n";
            (void)!write(2, msg, sizeof msg - 1);
            _exit(99);
        }
    }
    return *slot;
}

static int kind_of_path(const char *path, const char *exe) {
    if (strcmp(path, exe) == 0) {
        return AC_EXE;
    }
    static const char *const runtime[] = {"/libc.so", "/libstdc++.so", "/libgcc_s.so",
                                          "/libm.so", "/ld-linux", NULL};
    for (int i = 0; runtime[i] != NULL; i++) {
        if (strstr(path, runtime[i]) != NULL) {
            return AC_RUNTIME;
        }
    }
    return AC_OTHER;
}

/* Reads the executable mappings of /proc/self/maps with plain read(2) (no stdio buffers). */
static void read_maps(void) {
    char exe[4096];
    ssize_t el = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (el <= 0) {
        return;
    }
    exe[el] = '\0';
    int fd = open("/proc/self/maps", O_RDONLY);
    if (fd < 0) {
        return;
    }
    static char buf[1 << 20];
    size_t len = 0;
    ssize_t got;
    while (len < sizeof buf - 1 && (got = read(fd, buf + len, sizeof buf - 1 - len)) > 0) {
        len += (size_t)got;
    }
    close(fd);
    buf[len] = '\0';
    for (char *line = buf; line != NULL && *line != '\0';) {
        char *next = strchr(line, '\n');
        if (next != NULL) {
            *next++ = '\0';
        }
        unsigned long lo, hi, off;
        char perms[8];
        int pathpos = 0;
        if (sscanf(line, "%lx-%lx %7s %lx %*s %*s %n", &lo, &hi, perms, &off, &pathpos) >= 4 &&
            pathpos > 0) {
            const char *path = line + pathpos;
            int kind = kind_of_path(path, exe);
            uintptr_t self = (uintptr_t)&kind_of_path;
            if (self >= lo && self < hi) {
                kind = AC_RUNTIME; /* this library */
            }
            if (kind == AC_EXE && off == 0 && (exe_base == 0 || lo < exe_base)) {
                exe_base = lo;
            }
            if (perms[2] == 'x') {
                if (nranges == AC_MAX_RANGES) {
                    static const char msg[] = "alloc_count: too many mappings\n";
                    (void)!write(2, msg, sizeof msg - 1);
                    _exit(99);
                }
                ranges[nranges].lo = lo;
                ranges[nranges].hi = hi;
                ranges[nranges].kind = kind;
                nranges++;
            }
        }
        line = next;
    }
}

/* Binary search: /proc/self/maps lists the mappings in increasing address order. */
static int kind_of_addr(uintptr_t a) {
    int lo = 0, hi = nranges;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (a < ranges[mid].lo) {
            hi = mid;
        } else if (a >= ranges[mid].hi) {
            lo = mid + 1;
        } else {
            return ranges[mid].kind;
        }
    }
    return AC_OTHER; /* libraries loaded later (dlopen) are SUMO's, not ours */
}

static void add_site(uintptr_t a) {
    while (__sync_lock_test_and_set(&site_lock, 1)) {
    }
    size_t h = (size_t)((a * 0x9E3779B97F4A7C15ULL) >> 40) % AC_MAX_SITES;
    for (int probe = 0; probe < AC_MAX_SITES; probe++) {
        size_t i = (h + (size_t)probe) % AC_MAX_SITES;
        if (site_addr[i] == a || site_addr[i] == 0) {
            site_addr[i] = a;
            site_count[i]++;
            break;
        }
    }
    __sync_lock_release(&site_lock);
}

/* Counts one allocation call; must run with in_hook set (backtrace may allocate). */
static void count(void) {
    __sync_fetch_and_add(&total_calls, 1);
    if (!ready) {
        return;
    }
    void *frames[AC_DEPTH];
    int n = backtrace(frames, AC_DEPTH);
    for (int i = 1; i < n; i++) { /* frame 0 is count() itself */
        uintptr_t a = (uintptr_t)frames[i] - 1; /* inside the call instruction */
        int k = kind_of_addr(a);
        if (k == AC_RUNTIME) {
            continue;
        }
        if (k == AC_EXE) {
            __sync_fetch_and_add(&our_calls, 1);
            add_site(a - exe_base);
        }
        return;
    }
}

void *malloc(size_t n) {
    if (!in_hook) {
        in_hook = 1;
        count();
        in_hook = 0;
    }
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t size) {
    if (!in_hook) {
        in_hook = 1;
        count();
        in_hook = 0;
    }
    return __libc_calloc(n, size);
}

void *realloc(void *p, size_t n) {
    if (!in_hook) {
        in_hook = 1;
        count();
        in_hook = 0;
    }
    return __libc_realloc(p, n);
}

/* Clears in_hook when an outer operator new leaves, normally or by std::bad_alloc (the test
** compiles this file with -fexceptions, so the cleanup runs during unwinding). */
static void leave_new(int *outer) {
    if (*outer) {
        in_hook = 0;
    }
}

/* operator new(size_t) and operator new[](size_t), mangled; the real ones come from
** libstdc++ (they throw std::bad_alloc, which passes through this frame unchanged). */
void *_Znwm(size_t n) {
    __attribute__((cleanup(leave_new))) int outer = !in_hook;
    in_hook = 1;
    if (outer) {
        count();
    }
    /* its inner malloc runs with in_hook set: not counted a second time */
    return resolve(&real_new, "_Znwm")(n);
}

void *_Znam(size_t n) {
    __attribute__((cleanup(leave_new))) int outer = !in_hook;
    in_hook = 1;
    if (outer) {
        count();
    }
    return resolve(&real_new_array, "_Znam")(n);
}

/* A forked child reports only what it allocates itself. */
static void ac_atfork_child(void) {
    total_calls = 0;
    our_calls = 0;
    memset(site_addr, 0, sizeof site_addr);
    memset(site_count, 0, sizeof site_count);
}

__attribute__((constructor)) static void ac_init(void) {
    in_hook = 1;
    pthread_atfork(NULL, NULL, ac_atfork_child);
    void *frames[2];
    backtrace(frames, 2); /* loads libgcc_s now, not inside the first counted call */
    read_maps();
    ready = nranges > 0 && exe_base != 0;
    in_hook = 0;
}

__attribute__((destructor)) static void ac_report(void) {
    in_hook = 1;
    int fd = 2;
    const char *path = getenv("ALLOC_COUNT_OUT");
    if (path != NULL) {
        fd = open(path, O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd < 0) {
            return;
        }
    }
    char line[96];
    int len = snprintf(line, sizeof line, "pid %ld\ntotal %ld\nours %ld\n", (long)getpid(),
                       total_calls, our_calls);
    (void)!write(fd, line, (size_t)len);
    for (int i = 0; i < AC_MAX_SITES; i++) {
        if (site_addr[i] != 0) {
            len = snprintf(line, sizeof line, "site 0x%lx %ld\n", (unsigned long)site_addr[i],
                           site_count[i]);
            (void)!write(fd, line, (size_t)len);
        }
    }
    if (fd != 2) {
        close(fd);
    }
}

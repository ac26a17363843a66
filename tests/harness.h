/* SPDX-License-Identifier: GPL-3.0-or-later
 * A small test harness: CHECK and CHECK_NEAR record failures with file:line and keep going;
 * TEST_MAIN runs the listed test functions and returns non-zero if any check failed. */
#ifndef TS_TESTS_HARNESS_H
#define TS_TESTS_HARNESS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int ts_test_failures;
static int ts_test_checks;

#define CHECK(cond)                                                                       \
    do {                                                                                  \
        ts_test_checks++;                                                                 \
        if (!(cond)) {                                                                    \
            ts_test_failures++;                                                           \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);      \
        }                                                                                 \
    } while (0)

#define CHECK_MSG(cond, ...)                                                              \
    do {                                                                                  \
        ts_test_checks++;                                                                 \
        if (!(cond)) {                                                                    \
            ts_test_failures++;                                                           \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);      \
            fprintf(stderr, __VA_ARGS__);                                                 \
            fputc('\n', stderr);                                                          \
        }                                                                                 \
    } while (0)

/* |a - b| <= abs_tol + rel_tol * |b| */
#define CHECK_NEAR(a, b, abs_tol, rel_tol)                                                \
    do {                                                                                  \
        double ts_a_ = (a), ts_b_ = (b);                                                  \
        ts_test_checks++;                                                                 \
        if (!(fabs(ts_a_ - ts_b_) <= (abs_tol) + (rel_tol)*fabs(ts_b_))) {                \
            ts_test_failures++;                                                           \
            fprintf(stderr, "%s:%d: %s = %.17g, expected %s = %.17g\n", __FILE__, __LINE__, \
                    #a, ts_a_, #b, ts_b_);                                                \
        }                                                                                 \
    } while (0)

/* Each test program's temporary folder (its set-up writes a mkdtemp template of at most
 * TS_TEST_TMPDIR_LEN - 1 characters into ts_test_tmpdir() and calls mkdtemp on it), names inside it
 * (ts_test_path: eight buffers in turn, so one statement may hold several), and a whole file read
 * into memory. */
#define TS_TEST_TMPDIR_LEN 64

static inline char *ts_test_tmpdir(void)
{
    static char dir[TS_TEST_TMPDIR_LEN];
    return dir;
}

static inline const char *ts_test_path(const char *name)
{
    static char buf[8][256];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", ts_test_tmpdir(), name);
    return buf[k];
}

/* The file at path as a NUL-terminated malloc'ed string (NULL if it cannot be read); its size in
 * *len if len is not NULL. Reads to the end, so pipes work too. */
static inline char *ts_test_slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 1 << 16, n = 0, got;
    char *buf = malloc(cap + 1);
    while (buf && (got = fread(buf + n, 1, cap - n, fp)) > 0) {
        n += got;
        if (n == cap) {
            char *b = realloc(buf, 2 * cap + 1);
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
    }
    fclose(fp);
    if (buf) buf[n] = '\0';
    if (len) *len = n;
    return buf;
}

typedef void (*ts_test_fn)(void);

/* A pinned reference (a validation/results/ CSV file): the line "tape,figure,mean,sd,n" of tape
 * and figure, after comment lines starting with # and the header. 0 if found, -1 if not (or no file). */
static inline int ts_test_reference(const char *path, const char *tape, const char *figure, double *mean,
                                    double *sd, int *n)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[512];
    int found = -1;
    while (found != 0 && fgets(line, sizeof line, fp)) {
        if (line[0] == '#' || !strncmp(line, "tape,", 5)) continue;
        char t[64], f[64];
        double m, s;
        int c;
        if (sscanf(line, "%63[^,],%63[^,],%lf,%lf,%d", t, f, &m, &s, &c) == 5 && !strcmp(t, tape) &&
            !strcmp(f, figure))
            *mean = m, *sd = s, *n = c, found = 0;
    }
    fclose(fp);
    return found;
}

static inline int ts_test_run(const char *name, const ts_test_fn *fns, const char *const *names,
                              int n)
{
    for (int i = 0; i < n; i++) {
        int before = ts_test_failures;
        fns[i]();
        fprintf(stderr, "[%s] %s: %s\n", name, names[i],
                ts_test_failures == before ? "ok" : "FAILED");
    }
    fprintf(stderr, "[%s] %d checks, %d failed\n", name, ts_test_checks, ts_test_failures);
    return ts_test_failures ? 1 : 0;
}

#define TEST_MAIN(suite, ...)                                                             \
    int main(void)                                                                        \
    {                                                                                     \
        const ts_test_fn fns[] = {__VA_ARGS__};                                           \
        const char *names = #__VA_ARGS__;                                                 \
        const char *list[64];                                                             \
        static char buf[4096];                                                            \
        int n = (int)(sizeof fns / sizeof fns[0]);                                        \
        snprintf(buf, sizeof buf, "%s", names);                                           \
        char *s = buf;                                                                    \
        for (int i = 0; i < n && i < 64; i++) {                                           \
            while (*s == ' ' || *s == ',') s++;                                           \
            list[i] = s;                                                                  \
            while (*s && *s != ',') s++;                                                  \
            if (*s) *s++ = 0;                                                             \
        }                                                                                 \
        return ts_test_run(suite, fns, list, n);                                          \
    }

#endif

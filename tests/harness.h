/* SPDX-License-Identifier: GPL-3.0-or-later
 * A small test harness: CHECK and CHECK_NEAR record failures with file:line and keep going;
 * TEST_MAIN runs the listed test functions and returns non-zero if any check failed. */
#ifndef TS_TESTS_HARNESS_H
#define TS_TESTS_HARNESS_H

#include <math.h>
#include <stdio.h>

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

typedef void (*ts_test_fn)(void);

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

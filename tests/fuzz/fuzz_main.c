/* SPDX-License-Identifier: GPL-3.0-or-later
 * Plain driver of the restart fuzz target: replays every file given, or every file in each folder given,
 * through ts_fuzz_restart_one (for ctest, without libFuzzer). With --check-names, a file whose name starts
 * with "ok-" must be accepted and one starting with "bad-" refused (code 3); -v prints the reader's
 * messages. Exit status: 0 if every file was replayed (and met its expectation), 1 otherwise, 2 if
 * there was nothing to replay. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_restart.h"
#include "fuzz_targets.h"
#include "restart.h"

/* The target replayed: the restart reader by default; -DTS_FUZZ_TARGET=ts_fuzz_tape_one or
 * ts_fuzz_vtu_one for the others, whose "bad-" files must give any refusal (a code > 0). */
#ifndef TS_FUZZ_TARGET
#define TS_FUZZ_TARGET ts_fuzz_restart_one
#define TS_FUZZ_BAD_CODE TS_RESTART_REFUSED
#endif

typedef struct opts {
    bool check_names, verbose;
    int files, failures;
} opts;

static uint8_t *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    uint8_t *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n == cap) {
            size_t nc = cap ? 2 * cap : 65536;
            uint8_t *nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                fclose(fp);
                return NULL;
            }
            buf = nb;
            cap = nc;
        }
        size_t k = fread(buf + n, 1, cap - n, fp);
        n += k;
        if (k == 0) break;
    }
    bool bad = ferror(fp) != 0;
    fclose(fp);
    if (bad) {
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

/* The "ok-" files hold a generator state saved on a little-endian LP64 host; elsewhere they are refused. */
static bool host_like_corpus(void)
{
    const uint16_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return sizeof(unsigned long) == 8 && b == 1;
}

static void replay_file(const char *path, const char *base, opts *o)
{
    size_t len = 0;
    uint8_t *data = slurp(path, &len);
    if (!data) {
        fprintf(stderr, "fuzz: cannot read %s\n", path);
        o->failures++;
        return;
    }
    int rc = TS_FUZZ_TARGET(data, len, o->verbose ? stderr : NULL);
    free(data);
    o->files++;
    if (rc < 0) {
        fprintf(stderr, "fuzz: %s: cannot create the generator\n", path);
        o->failures++;
        return;
    }
    if (o->verbose) fprintf(stderr, "fuzz: %s: code %d\n", path, rc);
    if (!o->check_names) return;
    if (strncmp(base, "ok-", 3) == 0 && rc != TS_RESTART_OK &&
        !(rc == TS_RESTART_REFUSED && !host_like_corpus())) {
        fprintf(stderr, "fuzz: %s: expected to be accepted, got code %d\n", path, rc);
        o->failures++;
    }
#ifdef TS_FUZZ_BAD_CODE
    else if (strncmp(base, "bad-", 4) == 0 && rc != TS_FUZZ_BAD_CODE) {
        fprintf(stderr, "fuzz: %s: expected to be refused (code %d), got code %d\n", path, TS_FUZZ_BAD_CODE, rc);
        o->failures++;
    }
#else
    else if (strncmp(base, "bad-", 4) == 0 && rc <= 0) {
        fprintf(stderr, "fuzz: %s: expected to be refused, got code %d\n", path, rc);
        o->failures++;
    }
#endif
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void replay_dir(const char *dir, opts *o)
{
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "fuzz: cannot open folder %s\n", dir);
        o->failures++;
        return;
    }
    char **names = NULL;
    size_t n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            char **nn = realloc(names, sizeof *names * cap);
            if (!nn) break;
            names = nn;
        }
        size_t k = strlen(e->d_name) + 1;
        names[n] = malloc(k);
        if (!names[n]) break;
        memcpy(names[n++], e->d_name, k);
    }
    closedir(d);
    if (n) qsort(names, n, sizeof *names, by_name);
    for (size_t i = 0; i < n; i++) {
        size_t k = strlen(dir) + strlen(names[i]) + 2;
        char *path = malloc(k);
        if (path) {
            snprintf(path, k, "%s/%s", dir, names[i]);
            struct stat st;
            if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) replay_file(path, names[i], o);
        }
        free(path);
        free(names[i]);
    }
    free(names);
}

int main(int argc, char **argv)
{
    opts o = {0};
    int given = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--check-names") == 0) {
            o.check_names = true;
            continue;
        }
        if (strcmp(argv[i], "-v") == 0) {
            o.verbose = true;
            continue;
        }
        given++;
        struct stat st;
        if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
            replay_dir(argv[i], &o);
        } else {
            const char *slash = strrchr(argv[i], '/');
            replay_file(argv[i], slash ? slash + 1 : argv[i], &o);
        }
    }
    if (!given || !o.files) {
        fprintf(stderr, "usage: %s [--check-names] [-v] CORPUS-FOLDER-OR-FILE...\n(no file replayed)\n",
                argv[0]);
        return 2;
    }
    fprintf(stderr, "fuzz: replayed %d files, %d failures\n", o.files, o.failures);
    return o.failures ? 1 : 0;
}

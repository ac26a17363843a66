/* SPDX-License-Identifier: GPL-3.0-or-later
 * plot: command line of `trisurf plot`; finds scripts/trisurf_plot.py and runs it with python3. */
#define _POSIX_C_SOURCE 200809L

#include "plot.h"

#include <errno.h>
#include <limits.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "analyze.h"
#include "cli.h"

#ifndef TS_PLOT_SCRIPT_INSTALLED
#define TS_PLOT_SCRIPT_INSTALLED "/usr/local/share/trisurf/trisurf_plot.py"
#endif
#ifndef TS_PLOT_SCRIPT_SOURCE
#define TS_PLOT_SCRIPT_SOURCE ""
#endif
#define TS_PLOT_PYTHON "/usr/bin/python3"

static void usage(FILE *out)
{
    fputs("usage: trisurf plot [-o OUTDIR] RUNDIR\n"
          "\n"
          "Draws PNGs of a run into OUTDIR (default RUNDIR): energy.png and acceptance.png from\n"
          "statistics.csv; shape.png (lambda^2 and <N> against sweeps, the detected start of the steady\n"
          "state marked); clusters.png (cluster size against time with the total active force, the paper's\n"
          "Fig. 7A); segregation.png (Fig. 8B); final_shape.png (the last snapshot's vertices coloured by\n"
          "species). Reads analysis.csv, clusters.csv and summary.csv from RUNDIR; runs `trisurf analyze`\n"
          "first if RUNDIR has no analysis.csv. Needs python3 and matplotlib (Debian: python3-matplotlib).\n"
          "The script is $TRISURF_PLOT_SCRIPT if set, else the installed trisurf_plot.py, else the one of\n"
          "the source tree; the interpreter is $TRISURF_PYTHON if set, else " TS_PLOT_PYTHON ".\n"
          "\n"
          "  -o, --output DIR  write the PNGs into DIR (created if absent)\n"
          "  -h, --help        this help\n"
          "\n"
          "Exit codes: 0 done; 1 a file cannot be read or written, or python3 or matplotlib is missing;\n"
          "2 bad command line; 3 the data cannot be plotted (or analysed); 70 internal error.\n",
          out);
}

static bool is_file(const char *path)
{
    struct stat st;
    return path && path[0] && stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The script: $TRISURF_PLOT_SCRIPT, next to the executable (../share/trisurf/), the configured install
 * path, the source tree. NULL if none exists (message on stderr). */
static const char *find_script(char *buf, size_t size)
{
    const char *env = getenv("TRISURF_PLOT_SCRIPT");
    if (env && env[0]) {
        if (is_file(env)) return env;
        fprintf(stderr, "trisurf plot: error: TRISURF_PLOT_SCRIPT=%s: no such file\n", env);
        return NULL;
    }
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = 0;
        char *slash = strrchr(exe, '/');
        if (slash) {
            *slash = 0;
            snprintf(buf, size, "%s/../share/trisurf/trisurf_plot.py", exe);
            if (is_file(buf)) return buf;
        }
    }
    if (is_file(TS_PLOT_SCRIPT_INSTALLED)) return TS_PLOT_SCRIPT_INSTALLED;
    if (is_file(TS_PLOT_SCRIPT_SOURCE)) return TS_PLOT_SCRIPT_SOURCE;
    fprintf(stderr, "trisurf plot: error: trisurf_plot.py not found (looked next to the program in "
                    "../share/trisurf/, in " TS_PLOT_SCRIPT_INSTALLED " and in the source tree); set "
                    "TRISURF_PLOT_SCRIPT to its path\n");
    return NULL;
}

int ts_plot_run(const char *dir, const char *stats, const char *outdir)
{
    char buf[PATH_MAX + 64];
    const char *script = find_script(buf, sizeof buf);
    if (!script) return TS_EXIT_IO;
    const char *env = getenv("TRISURF_PYTHON");
    const char *python = env && env[0] ? env : TS_PLOT_PYTHON;
    if (access(python, X_OK) != 0) {
        fprintf(stderr, "trisurf plot: error: %s not found: the plots need python3 and matplotlib "
                        "(Debian/Ubuntu: sudo apt-get install python3 python3-matplotlib)\n", python);
        return TS_EXIT_IO;
    }
    if (mkdir(outdir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "%s: error: cannot create the output folder: %s\n", outdir, strerror(errno));
        return TS_EXIT_IO;
    }
    char *args[10];
    int k = 0;
    args[k++] = (char *)python;
    args[k++] = (char *)script;
    args[k++] = (char *)"--dir";
    args[k++] = (char *)dir;
    args[k++] = (char *)"--out";
    args[k++] = (char *)outdir;
    if (stats) {
        args[k++] = (char *)"--statistics";
        args[k++] = (char *)stats;
    }
    args[k] = NULL;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "trisurf plot: error: cannot start %s: %s\n", python, strerror(errno));
        return TS_EXIT_INTERNAL;
    }
    if (pid == 0) {
        execv(python, args);
        fprintf(stderr, "trisurf plot: error: cannot run %s: %s\n", python, strerror(errno));
        _exit(127);
    }
    int wst = 0;
    while (waitpid(pid, &wst, 0) < 0)
        if (errno != EINTR) return TS_EXIT_INTERNAL;
    if (!WIFEXITED(wst)) {
        fprintf(stderr, "trisurf plot: error: %s %s was stopped by signal %d\n", python, script,
                WIFSIGNALED(wst) ? WTERMSIG(wst) : 0);
        return TS_EXIT_INTERNAL;
    }
    /* the script's codes: 0 done, 1 a file, 3 data, 4 matplotlib missing */
    switch (WEXITSTATUS(wst)) {
    case 0: return TS_EXIT_OK;
    case 1: return TS_EXIT_IO;
    case 3: return TS_EXIT_STATE;
    case 4: return TS_EXIT_IO;
    case 127: return TS_EXIT_IO;
    default: return TS_EXIT_INTERNAL;
    }
}

int ts_plot_main(int argc, char **argv)
{
    const char *outdir = NULL, *dir = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return TS_EXIT_OK;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "trisurf plot: error: %s needs a folder\n", a);
                return TS_EXIT_INPUT;
            }
            outdir = argv[++i];
        } else if (a[0] == '-' && a[1] != 0) {
            fprintf(stderr, "trisurf plot: error: unknown option '%s' (see trisurf plot --help)\n", a);
            return TS_EXIT_INPUT;
        } else if (dir) {
            fprintf(stderr, "trisurf plot: error: one run folder only ('%s' and '%s')\n", dir, a);
            return TS_EXIT_INPUT;
        } else {
            dir = a;
        }
    }
    if (!dir) {
        fprintf(stderr, "trisurf plot: error: give a run folder (see trisurf plot --help)\n");
        return TS_EXIT_INPUT;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "%s: error: not a folder\n", dir);
        return TS_EXIT_INPUT;
    }
    if (!outdir) outdir = dir;
    size_t len = strlen(dir) + 32;
    char *analysis = malloc(len), *stats = malloc(len);
    if (!analysis || !stats) {
        free(analysis);
        free(stats);
        return TS_EXIT_INTERNAL;
    }
    snprintf(analysis, len, "%s/analysis.csv", dir);
    snprintf(stats, len, "%s/statistics.csv", dir);
    const char *from = dir;
    int rc = TS_EXIT_OK;
    if (!is_file(analysis)) {
        /* analyse first, into the output folder */
        char *av[] = {(char *)"analyze", (char *)"-o", (char *)outdir, (char *)dir, NULL};
        rc = ts_analyze_main(4, av);
        from = outdir;
    }
    if (rc == TS_EXIT_OK) rc = ts_plot_run(from, is_file(stats) ? stats : NULL, outdir);
    free(analysis);
    free(stats);
    return rc;
}

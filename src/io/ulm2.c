/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "ulm2.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ioerr.h"

size_t ts_ulm2_header(int lmax, char *buf, size_t size)
{
    size_t len = 0;
    if (size) buf[0] = '\0';
    int k = snprintf(buf, size, "timestep,OuterLoop,R");
    if (k > 0) len += (size_t)k;
    for (int l = 0; l <= lmax; l++)
        for (int m = 0; m <= l; m++) {
            k = snprintf(len < size ? buf + len : NULL, len < size ? size - len : 0, ",l%dm%d", l, m);
            if (k > 0) len += (size_t)k;
        }
    return len;
}

static char *header_string(int lmax)
{
    size_t n = ts_ulm2_header(lmax, NULL, 0);
    char *h = malloc(n + 1);
    if (h) ts_ulm2_header(lmax, h, n + 1);
    return h;
}

int ts_ulm2_open(ts_ulm2 *f, const char *path, int lmax, bool append, FILE *err)
{
    memset(f, 0, sizeof *f);
    f->lmax = lmax;
    char *header = header_string(lmax);
    size_t n = strlen(path) + 1;
    f->path = malloc(n);
    if (!header || !f->path) {
        free(header);
        ts_ulm2_close(f, NULL);
        ts_io_report(err, path, "out of memory");
        return 1;
    }
    memcpy(f->path, path, n);
    f->fp = fopen(path, append ? "a+" : "w");
    int rc = 0;
    long size = 0;
    if (!f->fp) {
        ts_io_report(err, path, "%s: %s", append ? "cannot open for appending" : "cannot create", strerror(errno));
        rc = 1;
    } else if (append) {
        if (fseek(f->fp, 0, SEEK_END) != 0 || (size = ftell(f->fp)) < 0) {
            ts_io_report(err, path, "cannot seek: %s", strerror(errno));
            rc = 1;
        } else if (size > 0) {
            size_t hl = strlen(header);
            char *line = malloc(hl + 2);
            size_t got = 0;
            if (line && fseek(f->fp, 0, SEEK_SET) == 0) got = fread(line, 1, hl + 1, f->fp);
            bool same = line && got == hl + 1 && memcmp(line, header, hl) == 0 && line[hl] == '\n';
            free(line);
            if (!same) {
                ts_io_report(err, path,
                             "cannot append: its columns are not those of spherical_harmonics_coefficients = %d "
                             "(the run was started with another value?); move the file away",
                             lmax + 1);
                rc = 2;
            } else if (fseek(f->fp, 0, SEEK_END) != 0) {
                ts_io_report(err, path, "cannot seek: %s", strerror(errno));
                rc = 1;
            }
        }
    }
    if (rc == 0 && size == 0) {
        fprintf(f->fp, "%s\n", header);
        if (fflush(f->fp) != 0 || ferror(f->fp)) {
            ts_io_report(err, path, "cannot write: %s", strerror(errno));
            rc = 1;
        }
    }
    free(header);
    if (rc != 0) ts_ulm2_close(f, NULL);
    return rc;
}

/* A real as the shortest text that reads back to the same double; nan, inf, -inf as such. */
static void put_real(FILE *fp, double x)
{
    if (isnan(x)) fputs(",nan", fp);
    else if (isinf(x)) fputs(x > 0 ? ",inf" : ",-inf", fp);
    else fprintf(fp, ",%.17g", x);
}

int ts_ulm2_row(ts_ulm2 *f, long timestep, long outer_iteration, const ts_shmodes *s, FILE *err)
{
    if (!f->fp || s->lmax != f->lmax) {
        ts_io_report(err, f->path ? f->path : "ulm2.csv", "internal error: spectrum of the wrong size");
        return 1;
    }
    fprintf(f->fp, "%ld,%ld", timestep, outer_iteration);
    put_real(f->fp, s->R);
    for (int l = 0; l <= f->lmax; l++)
        for (int m = 0; m <= l; m++) put_real(f->fp, ts_shmodes_power_lm(s, l, m));
    fputc('\n', f->fp);
    if (fflush(f->fp) != 0 || ferror(f->fp)) {
        ts_io_report(err, f->path, "cannot write a row: %s", strerror(errno));
        return 1;
    }
    return 0;
}

int ts_ulm2_close(ts_ulm2 *f, FILE *err)
{
    int rc = 0;
    if (f->fp && fclose(f->fp) != 0) {
        ts_io_report(err, f->path ? f->path : "ulm2.csv", "cannot close: %s", strerror(errno));
        rc = 1;
    }
    free(f->path);
    f->fp = NULL;
    f->path = NULL;
    return rc;
}

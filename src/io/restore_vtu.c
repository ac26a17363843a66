/* SPDX-License-Identifier: GPL-3.0-or-later
 * restore_vtu: a vesicle from a VTU snapshot (docs/restore-vtu.md).
 *
 * Order of work: the file is read and parsed once (vtu.c's reader); then positions, cells (bonds and
 * triangles), rings, stars (always derived from rings and triangles, then checked against the stored
 * ones), the mesh validator, the point data, the species, the constraint targets, a full refresh, and
 * last the hard constraints on the recomputed state. Every refusal names the element or array. */
#define _POSIX_C_SOURCE 200809L

#include "restore_vtu.h"
#include "ioerr.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "mesh.h"
#include "params.h"
#include "spatial.h"
#include "vtu.h"

#define TS_PRINTF TS_IO_PRINTF

/* Internal: an optional array or element that the file does not have. */
#define ABSENT 2

/* The ghost type of the field: the signed char -128 printed as unsigned int (reference-model §9.2). */
#define FIELD_GHOST_TYPE 4294967168.0

typedef struct rctx {
    const char *path;
    FILE *err;
    ts_vtu_reader *r;
    ts_vesicle *v;
    int32_t nv;
    bool omits; /* ours with <trisurf winding>: arrays the tape does not use are left out (output.md) */
} rctx;

static int refuse(const rctx *c, const char *fmt, ...) TS_PRINTF(2, 3);
static void note(const rctx *c, const char *fmt, ...) TS_PRINTF(2, 3);

static int refuse(const rctx *c, const char *fmt, ...)
{
    if (c->err) {
        va_list ap;
        va_start(ap, fmt);
        fprintf(c->err, "%s: error: cannot restore: ", c->path);
        vfprintf(c->err, fmt, ap);
        fputc('\n', c->err);
        va_end(ap);
    }
    return TS_RESTORE_EREFUSED;
}

static void note(const rctx *c, const char *fmt, ...)
{
    if (!c->err) return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(c->err, "%s: note: ", c->path);
    vfprintf(c->err, fmt, ap);
    fputc('\n', c->err);
    va_end(ap);
}

static int oom(const rctx *c)
{
    if (c->err) fprintf(c->err, "%s: error: out of memory\n", c->path);
    return TS_RESTORE_ENOMEM;
}

/* x as an integer in [lo, hi]. */
static bool as_int(double x, double lo, double hi, int64_t *out)
{
    if (!(x >= lo && x <= hi) || x != floor(x)) return false;
    *out = (int64_t)x;
    return true;
}

/* ---------------------------------------------------------------------------------------------
 * Reading arrays, elements and attributes */

/* DataArray name into *out (malloc'ed, *n tuples of ncomp components). With n_expected > 0 the array
 * must have that many tuples. Missing: ABSENT if not required, else refused; `what` says what the
 * array is for. */
static int get_array(const rctx *c, const char *name, size_t n_expected, int ncomp, bool required,
                     const char *what, double **out, size_t *n_out)
{
    size_t n = 0;
    int nc = 0;
    *out = NULL;
    int rc = ts_vtu_array(c->r, name, out, &n, &nc, NULL);
    if (rc == TS_VTU_ENOTFOUND) {
        if (!required) return ABSENT;
        return refuse(c, "no DataArray '%s' (%s)", name, what);
    }
    if (rc == TS_VTU_ENOMEM) return oom(c);
    if (rc != TS_VTU_OK) {
        /* decode again to have the reader's description of the problem printed */
        free(*out);
        *out = NULL;
        rc = ts_vtu_array(c->r, name, out, &n, &nc, c->err);
        free(*out);
        *out = NULL;
        return rc == TS_VTU_ENOMEM ? oom(c) : refuse(c, "DataArray '%s' cannot be decoded", name);
    }
    if (nc != ncomp || (n_expected && n != n_expected)) {
        free(*out);
        *out = NULL;
        if (nc != ncomp) return refuse(c, "DataArray '%s' has %d components per tuple, expected %d", name, nc, ncomp);
        return refuse(c, "DataArray '%s' has %zu tuples, expected %zu (%s)", name, n, n_expected, what);
    }
    if (n_out) *n_out = n;
    return TS_RESTORE_OK;
}

/* Text of element (malloc'ed) or ABSENT. */
static int get_text(const rctx *c, const char *element, char **text)
{
    int rc = ts_vtu_text(c->r, element, text, NULL);
    if (rc == TS_VTU_ENOTFOUND) return ABSENT;
    if (rc != TS_VTU_OK) return oom(c);
    return TS_RESTORE_OK;
}

static int get_attribute(const rctx *c, const char *element, const char *attr, char **value)
{
    int rc = ts_vtu_attribute(c->r, element, attr, value, NULL);
    if (rc == TS_VTU_ENOTFOUND) return ABSENT;
    if (rc != TS_VTU_OK) return oom(c);
    return TS_RESTORE_OK;
}

/* A whole string (blanks around allowed) as a finite real / an integer. */
static bool parse_real(const char *s, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    if (end == s || errno == ERANGE) return false;
    while (*end == ' ' || *end == '\n' || *end == '\t' || *end == '\r') end++;
    return !*end && isfinite(*x);
}

static bool parse_long(const char *s, long *x)
{
    char *end;
    errno = 0;
    *x = strtol(s, &end, 10);
    if (end == s || errno == ERANGE) return false;
    while (*end == ' ' || *end == '\n' || *end == '\t' || *end == '\r') end++;
    return !*end;
}

/* Length of the item at s (up to the next blank), for messages. */
static int item_len(const char *s)
{
    size_t n = strcspn(s, " \n\t\r");
    return n > 40 ? 40 : (int)n;
}

/* Whitespace-separated integers of text into out[0..max). Returns how many, or -1 if an item is not an
 * integer in [lo, hi) (*bad: its position, *bad_item: where it starts), or -2 if there are more than
 * max. */
static long parse_ints(const char *text, long lo, long hi, int32_t *out, long max, long *bad,
                       const char **bad_item)
{
    const char *s = text;
    long n = 0;
    for (;;) {
        while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r') s++;
        if (!*s) return n;
        char *end;
        errno = 0;
        long x = strtol(s, &end, 10);
        if (end == s || (*end && !strchr(" \n\t\r", *end)) || errno == ERANGE || x < lo || x >= hi) {
            *bad = n;
            *bad_item = s;
            return -1;
        }
        if (n >= max) return -2;
        out[n++] = (int32_t)x;
        s = end;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Positions and cells */

static int read_points(rctx *c, const ts_params *p)
{
    double *x = NULL;
    size_t n = 0;
    int rc = get_array(c, "Points", 0, 3, true, "the vertex positions", &x, &n);
    if (rc) return rc;
    if (n < 4 || n > (size_t)(INT32_MAX / 3)) {
        free(x);
        return refuse(c, "the Points array holds %zu points; a closed triangulated surface needs 4 to %d", n,
                      INT32_MAX / 3);
    }
    const int32_t nv = (int32_t)n;
    /* The field's <trisurf nvtx npoly>: polymers and filaments add points after the membrane. */
    char *s = NULL;
    rc = get_attribute(c, "trisurf", "npoly", &s);
    if (rc == TS_RESTORE_OK) {
        long np;
        bool ok = parse_long(s, &np);
        if (!ok || np != 0) {
            rc = refuse(c, "<trisurf npoly=\"%s\">: polymers are not supported", s);
            free(s);
            free(x);
            return rc;
        }
    } else if (rc != ABSENT) {
        free(x);
        return rc;
    }
    free(s);
    s = NULL;
    static const struct {
        const char *element, *attr;
    } counts[] = {{"trisurf", "nvtx"}, {"Piece", "NumberOfPoints"}};
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        rc = get_attribute(c, counts[k].element, counts[k].attr, &s);
        if (rc == ABSENT) continue;
        if (rc) {
            free(x);
            return rc;
        }
        long cnt;
        if (!parse_long(s, &cnt) || cnt != (long)nv) {
            rc = refuse(c, "<%s %s=\"%s\"> disagrees with the %d points of the Points array (only membrane "
                           "vertices are supported)",
                        counts[k].element, counts[k].attr, s, nv);
            free(s);
            free(x);
            return rc;
        }
        free(s);
        s = NULL;
    }
    for (size_t i = 0; i < 3 * n; i++) {
        if (!isfinite(x[i])) {
            free(x);
            return refuse(c, "Points: vertex %zu has a non-finite coordinate", i / 3);
        }
    }
    if (ts_vesicle_alloc(c->v, p, nv) != 0) {
        free(x);
        return oom(c);
    }
    c->nv = nv;
    memcpy(&c->v->m.x[0][0], x, 3 * n * sizeof(double));
    free(x);
    return TS_RESTORE_OK;
}

/* Bonds from the line cells, triangles from the triangle cells, in file order. */
static int read_cells(rctx *c)
{
    ts_mesh *m = &c->v->m;
    double *conn = NULL, *off = NULL, *types = NULL;
    size_t nconn = 0, ncells = 0, ntypes = 0;
    int rc = get_array(c, "connectivity", 0, 1, true, "the cells: bonds and triangles", &conn, &nconn);
    if (!rc) rc = get_array(c, "offsets", 0, 1, true, "the cells: bonds and triangles", &off, &ncells);
    if (!rc) rc = get_array(c, "types", ncells, 1, true, "the cell types, one per offset", &types, &ntypes);
    if (rc) goto out;
    /* pass 0 counts, pass 1 stores */
    for (int pass = 0; pass < 2; pass++) {
        size_t prev = 0;
        int32_t nl = 0, nt = 0;
        for (size_t k = 0; k < ncells; k++) {
            int64_t o, type;
            if (!as_int(off[k], (double)prev + 1, (double)nconn, &o)) {
                rc = refuse(c, "DataArray 'offsets': cell %zu has offset %.17g (after %zu; %zu connectivity "
                               "entries)",
                            k, off[k], prev, nconn);
                goto out;
            }
            size_t len = (size_t)o - prev;
            if (!as_int(types[k], 0, 255, &type) || (type != 3 && type != 5) || (type == 3 && len != 2) ||
                (type == 5 && len != 3)) {
                rc = refuse(c, "cell %zu has VTK type %.17g and %zu points; only lines (3) of 2 points and "
                               "triangles (5) of 3 points are read",
                            k, types[k], len);
                goto out;
            }
            if (pass == 1) {
                int32_t idx[3] = {0, 0, 0};
                for (size_t q = 0; q < len; q++) {
                    int64_t vi;
                    if (!as_int(conn[prev + q], 0, (double)c->nv - 1, &vi)) {
                        rc = refuse(c, "DataArray 'connectivity': cell %zu refers to %.17g, not a vertex index "
                                       "in [0, %d)",
                                    k, conn[prev + q], c->nv);
                        goto out;
                    }
                    idx[q] = (int32_t)vi;
                }
                if (idx[0] == idx[1] || (len == 3 && (idx[1] == idx[2] || idx[0] == idx[2]))) {
                    rc = refuse(c, "cell %zu repeats a vertex", k);
                    goto out;
                }
                if (type == 3) {
                    m->bond[nl][0] = idx[0];
                    m->bond[nl][1] = idx[1];
                } else {
                    for (int q = 0; q < 3; q++) m->tri[nt][q] = idx[q];
                }
            }
            if (type == 3) nl++;
            else nt++;
            if (pass == 0 && (nl > m->nb || nt > m->nt)) break;
            prev = (size_t)o;
        }
        if (pass == 0 && (nl != m->nb || nt != m->nt)) {
            rc = refuse(c, "the Cells hold %s%d line cells and %s%d triangles; a closed triangulated surface "
                           "of N = %d vertices has 3(N-2) = %d bonds and 2(N-2) = %d triangles",
                        nl > m->nb ? "more than " : "", nl > m->nb ? m->nb : nl, nt > m->nt ? "more than " : "",
                        nt > m->nt ? m->nt : nt, c->nv, m->nb, m->nt);
            goto out;
        }
    }
out:
    free(conn);
    free(off);
    free(types);
    return rc;
}

/* The field's <tria> must list the triangles of Cells, in the same order. */
static int check_tria(rctx *c)
{
    char *text = NULL;
    int rc = get_text(c, "tria", &text);
    if (rc) return rc == ABSENT ? TS_RESTORE_OK : rc;
    ts_mesh *m = &c->v->m;
    int32_t *t = malloc(sizeof(int32_t) * (3 * (size_t)m->nt + 1));
    if (!t) {
        free(text);
        return oom(c);
    }
    long bad = 0;
    const char *item = NULL;
    long n = parse_ints(text, 0, c->nv, t, 3 * (long)m->nt, &bad, &item);
    if (n == -1)
        rc = refuse(c, "<tria>: item %ld, '%.*s', is not a vertex index in [0, %d)", bad, item_len(item), item,
                    c->nv);
    else if (n != 3 * (long)m->nt)
        rc = refuse(c, "<tria> lists %s%ld vertex indices, expected 3 per triangle, %ld", n < 0 ? "more than " : "",
                    n < 0 ? 3 * (long)m->nt : n, 3 * (long)m->nt);
    free(text);
    for (int32_t k = 0; !rc && k < m->nt; k++) {
        if (t[3 * k] != m->tri[k][0] || t[3 * k + 1] != m->tri[k][1] || t[3 * k + 2] != m->tri[k][2])
            rc = refuse(c, "<tria> triangle %d is (%d %d %d), but triangle %d of Cells is (%d %d %d)", k, t[3 * k],
                        t[3 * k + 1], t[3 * k + 2], k, m->tri[k][0], m->tri[k][1], m->tri[k][2]);
    }
    free(t);
    return rc;
}

/* ---------------------------------------------------------------------------------------------
 * Rings and stars */

/* Ours: ring_size and ring. ABSENT if the file has no ring_size. */
static int read_our_rings(rctx *c)
{
    ts_mesh *m = &c->v->m;
    double *rs = NULL, *ring = NULL;
    size_t nring = 0;
    int rc = get_array(c, "ring_size", (size_t)c->nv, 1, false, "the valence of each vertex", &rs, NULL);
    if (rc) return rc;
    size_t sum = 0;
    for (int32_t i = 0; i < c->nv; i++) {
        int64_t k;
        if (!as_int(rs[i], 1, TS_MAX_VALENCE, &k)) {
            rc = refuse(c, "DataArray 'ring_size': vertex %d has %.17g neighbours (1 to %d supported)", i, rs[i],
                        TS_MAX_VALENCE);
            goto out;
        }
        m->nn[i] = (int32_t)k;
        sum += (size_t)k;
    }
    rc = get_array(c, "ring", sum, 1, true, "the neighbours in cyclic order, one per ring_size slot", &ring, &nring);
    if (rc) goto out;
    size_t q = 0;
    for (int32_t i = 0; i < c->nv; i++) {
        for (int32_t j = 0; j < m->nn[i]; j++, q++) {
            int64_t u;
            if (!as_int(ring[q], 0, (double)c->nv - 1, &u)) {
                rc = refuse(c, "DataArray 'ring': entry %zu (vertex %d, slot %d) is %.17g, not a vertex index in "
                               "[0, %d)",
                            q, i, j, ring[q], c->nv);
                goto out;
            }
            m->ring[i][j] = (int32_t)u;
        }
    }
out:
    free(rs);
    free(ring);
    return rc;
}

typedef struct row_ctx {
    rctx *c;
    uint8_t *seen;
    const char *element;
} row_ctx;

/* idx attribute of a per-vertex row element (<vtxn>, <tristar>), each vertex at most once. */
static int row_index(row_ctx *x, const char *value, int32_t *idx)
{
    long i;
    if (!value) return refuse(x->c, "a <%s> element has no idx attribute", x->element);
    if (!parse_long(value, &i) || i < 0 || i >= x->c->nv)
        return refuse(x->c, "<%s idx=\"%s\">: not a vertex index in [0, %d)", x->element, value, x->c->nv);
    if (x->seen[i]++) return refuse(x->c, "two <%s idx=\"%ld\"> elements", x->element, i);
    *idx = (int32_t)i;
    return 0;
}

static int vtxn_row(void *ctx, const char *value, const char *text)
{
    row_ctx *x = ctx;
    ts_mesh *m = &x->c->v->m;
    int32_t i = 0;
    int rc = row_index(x, value, &i);
    if (rc) return rc;
    long bad = 0;
    const char *item = NULL;
    long n = parse_ints(text, 0, x->c->nv, m->ring[i], TS_MAX_VALENCE, &bad, &item);
    if (n == -1)
        return refuse(x->c, "<vtxn idx=\"%d\">: entry %ld, '%.*s', is not a vertex index in [0, %d)", i, bad,
                      item_len(item), item, x->c->nv);
    if (n == -2) return refuse(x->c, "<vtxn idx=\"%d\"> lists more than %d neighbours", i, TS_MAX_VALENCE);
    m->nn[i] = (int32_t)n;
    return 0;
}

/* Row-wise checks after all rows have been read. */
static int rows_complete(row_ctx *x, size_t count)
{
    for (int32_t i = 0; i < x->c->nv; i++)
        if (!x->seen[i])
            return refuse(x->c, "%zu <%s> elements but none for vertex %d", count, x->element, i);
    return 0;
}

/* The field's <vtxn idx="i"> rows. ABSENT if there are none. */
static int read_field_rings(rctx *c)
{
    row_ctx x = {c, calloc((size_t)c->nv, 1), "vtxn"};
    if (!x.seen) return oom(c);
    size_t count = 0;
    int rc = ts_vtu_each_element(c->r, "vtxn", "idx", vtxn_row, &x, &count, c->err);
    if (rc == TS_VTU_ENOMEM) rc = TS_RESTORE_ENOMEM;
    if (!rc) rc = count == 0 ? ABSENT : rows_complete(&x, count);
    free(x.seen);
    return rc;
}

/* Signed volume enclosed by the triangles (positive for the inward orientation of §2.2). */
static double triangle_volume(const ts_mesh *m)
{
    double vol = 0.0;
    for (int32_t t = 0; t < m->nt; t++) {
        const double *a = m->x[m->tri[t][0]], *b = m->x[m->tri[t][1]], *d = m->x[m->tri[t][2]];
        vol -= (a[0] * (b[1] * d[2] - b[2] * d[1]) + a[1] * (b[2] * d[0] - b[0] * d[2]) +
                a[2] * (b[0] * d[1] - b[1] * d[0])) /
               6.0;
    }
    return vol;
}

/* Stars from rings and triangles: slot j of vertex a is the triangle (a, ring[j], ring[j+1]). A ring
 * that runs the other way round all its triangles is reversed (keeping its first entry). Refused unless
 * the triangle corners and the ring slots correspond one to one. */
static int build_stars(rctx *c)
{
    ts_mesh *m = &c->v->m;
    int8_t *dir = calloc((size_t)c->nv, 1);
    int32_t *by = malloc(sizeof(int32_t) * (size_t)c->nv); /* the triangle that set dir */
    if (!dir || !by) {
        free(dir);
        free(by);
        return oom(c);
    }
    int rc = 0;
    for (int32_t t = 0; t < m->nt && !rc; t++) {
        for (int k = 0; k < 3 && !rc; k++) {
            int32_t a = m->tri[t][k], b = m->tri[t][(k + 1) % 3], d = m->tri[t][(k + 2) % 3];
            const int n = m->nn[a];
            int j = ts_mesh_ring_index(m, a, b);
            int8_t s = 0;
            if (j >= 0 && n >= 3) s = m->ring[a][(j + 1) % n] == d ? 1 : m->ring[a][(j + n - 1) % n] == d ? -1 : 0;
            if (s == 0)
                rc = refuse(c, "triangle %d (%d %d %d) is not a triangle of the rings: %d and %d are not consecutive "
                               "neighbours of vertex %d",
                            t, m->tri[t][0], m->tri[t][1], m->tri[t][2], b, d, a);
            else if (dir[a] && dir[a] != s)
                rc = refuse(c, "triangles %d (%d %d %d) and %d (%d %d %d) run in opposite directions round the ring "
                               "of vertex %d: the rings and the triangle list are inconsistent",
                            by[a], m->tri[by[a]][0], m->tri[by[a]][1], m->tri[by[a]][2], t, m->tri[t][0],
                            m->tri[t][1], m->tri[t][2], a);
            else if (!dir[a]) dir[a] = s, by[a] = t;
        }
    }
    int32_t reversed = 0;
    for (int32_t a = 0; a < c->nv && !rc; a++) {
        if (dir[a] >= 0) continue;
        const int n = m->nn[a];
        int32_t tmp[TS_MAX_VALENCE];
        for (int j = 0; j < n; j++) tmp[j] = m->ring[a][(n - j) % n];
        memcpy(m->ring[a], tmp, sizeof(int32_t) * (size_t)n);
        reversed++;
    }
    if (reversed)
        note(c, "%d neighbour rings ran against their triangles; reversed to the convention of "
                "reference-model.md §2.2",
             reversed);
    for (int32_t a = 0; a < c->nv && !rc; a++)
        for (int j = 0; j < m->nn[a]; j++) m->star[a][j] = -1;
    for (int32_t t = 0; t < m->nt && !rc; t++) {
        for (int k = 0; k < 3 && !rc; k++) {
            int32_t a = m->tri[t][k], b = m->tri[t][(k + 1) % 3];
            int j = ts_mesh_ring_index(m, a, b);
            if (m->star[a][j] >= 0)
                rc = refuse(c, "triangles %d and %d both fill slot %d of the ring of vertex %d (a repeated "
                               "triangle)",
                            m->star[a][j], t, j, a);
            else m->star[a][j] = t;
        }
    }
    for (int32_t a = 0; a < c->nv && !rc; a++)
        for (int j = 0; j < m->nn[a] && !rc; j++)
            if (m->star[a][j] < 0)
                rc = refuse(c, "no triangle (%d %d %d) for slot %d of the ring of vertex %d", a, m->ring[a][j],
                            m->ring[a][(j + 1) % m->nn[a]], j, a);
    free(dir);
    free(by);
    return rc;
}

/* Ours: the stored triangle_star must be the derived one, slot by slot. */
static int check_our_stars(rctx *c)
{
    ts_mesh *m = &c->v->m;
    size_t sum = 0;
    for (int32_t i = 0; i < c->nv; i++) sum += (size_t)m->nn[i];
    double *st = NULL;
    int rc = get_array(c, "triangle_star", sum, 1, false, "one triangle per ring slot", &st, NULL);
    if (rc) return rc == ABSENT ? TS_RESTORE_OK : rc;
    size_t q = 0;
    for (int32_t i = 0; i < c->nv && !rc; i++)
        for (int32_t j = 0; j < m->nn[i] && !rc; j++, q++)
            if (st[q] != (double)m->star[i][j])
                rc = refuse(c, "DataArray 'triangle_star': slot %d of vertex %d is %.17g, but the triangle "
                               "(%d %d %d) is %d",
                            j, i, st[q], i, m->ring[i][j], m->ring[i][(j + 1) % m->nn[i]], m->star[i][j]);
    free(st);
    return rc;
}

static int tristar_row(void *ctx, const char *value, const char *text)
{
    row_ctx *x = ctx;
    const ts_mesh *m = &x->c->v->m;
    int32_t i = 0;
    int rc = row_index(x, value, &i);
    if (rc) return rc;
    int32_t t[TS_MAX_VALENCE];
    long bad = 0;
    const char *item = NULL;
    long n = parse_ints(text, 0, m->nt, t, TS_MAX_VALENCE, &bad, &item);
    if (n == -1)
        return refuse(x->c, "<tristar idx=\"%d\">: entry %ld, '%.*s', is not a triangle index in [0, %d)", i, bad,
                      item_len(item), item, m->nt);
    bool same = n == m->nn[i];
    for (long k = 0; same && k < n; k++) {
        bool in_star = false, in_row = false;
        for (int j = 0; j < m->nn[i]; j++) in_star |= m->star[i][j] == t[k];
        for (long q = 0; q < n; q++) in_row |= t[q] == m->star[i][k];
        same = in_star && in_row;
    }
    if (!same)
        return refuse(x->c, "<tristar idx=\"%d\"> does not list the %d triangles of vertex %d in <tria> and its "
                            "<vtxn>",
                      i, m->nn[i], i);
    return 0;
}

/* The field's <tristar idx="i"> rows (in no particular order) must hold the derived stars as sets. */
static int check_field_stars(rctx *c)
{
    row_ctx x = {c, calloc((size_t)c->nv, 1), "tristar"};
    if (!x.seen) return oom(c);
    size_t count = 0;
    int rc = ts_vtu_each_element(c->r, "tristar", "idx", tristar_row, &x, &count, c->err);
    if (rc == TS_VTU_ENOMEM) rc = TS_RESTORE_ENOMEM;
    if (!rc && count > 0) rc = rows_complete(&x, count);
    free(x.seen);
    return rc;
}

/* Whether the triangles m->tri run against the rings m->ring (inward convention: slot j of vertex a is
 * the triangle (a, ring[j], ring[j+1])): a majority over every corner whose next vertex is in the ring. */
static bool rings_say_outward(const ts_mesh *m)
{
    int64_t in = 0, out = 0;
    for (int32_t t = 0; t < m->nt; t++)
        for (int k = 0; k < 3; k++) {
            const int32_t a = m->tri[t][k], b = m->tri[t][(k + 1) % 3], d = m->tri[t][(k + 2) % 3];
            const int n = m->nn[a];
            const int j = n >= 3 ? ts_mesh_ring_index(m, a, b) : -1;
            if (j < 0) continue;
            in += m->ring[a][(j + 1) % n] == d;
            out += m->ring[a][(j + n - 1) % n] == d;
        }
    return out > in;
}

static int read_topology(rctx *c)
{
    ts_mesh *m = &c->v->m;
    /* our snapshots since winding="outward" write the triangles (a, c, b) of the inward mesh (a, b, c),
     * for ParaView; older ones, and the field's, write them inward */
    char *winding = NULL;
    int wrc = get_attribute(c, "trisurf", "winding", &winding);
    if (wrc != TS_RESTORE_OK && wrc != ABSENT) return wrc;
    const bool declared_out = winding && strcmp(winding, "outward") == 0;
    if (winding && !declared_out && strcmp(winding, "inward") != 0) {
        wrc = refuse(c, "<trisurf winding=\"%.40s\">: expected \"outward\" or \"inward\"", winding);
        free(winding);
        return wrc;
    }
    c->omits = winding != NULL;
    free(winding);
    /* Which way the triangles run: in our files (rings stored) by the rings, which follow the inward
     * convention, a vote over every triangle corner; otherwise (the field's files, VTK re-saves) by the
     * sign of the enclosed volume. The volume is no guide on a crumpled mesh whose triangles intersect:
     * a run with dmax 10, stepsize 1 and xk0 0.01 wrote a snapshot whose outward triangles enclose a
     * negative volume, and judged by it the restore refused the run's own snapshot. */
    int rc = read_our_rings(c);
    bool ours = rc == TS_RESTORE_OK;
    const bool outward = ours ? rings_say_outward(m) : triangle_volume(m) < 0.0;
    if (outward) {
        for (int32_t t = 0; t < m->nt; t++) {
            int32_t s = m->tri[t][1];
            m->tri[t][1] = m->tri[t][2];
            m->tri[t][2] = s;
        }
    }
    if (outward != declared_out)
        note(c, "the triangles were oriented %s%s; %s", outward ? "outwards" : "inwards",
             declared_out ? " although <trisurf winding=\"outward\"> says otherwise" : "",
             outward ? "reversed to the inward convention of reference-model.md §2.2" : "taken as they are");
    if (rc == ABSENT) rc = read_field_rings(c);
    if (rc == ABSENT) {
        /* neither: rings and stars from the triangles; the bonds must be their edges */
        int32_t (*bonds)[2] = malloc(sizeof *bonds * (size_t)m->nb);
        if (!bonds) return oom(c);
        memcpy(bonds, m->bond, sizeof *bonds * (size_t)m->nb);
        if (ts_mesh_topology_from_triangles(m) != 0)
            rc = refuse(c, "no rings (ring_size/ring or <vtxn>), and the triangles of Cells do not form a closed "
                           "oriented surface with at most %d neighbours per vertex",
                        TS_MAX_VALENCE);
        else if (memcmp(bonds, m->bond, sizeof *bonds * (size_t)m->nb) != 0)
            rc = refuse(c, "the line cells are not the edges of the triangles (a missing or repeated bond)");
        else rc = TS_RESTORE_OK;
        free(bonds);
        return rc;
    }
    if (rc) return rc;
    for (int32_t i = 0; i < c->nv; i++)
        if (m->nn[i] < TS_MIN_VALENCE || m->nn[i] > TS_MAX_VALENCE)
            return refuse(c, "vertex %d has %d neighbours; valences %d to %d are supported", i, m->nn[i],
                          TS_MIN_VALENCE, TS_MAX_VALENCE);
    rc = build_stars(c);
    if (!rc) rc = ours ? check_our_stars(c) : check_field_stars(c);
    return rc;
}

/* ---------------------------------------------------------------------------------------------
 * Point data and species */

static bool same_kind(const ts_vesicle *v, int32_t i, uint8_t type, double c0, double w, double f, double kappa)
{
    return v->type[i] == type && v->vr[i].c0 == c0 && v->w[i] == w && v->f[i] == f && v->vr[i].kappa == kappa;
}

/* No species array: species 0 for the bare type 4, else one species per distinct (type, c0, w, f,
 * kappa), numbered 1, 2, ... in order of first appearance. A new species that matches a species of the
 * tape (same five values) is that species' entry; otherwise it copies the tape's species 1 (species 0
 * if there is none) for the per-species settings (force model, Vicsek, inhibitor) and takes the five
 * values, kappa2 and adhesion (if the file has adhesion_strength) from its first vertex. The binding
 * table follows the matches. */
static int derive_species(rctx *c, bool have_kappa2, bool have_adw)
{
    ts_vesicle *v = c->v;
    const ts_params tape = v->p; /* the tape's table (legacy keys already expanded) */
    int ns = 1;
    int32_t first[TS_MAX_SPECIES] = {0};
    int match[TS_MAX_SPECIES];
    match[0] = 0;
    for (int32_t i = 0; i < c->nv; i++) {
        if (v->type[i] == TS_TYPE_BARE) {
            v->species[i] = 0;
            continue;
        }
        int k = 1;
        while (k < ns && !same_kind(v, i, v->type[first[k]], v->vr[first[k]].c0, v->w[first[k]], v->f[first[k]],
                                    v->vr[first[k]].kappa))
            k++;
        if (k == ns) {
            if (ns == TS_MAX_SPECIES)
                return refuse(c, "no 'species' array, and vertex %d would need species %d (one per distinct "
                                 "type, c0, w, f, kappa besides the bare type 4); at most %d species are supported",
                              i, ns, TS_MAX_SPECIES);
            first[ns++] = i;
        }
        v->species[i] = (uint8_t)k;
    }
    for (int k = 1; k < ns; k++) {
        const int32_t i = first[k];
        match[k] = -1;
        for (int s = 1; s < tape.nspecies && match[k] < 0; s++) {
            const ts_species *sp = &tape.species[s];
            if (same_kind(v, i, sp->type, sp->c0, sp->w, sp->f, sp->kappa)) match[k] = s;
        }
        ts_species sp = tape.species[match[k] >= 0 ? match[k] : tape.nspecies > 1 ? 1 : 0];
        if (match[k] < 0) {
            snprintf(sp.name, sizeof sp.name, "vtu%d", k);
            sp.type = v->type[i];
            sp.c0 = v->vr[i].c0;
            sp.w = v->w[i];
            sp.f = v->f[i];
            sp.kappa = v->vr[i].kappa;
            if (have_kappa2) sp.kappa2 = v->kappa2[i];
            if (have_adw) sp.adhesion = v->adw[i];
        }
        v->p.species[k] = sp;
    }
    for (int k = ns; k < TS_MAX_SPECIES; k++) memset(&v->p.species[k], 0, sizeof v->p.species[k]);
    for (int k = 0; k < TS_MAX_SPECIES; k++)
        for (int l = 0; l < TS_MAX_SPECIES; l++)
            v->p.bind_table[k][l] =
                k < ns && l < ns && match[k] >= 0 && match[l] >= 0 ? tape.bind_table[match[k]][match[l]] : 0.0;
    v->p.nspecies = ns;
    int count[TS_MAX_SPECIES] = {0};
    for (int32_t i = 0; i < c->nv; i++) count[v->species[i]]++;
    for (int k = 1; k < ns; k++) {
        const ts_species *sp = &v->p.species[k];
        note(c, "species %d (%s the tape's species %d '%s'): %d vert%s of type %u, c0 %g, w %g, f %g, kappa %g", k,
             match[k] >= 0 ? "is" : "new; settings from", match[k] >= 0 ? match[k] : tape.nspecies > 1 ? 1 : 0,
             tape.species[match[k] >= 0 ? match[k] : tape.nspecies > 1 ? 1 : 0].name, count[k],
             count[k] == 1 ? "ex" : "ices", (unsigned)sp->type,
             sp->c0, sp->w, sp->f, sp->kappa);
    }
    return TS_RESTORE_OK;
}

static int read_point_data(rctx *c)
{
    ts_vesicle *v = c->v;
    const size_t nv = (size_t)c->nv;
    double *a = NULL;
    /* type: required; the field's ghosts (signed char -128 printed unsigned) are refused */
    int rc = get_array(c, "type", nv, 1, true, "the type bits of each vertex", &a, NULL);
    if (rc) return rc;
    for (size_t i = 0; i < nv && !rc; i++) {
        int64_t t;
        if (a[i] == FIELD_GHOST_TYPE || a[i] == -128.0)
            rc = refuse(c, "DataArray 'type': vertex %zu is a ghost (type %.0f, the field's -128); ghost vertices "
                           "are not supported",
                        i, a[i]);
        else if (!as_int(a[i], 0, 127, &t))
            rc = refuse(c, "DataArray 'type': vertex %zu has type %.17g, not an integer in [0, 127]", i, a[i]);
        else v->type[i] = (uint8_t)t;
    }
    free(a);
    if (rc) return rc;

    /* Our writer leaves out direct_force when no species has a force and adhesion_strength when
     * adhesion is off. Then f is 0 (what the omission means) and ad_w (unused) the vertex's species'
     * value, from the file's species array, or from the derived table without one. */
    double *sp = NULL;
    rc = get_array(c, "species", nv, 1, false, NULL, &sp, NULL);
    if (rc && rc != ABSENT) return rc;
    const bool have_species = rc == TS_RESTORE_OK;
    rc = TS_RESTORE_OK;

    const size_t rec = TS_VREC_STRIDE;
    const struct {
        const char *name;
        double *dst;
        size_t stride; /* 1: an array; rec: a field of the vertex records */
        bool required;
        bool omissible; /* our writer leaves it out when the tape does not use it */
        const char *what;
    } reals[] = {
        {"spontaneous_curvature", &v->vr[0].c0, rec, true, false, "c0 of each vertex"},
        {"bonding_strength", v->w, 1, true, false, "w of each vertex"},
        {"direct_force", v->f, 1, true, true, "the active force f of each vertex"},
        {"adhesion_strength", v->adw, 1, true, true, "ad_w of each vertex"},
        {"bending_modulus", &v->vr[0].kappa, rec, true, false, "kappa of each vertex"},
        {"second_bending_modulus", v->kappa2, 1, false, false, NULL},
    };
    bool have_kappa2 = false, have_f = true, have_adw = true;
    for (size_t k = 0; k < sizeof reals / sizeof reals[0] && !rc; k++) {
        const bool required = reals[k].required && !(c->omits && reals[k].omissible);
        rc = get_array(c, reals[k].name, nv, 1, required, reals[k].what, &a, NULL);
        if (rc == ABSENT) {
            rc = TS_RESTORE_OK;
            if (reals[k].dst == v->f) have_f = false;
            if (reals[k].dst == v->adw) have_adw = false;
            continue;
        }
        if (rc) break;
        for (size_t i = 0; i < nv && !rc; i++) {
            if (!isfinite(a[i])) rc = refuse(c, "DataArray '%s': vertex %zu has a non-finite value", reals[k].name, i);
            reals[k].dst[i * reals[k].stride] = a[i];
        }
        free(a);
        if (reals[k].dst == v->kappa2) have_kappa2 = true;
    }
    if (rc) {
        free(sp);
        return rc;
    }

    if (!have_f)
        for (size_t i = 0; i < nv; i++) v->f[i] = 0.0;
    if (!have_species) {
        rc = derive_species(c, have_kappa2, have_adw);
    } else {
        for (size_t i = 0; i < nv && !rc; i++) {
            int64_t s;
            if (!as_int(sp[i], 0, v->p.nspecies - 1, &s))
                rc = refuse(c, "DataArray 'species': vertex %zu has species %.17g, but the tape defines species 0 to "
                               "%d",
                            i, sp[i], v->p.nspecies - 1);
            else v->species[i] = (uint8_t)s;
        }
        free(sp);
    }
    if (rc) return rc;
    if (!have_adw)
        for (size_t i = 0; i < nv; i++) v->adw[i] = v->p.species[v->species[i]].adhesion;
    for (int s = 0; s < TS_MAX_SPECIES; s++) v->p.species_count[s] = 0;
    for (size_t i = 0; i < nv; i++)
        if (v->species[i] > 0) v->p.species_count[v->species[i]]++;
    if (!have_kappa2)
        for (size_t i = 0; i < nv; i++) v->kappa2[i] = v->p.species[v->species[i]].kappa2;
    int bad = -1;
    const char *why = ts_params_check_species(&v->p, &bad);
    if (why) return refuse(c, "the species table (tape and file) is not usable: %s (species %d)", why, bad);
    return TS_RESTORE_OK;
}

/* force (fdir): optional; ABSENT means "compute as at creation" after the refresh. */
static int read_force(rctx *c)
{
    double *a = NULL;
    int rc = get_array(c, "force", (size_t)c->nv, 3, false, NULL, &a, NULL);
    if (rc) return rc;
    for (size_t i = 0; i < 3 * (size_t)c->nv && !rc; i++)
        if (!isfinite(a[i])) rc = refuse(c, "DataArray 'force': vertex %zu has a non-finite component", i / 3);
    if (!rc) memcpy(&c->v->fdir[0][0], a, 3 * (size_t)c->nv * sizeof(double));
    free(a);
    return rc;
}

/* A real-valued element such as <constant_volume>: ABSENT, or a finite number in *x. */
static int read_real_element(rctx *c, const char *element, double *x)
{
    char *text = NULL;
    int rc = get_text(c, element, &text);
    if (rc) return rc;
    if (!parse_real(text, x)) rc = refuse(c, "<%s> is not a finite number: '%.40s'", element, text);
    free(text);
    return rc;
}

/* ---------------------------------------------------------------------------------------------
 * Hard constraints of the recomputed state */

static int check_constraints(rctx *c)
{
    const ts_vesicle *v = c->v;
    const ts_mesh *m = &v->m;
    const double lo = 1.0 - TS_RESTORE_LENGTH_SLACK;
    const double hi = v->p.dmax * v->p.dmax * (1.0 + TS_RESTORE_LENGTH_SLACK);
    for (int32_t i = 0; i < m->nv; i++) {
        if (!ts_spatial_any_within(&v->grid, (const double (*)[3])m->x, m->x[i], i, lo)) continue;
        for (int32_t j = 0; j < m->nv; j++) {
            const double *p = m->x[i], *q = m->x[j];
            double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
            if (j != i && d2 <= lo)
                return refuse(c, "vertices %d and %d are %.17g apart, closer than 1 (self-avoidance)", i, j, sqrt(d2));
        }
    }
    for (int32_t b = 0; b < m->nb; b++) {
        const double *p = m->x[m->bond[b][0]], *q = m->x[m->bond[b][1]];
        double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
        if (!(d2 >= lo && d2 <= hi))
            return refuse(c, "bond %d (vertices %d and %d) has length %.17g, outside [1, dmax = %g]", b, m->bond[b][0],
                          m->bond[b][1], sqrt(d2), v->p.dmax);
    }
    for (int32_t i = 0; i < m->nv; i++)
        if (ts_energy_below_floor(v, m->x[i]))
            return refuse(c, "vertex %d (z = %.17g) is beyond the adhesion substrate of the tape", i, m->x[i][2]);
    ts_energy e;
    ts_energy_sum(v, &e);
    if (!isfinite(e.total))
        return refuse(c, "the energy of the restored state is not finite (bending %g, binding %g, stretching %g; "
                         "degenerate triangles?)",
                      e.bending, e.binding, e.stretching);
    return TS_RESTORE_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The whole restore */

static int restore(rctx *c, const ts_params *p, long *iteration_out)
{
    ts_vesicle *v = c->v;
    int rc = read_points(c, p);
    if (rc) return rc;
    /* the file's N wins over the tape's nshell */
    int n = 1;
    while (5L * n * n + 2 < (long)c->nv) n++;
    if (5L * n * n + 2 == (long)c->nv) {
        if (p->nshell != n)
            note(c, "the file holds N = %d vertices (nshell %d); the tape's nshell = %d is not used", c->nv, n,
                 p->nshell);
        v->p.nshell = n;
    } else {
        note(c, "the file holds N = %d vertices, not 5 nshell^2 + 2; the tape's nshell = %d is not used", c->nv,
             p->nshell);
    }
    if ((rc = read_cells(c)) != 0) return rc;
    if ((rc = check_tria(c)) != 0) return rc;
    if ((rc = read_topology(c)) != 0) return rc;
    const char *why = NULL;
    if (ts_mesh_validate(&v->m, &why) != 0) return refuse(c, "the mesh is not valid: %s", why);
    if ((rc = read_point_data(c)) != 0) return rc;
    rc = read_force(c);
    const bool have_force = rc == TS_RESTORE_OK;
    if (rc && rc != ABSENT) return rc;

    double V0 = 0.0, A0 = 0.0, a0 = v->stretch_a0;
    rc = read_real_element(c, "constant_volume", &V0);
    if (rc && rc != ABSENT) return rc;
    rc = read_real_element(c, "constant_area", &A0);
    if (rc && rc != ABSENT) return rc;
    rc = read_real_element(c, "stretch_a0", &a0);
    if (rc && rc != ABSENT) return rc;
    if (!(a0 > 0.0)) return refuse(c, "<stretch_a0> is %.17g, not positive", a0);
    v->stretch_a0 = a0;

    if (ts_vesicle_refresh(v) != 0) return oom(c);
    if (!have_force) {
        /* as at creation (ts_vesicle_create): directions from the fresh caches, then refresh again */
        for (int32_t i = 0; i < c->nv; i++) {
            double d[3];
            if (ts_energy_force_direction(v, i, d)) v->fdir[i][0] = d[0], v->fdir[i][1] = d[1], v->fdir[i][2] = d[2];
        }
        if (ts_vesicle_refresh(v) != 0) return oom(c);
    }
    /* targets: the stored V0 and A0 (reference-model §4.5: values below 1e-6 mean "current"), with the
     * tolerances of ts_vesicle_set_targets computed from them */
    const double vol = v->volume, area = v->total_area;
    if (V0 >= 1e-6) v->volume = V0;
    if (A0 >= 1e-6) v->total_area = A0;
    ts_vesicle_set_targets(v);
    v->volume = vol;
    v->total_area = area;

    if ((rc = check_constraints(c)) != 0) return rc;

    char *s = NULL;
    rc = get_attribute(c, "trisurf", "iteration", &s);
    if (rc == TS_RESTORE_OK) {
        long it;
        if (!parse_long(s, &it)) rc = refuse(c, "<trisurf iteration=\"%s\"> is not an iteration number", s);
        else if (iteration_out) *iteration_out = it;
        free(s);
    } else if (rc == ABSENT) {
        rc = TS_RESTORE_OK;
    }
    return rc;
}

int ts_restore_vtu(const char *path, const ts_params *p, ts_vesicle *v, long *iteration_out, FILE *err)
{
    memset(v, 0, sizeof *v);
    if (iteration_out) *iteration_out = -1;
    rctx c = {.path = path, .err = err, .v = v};
    bool io_error = false; /* the file is read once (a pipe works): "cannot read" is 1, "not XML" 3 */
    int rc = ts_vtu_open_ex(&c.r, path, &io_error, err); /* prints "not a well-formed XML file" and the like */
    if (rc) return rc == TS_VTU_ENOMEM ? TS_RESTORE_ENOMEM : io_error ? TS_RESTORE_EIO : TS_RESTORE_EREFUSED;
    long it = -1;
    rc = restore(&c, p, &it);
    ts_vtu_close(c.r);
    if (rc) {
        if (c.nv) ts_vesicle_free(v);
        memset(v, 0, sizeof *v);
        return rc;
    }
    if (iteration_out) *iteration_out = it;
    return TS_RESTORE_OK;
}

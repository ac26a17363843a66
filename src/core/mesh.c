/* SPDX-License-Identifier: GPL-3.0-or-later
 * mesh: the initial bipyramid, topology reconstruction from triangles and the validator. */
#include "mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ts_mesh_alloc(ts_mesh *m, int32_t nv)
{
    memset(m, 0, sizeof *m);
    if (nv < 4) return -1;
    m->nv = nv;
    m->nb = 3 * (nv - 2);
    m->nt = 2 * (nv - 2);
    m->x = calloc((size_t)nv, sizeof *m->x);
    m->nn = calloc((size_t)nv, sizeof *m->nn);
    m->ring = calloc((size_t)nv, sizeof *m->ring);
    m->star = calloc((size_t)nv, sizeof *m->star);
    m->bond = calloc((size_t)m->nb, sizeof *m->bond);
    m->tri = calloc((size_t)m->nt, sizeof *m->tri);
    if (!m->x || !m->nn || !m->ring || !m->star || !m->bond || !m->tri) {
        ts_mesh_free(m);
        return -1;
    }
    return 0;
}

void ts_mesh_free(ts_mesh *m)
{
    if (!m) return;
    free(m->x);
    free(m->nn);
    free(m->ring);
    free(m->star);
    free(m->bond);
    free(m->tri);
    memset(m, 0, sizeof *m);
}

/* Sort the neighbours of v so that consecutive (a, b) satisfy (a - v) x (b - v) . out < 0, i.e. the
 * ring runs clockwise seen from outside; out is the outward direction (here the position itself,
 * since the bipyramid is star-shaped about the origin). Then rotate so the ring starts at its
 * lowest-index neighbour, as the reference does. */
static void sort_ring(ts_mesh *m, int32_t v)
{
    const double *p = m->x[v];
    double len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    double n[3] = {p[0] / len, p[1] / len, p[2] / len};
    /* tangent basis e1, e2 with e1 x e2 = n */
    double a[3] = {1, 0, 0};
    if (fabs(n[0]) > 0.9) a[0] = 0, a[1] = 1;
    double d = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
    double e1[3] = {a[0] - d * n[0], a[1] - d * n[1], a[2] - d * n[2]};
    double l1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (int k = 0; k < 3; k++) e1[k] /= l1;
    double e2[3] = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]};
    int nn = m->nn[v];
    double ang[TS_MAX_VALENCE];
    for (int j = 0; j < nn; j++) {
        const double *q = m->x[m->ring[v][j]];
        double r[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        /* negative angle: decreasing angle about the outward normal = clockwise from outside */
        ang[j] = -atan2(r[0] * e2[0] + r[1] * e2[1] + r[2] * e2[2], r[0] * e1[0] + r[1] * e1[1] + r[2] * e1[2]);
    }
    for (int i = 1; i < nn; i++) { /* insertion sort by angle */
        double ka = ang[i];
        int32_t kv = m->ring[v][i];
        int j = i - 1;
        while (j >= 0 && ang[j] > ka) {
            ang[j + 1] = ang[j];
            m->ring[v][j + 1] = m->ring[v][j];
            j--;
        }
        ang[j + 1] = ka;
        m->ring[v][j + 1] = kv;
    }
    int lo = 0;
    for (int j = 1; j < nn; j++)
        if (m->ring[v][j] < m->ring[v][lo]) lo = j;
    int32_t tmp[TS_MAX_VALENCE];
    for (int j = 0; j < nn; j++) tmp[j] = m->ring[v][(j + lo) % nn];
    memcpy(m->ring[v], tmp, sizeof(int32_t) * (size_t)nn);
}

/* Bonds in the reference's order, triangles from their lowest-index vertex, stars aligned with rings. */
static int build_bonds_triangles(ts_mesh *m)
{
    int32_t nb = 0, nt = 0;
    for (int32_t v = 0; v < m->nv; v++) {
        int nn = m->nn[v];
        for (int j = 0; j < nn; j++) {
            int32_t u = m->ring[v][j], w = m->ring[v][(j + 1) % nn];
            if (u > v) {
                if (nb >= m->nb) return -1;
                m->bond[nb][0] = v;
                m->bond[nb][1] = u;
                nb++;
            }
            if (u > v && w > v) {
                if (nt >= m->nt) return -1;
                m->tri[nt][0] = v;
                m->tri[nt][1] = u;
                m->tri[nt][2] = w;
                nt++;
            }
        }
    }
    if (nb != m->nb || nt != m->nt) return -1;
    for (int32_t t = 0; t < m->nt; t++) {
        for (int c = 0; c < 3; c++) {
            int32_t a = m->tri[t][c], b = m->tri[t][(c + 1) % 3], d = m->tri[t][(c + 2) % 3];
            int j = ts_mesh_ring_index(m, a, b);
            if (j < 0 || m->ring[a][(j + 1) % m->nn[a]] != d) return -1;
            m->star[a][j] = t;
        }
    }
    return 0;
}

int ts_mesh_bipyramid(ts_mesh *m, int nshell)
{
    const int n = nshell;
    if (n < 1) return -1;
    const int32_t nv = 5 * n * n + 2;
    if (ts_mesh_alloc(m, nv) != 0) return -1;
    const double a = TS_BIPYRAMID_EDGE;
    const double pi = 3.14159265358979323846;
    const double xl0 = a / (2.0 * sin(pi / 5.0));
    const double z0 = sqrt(a * a - xl0 * xl0);

    m->x[0][0] = 0;
    m->x[0][1] = 0;
    m->x[0][2] = n * z0;
    for (int i = 1; i <= n; i++) {
        int32_t s = 1 + 5 * i * (i - 1) / 2;
        double r = i * xl0, z = z0 * (n - i);
        for (int k = 0; k < 5; k++) {
            double c0x = r * sin(2 * pi * k / 5), c0y = r * cos(2 * pi * k / 5);
            double c1x = r * sin(2 * pi * ((k + 1) % 5) / 5), c1y = r * cos(2 * pi * ((k + 1) % 5) / 5);
            for (int j = 0; j < i; j++) {
                int32_t idx = s + k * i + j;
                double t = (double)j / i;
                m->x[idx][0] = c0x + t * (c1x - c0x);
                m->x[idx][1] = c0y + t * (c1y - c0y);
                m->x[idx][2] = z;
            }
        }
    }
    for (int32_t idx = 1 + 5 * n * (n + 1) / 2; idx < nv; idx++) {
        int32_t mir = nv - 1 - idx;
        m->x[idx][0] = m->x[mir][0];
        m->x[idx][1] = m->x[mir][1];
        m->x[idx][2] = -m->x[mir][2];
    }

    /* Neighbours: pairs at distance a. Only vertices in the same or adjacent layers can qualify; the
     * layer of a vertex is its ring number from the top (0 .. 2n), so the search is O(N sqrt N). */
    int32_t *layer_start = malloc(sizeof(int32_t) * (size_t)(2 * n + 2));
    if (!layer_start) {
        ts_mesh_free(m);
        return -1;
    }
    layer_start[0] = 0;
    for (int L = 1; L <= n; L++) layer_start[L] = 1 + 5 * L * (L - 1) / 2;
    /* bottom layers: layer 2n - i holds the mirror of ring i; in index order they come after the top */
    for (int L = n + 1; L <= 2 * n; L++) {
        int i = 2 * n - L; /* mirrored ring (ring 0 = apex) */
        /* mirror of ring i occupies indices nv-1-(end of ring i) .. nv-1-(start of ring i) */
        int32_t end_i = (i == 0) ? 0 : 1 + 5 * i * (i - 1) / 2 + 5 * i - 1;
        layer_start[L] = nv - 1 - end_i;
    }
    layer_start[2 * n + 1] = nv;
    const double lo = 0.001, hi = a * a + 0.001;
    int fail = 0;
    for (int L = 0; L <= 2 * n && !fail; L++) {
        int Lhi = L + 1 <= 2 * n ? L + 1 : 2 * n;
        for (int32_t v = layer_start[L]; v < layer_start[L + 1] && !fail; v++) {
            for (int32_t u = v + 1; u < layer_start[Lhi + 1]; u++) {
                double dx = m->x[u][0] - m->x[v][0], dy = m->x[u][1] - m->x[v][1],
                       dz = m->x[u][2] - m->x[v][2];
                double d2 = dx * dx + dy * dy + dz * dz;
                if (d2 > lo && d2 < hi) {
                    if (m->nn[v] >= TS_MAX_VALENCE || m->nn[u] >= TS_MAX_VALENCE) {
                        fail = 1;
                        break;
                    }
                    m->ring[v][m->nn[v]++] = u;
                    m->ring[u][m->nn[u]++] = v;
                }
            }
        }
    }
    free(layer_start);
    if (fail) {
        ts_mesh_free(m);
        return -1;
    }
    /* neighbours were appended in index order; sorting makes the ring cyclic and oriented */
    for (int32_t v = 0; v < nv; v++) sort_ring(m, v);
    if (build_bonds_triangles(m) != 0) {
        ts_mesh_free(m);
        return -1;
    }
    return 0;
}

int ts_mesh_topology_from_triangles(ts_mesh *m)
{
    /* For each vertex, the directed edges p -> q of its triangles (v, p, q). */
    int32_t (*from)[TS_MAX_VALENCE] = calloc((size_t)m->nv, sizeof *from);
    int32_t (*to)[TS_MAX_VALENCE] = calloc((size_t)m->nv, sizeof *to);
    int32_t (*tt)[TS_MAX_VALENCE] = calloc((size_t)m->nv, sizeof *tt);
    int rc = -1;
    if (!from || !to || !tt) goto out;
    for (int32_t v = 0; v < m->nv; v++) m->nn[v] = 0;
    for (int32_t t = 0; t < m->nt; t++) {
        for (int c = 0; c < 3; c++) {
            int32_t v = m->tri[t][c];
            if (v < 0 || v >= m->nv) goto out;
            if (m->nn[v] >= TS_MAX_VALENCE) goto out;
            from[v][m->nn[v]] = m->tri[t][(c + 1) % 3];
            to[v][m->nn[v]] = m->tri[t][(c + 2) % 3];
            tt[v][m->nn[v]] = t;
            m->nn[v]++;
        }
    }
    for (int32_t v = 0; v < m->nv; v++) {
        int nn = m->nn[v];
        if (nn < 3) goto out;
        int start = 0;
        for (int j = 1; j < nn; j++)
            if (from[v][j] < from[v][start]) start = j;
        int cur = start;
        for (int j = 0; j < nn; j++) {
            m->ring[v][j] = from[v][cur];
            m->star[v][j] = tt[v][cur];
            int32_t want = to[v][cur];
            int nxt = -1;
            for (int q = 0; q < nn; q++)
                if (from[v][q] == want) nxt = q;
            if (nxt < 0) goto out;
            if (j == nn - 1 && nxt != start) goto out;
            if (j < nn - 1 && nxt == start) goto out;
            cur = nxt;
        }
    }
    /* bonds: keep them if they are exactly the edges, otherwise rebuild in scanning order */
    int keep = 1;
    int64_t sum = 0;
    for (int32_t v = 0; v < m->nv; v++) sum += m->nn[v];
    if (sum != 2 * (int64_t)m->nb) goto out;
    for (int32_t b = 0; b < m->nb && keep; b++) {
        int32_t p = m->bond[b][0], q = m->bond[b][1];
        if (p < 0 || q < 0 || p >= m->nv || q >= m->nv || p == q || ts_mesh_ring_index(m, p, q) < 0) keep = 0;
    }
    if (keep) {
        /* duplicates: mark each edge at its lower end */
        uint8_t *seen = calloc((size_t)m->nv * TS_MAX_VALENCE, 1);
        if (!seen) goto out;
        for (int32_t b = 0; b < m->nb && keep; b++) {
            int32_t p = m->bond[b][0] < m->bond[b][1] ? m->bond[b][0] : m->bond[b][1];
            int32_t q = m->bond[b][0] ^ m->bond[b][1] ^ p;
            int j = ts_mesh_ring_index(m, p, q);
            if (seen[(size_t)p * TS_MAX_VALENCE + j]++) keep = 0;
        }
        free(seen);
    }
    if (!keep) {
        int32_t nb = 0;
        for (int32_t v = 0; v < m->nv; v++)
            for (int j = 0; j < m->nn[v]; j++)
                if (m->ring[v][j] > v) {
                    if (nb >= m->nb) goto out;
                    m->bond[nb][0] = v;
                    m->bond[nb][1] = m->ring[v][j];
                    nb++;
                }
    }
    rc = 0;
out:
    free(from);
    free(to);
    free(tt);
    return rc;
}

int ts_mesh_validate(const ts_mesh *m, const char **why)
{
    const char *dummy;
    if (!why) why = &dummy;
    *why = "valid";
    if ((int64_t)m->nv - m->nb + m->nt != 2) return *why = "Euler characteristic is not 2", 1;
    if (m->nb != 3 * (m->nv - 2) || m->nt != 2 * (m->nv - 2)) return *why = "bond or triangle count", 2;
    int64_t sum = 0;
    for (int32_t v = 0; v < m->nv; v++) {
        int nn = m->nn[v];
        if (nn < TS_MIN_VALENCE || nn > TS_MAX_VALENCE) return *why = "valence out of bounds", 3;
        sum += nn;
        for (int j = 0; j < nn; j++) {
            int32_t u = m->ring[v][j], w = m->ring[v][(j + 1) % nn];
            if (u < 0 || u >= m->nv || u == v) return *why = "ring entry out of range", 4;
            for (int q = j + 1; q < nn; q++)
                if (m->ring[v][q] == u) return *why = "duplicate ring entry", 5;
            if (ts_mesh_ring_index(m, u, v) < 0) return *why = "ring not symmetric", 6;
            int32_t t = m->star[v][j];
            if (t < 0 || t >= m->nt) return *why = "star entry out of range", 7;
            const int32_t *T = m->tri[t];
            int c = T[0] == v ? 0 : T[1] == v ? 1 : T[2] == v ? 2 : -1;
            if (c < 0 || T[(c + 1) % 3] != u || T[(c + 2) % 3] != w)
                return *why = "star triangle does not match ring order", 8;
        }
    }
    if (sum != 2 * (int64_t)m->nb || sum != 3 * (int64_t)m->nt) return *why = "ring sizes inconsistent", 9;
    /* every bond is an edge, and no edge is listed twice: count bonds per vertex pair via the rings */
    int32_t *seen = calloc((size_t)m->nv * TS_MAX_VALENCE, sizeof *seen);
    if (!seen) return *why = "out of memory", 10;
    int rc = 0;
    for (int32_t b = 0; b < m->nb && !rc; b++) {
        int32_t p = m->bond[b][0] < m->bond[b][1] ? m->bond[b][0] : m->bond[b][1];
        int32_t q = m->bond[b][0] < m->bond[b][1] ? m->bond[b][1] : m->bond[b][0];
        if (p < 0 || q < 0 || p >= m->nv || q >= m->nv) rc = 11, *why = "bond end out of range";
        else {
            int j = ts_mesh_ring_index(m, p, q);
            if (j < 0) rc = 12, *why = "bond is not an edge";
            else if (seen[(size_t)p * TS_MAX_VALENCE + j]++) rc = 13, *why = "duplicate bond";
        }
    }
    free(seen);
    return rc;
}

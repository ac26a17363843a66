/* SPDX-License-Identifier: GPL-3.0-or-later
 * The paper's measures (src/core/measures.c) against answers that follow from the geometry of the mesh,
 * never from the code's own output:
 *  - dual edges on a flat hexagonal fan: a/sqrt3 for equilateral triangles; signed distances from the
 *    bond midpoint to explicitly solved circumcentres for perturbed (also obtuse) triangles;
 *  - the unprojected bipyramid, whose small triangles are all equilateral with edge a = 1.2: a polar cap
 *    of rings 0..k has boundary 5(2k+1) a/sqrt3 exactly; isolated CMC have boundary nn a/sqrt3 each;
 *  - polar caps on the sphere (the bipyramid projected) at nshell 10 and 40: the dual-edge boundary of a
 *    lattice region is a staircase of Voronoi walls, and for a circle on a triangular lattice it tends
 *    to 4/pi times the circumference (docs/output.md, "statistics.csv"), within the digitisation error
 *    of one bond length over the cap radius;
 *  - species by ring of the bipyramid (stripes): S and the per-pair S from closed-form counts of the
 *    bonds within and between rings;
 *  - the adhered fraction from the layer heights of the bipyramid; the bending split adds to E_bending;
 *  - cluster records: ids, sizes, species counts, centroids, forces (symmetry of the bipyramid);
 *  - the statistics header and row carry the new columns, named after the species, and they parse. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "energy.h"
#include "harness.h"
#include "measures.h"
#include "rng.h"
#include "stats.h"
#include "sweep.h"
#include "vesicle.h"

static const double PI = 3.14159265358979323846;
#define A_EDGE TS_BIPYRAMID_EDGE

/* Four species: membrane, and CMC "red", "green", "blue" (no CMC placed: every vertex starts bare). */
static void params4(ts_params *p, int nshell)
{
    ts_params_defaults(p);
    p->nshell = nshell;
    p->kappa = 20;
    p->nspecies = 4;
    ts_species *s = p->species;
    memset(s, 0, sizeof p->species);
    static const char *const names[4] = {"membrane", "red", "green", "blue"};
    for (int k = 0; k < 4; k++) {
        snprintf(s[k].name, sizeof s[k].name, "%s", names[k]);
        s[k].type = k ? TS_TYPE_CMC : TS_TYPE_BARE;
        s[k].kappa = 20;
        s[k].c0 = k ? 0.5 : 0.0;
        s[k].f = k ? 0.7 : 0.0;
    }
    for (int k = 0; k < TS_MAX_SPECIES; k++) p->species_count[k] = 0;
}

static int make(ts_vesicle *v, int nshell)
{
    ts_params p;
    params4(&p, nshell);
    ts_rng *rng = ts_rng_create(7);
    int rc = ts_vesicle_create(v, &p, rng);
    ts_rng_destroy(rng);
    CHECK(rc == 0);
    return rc;
}

/* ts_measures_compute with a workspace followed by a guard, which must survive. */
static int32_t measure(const ts_vesicle *v, ts_measures *ms, ts_cluster_record *rec, int32_t cap)
{
    const size_t n = ts_measures_workspace_size(v->m.nv);
    unsigned char *ws = malloc(n + 64);
    CHECK(ws != NULL);
    if (!ws) return -1;
    memset(ws + n, 0xa5, 64);
    int32_t nc = ts_measures_compute(v, ws, ms, rec, cap);
    int bad = 0;
    for (int k = 0; k < 64; k++) bad += ws[n + k] != 0xa5;
    CHECK_MSG(bad == 0, "ts_measures_compute wrote past its workspace");
    free(ws);
    return nc;
}

/* Layer of vertex i of the bipyramid (its ring number from the top apex, 0 .. 2n), from the index
 * layout of ts_mesh_bipyramid: ring r (1 <= r <= n) holds indices 1 + 5r(r-1)/2 .. + 5r - 1; the
 * bottom half mirrors the top through index nv - 1 - i. */
static int layer_of(int32_t i, int n)
{
    const int32_t nv = 5 * n * n + 2;
    const int32_t top_end = 5 * n * (n + 1) / 2; /* last index of ring n */
    if (i > top_end) return 2 * n - layer_of(nv - 1 - i, n);
    int r = 0;
    while (i > 5 * r * (r + 1) / 2) r++;
    return r;
}

/* Vertices in layer L and bonds within / between layers of the bipyramid (closed forms: layer L is a
 * cycle of 5 r vertices, r = min(L, 2n - L); between rings r and r + 1 there are 5 (2r + 1) bonds). */
static int64_t ring_r(int L, int n) { return L < 2 * n - L ? L : 2 * n - L; }
static int64_t within_bonds(int L, int n) { return ring_r(L, n) ? 5 * ring_r(L, n) : 0; }
static int64_t between_bonds(int L, int n)
{
    const int64_t r = ring_r(L, n) < ring_r(L + 1, n) ? ring_r(L, n) : ring_r(L + 1, n);
    return 5 * (2 * r + 1);
}

/* A flat fan: vertex 0 at the origin, ring 1..6 at the given positions (counter-clockwise). */
static void fan(ts_mesh *m, double ring[6][2])
{
    CHECK(ts_mesh_alloc(m, 7) == 0);
    memset(m->x[0], 0, sizeof m->x[0]);
    m->nn[0] = 6;
    for (int k = 0; k < 6; k++) {
        m->ring[0][k] = k + 1;
        m->x[k + 1][0] = ring[k][0];
        m->x[k + 1][1] = ring[k][1];
        m->x[k + 1][2] = 0.0;
    }
}

/* Signed distance from the midpoint M of ab to the circumcentre O of the flat triangle (a, b, c):
 * |OM|, positive when O is on c's side of the line ab. The circumcentre is solved from
 * |O - a| = |O - b| = |O - c| (two linear equations), not from angles. */
static double circum_part(const double *a, const double *b, const double *c)
{
    /* 2 (b - a).O = |b|^2 - |a|^2, 2 (c - a).O = |c|^2 - |a|^2 */
    const double a11 = 2 * (b[0] - a[0]), a12 = 2 * (b[1] - a[1]);
    const double a21 = 2 * (c[0] - a[0]), a22 = 2 * (c[1] - a[1]);
    const double r1 = b[0] * b[0] + b[1] * b[1] - a[0] * a[0] - a[1] * a[1];
    const double r2 = c[0] * c[0] + c[1] * c[1] - a[0] * a[0] - a[1] * a[1];
    const double det = a11 * a22 - a12 * a21;
    const double O[2] = {(r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det};
    const double M[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
    const double d = hypot(O[0] - M[0], O[1] - M[1]);
    /* side: sign of the cross products (b - a) x (O - a) and (b - a) x (c - a) */
    const double sO = (b[0] - a[0]) * (O[1] - a[1]) - (b[1] - a[1]) * (O[0] - a[0]);
    const double sc = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    return sO * sc >= 0 ? d : -d;
}

static void dual_edge_flat(void)
{
    /* regular hexagon of side l: six equilateral triangles, each dual edge l / sqrt 3 */
    const double l = 1.37;
    double hex[6][2];
    for (int k = 0; k < 6; k++) hex[k][0] = l * cos(PI * k / 3), hex[k][1] = l * sin(PI * k / 3);
    ts_mesh m;
    fan(&m, hex);
    for (int k = 1; k <= 6; k++) CHECK_NEAR(ts_measures_dual_edge(&m, 0, k), l / sqrt(3.0), 1e-14, 1e-13);
    CHECK(isnan(ts_measures_dual_edge(&m, 1, 4))); /* not neighbours: 4 is not in 1's (empty) ring */
    ts_mesh_free(&m);

    /* perturbed fans, some with obtuse corners opposite the bond: the signed sum of the two
     * midpoint-to-circumcentre distances */
    ts_rng *rng = ts_rng_create(3);
    int obtuse = 0;
    for (int trial = 0; trial < 200; trial++) {
        double q[6][2];
        for (int k = 0; k < 6; k++) {
            const double rad = 1.0 + 0.6 * (ts_rng_uniform(rng) - 0.5);
            const double ang = PI * k / 3 + 0.5 * (ts_rng_uniform(rng) - 0.5);
            q[k][0] = rad * cos(ang), q[k][1] = rad * sin(ang);
        }
        fan(&m, q);
        for (int k = 0; k < 6; k++) {
            const double *a = m.x[0], *b = m.x[k + 1], *c = m.x[1 + (k + 5) % 6], *d = m.x[1 + (k + 1) % 6];
            const double expect = circum_part(a, b, c) + circum_part(a, b, d);
            /* an obtuse corner opposite the bond: (a - c).(b - c) < 0 */
            obtuse += (a[0] - c[0]) * (b[0] - c[0]) + (a[1] - c[1]) * (b[1] - c[1]) < 0;
            CHECK_NEAR(ts_measures_dual_edge(&m, 0, k + 1), expect, 1e-12, 1e-10);
        }
        ts_mesh_free(&m);
    }
    CHECK_MSG(obtuse > 20, "only %d obtuse corners: the signed case is not exercised", obtuse);
    ts_rng_destroy(rng);
}

/* Polar cap of rings 0..k on the unprojected bipyramid: all its triangles are equilateral (edge a),
 * so each boundary bond has dual edge a / sqrt 3, and there are 5 (2k + 1) of them. */
static void bipyramid_cap_exact(void)
{
    const int n = 8;
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    for (int k = 1; k < n; k++) {
        int32_t size = 0;
        for (int32_t i = 0; i < v.m.nv; i++) {
            const int in = layer_of(i, n) <= k;
            ts_vesicle_set_species(&v, i, in ? 1 : 0);
            size += in;
        }
        CHECK(size == 1 + 5 * k * (k + 1) / 2);
        ts_measures ms;
        ts_cluster_record rec[4];
        CHECK(measure(&v, &ms, rec, 4) == 1);
        const double expect = 5 * (2 * k + 1) * A_EDGE / sqrt(3.0);
        CHECK(ms.cl.nclusters == 1 && ms.cl.ncmc == size && ms.cl.largest == size);
        CHECK(ms.nclusters_multi == 1);
        CHECK_NEAR(ms.boundary_total, expect, 1e-12, 1e-12);
        CHECK_NEAR(ms.lbar_p, expect / size, 1e-12, 1e-12);
        CHECK_NEAR(ms.largest_share, 1.0, 0, 0);
        CHECK_NEAR(rec[0].boundary, expect, 1e-12, 1e-12);
        CHECK(rec[0].id == 0 && rec[0].size == size && rec[0].species_count[1] == size);
        CHECK(ms.S == 1.0); /* one species: every CMC-CMC bond joins the same species */
    }
    ts_vesicle_free(&v);
}

/* CMC that are nobody's neighbours: one cluster each, <N> = 1, no cluster larger than 1 (lbar_p NaN),
 * no CMC-CMC bond (S NaN); the boundary is the sum of their dual-cell perimeters, nn a / sqrt 3 on the
 * unprojected bipyramid. */
static void isolated_cmc(void)
{
    const int n = 6;
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    int32_t count = 0;
    int64_t valence_sum = 0;
    for (int32_t i = 0; i < v.m.nv; i++) {
        int free_ = 1;
        for (int j = 0; j < v.m.nn[i]; j++) free_ &= v.species[v.m.ring[i][j]] == 0;
        if (free_ && i % 3 == 0) {
            ts_vesicle_set_species(&v, i, 1 + (int)(count % 3));
            count++;
            valence_sum += v.m.nn[i];
        }
    }
    CHECK(count > 10);
    ts_measures ms;
    CHECK(measure(&v, &ms, NULL, 0) == count);
    CHECK(ms.cl.ncmc == count && ms.cl.nclusters == count && ms.cl.largest == 1);
    CHECK(ms.cl.mean == 1.0 && ms.cl.weight_mean == 1.0);
    CHECK(ms.nclusters_multi == 0);
    CHECK(isnan(ms.lbar_p));
    CHECK(ms.cmc_bonds == 0 && isnan(ms.S));
    CHECK(isnan(ms.S_pair[1][2]) && isnan(ms.S_pair[2][3]));
    CHECK_NEAR(ms.largest_share, 1.0 / count, 0, 1e-15);
    CHECK_NEAR(ms.boundary_total, (double)valence_sum * A_EDGE / sqrt(3.0), 1e-12, 1e-12);

    /* no CMC at all */
    for (int32_t i = 0; i < v.m.nv; i++) ts_vesicle_set_species(&v, i, 0);
    CHECK(measure(&v, &ms, NULL, 0) == 0);
    CHECK(ms.cl.ncmc == 0 && ms.cl.nclusters == 0 && isnan(ms.lbar_p) && isnan(ms.S) &&
          isnan(ms.largest_share) && ms.boundary_total == 0.0);
    ts_vesicle_free(&v);
}

/* Caps z > R cos(theta) on the bipyramid projected to a sphere of radius R: one cluster whose boundary,
 * over the circumference 2 pi R sin(theta), tends to 4/pi (the honeycomb staircase of the Voronoi walls,
 * averaged over the directions of the circle relative to the lattice). Each cap is within one bond
 * length over the cap radius of it (the digitised circle lies within a lattice spacing of the true one);
 * the worst cap error shrinks with the mesh spacing (nshell 10 -> 40: spacing / 4). */
static void sphere_cap(int n, double *worst_out, double *mean_out)
{
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    const double R = 5.0;
    for (int32_t i = 0; i < v.m.nv; i++) {
        double *x = v.m.x[i];
        const double l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for (int k = 0; k < 3; k++) x[k] *= R / l;
    }
    double lbar = 0;
    for (int32_t b = 0; b < v.m.nb; b++) {
        const double *p = v.m.x[v.m.bond[b][0]], *q = v.m.x[v.m.bond[b][1]];
        lbar += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    }
    lbar /= v.m.nb;
    const int K = 24;
    double worst = 0, mean = 0;
    for (int c = 0; c < K; c++) {
        const double theta = 0.3 + 0.5 * (c + 0.5) / K;
        for (int32_t i = 0; i < v.m.nv; i++) ts_vesicle_set_species(&v, i, v.m.x[i][2] > R * cos(theta));
        ts_measures ms;
        CHECK(measure(&v, &ms, NULL, 0) == 1);
        const double r = R * sin(theta);
        const double ratio = ms.boundary_total / (2 * PI * r) / (4 / PI);
        CHECK_MSG(fabs(ratio - 1) <= lbar / r,
                  "nshell %d theta %.3f: boundary / (8 R sin theta) = %.5f, beyond 1 +- %.4f", n, theta, ratio,
                  lbar / r);
        if (fabs(ratio - 1) > worst) worst = fabs(ratio - 1);
        mean += ratio / K;
    }
    *worst_out = worst;
    *mean_out = mean;
    ts_vesicle_free(&v);
}

static void sphere_cap_converges(void)
{
    double w10 = 1, m10 = 0, w40 = 1, m40 = 0;
    sphere_cap(10, &w10, &m10);
    sphere_cap(40, &w40, &m40);
    fprintf(stderr, "  sphere caps: boundary / (4/pi 2 pi R sin theta): nshell 10 mean %.5f worst %.4f; "
                    "nshell 40 mean %.5f worst %.4f\n", m10, w10, m40, w40);
    CHECK(w40 < 0.5 * w10);                 /* the digitisation error shrinks with the spacing */
    CHECK(fabs(m40 - 1) < fabs(m10 - 1));
    CHECK(fabs(m40 - 1) < 0.01);            /* averaged over caps, the limit is 4/pi, not 1 */
}

/* Species by layer of the bipyramid, all vertices CMC: layer L gets species 1 + (L mod 3). Bonds within
 * a layer join the same species, bonds between layers L and L + 1 two different ones. */
static void stripes_segregation(void)
{
    const int n = 7;
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    for (int32_t i = 0; i < v.m.nv; i++) ts_vesicle_set_species(&v, i, 1 + layer_of(i, n) % 3);
    int64_t cnt[4][4] = {{0}};
    for (int L = 0; L <= 2 * n; L++) {
        const int s = 1 + L % 3;
        cnt[s][s] += within_bonds(L, n);
        if (L < 2 * n) {
            const int t = 1 + (L + 1) % 3;
            cnt[s][t] += between_bonds(L, n);
            cnt[t][s] += between_bonds(L, n);
        }
    }
    const int64_t same = cnt[1][1] + cnt[2][2] + cnt[3][3];
    const int64_t all = 15 * (int64_t)n * n; /* every bond: nb = 3 (N - 2) */
    CHECK(same == 5 * (int64_t)n * n);     /* the layers' cycles */
    ts_measures ms;
    ts_cluster_record rec[2];
    CHECK(measure(&v, &ms, rec, 2) == 1);
    CHECK(ms.cmc_bonds == all);
    CHECK_NEAR(ms.S, -1.0 / 3.0, 1e-15, 0);
    CHECK_NEAR(rec[0].S, -1.0 / 3.0, 1e-15, 0);
    CHECK(rec[0].species_count[1] + rec[0].species_count[2] + rec[0].species_count[3] == v.m.nv);
    for (int a = 1; a <= 3; a++)
        for (int b = 1; b <= 3; b++) {
            CHECK(ms.nbond[a][b] == cnt[a][b]);
            if (a == b) {
                CHECK(isnan(ms.S_pair[a][b]));
                continue;
            }
            const int64_t s2 = cnt[a][a] + cnt[b][b];
            CHECK_NEAR(ms.S_pair[a][b], 2.0 * (double)s2 / (double)(s2 + cnt[a][b]) - 1.0, 1e-15, 0);
        }
    CHECK(isnan(ms.S_pair[0][1]) && isnan(ms.S_pair[1][0]));
    CHECK(ms.boundary_total == 0.0 && ms.cl.nclusters == 1);

    /* two species by parity of the layer: the same count of same-species bonds, S = -1/3 again, and
     * S_12 equals S (every CMC is of species 1 or 2) */
    for (int32_t i = 0; i < v.m.nv; i++) ts_vesicle_set_species(&v, i, 1 + layer_of(i, n) % 2);
    CHECK(measure(&v, &ms, NULL, 0) == 1);
    CHECK_NEAR(ms.S, -1.0 / 3.0, 1e-15, 0);
    CHECK_NEAR(ms.S_pair[1][2], -1.0 / 3.0, 1e-15, 0);
    CHECK(ms.S_pair[1][3] == 1.0); /* no species 3: the bonds within {1, 3} are the 1-1 bonds */
    ts_vesicle_free(&v);
}

/* Two caps (rings 0..k at each apex) of different make-up: ids in the order of their lowest vertex,
 * centroids from the layer heights, forces f along the normals (model 0, g = 1), per-cluster S. */
static void cluster_records(void)
{
    const int n = 8, k = 3;
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    for (int32_t i = 0; i < v.m.nv; i++) {
        const int L = layer_of(i, n);
        int s = 0;
        if (L <= k) s = 1;                              /* top cap: species 1 only */
        if (L >= 2 * n - k) s = 2 + (2 * n - L) % 2;    /* bottom cap: 2 and 3 by ring parity */
        ts_vesicle_set_species(&v, i, s);
    }
    CHECK(ts_vesicle_refresh(&v) == 0);
    ts_measures ms;
    ts_cluster_record rec[3];
    memset(rec, 0x7f, sizeof rec);
    CHECK(measure(&v, &ms, rec, 3) == 2);
    const int32_t size = 1 + 5 * k * (k + 1) / 2;
    const double z0 = sqrt(A_EDGE * A_EDGE - pow(A_EDGE / (2 * sin(PI / 5)), 2));
    double zsum = n * z0; /* apex */
    for (int r = 1; r <= k; r++) zsum += 5 * r * z0 * (n - r);
    CHECK(rec[0].id == 0 && rec[1].id == 1);
    CHECK(rec[0].size == size && rec[1].size == size);
    CHECK(rec[0].species_count[1] == size && rec[0].species_count[2] == 0);
    int32_t n2 = 0, n3 = 0;
    for (int r = 0; r <= k; r++) {
        if (r % 2) n3 += 5 * r;
        else n2 += r ? 5 * r : 1;
    }
    CHECK(rec[1].species_count[2] == n2 && rec[1].species_count[3] == n3);
    CHECK_NEAR(rec[0].centroid[2], zsum / size, 1e-12, 1e-12);
    CHECK_NEAR(rec[1].centroid[2], -zsum / size, 1e-12, 1e-12);
    CHECK_NEAR(rec[0].centroid[0], 0, 1e-12, 0);
    CHECK_NEAR(rec[1].centroid[1], 0, 1e-12, 0);
    for (int c = 0; c < 2; c++) {
        const double expect = 5 * (2 * k + 1) * A_EDGE / sqrt(3.0);
        CHECK_NEAR(rec[c].boundary, expect, 1e-12, 1e-12);
        CHECK_NEAR(rec[c].force_sum, 0.7 * size, 1e-12, 1e-12); /* unit normals, g = 1 */
        /* 5-fold symmetry: the sum points along the axis, up for the top cap and down for the bottom */
        CHECK_NEAR(rec[c].force_vec[0], 0, 1e-9, 0);
        CHECK_NEAR(rec[c].force_vec[1], 0, 1e-9, 0);
        CHECK((c == 0) == (rec[c].force_vec[2] > 0));
        CHECK_NEAR(rec[c].force_norm, fabs(rec[c].force_vec[2]), 1e-9, 1e-9);
        CHECK(rec[c].force_norm < rec[c].force_sum);
    }
    CHECK(rec[0].S == 1.0 && rec[0].same_bonds == rec[0].cmc_bonds);
    /* bottom cap: within rings 1..k (same), between rings (mixed) */
    int64_t same = 0, mixed = 0;
    for (int r = 1; r <= k; r++) same += 5 * r;
    for (int r = 0; r < k; r++) mixed += 5 * (2 * r + 1);
    CHECK(rec[1].cmc_bonds == same + mixed && rec[1].same_bonds == same);
    CHECK_NEAR(rec[1].S, 2.0 * (double)same / (double)(same + mixed) - 1.0, 1e-15, 0);
    int touched = 0;
    for (size_t b = 0; b < sizeof rec[2]; b++) touched += ((const unsigned char *)&rec[2])[b] != 0x7f;
    CHECK(touched == 0); /* records beyond the clusters are left alone */

    /* cap smaller than the clusters: only the first records */
    ts_cluster_record one[1];
    CHECK(measure(&v, &ms, one, 1) == 2);
    CHECK(one[0].id == 0 && one[0].size == size);

    /* every vertex an active CMC: the force sum over the closed, symmetric surface vanishes */
    for (int32_t i = 0; i < v.m.nv; i++) ts_vesicle_set_species(&v, i, 1);
    CHECK(ts_vesicle_refresh(&v) == 0);
    CHECK(measure(&v, &ms, rec, 3) == 1);
    CHECK_NEAR(rec[0].force_sum, 0.7 * v.m.nv, 1e-9, 1e-12);
    CHECK_NEAR(rec[0].force_norm, 0, 1e-9, 0);
    CHECK(isnan(ms.lbar_p) == 0 && ms.lbar_p == 0.0 && ms.boundary_total == 0.0);
    ts_vesicle_free(&v);
}

/* Inhibited force (model 2, paper Eq. 4: g = fraction of non-inhibiting neighbours): an active cap of
 * rings 0..k ringed by inhibiting, passive CMC in ring k + 1. On the unprojected bipyramid every vertex
 * of ring k (k < n) has 6 neighbours, and the 5 (2k + 1) bonds to ring k + 1 each take 1/6 from g, so
 * sum f g = f (size - 5 (2k + 1) / 6). */
static void inhibited_force(void)
{
    const int n = 8, k = 3;
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    v.p.species[1].force_model = TS_FORCE_PROPORTIONAL;
    v.p.species[2].type = TS_TYPE_CMC & ~TS_TYPE_ACTIVE;
    v.p.species[2].inhibitor = TS_INHIBITOR_YES;
    for (int32_t i = 0; i < v.m.nv; i++) {
        const int L = layer_of(i, n);
        ts_vesicle_set_species(&v, i, L <= k ? 1 : L == k + 1 ? 2 : 0);
    }
    CHECK(ts_vesicle_refresh(&v) == 0);
    ts_measures ms;
    ts_cluster_record rec[2];
    CHECK(measure(&v, &ms, rec, 2) == 1);
    const int32_t size = 1 + 5 * k * (k + 1) / 2;
    CHECK(rec[0].size == size + 5 * (k + 1) && rec[0].species_count[1] == size);
    CHECK_NEAR(rec[0].force_sum, 0.7 * (size - 5.0 * (2 * k + 1) / 6.0), 1e-12, 1e-12);
    ts_vesicle_free(&v);
}

/* A mesh after Monte Carlo sweeps (flips included, so irregular and with obtuse corners): the signed
 * dual edges around each vertex rebuild the circumcentric dual area that the curvature scheme caches,
 * A_i = sum_j |x_i - x_j| l_ij / 4 (a different code path, in fixed point); the boundary, the cluster
 * sizes and the CMC-CMC bond counts from the neighbour rings (each bond seen from both ends) agree with
 * the measures, which go over the bond list. */
static void after_sweeps(void)
{
    ts_params p;
    params4(&p, 8);
    p.species_count[1] = 40, p.species_count[2] = 30, p.species_count[3] = 20;
    p.species[1].w = p.species[2].w = p.species[3].w = 2.0;
    ts_rng *rng = ts_rng_create(11);
    ts_vesicle v;
    CHECK(ts_vesicle_create(&v, &p, rng) == 0);
    for (int s = 0; s < 200; s++) ts_sweep(&v, rng);
    CHECK(v.count.flip_result[TS_MOVE_ACCEPTED] > 0);
    const ts_mesh *m = &v.m;
    int obtuse = 0;
    double worst = 0;
    double boundary = 0;
    int64_t pairs[4][4] = {{0}};
    for (int32_t i = 0; i < m->nv; i++) {
        double a = 0;
        for (int j = 0; j < m->nn[i]; j++) {
            const int32_t k = m->ring[i][j], c = m->ring[i][(j + 1) % m->nn[i]];
            const double *xi = m->x[i], *xk = m->x[k], *xc = m->x[c];
            const double l = ts_measures_dual_edge(m, i, k);
            CHECK_NEAR(l, ts_measures_dual_edge(m, k, i), 1e-13, 1e-12); /* symmetric */
            a += sqrt((xi[0] - xk[0]) * (xi[0] - xk[0]) + (xi[1] - xk[1]) * (xi[1] - xk[1]) +
                      (xi[2] - xk[2]) * (xi[2] - xk[2])) * l / 4;
            obtuse += (xi[0] - xc[0]) * (xk[0] - xc[0]) + (xi[1] - xc[1]) * (xk[1] - xc[1]) +
                      (xi[2] - xc[2]) * (xk[2] - xc[2]) < 0;
            if (v.species[i] != 0 && v.species[k] == 0) boundary += l;
            if (v.species[i] != 0 && v.species[k] != 0) pairs[v.species[i]][v.species[k]]++;
        }
        const double rel = fabs(a / v.vr[i].area - 1);
        if (rel > worst) worst = rel;
    }
    CHECK_MSG(worst < 1e-9, "dual areas from the dual edges differ from the cached ones by %.3g", worst);
    CHECK_MSG(obtuse > 0, "no obtuse corner after the sweeps: the signed case is not exercised");
    ts_measures ms;
    ts_cluster_record rec[100];
    const int32_t nc = measure(&v, &ms, rec, 100);
    CHECK(nc == ms.cl.nclusters && nc <= 90 && ms.cl.ncmc == 90);
    CHECK_NEAR(ms.boundary_total, boundary, 1e-9, 1e-12);
    double rb = 0, lsum = 0;
    int64_t rs = 0, rbonds = 0;
    int multi = 0;
    for (int32_t c = 0; c < nc; c++) {
        rb += rec[c].boundary, rs += rec[c].size, rbonds += rec[c].cmc_bonds;
        if (rec[c].size > 1) multi++, lsum += rec[c].boundary / rec[c].size;
    }
    CHECK_NEAR(rb, boundary, 1e-9, 1e-12);
    CHECK(rs == 90 && multi == ms.nclusters_multi);
    if (multi) CHECK_NEAR(ms.lbar_p, lsum / multi, 1e-12, 1e-12);
    int64_t same = 0, all = 0;
    for (int a = 1; a <= 3; a++)
        for (int b = 1; b <= 3; b++) {
            CHECK(pairs[a][b] == (a == b ? 2 : 1) * ms.nbond[a][b]); /* a-a bonds seen from both ends */
            all += pairs[a][b];
            if (a == b) same += pairs[a][b];
        }
    CHECK(all == 2 * ms.cmc_bonds && rbonds == ms.cmc_bonds);
    if (all) CHECK_NEAR(ms.S, 2.0 * (double)same / (double)all - 1.0, 1e-14, 0);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
}

/* Adhesion: step and parabolic wells at the bottom apex of height 1.5 layer spacings count the apex and
 * its ring (6 vertices); a vertex without the adhesive bit does not count; off: NaN. */
static void adhered_fraction(void)
{
    const int n = 6;
    ts_vesicle v;
    if (make(&v, n) != 0) return;
    const double z0 = sqrt(A_EDGE * A_EDGE - pow(A_EDGE / (2 * sin(PI / 5)), 2));
    ts_measures ms;
    measure(&v, &ms, NULL, 0);
    CHECK(isnan(ms.adhered_fraction) && ms.nadhered == 0); /* adhesion off by default */
    v.p.adhesion_on = true;
    v.p.adhesion_model = TS_ADH_STEP;
    v.p.z_adhesion = -n * z0;
    v.p.adhesion_cutoff = 1.5 * z0;
    measure(&v, &ms, NULL, 0);
    CHECK(ms.nadhered == 6);
    CHECK_NEAR(ms.adhered_fraction, 6.0 / v.m.nv, 0, 1e-15);
    v.p.adhesion_model = TS_ADH_PARABOLIC;
    measure(&v, &ms, NULL, 0);
    CHECK(ms.nadhered == 6);
    v.type[v.m.nv - 1] &= (uint8_t)~TS_TYPE_ADHESIVE; /* the bottom apex */
    measure(&v, &ms, NULL, 0);
    CHECK(ms.nadhered == 5);
    v.p.adhesion_cutoff = 0.5 * z0;                    /* parabolic well: 0 <= z - z_ad <= dz */
    measure(&v, &ms, NULL, 0);
    CHECK(ms.nadhered == 0);
    v.p.adhesion_model = TS_ADH_NONE;
    measure(&v, &ms, NULL, 0);
    CHECK(isnan(ms.adhered_fraction));
    ts_vesicle_free(&v);
}

/* The bending energies of bare and CMC vertices add to E_bending; all bare: the CMC part is 0. */
static void bending_split(void)
{
    ts_vesicle v;
    if (make(&v, 6) != 0) return;
    ts_energy e;
    ts_measures ms;
    ts_energy_sum(&v, &e);
    measure(&v, &ms, NULL, 0);
    CHECK(ms.ebend_cmc == 0.0);
    CHECK_NEAR(ms.ebend_bare, e.bending, 1e-12, 1e-12);
    ts_rng *rng = ts_rng_create(5);
    for (int32_t i = 0; i < v.m.nv; i++)
        if (ts_rng_uniform(rng) < 0.3) ts_vesicle_set_species(&v, i, 1 + (int)(3 * ts_rng_uniform(rng)));
    ts_rng_destroy(rng);
    CHECK(ts_vesicle_refresh(&v) == 0); /* c0 of the CMC enters their bending energies */
    ts_energy_sum(&v, &e);
    measure(&v, &ms, NULL, 0);
    CHECK(ms.ebend_cmc > 0 && ms.ebend_bare > 0);
    CHECK_NEAR(ms.ebend_bare + ms.ebend_cmc, e.bending, 1e-12, 1e-12);
    ts_vesicle_free(&v);
}

/* The n-th comma-separated field of line (0-based), copied into out. */
static int field(const char *line, int nth, char *out, size_t size)
{
    for (int k = 0; k < nth; k++) {
        line = strchr(line, ',');
        if (!line) return -1;
        line++;
    }
    size_t len = strcspn(line, ",\n");
    if (len >= size) return -1;
    memcpy(out, line, len);
    out[len] = '\0';
    return 0;
}

static int column(const char *header, const char *name)
{
    char f[64];
    for (int k = 0; field(header, k, f, sizeof f) == 0; k++)
        if (strcmp(f, name) == 0) return k;
    return -1;
}

static void statistics_columns(void)
{
    ts_vesicle v;
    if (make(&v, 7) != 0) return;
    for (int32_t i = 0; i < v.m.nv; i++) ts_vesicle_set_species(&v, i, layer_of(i, 7) <= 3 ? 1 + layer_of(i, 7) % 3 : 0);
    CHECK(ts_vesicle_refresh(&v) == 0);
    char header[4096];
    const size_t hl = ts_stats_header(&v.p, header, sizeof header);
    CHECK(hl < sizeof header);
    static const char *const cols[] = {"cmc_clusters_multi", "cmc_weighted_mean_cluster_size",
                                       "cmc_largest_share", "boundary_length", "lbar_p", "S",
                                       "S_red_green", "S_red_blue", "S_green_blue", "adhered_fraction",
                                       "E_bending_bare", "E_bending_cmc", "wall_seconds"};
    const int ncols = (int)(sizeof cols / sizeof cols[0]);
    int at[16];
    for (int c = 0; c < ncols; c++) {
        at[c] = column(header, cols[c]);
        CHECK_MSG(at[c] > 0, "column %s missing", cols[c]);
        if (c) CHECK_MSG(at[c] == at[c - 1] + 1, "column %s out of order", cols[c]);
    }
    CHECK(column(header, "S_green_red") < 0);
    /* one species: no pair columns */
    ts_params p1 = v.p;
    p1.nspecies = 2;
    char h1[4096];
    ts_stats_header(&p1, h1, sizeof h1);
    CHECK(column(h1, "S") > 0 && strstr(h1, "S_") == NULL);

    char dir[] = "/tmp/test_measures.XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[64], path2[64];
    snprintf(path, sizeof path, "%s/statistics.csv", dir);
    snprintf(path2, sizeof path2, "%s/other.csv", dir);
    ts_stats st;
    CHECK(ts_stats_open(&st, path, &v.p, false, stderr) == 0);
    CHECK(ts_stats_row(&st, &v, 3, 1700000000, NULL, stderr) == 0);
    CHECK(ts_stats_row(&st, &v, 4, 1700000001, NULL, stderr) == 0);
    CHECK(ts_stats_close(&st, stderr) == 0);
    /* appending with the same species works; with other species the header differs: refused */
    CHECK(ts_stats_open(&st, path, &v.p, true, stderr) == 0);
    CHECK(ts_stats_close(&st, stderr) == 0);
    FILE *err = tmpfile();
    CHECK(ts_stats_open(&st, path, &p1, true, err) == 2);
    if (err) fclose(err);

    FILE *fp = fopen(path, "r");
    CHECK(fp != NULL);
    if (!fp) return;
    char line[8192];
    CHECK(fgets(line, sizeof line, fp) && strncmp(line, header, hl) == 0 && line[hl] == '\n');
    CHECK(fgets(line, sizeof line, fp) != NULL);
    fclose(fp);
    int commas_h = 0, commas_r = 0;
    for (const char *c = header; *c; c++) commas_h += *c == ',';
    for (const char *c = line; *c; c++) commas_r += *c == ',';
    CHECK(commas_h == commas_r);

    /* the values: the cap of layers 0..3 is one cluster with three species by layer */
    ts_measures ms;
    measure(&v, &ms, NULL, 0);
    char f[64];
    const double expect[] = {1, ms.cl.weight_mean, 1, 5 * 7 * A_EDGE / sqrt(3.0), 5 * 7 * A_EDGE / sqrt(3.0) / 31,
                             ms.S, ms.S_pair[1][2], ms.S_pair[1][3], ms.S_pair[2][3], NAN,
                             ms.ebend_bare, ms.ebend_cmc};
    for (int c = 0; c < ncols - 1; c++) {
        CHECK(field(line, at[c], f, sizeof f) == 0);
        char *end;
        const double x = strtod(f, &end);
        CHECK_MSG(*end == '\0', "column %s: '%s' does not parse", cols[c], f);
        if (isnan(expect[c])) CHECK_MSG(isnan(x), "column %s = %s, expected nan", cols[c], f);
        else CHECK_NEAR(x, expect[c], 1e-12, 1e-12);
    }
    CHECK(ms.cl.ncmc == 31 && isfinite(ms.S_pair[1][2]));
    remove(path);
    remove(path2);
    CHECK(rmdir(dir) == 0);
    ts_vesicle_free(&v);
}

TEST_MAIN("measures", dual_edge_flat, bipyramid_cap_exact, isolated_cmc, sphere_cap_converges,
          stripes_segregation, cluster_records, inhibited_force, after_sweeps, adhered_fraction, bending_split, statistics_columns)

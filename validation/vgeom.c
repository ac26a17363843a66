/* SPDX-License-Identifier: GPL-3.0-or-later
 * Analytic test meshes for the validation tool: the bipyramid on a sphere (regular and randomised by
 * flips and jitter) and a closed torus, the periodic stand-in for a cylinder. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "energy.h"
#include "geometry.h"
#include "moves.h"
#include "rng.h"
#include "valid.h"

static const double PI = 3.14159265358979323846;

void ts_val_passive_params(ts_params *p, int nshell, double kappa, ts_scheme scheme)
{
    ts_params_defaults(p);
    p->nshell = nshell;
    p->ncmc = 0;
    p->f = 0.0;
    p->kappa = kappa;
    p->scheme = scheme;
}

void ts_val_project_sphere(ts_vesicle *v, double R)
{
    for (int32_t i = 0; i < v->m.nv; i++) {
        double *x = v->m.x[i];
        double l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for (int k = 0; k < 3; k++) x[k] *= R / l;
    }
}

double ts_val_mean_bond(const ts_vesicle *v)
{
    double s = 0;
    for (int32_t b = 0; b < v->m.nb; b++) {
        double d[3];
        ts_geom_sub3(v->m.x[v->m.bond[b][0]], v->m.x[v->m.bond[b][1]], d);
        s += sqrt(ts_geom_dot3(d, d));
    }
    return s / v->m.nb;
}

double ts_val_start_on_sphere(ts_vesicle *v, double mean_bond)
{
    ts_val_project_sphere(v, 1.0);
    double R = mean_bond / ts_val_mean_bond(v);
    ts_val_project_sphere(v, R);
    ts_vesicle_refresh(v);
    ts_vesicle_set_targets(v);
    return R;
}

static bool folded(const ts_vesicle *v, int32_t t)
{
    const int32_t *T = v->m.tri[t];
    double c[3];
    for (int k = 0; k < 3; k++) c[k] = v->m.x[T[0]][k] + v->m.x[T[1]][k] + v->m.x[T[2]][k];
    double normal[3];
    ts_geom_triangle_shape(v, t, normal, NULL);
    return !(ts_geom_dot3(normal, c) < 0); /* the inward normal must point towards the origin */
}

/* the same from the positions (for a triangle whose cache is stale) */
static bool folded_at(const ts_mesh *m, int32_t t)
{
    const int32_t *T = m->tri[t];
    double ab[3], ac[3], c[3];
    ts_geom_sub3(m->x[T[1]], m->x[T[0]], ab);
    ts_geom_sub3(m->x[T[2]], m->x[T[0]], ac);
    double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
    for (int k = 0; k < 3; k++) c[k] = m->x[T[0]][k] + m->x[T[1]][k] + m->x[T[2]][k];
    return !(ts_geom_dot3(cr, c) < 0);
}

int32_t ts_val_obtuse_triangles(const ts_vesicle *v)
{
    int32_t n = 0;
    for (int32_t t = 0; t < v->m.nt; t++) {
        double cot[3];
        ts_geom_triangle_shape(v, t, NULL, cot);
        n += cot[0] < 0 || cot[1] < 0 || cot[2] < 0;
    }
    return n;
}

int32_t ts_val_folded_triangles(const ts_vesicle *v)
{
    int32_t n = 0;
    for (int32_t t = 0; t < v->m.nt; t++) n += folded(v, t);
    return n;
}

void ts_val_randomise_sphere(ts_vesicle *v, double R, int64_t flip_attempts, double jitter, ts_rng *rng,
                             ts_val_randomise_stats *st)
{
    ts_mesh *m = &v->m;
    memset(st, 0, sizeof *st);
    for (int64_t q = 0; q < flip_attempts; q++) {
        int32_t b = (int32_t)ts_rng_uniform_int(rng, (uint32_t)m->nb);
        st->flip_attempts++;
        if (ts_move_flip_u(v, b, -1.0, NULL) != TS_MOVE_ACCEPTED) continue;
        st->flips_accepted++;
        /* the two triangles on the new bond */
        int32_t a = m->bond[b][0], c = m->bond[b][1];
        int j = ts_mesh_ring_index(m, a, c);
        int jm = j > 0 ? j - 1 : m->nn[a] - 1;
        if (folded(v, m->star[a][j]) || folded(v, m->star[a][jm])) {
            ts_move_flip_u(v, b, -1.0, NULL); /* a flip is its own inverse */
            st->flips_undone++;
        }
    }
    for (int32_t i = 0; i < m->nv; i++) {
        double *x = m->x[i];
        double n[3] = {x[0] / R, x[1] / R, x[2] / R};
        /* tangent basis: e1 = n x (the axis least aligned with n), e2 = n x e1 */
        double ax[3] = {0, 0, 0};
        int k0 = fabs(n[0]) < fabs(n[1]) ? (fabs(n[0]) < fabs(n[2]) ? 0 : 2) : (fabs(n[1]) < fabs(n[2]) ? 1 : 2);
        ax[k0] = 1;
        double e1[3] = {n[1] * ax[2] - n[2] * ax[1], n[2] * ax[0] - n[0] * ax[2], n[0] * ax[1] - n[1] * ax[0]};
        double l1 = sqrt(ts_geom_dot3(e1, e1));
        for (int k = 0; k < 3; k++) e1[k] /= l1;
        double e2[3] = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]};
        double u1 = jitter * (2 * ts_rng_uniform(rng) - 1), u2 = jitter * (2 * ts_rng_uniform(rng) - 1);
        const double xo[3] = {x[0], x[1], x[2]};
        for (int k = 0; k < 3; k++) x[k] += u1 * e1[k] + u2 * e2[k];
        double l = sqrt(ts_geom_dot3(x, x));
        for (int k = 0; k < 3; k++) x[k] *= R / l;
        /* keep the surface unfolded: undo a jitter that turns a star triangle over */
        bool bad = false;
        for (int j = 0; j < m->nn[i] && !bad; j++) bad = folded_at(m, m->star[i][j]);
        if (bad) {
            memcpy(x, xo, sizeof xo);
            st->jitter_undone++;
        }
    }
    ts_vesicle_refresh(v);
    st->folded_after = ts_val_folded_triangles(v);
    st->valence_min = TS_MAX_VALENCE;
    for (int32_t i = 0; i < m->nv; i++) {
        if (m->nn[i] < st->valence_min) st->valence_min = m->nn[i];
        if (m->nn[i] > st->valence_max) st->valence_max = m->nn[i];
    }
}

int ts_val_torus(ts_vesicle *v, const ts_params *p, double r, double Rc, int ntube, int *nring_out)
{
    if (ntube < 4 || r <= 0 || Rc <= 2 * r) return -1;
    /* ring spacing h = (sqrt 3 / 2) times the spacing around the tube */
    double h = 0.5 * sqrt(3.0) * 2 * PI * r / ntube;
    int nring = 2 * (int)lround(PI * Rc / h);
    if (nring < 6) nring = 6;
    int32_t nv = (int32_t)nring * ntube;
    /* ts_vesicle_alloc sizes a closed genus-0 mesh: nt = 2 (nv' - 2), nb = 3 (nv' - 2). With nv' = nv + 2
     * these are exactly the torus counts 2 nv and 3 nv; the two spare vertices stay unused. */
    if (ts_vesicle_alloc(v, p, nv + 2) != 0) return -1;
    ts_mesh *m = &v->m;
    m->nv = nv;
    for (int a = 0; a < nring; a++) {
        double phi = 2 * PI * a / nring;
        for (int k = 0; k < ntube; k++) {
            double psi = 2 * PI * (k + 0.5 * (a & 1)) / ntube;
            double *x = m->x[a * ntube + k];
            x[0] = (Rc + r * cos(psi)) * cos(phi);
            x[1] = (Rc + r * cos(psi)) * sin(phi);
            x[2] = r * sin(psi);
        }
    }
    int32_t t = 0;
    for (int a = 0; a < nring; a++) {
        int a1 = (a + 1) % nring;
        for (int k = 0; k < ntube; k++) {
            int k1 = (k + 1) % ntube;
            int32_t q[2][3];
            if (!(a & 1)) {
                int32_t t0[3] = {a * ntube + k, a1 * ntube + k, a * ntube + k1};
                int32_t t1[3] = {a * ntube + k1, a1 * ntube + k, a1 * ntube + k1};
                memcpy(q[0], t0, sizeof t0);
                memcpy(q[1], t1, sizeof t1);
            } else {
                int32_t t0[3] = {a * ntube + k, a1 * ntube + k1, a * ntube + k1};
                int32_t t1[3] = {a * ntube + k, a1 * ntube + k, a1 * ntube + k1};
                memcpy(q[0], t0, sizeof t0);
                memcpy(q[1], t1, sizeof t1);
            }
            for (int s = 0; s < 2; s++) {
                const double *A = m->x[q[s][0]], *B = m->x[q[s][1]], *C = m->x[q[s][2]];
                double ab[3], ac[3], cen[3], in[3];
                ts_geom_sub3(B, A, ab);
                ts_geom_sub3(C, A, ac);
                double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
                for (int c = 0; c < 3; c++) cen[c] = (A[c] + B[c] + C[c]) / 3;
                double pc = atan2(cen[1], cen[0]);
                double core[3] = {Rc * cos(pc), Rc * sin(pc), 0}; /* nearest centre-line point */
                ts_geom_sub3(core, cen, in);
                if (ts_geom_dot3(cr, in) < 0) {
                    int32_t tmp = q[s][1];
                    q[s][1] = q[s][2];
                    q[s][2] = tmp;
                }
                memcpy(m->tri[t++], q[s], sizeof q[s]);
            }
        }
    }
    if (t != m->nt || ts_mesh_topology_from_triangles(m) != 0) {
        ts_vesicle_free(v);
        return -1;
    }
    for (int32_t i = 0; i < nv; i++) ts_vesicle_set_species(v, i, 0);
    if (ts_vesicle_refresh(v) != 0) {
        ts_vesicle_free(v);
        return -1;
    }
    if (nring_out) *nring_out = nring;
    return 0;
}

double ts_val_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

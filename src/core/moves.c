/* SPDX-License-Identifier: GPL-3.0-or-later
 * moves: vertex move (reference-model.md §5) and bond flip (§6). Each move backs up exactly the caches
 * it touches into stack buffers, recomputes them, and either keeps them or copies the backup back.
 * Hard rejections come first and are cheap; no move allocates. */
#include "moves.h"

#include <math.h>
#include <string.h>

#include "energy.h"
#include "geometry.h"
#include "rng.h"

typedef struct tri_backup {
    double normal[3], area, vol, cot[3], angle[3], stretch;
} tri_backup;

typedef struct vtx_backup {
    double area, curv, gauss, normal[3], ebend;
} vtx_backup;

static inline void save_tri(const ts_vesicle *v, int32_t t, tri_backup *b)
{
    memcpy(b->normal, v->tnormal[t], sizeof b->normal);
    b->area = v->tarea[t];
    b->vol = v->tvol[t];
    memcpy(b->cot, v->tcot[t], sizeof b->cot);
    memcpy(b->angle, v->tangle[t], sizeof b->angle);
    b->stretch = v->estretch[t];
}

static inline void load_tri(ts_vesicle *v, int32_t t, const tri_backup *b)
{
    memcpy(v->tnormal[t], b->normal, sizeof b->normal);
    v->tarea[t] = b->area;
    v->tvol[t] = b->vol;
    memcpy(v->tcot[t], b->cot, sizeof b->cot);
    memcpy(v->tangle[t], b->angle, sizeof b->angle);
    v->estretch[t] = b->stretch;
}

static inline void save_vtx(const ts_vesicle *v, int32_t i, vtx_backup *b)
{
    b->area = v->area[i];
    b->curv = v->curv[i];
    b->gauss = v->gauss[i];
    memcpy(b->normal, v->normal[i], sizeof b->normal);
    b->ebend = v->ebend[i];
}

static inline void load_vtx(ts_vesicle *v, int32_t i, const vtx_backup *b)
{
    v->area[i] = b->area;
    v->curv[i] = b->curv;
    v->gauss[i] = b->gauss;
    memcpy(v->normal[i], b->normal, sizeof b->normal);
    v->ebend[i] = b->ebend;
}

/* Metropolis with the reference's draw rule: a uniform is drawn only when dE >= 0. u_fixed >= 0
 * replaces the draw (tests). */
static inline bool metropolis_reject(double dE, ts_rng *rng, double u_fixed)
{
    if (dE < 0) return false;
    double u = rng ? ts_rng_uniform(rng) : u_fixed;
    return exp(-dE) < u;
}

static ts_move_result vertex_move(ts_vesicle *v, int32_t i, const double dx[3], ts_rng *rng,
                                  double u_fixed, ts_move_info *info)
{
    ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    v->count.vertex_attempts++;
    if (info) {
        info->dE = 0;
        info->work = 0;
        memcpy(info->dx, dx, sizeof info->dx);
    }
    double *xi = m->x[i];
    const double xo[3] = {xi[0], xi[1], xi[2]};
    const double xn[3] = {xo[0] + dx[0], xo[1] + dx[1], xo[2] + dx[2]};
    ts_move_result r = TS_MOVE_ACCEPTED;
    if (!isfinite(xn[0]) || !isfinite(xn[1]) || !isfinite(xn[2])) {
        r = TS_REJ_NONFINITE;
        goto done;
    }
    /* 1. bond lengths in [1, dmax] */
    const int nn = m->nn[i];
    const int32_t *ring = m->ring[i];
    const double dmax2 = p->dmax * p->dmax;
    for (int j = 0; j < nn; j++) {
        const double *q = m->x[ring[j]];
        double a = q[0] - xn[0], b = q[1] - xn[1], c = q[2] - xn[2];
        double d2 = a * a + b * b + c * c;
        if (d2 < 1.0 || d2 > dmax2) {
            r = TS_REJ_BOND_LENGTH;
            goto done;
        }
    }
    /* 2. adhesion floor */
    if (p->adhesion_on && ts_energy_below_floor(v, xn)) {
        r = TS_REJ_FLOOR;
        goto done;
    }
    /* 3. self-avoidance: every other vertex farther than 1 */
    if (ts_spatial_any_within(&v->grid, (const double (*)[3])m->x, xn, i, 1.0)) {
        r = TS_REJ_SELF_AVOID;
        goto done;
    }

    /* energy change */
    tri_backup tb[TS_MAX_VALENCE];
    vtx_backup vb[TS_MAX_VALENCE + 1];
    const int32_t *star = m->star[i];
    for (int j = 0; j < nn; j++) save_tri(v, star[j], &tb[j]);
    save_vtx(v, i, &vb[0]);
    for (int j = 0; j < nn; j++) save_vtx(v, ring[j], &vb[j + 1]);

    xi[0] = xn[0];
    xi[1] = xn[1];
    xi[2] = xn[2];
    double dV = 0, dA = 0, dS = 0;
    for (int j = 0; j < nn; j++) {
        int32_t t = star[j];
        ts_geom_triangle(v, t);
        dV += v->tvol[t] - tb[j].vol;
        dA += v->tarea[t] - tb[j].area;
        if (p->stretch_on) {
            v->estretch[t] = ts_energy_stretching(v, v->tarea[t]);
            dS += v->estretch[t] - tb[j].stretch;
        }
    }
    ts_geom_vertex(v, i);
    v->ebend[i] = ts_energy_bending(v, i);
    double dE = v->ebend[i] - vb[0].ebend;
    for (int j = 0; j < nn; j++) {
        int32_t k = ring[j];
        ts_geom_vertex(v, k);
        v->ebend[k] = ts_energy_bending(v, k);
        dE += v->ebend[k] - vb[j + 1].ebend;
    }
    if (p->pressure_on) dE -= p->pressure * dV;
    if (p->constarea == 2 && fabs(v->total_area + dA - v->A0) > v->epsarea) {
        r = TS_REJ_AREA;
        goto restore;
    }
    if (p->constvol == 2 && fabs(v->volume + dV - v->V0) > v->epsvol) {
        r = TS_REJ_VOLUME;
        goto restore;
    }
    /* active work with the trial-state normals (reference §5.4 step 7, D11) */
    double dir[3] = {0, 0, 0}, work = 0;
    bool active = ts_energy_force_direction(v, i, dir);
    if (active) {
        work = v->f[i] * (dir[0] * dx[0] + dir[1] * dx[1] + dir[2] * dx[2]);
        dE -= work;
    }
    /* force balance along z: uniform body force -F_z/N per vertex (reference §8.6 with FIX D10) */
    if (p->force_balance_z && v->fz_total > 0) dE += v->fz_total * dx[2] / m->nv;
    dE += dS;
    double eadh_new = 0;
    if (p->adhesion_on) {
        eadh_new = ts_energy_adhesion(v, i, xn);
        dE += eadh_new - v->eadh[i];
    }
    if (info) {
        info->dE = dE;
        info->work = work;
    }
    if (!isfinite(dE)) {
        r = TS_REJ_NONFINITE;
        goto restore;
    }
    if (metropolis_reject(dE, rng, u_fixed)) {
        r = TS_REJ_METROPOLIS;
        goto restore;
    }
    /* accept */
    ts_spatial_update(&v->grid, (const double (*)[3])m->x, i);
    v->volume += dV;
    v->total_area += dA;
    if (p->adhesion_on) v->eadh[i] = eadh_new;
    if (active) {
        v->fz_total += v->f[i] * (dir[2] - v->fdir[i][2]);
        memcpy(v->fdir[i], dir, sizeof dir);
        v->count.work += work;
    }
    goto done;

restore:
    xi[0] = xo[0];
    xi[1] = xo[1];
    xi[2] = xo[2];
    for (int j = 0; j < nn; j++) load_tri(v, star[j], &tb[j]);
    load_vtx(v, i, &vb[0]);
    for (int j = 0; j < nn; j++) load_vtx(v, ring[j], &vb[j + 1]);
done:
    v->count.vertex_result[r]++;
    return r;
}

ts_move_result ts_move_vertex(ts_vesicle *v, int32_t i, ts_rng *rng, ts_move_info *info)
{
    /* Proposal (reference §5.1): radius uniform in [0, stepsize], isotropic direction. */
    double r = v->p.stepsize * ts_rng_uniform(rng);
    double phi = 2.0 * 3.14159265358979323846 * ts_rng_uniform(rng);
    double ct = 2.0 * ts_rng_uniform(rng) - 1.0;
    double st = sqrt(1.0 - ct * ct);
    double dx[3] = {r * st * cos(phi), r * st * sin(phi), r * ct};
    return vertex_move(v, i, dx, rng, 0.0, info);
}

ts_move_result ts_move_vertex_by(ts_vesicle *v, int32_t i, const double dx[3], double u, ts_move_info *info)
{
    return vertex_move(v, i, dx, NULL, u, info);
}

/* ---- bond flip ---------------------------------------------------------------------------------- */

/* Remove ring[v][pos]; the two star triangles on either side of it are replaced by merged. */
static void ring_remove(ts_mesh *m, int32_t v, int pos, int32_t merged)
{
    int n = m->nn[v];
    int32_t *r = m->ring[v], *s = m->star[v];
    if (pos > 0) {
        memmove(r + pos, r + pos + 1, sizeof(int32_t) * (size_t)(n - 1 - pos));
        s[pos - 1] = merged;
        memmove(s + pos, s + pos + 1, sizeof(int32_t) * (size_t)(n - 1 - pos));
    } else {
        memmove(r, r + 1, sizeof(int32_t) * (size_t)(n - 1));
        memmove(s, s + 1, sizeof(int32_t) * (size_t)(n - 1));
        s[n - 2] = merged;
    }
    m->nn[v] = n - 1;
}

/* Insert u into the ring of v after position a; star[a] becomes t1 (between ring[a] and u) and t2
 * is inserted after it (between u and the old ring[a+1]). */
static void ring_insert(ts_mesh *m, int32_t v, int a, int32_t u, int32_t t1, int32_t t2)
{
    int n = m->nn[v];
    int32_t *r = m->ring[v], *s = m->star[v];
    memmove(r + a + 2, r + a + 1, sizeof(int32_t) * (size_t)(n - 1 - a));
    r[a + 1] = u;
    s[a] = t1;
    memmove(s + a + 2, s + a + 1, sizeof(int32_t) * (size_t)(n - 1 - a));
    s[a + 1] = t2;
    m->nn[v] = n + 1;
}

static inline void replace3(int32_t *T, int32_t from, int32_t to)
{
    for (int c = 0; c < 3; c++)
        if (T[c] == from) T[c] = to;
}

typedef struct row_backup {
    int32_t nn, ring[TS_MAX_VALENCE], star[TS_MAX_VALENCE];
} row_backup;

static inline void save_row(const ts_mesh *m, int32_t v, row_backup *b)
{
    b->nn = m->nn[v];
    memcpy(b->ring, m->ring[v], sizeof b->ring);
    memcpy(b->star, m->star[v], sizeof b->star);
}

static inline void load_row(ts_mesh *m, int32_t v, const row_backup *b)
{
    m->nn[v] = b->nn;
    memcpy(m->ring[v], b->ring, sizeof b->ring);
    memcpy(m->star[v], b->star, sizeof b->star);
}

static ts_move_result flip(ts_vesicle *v, int32_t b, ts_rng *rng, double u_fixed, ts_move_info *info)
{
    ts_mesh *m = &v->m;
    const ts_params *p = &v->p;
    v->count.flip_attempts++;
    if (info) {
        info->dE = 0;
        info->work = 0;
        info->dx[0] = info->dx[1] = info->dx[2] = 0;
    }
    ts_move_result r = TS_MOVE_ACCEPTED;
    const int32_t it = m->bond[b][0], k = m->bond[b][1];
    const int n_it = m->nn[it];
    const int j = ts_mesh_ring_index(m, it, k);
    const int jm = j > 0 ? j - 1 : n_it - 1, jp = j + 1 < n_it ? j + 1 : 0;
    const int32_t km = m->ring[it][jm], kp = m->ring[it][jp];
    /* cheap hard checks first: valence floor and ceiling, topology, new bond length */
    if (n_it <= TS_MIN_VALENCE || m->nn[k] <= TS_MIN_VALENCE || m->nn[km] >= TS_MAX_VALENCE ||
        m->nn[kp] >= TS_MAX_VALENCE) {
        r = TS_REJ_VALENCE;
        goto done;
    }
    if (ts_mesh_ring_index(m, km, kp) >= 0) {
        r = TS_REJ_TOPOLOGY;
        goto done;
    }
    {
        const double *a = m->x[km], *c = m->x[kp];
        double d0 = a[0] - c[0], d1 = a[1] - c[1], d2 = a[2] - c[2];
        if (d0 * d0 + d1 * d1 + d2 * d2 > p->dmax * p->dmax) {
            r = TS_REJ_BOND_LENGTH;
            goto done;
        }
    }
    const int32_t lm = m->star[it][jm]; /* (it, km, k) */
    const int32_t lp = m->star[it][j];  /* (it, k, kp) */
    const int32_t quad[4] = {it, k, km, kp};
    row_backup rb[4];
    vtx_backup vb[4];
    tri_backup tbm, tbp;
    int32_t trm[3], trp[3];
    for (int q = 0; q < 4; q++) {
        save_row(m, quad[q], &rb[q]);
        save_vtx(v, quad[q], &vb[q]);
    }
    save_tri(v, lm, &tbm);
    save_tri(v, lp, &tbp);
    memcpy(trm, m->tri[lm], sizeof trm);
    memcpy(trp, m->tri[lp], sizeof trp);
    const double ebind_old = v->ebind[b];

    /* topology update (reference §6.3), keeping stars aligned with rings */
    ring_remove(m, it, j, lp);
    ring_remove(m, k, ts_mesh_ring_index(m, k, it), lm);
    ring_insert(m, km, ts_mesh_ring_index(m, km, k), kp, lm, lp);
    ring_insert(m, kp, ts_mesh_ring_index(m, kp, it), km, lp, lm);
    replace3(m->tri[lm], it, kp); /* (kp, km, k) */
    replace3(m->tri[lp], k, km);  /* (it, km, kp) */

    ts_geom_triangle(v, lm);
    ts_geom_triangle(v, lp);
    double dE = 0;
    for (int q = 0; q < 4; q++) {
        ts_geom_vertex(v, quad[q]);
        v->ebend[quad[q]] = ts_energy_bending(v, quad[q]);
        dE += v->ebend[quad[q]] - vb[q].ebend;
    }
    double ebind_new = ts_energy_binding(v, km, kp);
    dE += ebind_new - ebind_old;
    if (p->stretch_on) {
        v->estretch[lm] = ts_energy_stretching(v, v->tarea[lm]);
        v->estretch[lp] = ts_energy_stretching(v, v->tarea[lp]);
        dE += v->estretch[lm] + v->estretch[lp] - tbm.stretch - tbp.stretch;
    }
    double dV = v->tvol[lm] + v->tvol[lp] - tbm.vol - tbp.vol;
    double dA = v->tarea[lm] + v->tarea[lp] - tbm.area - tbp.area;
    if (p->pressure_on) dE -= p->pressure * dV;
    if (info) info->dE = dE;
    if (p->constarea == 2 && fabs(v->total_area + dA - v->A0) > v->epsarea) {
        r = TS_REJ_AREA;
        goto restore;
    }
    if (p->constvol == 2 && fabs(v->volume + dV - v->V0) > v->epsvol) {
        r = TS_REJ_VOLUME;
        goto restore;
    }
    if (!isfinite(dE)) {
        r = TS_REJ_NONFINITE;
        goto restore;
    }
    if (metropolis_reject(dE, rng, u_fixed)) {
        r = TS_REJ_METROPOLIS;
        goto restore;
    }
    m->bond[b][0] = km;
    m->bond[b][1] = kp;
    v->ebind[b] = ebind_new;
    v->volume += dV;
    v->total_area += dA;
    goto done;

restore:
    for (int q = 0; q < 4; q++) {
        load_row(m, quad[q], &rb[q]);
        load_vtx(v, quad[q], &vb[q]);
    }
    memcpy(m->tri[lm], trm, sizeof trm);
    memcpy(m->tri[lp], trp, sizeof trp);
    load_tri(v, lm, &tbm);
    load_tri(v, lp, &tbp);
done:
    v->count.flip_result[r]++;
    return r;
}

ts_move_result ts_move_flip(ts_vesicle *v, int32_t b, ts_rng *rng, ts_move_info *info)
{
    return flip(v, b, rng, 0.0, info);
}

ts_move_result ts_move_flip_u(ts_vesicle *v, int32_t b, double u, ts_move_info *info)
{
    return flip(v, b, NULL, u, info);
}

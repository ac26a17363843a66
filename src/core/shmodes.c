/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "shmodes.h"

#include <gsl/gsl_sf_legendre.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geometry.h"
#include "sweep.h"

int ts_shmodes_init(ts_shmodes *s, int lmax, int32_t nv)
{
    memset(s, 0, sizeof *s);
    if (lmax < 0 || lmax > 200 || nv < 1) return -1;
    const size_t nlm = (size_t)ts_shm_nlm(lmax);
    s->lmax = lmax;
    s->nv = nv;
    s->weight = malloc(sizeof(double) * (size_t)nv);
    s->legendre = malloc(sizeof(double) * gsl_sf_legendre_array_n((size_t)lmax));
    s->ylm = malloc(sizeof(double) * nlm);
    s->ulm = calloc(nlm, sizeof(double));
    if (!s->weight || !s->legendre || !s->ylm || !s->ulm) {
        ts_shmodes_free(s);
        return -1;
    }
    return 0;
}

void ts_shmodes_free(ts_shmodes *s)
{
    free(s->weight);
    free(s->legendre);
    free(s->ylm);
    free(s->ulm);
    memset(s, 0, sizeof *s);
}

void ts_shmodes_ylm_real(int lmax, double cos_theta, double phi, double *work, double *out)
{
    gsl_sf_legendre_array_e(GSL_SF_LEGENDRE_SPHARM, (size_t)lmax, cos_theta, 1.0, work);
    const double s2 = sqrt(2.0);
    for (int l = 0; l <= lmax; l++) {
        out[ts_shm_lm(l, 0)] = work[gsl_sf_legendre_array_index((size_t)l, 0)];
        for (int m = 1; m <= l; m++) {
            double p = s2 * work[gsl_sf_legendre_array_index((size_t)l, (size_t)m)];
            out[ts_shm_lm(l, m)] = p * cos(m * phi);
            out[ts_shm_lm(l, -m)] = p * sin(m * phi);
        }
    }
}

int ts_shmodes_compute(ts_shmodes *s, const ts_vesicle *v)
{
    const ts_mesh *m = &v->m;
    if (!s->weight || m->nv != s->nv) {
        if (s->ulm) for (int k = 0; k < ts_shm_nlm(s->lmax); k++) s->ulm[k] = NAN;
        s->R = NAN;
        return -1;
    }
    const int lmax = s->lmax, nlm = ts_shm_nlm(lmax);
    double *w = s->weight;
    for (int32_t i = 0; i < m->nv; i++) w[i] = 0;
    double cm[3];
    ts_center_of_mass(v, cm);
    /* solid angle of each triangle seen from cm (van Oosterom and Strackee), a third to each corner */
    for (int32_t t = 0; t < m->nt; t++) {
        const int32_t *T = m->tri[t];
        double a[3], b[3], c[3];
        ts_geom_sub3(m->x[T[0]], cm, a);
        ts_geom_sub3(m->x[T[1]], cm, b);
        ts_geom_sub3(m->x[T[2]], cm, c);
        double bxc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
        double la = sqrt(ts_geom_dot3(a, a)), lb = sqrt(ts_geom_dot3(b, b)), lc = sqrt(ts_geom_dot3(c, c));
        double num = -ts_geom_dot3(a, bxc); /* > 0: the triangles are oriented with inward normals */
        double den = la * lb * lc + ts_geom_dot3(a, b) * lc + ts_geom_dot3(a, c) * lb + ts_geom_dot3(b, c) * la;
        double omega = 2.0 * atan2(num, den);
        for (int k = 0; k < 3; k++) w[T[k]] += omega / 3.0;
    }
    double sw = 0, swr = 0;
    for (int32_t i = 0; i < m->nv; i++) {
        double d[3];
        ts_geom_sub3(m->x[i], cm, d);
        sw += w[i];
        swr += w[i] * sqrt(ts_geom_dot3(d, d));
    }
    if (!(sw > 0) || !(swr > 0)) {
        for (int k = 0; k < nlm; k++) s->ulm[k] = NAN;
        s->R = NAN;
        return -1;
    }
    const double R = swr / sw;
    double *ulm = s->ulm, *y = s->ylm;
    for (int k = 0; k < nlm; k++) ulm[k] = 0;
    for (int32_t i = 0; i < m->nv; i++) {
        double d[3];
        ts_geom_sub3(m->x[i], cm, d);
        double r = sqrt(ts_geom_dot3(d, d));
        if (!(r > 0)) continue;
        double u = r / R - 1.0;
        ts_shmodes_ylm_real(lmax, d[2] / r, atan2(d[1], d[0]), s->legendre, y);
        double wu = w[i] * u;
        for (int k = 0; k < nlm; k++) ulm[k] += wu * y[k];
    }
    s->R = R;
    return 0;
}

double ts_shmodes_power_lm(const ts_shmodes *s, int l, int m)
{
    const double *u = s->ulm;
    if (m == 0) return u[ts_shm_lm(l, 0)] * u[ts_shm_lm(l, 0)];
    double a = u[ts_shm_lm(l, m)], b = u[ts_shm_lm(l, -m)];
    return 0.5 * (a * a + b * b);
}

void ts_shmodes_power_l(int lmax, const double *ulm, double *P)
{
    for (int l = 0; l <= lmax; l++) {
        double s = 0;
        for (int m = -l; m <= l; m++) s += ulm[ts_shm_lm(l, m)] * ulm[ts_shm_lm(l, m)];
        P[l] = s / (2 * l + 1);
    }
}

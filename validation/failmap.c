/* SPDX-License-Identifier: GPL-3.0-or-later
 * ts_validate failmap: where a curvature scheme goes wrong (issue 6, "the stability map"). Short runs
 * from the bipyramid, one parameter varied at a time about a passive base point (kappa 20, c0 0,
 * stepsize 0.15, dmax 1.7); c0 with CMC at 20 % coverage, w 1, f 0; then active CMC (10 %, c0 1, w 1)
 * at large f. Per point: mesh quality (obtuse triangles, edges with a negative cotangent weight,
 * smallest dual area, smallest corner angle), the non-finite rejections the moves counted, the
 * sphere-energy error of the final triangulation projected onto a sphere, and for the active runs the
 * total work, the largest |x - x_cm| and whether any energy went non-finite. Columns and results:
 * docs/accuracy.md, "Chart 4: the failure map". */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "geometry.h"
#include "rng.h"
#include "sweep.h"
#include "valid.h"
#include "vesicle.h"

int ts_val_cmd_failmap(const char *scheme, int nshell, long sweeps, uint64_t seed, FILE *out);

static const double PI = 3.14159265358979323846;

typedef struct fm_point {
    const char *parameter;
    double value;
    double kappa, c0, stepsize, dmax, f;
    double rho; /* CMC coverage */
} fm_point;

typedef struct fm_row {
    double obtuse, negcot, min_area, min_angle;
    int degenerate; /* triangles with a corner below 1 degree */
    unsigned long long nf_vertex, nf_flip;
    double energy_err, work, max_r, acc_v, acc_f;
    int nonfinite_energy;
    int folded; /* triangles turned over by the projection onto the sphere */
    double e_total; /* total energy after the sweeps */
} fm_row;

static void mesh_quality(const ts_vesicle *v, fm_row *r, double *wsum)
{
    const int32_t nt = v->m.nt, nb = v->m.nb;
    for (int32_t b = 0; b < nb; b++) wsum[b] = 0;
    double amin = INFINITY;
    int32_t obtuse = 0, degen = 0;
    for (int32_t t = 0; t < nt; t++) {
        bool obt = false, dg = false;
        double cot[3];
        ts_geom_triangle_shape(v, t, NULL, cot);
        for (int k = 0; k < 3; k++) {
            const double c = cot[k];
            const double ang = atan2(1.0, c); /* corner angle in (0, pi) */
            if (!(ang >= amin)) amin = ang;
            if (!(c > 0)) obt = true;
            if (!(ang >= PI / 180)) dg = true;
            const int32_t e = v->tbond[t][k];
            if (e >= 0) wsum[e] += c;
        }
        obtuse += obt;
        degen += dg;
    }
    int32_t neg = 0;
    for (int32_t b = 0; b < nb; b++) neg += !(wsum[b] >= 0);
    double vmin = INFINITY;
    for (int32_t i = 0; i < v->m.nv; i++)
        if (!(v->vr[i].area >= vmin)) vmin = v->vr[i].area;
    r->obtuse = (double)obtuse / nt;
    r->negcot = (double)neg / nb;
    r->min_area = vmin;
    r->min_angle = amin * 180 / PI;
    r->degenerate = degen;
}

static int run_point(const fm_point *pt, ts_scheme scheme, int nshell, long sweeps, uint64_t seed, fm_row *r)
{
    ts_params p;
    ts_val_passive_params(&p, nshell, pt->kappa, scheme);
    p.stepsize = pt->stepsize;
    p.dmax = pt->dmax;
    const int nv = 5 * nshell * nshell + 2;
    if (pt->rho > 0) {
        p.ncmc = (int)lround(pt->rho * nv);
        p.c0 = pt->c0;
        p.w = 1.0;
        p.f = pt->f;
        p.force_model = TS_FORCE_NORMAL;
    }
    ts_rng *rng = ts_rng_create(seed);
    ts_vesicle v;
    if (!rng || ts_vesicle_create(&v, &p, rng) != 0) {
        ts_rng_destroy(rng);
        return -1;
    }
    memset(r, 0, sizeof *r);
    for (long s = 0; s < sweeps; s++) {
        ts_sweep(&v, rng);
        if (ts_center(&v) != 0) break;
        ts_energy e;
        ts_energy_sum(&v, &e);
        if (!isfinite(e.total)) r->nonfinite_energy = 1;
    }
    /* the largest distance from the centre of mass at the end (a runaway shows here) */
    double max_r = 0, cm[3];
    ts_center_of_mass(&v, cm);
    for (int32_t i = 0; i < v.m.nv; i++) {
        double d[3] = {v.m.x[i][0] - cm[0], v.m.x[i][1] - cm[1], v.m.x[i][2] - cm[2]};
        double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(l <= max_r)) max_r = l;
    }
    ts_energy e;
    ts_energy_full(&v, &e);
    if (!isfinite(e.total)) r->nonfinite_energy = 1;
    r->e_total = e.total;
    double *wsum = calloc((size_t)v.m.nb + 1, sizeof *wsum);
    if (!wsum) {
        ts_vesicle_free(&v);
        ts_rng_destroy(rng);
        return -1;
    }
    mesh_quality(&v, r, wsum);
    r->nf_vertex = (unsigned long long)v.count.vertex_result[TS_REJ_NONFINITE];
    r->nf_flip = (unsigned long long)v.count.flip_result[TS_REJ_NONFINITE];
    r->work = v.count.work;
    r->max_r = max_r;
    r->acc_v = v.count.vertex_attempts ? (double)v.count.vertex_result[TS_MOVE_ACCEPTED] / (double)v.count.vertex_attempts : 0;
    r->acc_f = v.count.flip_attempts ? (double)v.count.flip_result[TS_MOVE_ACCEPTED] / (double)v.count.flip_attempts : 0;
    /* sphere-energy error of this triangulation: project onto the sphere on which the mean bond is 1.3,
     * c0 = 0 everywhere, compare the bending energy with 8 pi kappa (the mesh is destroyed) */
    ts_val_project_sphere(&v, 1.0);
    ts_vesicle_refresh(&v);
    const double R = 1.3 / ts_val_mean_bond(&v);
    ts_val_project_sphere(&v, R);
    ts_vesicle_refresh(&v);
    r->folded = (int)ts_val_folded_triangles(&v);
    for (int32_t i = 0; i < v.m.nv; i++) v.vr[i].c0 = 0.0, v.vr[i].kappa = pt->kappa;
    ts_energy_full(&v, &e);
    r->energy_err = e.bending / (8 * PI * pt->kappa) - 1;
    free(wsum);
    ts_vesicle_free(&v);
    ts_rng_destroy(rng);
    return 0;
}

int ts_val_cmd_failmap(const char *scheme, int nshell, long sweeps, uint64_t seed, FILE *out)
{
    /* base point: passive, kappa 20, stepsize 0.15, dmax 1.7 */
    fm_point pts[64];
    int n = 0;
    const fm_point base = {"", 0, 20.0, 0.0, 0.15, 1.7, 0.0, 0.0};
    static const double kap[] = {5, 20, 50}, c0s[] = {0, 0.5, 1, 1.5}, steps[] = {0.05, 0.15, 0.3},
                        dmaxs[] = {1.5, 1.7, 2.0, 2.3}, fs[] = {1, 2, 5};
    for (int k = 0; k < 3; k++) pts[n] = base, pts[n].parameter = "kappa", pts[n].value = pts[n].kappa = kap[k], n++;
    for (int k = 0; k < 4; k++)
        pts[n] = base, pts[n].parameter = "c0", pts[n].value = pts[n].c0 = c0s[k], pts[n].rho = 0.2, n++;
    for (int k = 0; k < 3; k++)
        pts[n] = base, pts[n].parameter = "stepsize", pts[n].value = pts[n].stepsize = steps[k], n++;
    for (int k = 0; k < 4; k++) pts[n] = base, pts[n].parameter = "dmax", pts[n].value = pts[n].dmax = dmaxs[k], n++;
    for (int k = 0; k < 3; k++)
        pts[n] = base, pts[n].parameter = "f", pts[n].value = pts[n].f = fs[k], pts[n].c0 = 1.0, pts[n].rho = 0.1, n++;

    fprintf(out, "scheme,parameter,value,kappa,c0,stepsize,dmax,f,rho,nshell,nv,sweeps,obtuse_frac,negcot_frac,"
                 "min_vertex_area,min_angle_deg,degenerate_tri,nonfinite_vertex,nonfinite_flip,energy_err,work,"
                 "max_r,e_total,nonfinite_energy,folded_projected,acc_vertex,acc_flip,cpu_s\n");
    for (int k = 0; k < ts_val_nschemes; k++) {
        const ts_val_scheme *sc = &ts_val_schemes[k];
        if (scheme && strcmp(scheme, sc->name)) continue;
        for (int q = 0; q < n; q++) {
            const fm_point *pt = &pts[q];
            fm_row r;
            double t0 = ts_val_cpu_seconds();
            if (run_point(pt, sc->id, nshell, sweeps, seed + (uint64_t)q, &r) != 0) return 1;
            double cpu = ts_val_cpu_seconds() - t0;
            fprintf(out, "%s,%s,%g,%g,%g,%g,%g,%g,%g,%d,%d,%ld,%.4f,%.4f,%.4e,%.3f,%d,%llu,%llu,%.4e,%.6g,%.4f,%.6g,%d,%d,%.4f,%.4f,%.3f\n",
                    sc->name, pt->parameter, pt->value, pt->kappa, pt->c0, pt->stepsize, pt->dmax, pt->f, pt->rho,
                    nshell, 5 * nshell * nshell + 2, sweeps, r.obtuse, r.negcot, r.min_area, r.min_angle, r.degenerate,
                    r.nf_vertex, r.nf_flip, r.energy_err, r.work, r.max_r, r.e_total, r.nonfinite_energy, r.folded, r.acc_v, r.acc_f, cpu);
            fflush(out);
            fprintf(stderr, "failmap %s %s = %g: obtuse %.3f, negcot %.3f, min angle %.2f deg, min A %.3g, "
                            "nonfinite %llu/%llu, E err %.3e (folded %d), work %.4g, max r %.2f\n",
                    sc->name, pt->parameter, pt->value, r.obtuse, r.negcot, r.min_angle, r.min_area, r.nf_vertex,
                    r.nf_flip, r.energy_err, r.folded, r.work, r.max_r);
        }
    }
    return 0;
}

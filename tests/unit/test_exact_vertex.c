/* SPDX-License-Identifier: GPL-3.0-or-later
 * Exact small systems for the vertex move (issue 20, docs/validation.md "Tests with known answers").
 *
 * One vertex i of a small vesicle (nshell 3, N = 47) is moved by the real kernel (ts_move_vertex:
 * proposal, hard checks, fast-path energy change, Metropolis) while every other vertex stays where it
 * is and no flip is made. Its stationary distribution is then exactly the Boltzmann weight
 * exp(-E(x)) on the region the hard constraints allow (bonds in [1, dmax], every other vertex farther
 * than 1, the adhesion floor): the proposal is symmetric and the region connected. That weight is
 * integrated here by quadrature on a randomly shifted lattice, with E(x) from an independent
 * implementation of the documented energy (exact_model.h), and compared with the chain:
 *   - <E> (local energy of i and its ring): |z| < 4 with the batch-means error of the chain and the
 *     shift-to-shift error of the quadrature;
 *   - the distribution of the coordinate u = (x - x0) . n0 along the initial normal: chi-square over
 *     bins with at least 25 expected counts, p > 1e-4 (samples thinned to one per T moves; the lag-1
 *     autocorrelation r of the thinned series must be below 0.1, and the chi-square is divided by
 *     (1 + r)/(1 - r), the variance inflation of an AR(1) series, so that the remaining correlation
 *     is not counted as a misfit).
 * Cases: bending (bare vertex, kappa 3), bending with spontaneous curvature (a CMC vertex, c0 0.8),
 * adhesion (the bottom apex over a step potential: floor at z0, well -ad_w within dz).
 *
 * The active force has no Boltzmann form: the work f e(y) . (y - x) uses the normal e at the trial
 * position y (docs/physics-forces.md), so a move and its reverse see different directions and the
 * chain is not reversible (active_rule below). Its stationary distribution is compared instead with
 * an independent simulation of the documented rule (own proposal by angles, own energy and normal,
 * own Metropolis): two-sample chi-square of u, z-tests of <E> and <u>.
 *
 * Sample sizes: 10^5 thinned samples per case (T = 40 moves, 100 for the adhesion case; stepsize 0.5), so the wrong temperature
 * (exp(-0.75 dE)) and a 10 % error of kappa change the u distribution by tens of standard errors. */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exact_model.h"
#include "harness.h"
#include "moves.h"
#include "rng.h"
#include "vesicle.h"

#define NBINS 48
/* Under the sanitizers (CI's ASan/UBSan pass, about 15x slower) the sample sizes are divided by 10
 * and the quadrature budget by 4: that pass checks memory and undefined behaviour; the statistical
 * power is the optimised build's. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
#define NSAMPLES 10000
#define QUAD_POINTS 1e5
#else
#define NSAMPLES 100000
#define QUAD_POINTS 4e5
#endif

typedef struct frame {
    double x0[3], n0[3], t1[3], t2[3];
} frame;

static void make_frame(const ts_vesicle *v, int32_t i, frame *f)
{
    xm_ctx c = {v, -1, {0, 0, 0}};
    double a, k;
    xm_vertex(&c, i, &a, &k, f->n0);
    memcpy(f->x0, v->m.x[i], sizeof f->x0);
    const double *n = f->n0;
    double h[3] = {1, 0, 0};
    if (fabs(n[0]) > 0.8) h[0] = 0, h[1] = 1;
    xm_cross(n, h, f->t1);
    double l = sqrt(xm_dot(f->t1, f->t1));
    for (int q = 0; q < 3; q++) f->t1[q] /= l;
    xm_cross(n, f->t1, f->t2);
}

static void frame_point(const frame *f, double a, double b, double u, double x[3])
{
    for (int q = 0; q < 3; q++) x[q] = f->x0[q] + a * f->t1[q] + b * f->t2[q] + u * f->n0[q];
}

static double frame_u(const frame *f, const double x[3])
{
    double d[3];
    xm_sub(x, f->x0, d);
    return xm_dot(d, f->n0);
}

/* Quadrature of exp(-E) over the allowed region: <E> and the probabilities of the u bins, each as the
 * mean over nshift randomly shifted lattices of spacing hs, with the standard error of that mean. */
typedef struct quad {
    double umin, umax;
    double E, E_se, P[NBINS], P_se[NBINS], u, u_se;
    long points;
} quad;

static void quadrature(const ts_vesicle *v, int32_t i, const frame *f, quad *Q)
{
    xm_ctx c = {v, i, {0, 0, 0}};
    /* coarse scan: the box where the weight is above e^-30 of its largest value */
    const double hc = 0.05, L = 1.8;
    const int nc = (int)(2 * L / hc);
    double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9}, emin = 1e300;
    for (int pass = 0; pass < 2; pass++)
        for (int ia = 0; ia <= nc; ia++)
            for (int ib = 0; ib <= nc; ib++)
                for (int iu = 0; iu <= nc; iu++) {
                    const double g[3] = {-L + ia * hc, -L + ib * hc, -L + iu * hc};
                    frame_point(f, g[0], g[1], g[2], c.xm);
                    if (!xm_allowed(&c)) continue;
                    const double e = xm_local_energy(&c);
                    if (pass == 0) {
                        if (e < emin) emin = e;
                    } else if (e - emin < 30) {
                        for (int q = 0; q < 3; q++) lo[q] = fmin(lo[q], g[q]), hi[q] = fmax(hi[q], g[q]);
                    }
                }
    for (int q = 0; q < 3; q++) lo[q] -= 2 * hc, hi[q] += 2 * hc;
    Q->umin = lo[2], Q->umax = hi[2];
    /* fine lattices, about 4e5 points each: eight planes of u per bin (each bin's probability is then a
     * midpoint rule over its own planes), the lateral spacing from the budget */
    const int nu = 8 * NBINS;
    const double hu = (hi[2] - lo[2]) / nu;
    const double hl = sqrt((hi[0] - lo[0]) * (hi[1] - lo[1]) / (QUAD_POINTS / nu));
    enum { NSHIFT = 6 };
    double Es[NSHIFT], us[NSHIFT], Ps[NSHIFT][NBINS];
    ts_rng *r = ts_rng_create(977);
    Q->points = 0;
    for (int s = 0; s < NSHIFT; s++) {
        const double sh[3] = {hl * ts_rng_uniform(r), hl * ts_rng_uniform(r), hu * ts_rng_uniform(r)};
        double Z = 0, ZE = 0, Zu = 0, Zb[NBINS] = {0};
        for (double a = lo[0] + sh[0]; a < hi[0]; a += hl)
            for (double b = lo[1] + sh[1]; b < hi[1]; b += hl)
                for (int ju = 0; ju < nu; ju++) {
                    const double u = lo[2] + sh[2] + ju * hu;
                    frame_point(f, a, b, u, c.xm);
                    if (!xm_allowed(&c)) continue;
                    const double e = xm_local_energy(&c), w = exp(-(e - emin));
                    const int bin = ju / 8;
                    Z += w, ZE += w * e, Zu += w * u, Zb[bin] += w;
                    Q->points++;
                }
        Es[s] = ZE / Z, us[s] = Zu / Z;
        for (int k = 0; k < NBINS; k++) Ps[s][k] = Zb[k] / Z;
    }
    ts_rng_destroy(r);
#define MEAN_SE(arr, m, se)                                                                          \
    do {                                                                                             \
        double s1_ = 0, s2_ = 0;                                                                     \
        for (int s = 0; s < NSHIFT; s++) s1_ += (arr), s2_ += (arr) * (arr);                         \
        (m) = s1_ / NSHIFT;                                                                          \
        (se) = sqrt(fmax(0, (s2_ - s1_ * s1_ / NSHIFT) / (NSHIFT - 1)) / NSHIFT);                   \
    } while (0)
    MEAN_SE(Es[s], Q->E, Q->E_se);
    MEAN_SE(us[s], Q->u, Q->u_se);
    for (int k = 0; k < NBINS; k++) MEAN_SE(Ps[s][k], Q->P[k], Q->P_se[k]);
#undef MEAN_SE
}

/* Samples of a chain: local energy and u, one per THIN moves. */
typedef struct chain {
    double *E, *u;
    long n;
    double accept;
} chain;

static void mean_batch_se(const double *x, long n, double *mean, double *se)
{
    enum { NB = 50 };
    double s = 0, bm[NB], s1 = 0, s2 = 0;
    for (long k = 0; k < n; k++) s += x[k];
    *mean = s / n;
    const long per = n / NB;
    for (int b = 0; b < NB; b++) {
        bm[b] = 0;
        for (long k = b * per; k < (b + 1) * per; k++) bm[b] += x[k] / per;
        s1 += bm[b], s2 += bm[b] * bm[b];
    }
    *se = sqrt(fmax(0, (s2 - s1 * s1 / NB) / (NB - 1)) / NB);
}

static double lag1(const double *x, long n)
{
    double m = 0, c0 = 0, c1 = 0;
    for (long k = 0; k < n; k++) m += x[k] / n;
    for (long k = 0; k < n; k++) {
        c0 += (x[k] - m) * (x[k] - m);
        if (k) c1 += (x[k] - m) * (x[k - 1] - m);
    }
    return c1 / c0;
}

static int ubin(const quad *Q, double u)
{
    int bin = (int)((u - Q->umin) / (Q->umax - Q->umin) * NBINS);
    return bin < 0 ? 0 : bin >= NBINS ? NBINS - 1 : bin;
}

/* The real kernel on vertex i, the rest frozen. */
static void run_kernel(ts_vesicle *v, int32_t i, const frame *f, uint64_t seed, int thin, chain *ch)
{
    ts_rng *rng = ts_rng_create(seed);
    xm_ctx c = {v, i, {0, 0, 0}};
    for (int k = 0; k < 2000; k++) ts_move_vertex(v, i, rng, NULL);
    long acc = 0;
    for (long s = 0; s < ch->n; s++) {
        for (int k = 0; k < thin; k++) acc += ts_move_vertex(v, i, rng, NULL) == TS_MOVE_ACCEPTED;
        memcpy(c.xm, v->m.x[i], sizeof c.xm);
        ch->E[s] = xm_local_energy(&c);
        ch->u[s] = frame_u(f, c.xm);
    }
    ch->accept = (double)acc / (ch->n * thin);
    ts_rng_destroy(rng);
}

/* An independent simulation of the documented vertex move of an active vertex (f, force model 0):
 * radius h U, direction from two angles, the hard constraints, dE = E(y) - E(x) - f n(y) . (y - x)
 * with n(y) the outward normal at the trial position, Metropolis exp(-dE). The core's generator is
 * used only as a source of uniforms. */
static void run_independent(const ts_vesicle *v, int32_t i, const frame *f, double fa, uint64_t seed, int thin,
                            chain *ch)
{
    ts_rng *rng = ts_rng_create(seed);
    xm_ctx c = {v, i, {0, 0, 0}};
    double x[3], ex;
    memcpy(x, v->m.x[i], sizeof x);
    memcpy(c.xm, x, sizeof x);
    ex = xm_local_energy(&c);
    const double h = v->p.stepsize;
    long acc = 0, step = 0;
    for (long s = -2000 / thin; s < ch->n; s++) {
        for (int k = 0; k < thin; k++, step++) {
            const double r = h * ts_rng_uniform(rng);
            const double ct = 2 * ts_rng_uniform(rng) - 1, st = sqrt(1 - ct * ct);
            const double ph = 6.283185307179586 * ts_rng_uniform(rng);
            const double d[3] = {r * st * cos(ph), r * st * sin(ph), r * ct};
            for (int q = 0; q < 3; q++) c.xm[q] = x[q] + d[q];
            if (!xm_allowed(&c)) continue;
            double a, kk, n[3];
            xm_vertex(&c, i, &a, &kk, n);
            const double ey = xm_local_energy(&c);
            const double dE = ey - ex - fa * xm_dot(n, d);
            if (dE >= 0 && exp(-dE) < ts_rng_uniform(rng)) continue;
            memcpy(x, c.xm, sizeof x);
            ex = ey;
            if (s >= 0) acc++;
        }
        if (s < 0) continue;
        ch->E[s] = ex;
        ch->u[s] = frame_u(f, x);
    }
    ch->accept = (double)acc / (ch->n * thin);
    ts_rng_destroy(rng);
}

static void chain_alloc(chain *ch)
{
    ch->n = NSAMPLES;
    ch->E = malloc(sizeof *ch->E * NSAMPLES);
    ch->u = malloc(sizeof *ch->u * NSAMPLES);
}

static void chain_free(chain *ch)
{
    free(ch->E);
    free(ch->u);
}

/* A vesicle of 47 vertices with the given parameter changes; vertex *pick chosen by the case. */
typedef struct xcase {
    const char *name;
    double kappa, c0, f, stepsize;
    int thin;          /* moves per sample */
    bool cmc_vertex;   /* the moved vertex is a CMC (species 1) */
    bool adhesion;     /* step adhesion under the bottom apex, which is the moved vertex */
} xcase;

static int32_t setup(const xcase *xc, ts_vesicle *v)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 3;
    p.ncmc = 0;
    p.kappa = xc->kappa;
    p.c0 = xc->c0;
    p.f = xc->f;
    p.w = 0;
    p.stepsize = xc->stepsize;
    ts_rng *rng = ts_rng_create(3);
    ts_mesh m;
    ts_mesh_bipyramid(&m, 3);
    int32_t i = -1;
    if (xc->adhesion) {
        double zmin = 1e9;
        for (int32_t k = 0; k < m.nv; k++)
            if (m.x[k][2] < zmin) zmin = m.x[k][2], i = k;
        p.adhesion_on = true;
        p.adhesion_model = TS_ADH_STEP;
        p.z_adhesion = zmin - 0.1;
        p.adhesion_cutoff = 0.25;
        p.adhesion_strength = 1.5;
    }
    ts_mesh_free(&m);
    CHECK(ts_vesicle_create(v, &p, rng) == 0);
    ts_rng_destroy(rng);
    if (!xc->adhesion) { /* a valence-6 vertex inside a face: planar ring */
        xm_ctx c = {v, -1, {0, 0, 0}};
        double best = 1e9;
        for (int32_t k = 0; k < v->m.nv; k++) {
            double a, kk;
            xm_vertex(&c, k, &a, &kk, NULL);
            if (v->m.nn[k] == 6 && fabs(kk) < best) best = fabs(kk), i = k;
        }
    }
    if (xc->cmc_vertex) {
        ts_vesicle_set_species(v, i, 1);
        CHECK(ts_vesicle_refresh(v) == 0);
    }
    return i;
}

static void check_against_quadrature(const xcase *xc)
{
    ts_vesicle v;
    const int32_t i = setup(xc, &v);
    frame f;
    make_frame(&v, i, &f);
    quad Q;
    quadrature(&v, i, &f, &Q);
    chain ch;
    chain_alloc(&ch);
    run_kernel(&v, i, &f, 1000 + (uint64_t)xc->kappa, xc->thin, &ch);
    double Em, Ese, um, use;
    mean_batch_se(ch.E, ch.n, &Em, &Ese);
    mean_batch_se(ch.u, ch.n, &um, &use);
    long cnt[NBINS] = {0};
    for (long s = 0; s < ch.n; s++) cnt[ubin(&Q, ch.u[s])]++;
    /* chi-square over bins, merging neighbours until 25 expected counts */
    double chi2 = 0, expct = 0, var = 0, obs = 0;
    int dof = -1;
    for (int k = 0; k < NBINS; k++) {
        expct += ch.n * Q.P[k];
        var += ch.n * Q.P[k] + pow(ch.n * Q.P_se[k], 2);
        obs += cnt[k];
        if (expct >= 25 || k == NBINS - 1) {
            if (expct > 0) chi2 += (obs - expct) * (obs - expct) / var, dof++;
            expct = var = obs = 0;
        }
    }
    /* the residual correlation of the thinned samples inflates the variance of the counts by about
     * (1 + r1)/(1 - r1) (an AR(1) series): the chi-square is divided by it */
    const double r1 = lag1(ch.u, ch.n), infl = r1 > 0 ? (1 + r1) / (1 - r1) : 1.0;
    chi2 /= infl;
    const double pval = gsl_cdf_chisq_Q(chi2, dof);
    const double zE = (Em - Q.E) / sqrt(Ese * Ese + Q.E_se * Q.E_se);
    const double zu = (um - Q.u) / sqrt(use * use + Q.u_se * Q.u_se);
    fprintf(stderr,
            "  %s: vertex %d (valence %d), acceptance %.3f, %ld quadrature points\n"
            "    <E> chain %.4f +- %.4f, quadrature %.4f +- %.4f (z = %.2f)\n"
            "    <u> chain %.5f +- %.5f, quadrature %.5f +- %.5f (z = %.2f); lag-1 autocorrelation %.3f\n"
            "    u distribution: chi2 = %.1f for %d dof (divided by %.3f for the lag-1 correlation), p = %.3g\n",
            xc->name, i, v.m.nn[i], ch.accept, Q.points, Em, Ese, Q.E, Q.E_se, zE, um, use, Q.u, Q.u_se, zu, r1,
            chi2, dof, infl, pval);
    CHECK_MSG(fabs(zE) < 4, "%s: <E> z = %.2f", xc->name, zE);
    CHECK_MSG(fabs(zu) < 4, "%s: <u> z = %.2f", xc->name, zu);
    CHECK_MSG(pval > 1e-4, "%s: chi2 %.1f / %d dof, p = %.3g", xc->name, chi2, dof, pval);
    CHECK_MSG(r1 < 0.1, "%s: thinned samples correlated (%.3f)", xc->name, r1);
    chain_free(&ch);
    ts_vesicle_free(&v);
}

static void bending(void)
{
    const xcase c = {"bending, kappa 3", 3.0, 0.0, 0.0, 0.5, 40, false, false};
    check_against_quadrature(&c);
}

static void bending_c0(void)
{
    const xcase c = {"bending, CMC c0 0.8, kappa 3", 3.0, 0.8, 0.0, 0.5, 40, true, false};
    check_against_quadrature(&c);
}

static void adhesion(void)
{
    const xcase c = {"adhesion step, ad_w 1.5, kappa 3", 3.0, 0.0, 0.0, 0.5, 100, false, true};
    check_against_quadrature(&c);
}

/* Active CMC vertex (f = 2, force model 0) against an independent simulation of the rule. */
static void active_rule(void)
{
    const xcase xc = {"active, f 2, kappa 3", 3.0, 0.0, 2.0, 0.5, 40, true, false};
    ts_vesicle v;
    const int32_t i = setup(&xc, &v);
    frame f;
    make_frame(&v, i, &f);
    chain a, b;
    chain_alloc(&a);
    chain_alloc(&b);
    run_independent(&v, i, &f, xc.f, 77, xc.thin, &b);
    run_kernel(&v, i, &f, 78, xc.thin, &a);
    double Ea, Ease, Eb, Ebse, ua, uase, ub, ubse;
    mean_batch_se(a.E, a.n, &Ea, &Ease);
    mean_batch_se(b.E, b.n, &Eb, &Ebse);
    mean_batch_se(a.u, a.n, &ua, &uase);
    mean_batch_se(b.u, b.n, &ub, &ubse);
    double lo = 1e9, hi = -1e9;
    for (long s = 0; s < a.n; s++) lo = fmin(lo, fmin(a.u[s], b.u[s])), hi = fmax(hi, fmax(a.u[s], b.u[s]));
    long ca[NBINS] = {0}, cb[NBINS] = {0};
    for (long s = 0; s < a.n; s++) {
        int ka = (int)((a.u[s] - lo) / (hi - lo) * NBINS), kb = (int)((b.u[s] - lo) / (hi - lo) * NBINS);
        ca[ka >= NBINS ? NBINS - 1 : ka]++;
        cb[kb >= NBINS ? NBINS - 1 : kb]++;
    }
    double chi2 = 0, sa = 0, sb = 0;
    int dof = -1;
    for (int k = 0; k < NBINS; k++) {
        sa += ca[k], sb += cb[k];
        if (sa + sb >= 50 || k == NBINS - 1) {
            if (sa + sb > 0) chi2 += (sa - sb) * (sa - sb) / (sa + sb), dof++;
            sa = sb = 0;
        }
    }
    const double ra = lag1(a.u, a.n), rb = lag1(b.u, b.n), rr = fmax(ra, rb);
    chi2 /= rr > 0 ? (1 + rr) / (1 - rr) : 1.0; /* as above */
    const double pval = gsl_cdf_chisq_Q(chi2, dof);
    const double zE = (Ea - Eb) / sqrt(Ease * Ease + Ebse * Ebse), zu = (ua - ub) / sqrt(uase * uase + ubse * ubse);
    fprintf(stderr,
            "  %s: vertex %d, acceptance kernel %.3f, independent %.3f\n"
            "    <E> kernel %.4f +- %.4f, independent %.4f +- %.4f (z = %.2f)\n"
            "    <u> kernel %.5f +- %.5f, independent %.5f +- %.5f (z = %.2f); lag-1 %.3f, %.3f\n"
            "    u distributions: two-sample chi2 = %.1f for %d dof, p = %.3g\n",
            xc.name, i, a.accept, b.accept, Ea, Ease, Eb, Ebse, zE, ua, uase, ub, ubse, zu, ra, rb, chi2, dof,
            pval);
    CHECK_MSG(fabs(zE) < 4, "active: <E> z = %.2f", zE);
    CHECK_MSG(fabs(zu) < 4, "active: <u> z = %.2f", zu);
    CHECK_MSG(pval > 1e-4, "active: chi2 %.1f / %d dof, p = %.3g", chi2, dof, pval);
    chain_free(&a);
    chain_free(&b);
    ts_vesicle_free(&v);
}

TEST_MAIN("exact_vertex", bending, bending_c0, adhesion, active_rule)

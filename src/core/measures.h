/* SPDX-License-Identifier: GPL-3.0-or-later
 * measures: the paper's per-snapshot measures of a vesicle (phase-diagram section and SI section 1 of
 * the protrusions paper; docs/output.md, statistics.csv) and per-cluster records, from the state as it
 * stands (positions, topology, species, the cached vertex energies and normals). Clusters are those of
 * clusters.h (CMC: every species but 0; numbered as ts_clusters numbers them). Allocation-free: the
 * caller passes the workspace; never prints; changes nothing.
 *
 * Definitions (formulas in docs/output.md, "statistics.csv"):
 *  - Dual edge of a bond ab: the edge of the circumcentric (Voronoi) dual, from the bond's midpoint to
 *    the circumcentres of its two triangles, length |ab|/2 (cot g1 + cot g2), g1, g2 the angles opposite
 *    the bond. SIGNED: an obtuse opposite angle has a negative cotangent, the circumcentre lies beyond
 *    the bond, and that triangle's part counts negative (as the reference's tspoststat, and as the
 *    circumcentric dual areas of the curvature scheme, so the dual edges around a vertex close its dual
 *    cell). On a Delaunay mesh (g1 + g2 <= pi) the sum is >= 0.
 *  - Boundary length of cluster i, l_{p,i}: sum of the dual edges of the bonds between a CMC vertex of
 *    cluster i and a bare vertex (species 0). Bonds between two CMC, of whatever species, are not
 *    boundary.
 *  - lbar_p = < l_{p,i} / N_i > over the clusters with N_i > 1 (number average); NaN if there is none.
 *  - Segregation S = 2 P(same) - 1 over the CMC-CMC bonds: P(same) is the fraction of the bonds joining
 *    two CMC that join two of the same species (paper Eq. "segregation"); NaN without CMC-CMC bonds.
 *    Per pair (a, b) of CMC species, a != b: the same over the bonds whose two ends are both of species
 *    a or b: S_ab = 2 (n_aa + n_bb) / (n_aa + n_bb + n_ab) - 1; NaN when that count is 0.
 *  - Adhered: a vertex counts as adhered when the adhesion term would give it an energy, i.e. adhesion is
 *    on, the vertex has the adhesive type bit and it is inside the potential's well
 *    (ts_energy_adhered, energy.h: the same test ts_energy_adhesion applies). Fraction over all N
 *    vertices; NaN when adhesion is off (adhesion_switch false or adhesion model 0).
 *  - Bending energy split: sum of the cached vertex bending energies v->vr[i].ebend over species 0
 *    (bare) and over species != 0 (CMC); the two add to E_bending up to rounding. */
#ifndef TS_CORE_MEASURES_H
#define TS_CORE_MEASURES_H

#include <stddef.h>
#include <stdint.h>

#include "clusters.h"
#include "mesh.h"
#include "params.h"
#include "vesicle.h"

/* The measures of one snapshot. */
typedef struct ts_measures {
    /* clusters (as ts_cluster_stats) and beyond */
    ts_cluster_stats cl;      /* ncmc, nclusters, largest, mean <N>, weight_mean sum N^2 / sum N */
    int32_t nclusters_multi;  /* clusters with more than one CMC */
    double largest_share;     /* largest / ncmc: share of the CMC in the largest cluster; NaN without CMC */

    /* CMC-bare boundary */
    double boundary_total;    /* sum of l_{p,i} over all clusters, single CMC included */
    double lbar_p;            /* < l_{p,i} / N_i > over clusters with N_i > 1; NaN if none */

    /* segregation: nbond[a][b] (a, b >= 1, symmetric) counts the CMC-CMC bonds between species a and b */
    int64_t nbond[TS_MAX_SPECIES][TS_MAX_SPECIES];
    int64_t cmc_bonds;        /* sum of nbond over a <= b: all CMC-CMC bonds */
    double S;                 /* 2 P(same) - 1 over all CMC-CMC bonds; NaN if cmc_bonds == 0 */
    double S_pair[TS_MAX_SPECIES][TS_MAX_SPECIES]; /* S_ab for CMC species a != b (symmetric); NaN where
                                                    * undefined; entries with a or b = 0, or a = b, NaN */

    /* adhesion */
    int32_t nadhered;         /* vertices counted as adhered (0 when adhesion is off) */
    double adhered_fraction;  /* nadhered / N; NaN when adhesion is off */

    /* bending energy by kind of vertex */
    double ebend_bare;        /* sum of vr[i].ebend over species 0 */
    double ebend_cmc;         /* sum over species != 0 */
} ts_measures;

/* One cluster of one snapshot (a row of clusters.csv). */
typedef struct ts_cluster_record {
    int32_t id;                              /* cluster index of ts_clusters (0 .. nclusters-1) */
    int32_t size;                            /* N_i, its CMC */
    int32_t species_count[TS_MAX_SPECIES];   /* of which of each species (entry 0 is always 0) */
    double centroid[3];                      /* mean position of its vertices */
    double boundary;                         /* l_{p,i} */
    double force_sum;                        /* sum over its vertices of f_i g_i (g: inhibition factor;
                                              * 0 for vertices without force) */
    double force_vec[3];                     /* sum of f_i g_i e_i (e_i: unit force direction) */
    double force_norm;                       /* |force_vec| */
    int64_t cmc_bonds;                       /* bonds between two of its CMC */
    int64_t same_bonds;                      /* of which between two of the same species */
    double S;                                /* 2 same_bonds / cmc_bonds - 1; NaN if cmc_bonds == 0 */
} ts_cluster_record;

/* Bytes of workspace ts_measures_compute needs for a mesh of nv vertices (suitably aligned for double
 * and int32_t, as malloc returns). */
size_t ts_measures_workspace_size(int32_t nv);

/* Signed length of the dual (Voronoi) edge of the bond between vertices a and b of mesh m:
 * |ab|/2 (cot g1 + cot g2), g1 and g2 the corners opposite the bond in its two triangles (found from
 * a's ring). NaN if b is not a neighbour of a or a triangle is degenerate. */
double ts_measures_dual_edge(const ts_mesh *m, int32_t a, int32_t b);

/* Compute the measures of vesicle v into *out. ws: ts_measures_workspace_size(v->m.nv) bytes; on
 * return its first v->m.nv int32_t are the cluster labels of ts_clusters (-1 for bare vertices), the
 * rest is scratch. If rec is not NULL, the records of clusters 0 .. min(nclusters, cap) - 1 are
 * written to rec[0 ..] (cap >= v->m.nv always suffices; a cluster needs at least one CMC); the force
 * fields evaluate each CMC's active force from the current caches (ts_energy_force_direction), which for
 * the Vicsek models searches its neighbourhood, so records cost more than the measures alone.
 * Returns the number of clusters (out->cl.nclusters). */
int32_t ts_measures_compute(const ts_vesicle *v, void *ws, ts_measures *out, ts_cluster_record *rec,
                            int32_t cap);

/* The cluster labels that ts_measures_compute leaves at the start of its workspace. */
static inline const int32_t *ts_measures_labels(const void *ws) { return (const int32_t *)ws; }

#endif

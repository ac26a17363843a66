/* SPDX-License-Identifier: GPL-3.0-or-later
 * observe: what a caller reads from a simulation: sizes and schedule, observables, and copies of the
 * mesh arrays. Fills the public structs field by field (never the internal layout) and only as far as
 * the caller's struct size reaches (the ABI rule of include/trisurf/trisurf.h). */
#include "sim_internal.h"

#include <string.h>

#include "clusters.h"
#include "energy.h"
#include "sweep.h"

/* The first published sizes: a caller's struct must reach at least this far. */
#define INFO_MIN_SIZE (offsetof(ts_sim_info, sweeps_done) + sizeof(uint64_t))
#define OBS_MIN_SIZE (offsetof(ts_observables, weighted_cluster_size) + sizeof(double))

static ts_status check_out(ts_sim *sim, const char *what, const void *out, size_t size, size_t min)
{
    if (!sim) return TS_ERR_ARGUMENT;
    ts_api_set_error(sim, NULL);
    if (!out) return ts_api_fail(sim, TS_ERR_ARGUMENT, "%s: the output pointer is NULL", what);
    if (size < min)
        return ts_api_fail(sim, TS_ERR_ARGUMENT, "%s: size %zu is smaller than the struct's first version (%zu)",
                           what, size, min);
    return TS_OK;
}

ts_status ts_sim_get_info(ts_sim *sim, ts_sim_info *out, size_t size)
{
    ts_status st = check_out(sim, "ts_sim_get_info", out, size, INFO_MIN_SIZE);
    if (st != TS_OK) return st;
    const ts_vesicle *v = &sim->v;
    ts_sim_info i;
    memset(&i, 0, sizeof i);
    i.vertices = v->m.nv;
    i.bonds = v->m.nb;
    i.triangles = v->m.nt;
    i.species = v->p.nspecies;
    i.seed = sim->meta.seed;
    i.mcsweeps = v->p.mcsweeps;
    i.inititer = v->p.inititer;
    i.iterations = v->p.iterations;
    i.iteration = sim->meta.next_iteration;
    i.sweep_in_iteration = sim->meta.next_sweep;
    i.sweeps_done = sim->meta.sweeps_done;
    memcpy(out, &i, size < sizeof i ? size : sizeof i);
    return TS_OK;
}

ts_status ts_sim_get_observables(ts_sim *sim, ts_observables *out, size_t size)
{
    ts_status st = check_out(sim, "ts_sim_get_observables", out, size, OBS_MIN_SIZE);
    if (st != TS_OK) return st;
    const ts_vesicle *v = &sim->v;
    ts_observables o;
    memset(&o, 0, sizeof o);
    o.volume = v->volume;
    o.area = v->total_area;
    o.volume_target = v->V0;
    o.area_target = v->A0;
    ts_energy e;
    ts_energy_sum(v, &e);
    o.energy_total = e.total;
    o.energy_bending = e.bending;
    o.energy_binding = e.binding;
    o.energy_adhesion = e.adhesion;
    o.energy_pressure = e.pressure;
    o.energy_stretching = e.stretching;
    o.active_work = v->count.work;
    if (ts_gyration_eigen(v, o.gyration) != 0)
        return ts_api_fail(sim, TS_ERR_INTERNAL, "ts_sim_get_observables: the gyration tensor's eigenvalues failed");
    ts_center_of_mass(v, o.center_of_mass);
    o.vertex_attempts = v->count.vertex_attempts;
    o.vertex_accepted = v->count.vertex_result[TS_MOVE_ACCEPTED];
    o.flip_attempts = v->count.flip_attempts;
    o.flip_accepted = v->count.flip_result[TS_MOVE_ACCEPTED];
    ts_cluster_stats cs;
    ts_clusters(&v->m, v->species, sim->cluster_ws, &cs);
    o.cmc = cs.ncmc;
    o.clusters = cs.nclusters;
    o.largest_cluster = cs.largest;
    o.mean_cluster_size = cs.mean;
    o.weighted_cluster_size = cs.weight_mean;
    memcpy(out, &o, size < sizeof o ? size : sizeof o);
    return TS_OK;
}

static ts_status check_buffer(ts_sim *sim, const char *what, const void *out, size_t count, size_t need)
{
    if (!sim) return TS_ERR_ARGUMENT;
    ts_api_set_error(sim, NULL);
    if (!out) return ts_api_fail(sim, TS_ERR_ARGUMENT, "%s: the buffer is NULL", what);
    if (count < need)
        return ts_api_fail(sim, TS_ERR_ARGUMENT, "%s: the buffer holds %zu elements, %zu are needed", what, count,
                           need);
    return TS_OK;
}

ts_status ts_sim_copy_positions(ts_sim *sim, double *xyz, size_t count)
{
    ts_status st = check_buffer(sim, "ts_sim_copy_positions", xyz, count, sim ? 3 * (size_t)sim->v.m.nv : 0);
    if (st != TS_OK) return st;
    memcpy(xyz, sim->v.m.x, sizeof(double) * 3 * (size_t)sim->v.m.nv);
    return TS_OK;
}

ts_status ts_sim_copy_triangles(ts_sim *sim, int32_t *tri, size_t count)
{
    const ts_mesh *m = sim ? &sim->v.m : NULL;
    ts_status st = check_buffer(sim, "ts_sim_copy_triangles", tri, count, m ? 3 * (size_t)m->nt : 0);
    if (st != TS_OK) return st;
    /* the core's (a, b, c) has its right-hand normal inward (mesh.h): outward is (a, c, b) */
    for (int32_t t = 0; t < m->nt; t++) {
        tri[3 * t] = m->tri[t][0];
        tri[3 * t + 1] = m->tri[t][2];
        tri[3 * t + 2] = m->tri[t][1];
    }
    return TS_OK;
}

ts_status ts_sim_copy_bonds(ts_sim *sim, int32_t *bond, size_t count)
{
    ts_status st = check_buffer(sim, "ts_sim_copy_bonds", bond, count, sim ? 2 * (size_t)sim->v.m.nb : 0);
    if (st != TS_OK) return st;
    memcpy(bond, sim->v.m.bond, sizeof(int32_t) * 2 * (size_t)sim->v.m.nb);
    return TS_OK;
}

ts_status ts_sim_copy_species(ts_sim *sim, int32_t *species, size_t count)
{
    ts_status st = check_buffer(sim, "ts_sim_copy_species", species, count, sim ? (size_t)sim->v.m.nv : 0);
    if (st != TS_OK) return st;
    for (int32_t i = 0; i < sim->v.m.nv; i++) species[i] = sim->v.species[i];
    return TS_OK;
}

ts_status ts_sim_copy_vertex_field(ts_sim *sim, ts_vertex_field field, double *out, size_t count)
{
    ts_status st = check_buffer(sim, "ts_sim_copy_vertex_field", out, count, sim ? (size_t)sim->v.m.nv : 0);
    if (st != TS_OK) return st;
    if ((int)field < (int)TS_FIELD_AREA || (int)field > (int)TS_FIELD_NORMAL_Z)
        return ts_api_fail(sim, TS_ERR_ARGUMENT, "ts_sim_copy_vertex_field: unknown field %d", (int)field);
    const ts_vesicle *v = &sim->v;
    for (int32_t i = 0; i < v->m.nv; i++) {
        const ts_vrec *r = &v->vr[i];
        double x = 0.0;
        switch (field) {
        case TS_FIELD_AREA: x = r->area; break;
        case TS_FIELD_MEAN_CURVATURE: x = r->area != 0.0 ? r->curv / (2.0 * r->area) : 0.0; break;
        case TS_FIELD_SPONTANEOUS_CURVATURE: x = r->c0; break;
        case TS_FIELD_BENDING_MODULUS: x = r->kappa; break;
        case TS_FIELD_BENDING_ENERGY: x = r->ebend; break;
        case TS_FIELD_ADHESION_ENERGY: x = v->eadh[i]; break;
        case TS_FIELD_BINDING_STRENGTH: x = v->w[i]; break;
        case TS_FIELD_FORCE: x = v->f[i]; break;
        case TS_FIELD_NORMAL_X: x = r->normal[0]; break;
        case TS_FIELD_NORMAL_Y: x = r->normal[1]; break;
        case TS_FIELD_NORMAL_Z: x = r->normal[2]; break;
        }
        out[i] = x;
    }
    return TS_OK;
}

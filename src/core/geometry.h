/* SPDX-License-Identifier: GPL-3.0-or-later
 * geometry: triangle quantities and the discrete curvature of a vertex star. Reads the vesicle's
 * positions and caches, writes only the caches it is asked to. */
#ifndef TS_CORE_GEOMETRY_H
#define TS_CORE_GEOMETRY_H

#include "vesicle.h"

/* Recompute normal, area, volume, cotangents (and angles if needed) of triangle t. */
void ts_geom_triangle(ts_vesicle *v, int32_t t);

/* The curvature scheme: recompute area, integrated curvature, Gaussian curvature and outward normal of
 * vertex i from its star's cached triangle data. Dispatches on v->p.scheme. */
void ts_geom_vertex(ts_vesicle *v, int32_t i);

#endif

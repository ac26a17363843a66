/* SPDX-License-Identifier: GPL-3.0-or-later
 * sim_internal: the layout behind the public handle ts_sim (include/trisurf/trisurf.h), shared by the
 * files of src/api. Never installed: the public header only names the struct. */
#ifndef TS_API_SIM_INTERNAL_H
#define TS_API_SIM_INTERNAL_H

#include <stdint.h>
#include <stdio.h>

#include <trisurf/trisurf.h>

#include "restart.h"
#include "rng.h"
#include "vesicle.h"

struct ts_sim {
    ts_vesicle v;
    ts_rng *rng;
    /* schedule position and what a restart file needs: next_iteration, next_sweep, sweeps_done,
     * inititer, seed, tape_text (owned), iteration_start */
    ts_restart_meta meta;
    int32_t *cluster_ws; /* ts_clusters workspace, 2 N entries */
    char *error;         /* last error message, malloc'ed; NULL = none */
};

/* A stream that collects the messages the io layer prints; ts_api_msg_end stores them. */
typedef struct ts_api_msg {
    FILE *fp;
    char *buf;
    size_t len;
} ts_api_msg;

/* Open the collector (fp NULL when out of memory: the io layer then prints nothing). */
void ts_api_msg_begin(ts_api_msg *m);
/* Close it; returns the collected text without its trailing newline (malloc'ed, may be NULL). */
char *ts_api_msg_end(ts_api_msg *m);

/* Replace sim's last error by msg (taken over; NULL = none). */
void ts_api_set_error(ts_sim *sim, char *msg);
/* Set sim's last error from a format, and return status. */
ts_status ts_api_fail(ts_sim *sim, ts_status status, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif

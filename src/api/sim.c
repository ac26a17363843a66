/* SPDX-License-Identifier: GPL-3.0-or-later
 * sim: creation, stepping, files and destruction of the public handle (include/trisurf/trisurf.h),
 * over the core (vesicle, sweep, population) and io (tape, restart, vtu). Starts and steps a run the way
 * src/app/main.c does, so that the library and the program give the same bits. Prints nothing: the
 * messages of the io layer are collected into the handle's last error. */
#define _POSIX_C_SOURCE 200809L
#include "sim_internal.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "population.h"
#include "sweep.h"
#include "tape.h"
#include "vtu.h"

/* libconfuse's scanner keeps global state (tape.h): tapes are read one at a time. */
static pthread_mutex_t tape_lock = PTHREAD_MUTEX_INITIALIZER;

void ts_api_msg_begin(ts_api_msg *m)
{
    m->buf = NULL;
    m->len = 0;
    m->fp = open_memstream(&m->buf, &m->len);
}

char *ts_api_msg_end(ts_api_msg *m)
{
    if (!m->fp) return NULL;
    fclose(m->fp);
    m->fp = NULL;
    if (m->buf) {
        while (m->len > 0 && m->buf[m->len - 1] == '\n') m->buf[--m->len] = '\0';
        if (m->len == 0) {
            free(m->buf);
            m->buf = NULL;
        }
    }
    return m->buf;
}

void ts_api_set_error(ts_sim *sim, char *msg)
{
    free(sim->error);
    sim->error = msg;
}

static char *vformat(const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    if (n < 0) return NULL;
    char *s = malloc((size_t)n + 1);
    if (s) vsnprintf(s, (size_t)n + 1, fmt, ap);
    return s;
}

ts_status ts_api_fail(ts_sim *sim, ts_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ts_api_set_error(sim, vformat(fmt, ap));
    va_end(ap);
    return status;
}

const char *ts_sim_last_error(const ts_sim *sim)
{
    if (!sim) return "ts_sim_last_error: the handle is NULL";
    return sim->error ? sim->error : "";
}

const char *ts_sim_tape_text(const ts_sim *sim)
{
    return sim && sim->meta.tape_text ? sim->meta.tape_text : "";
}

/* A seed for tapes whose random_seed is 0, as the program picks one (recorded in the run). */
static uint64_t clock_seed(void)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    uint64_t s = (uint64_t)t.tv_sec * 1000003u ^ (uint64_t)t.tv_nsec ^ ((uint64_t)getpid() << 20);
    s &= 0x7fffffffffffull;
    return s ? s : 1;
}

void ts_sim_destroy(ts_sim *sim)
{
    if (!sim) return;
    ts_vesicle_free(&sim->v);
    ts_rng_destroy(sim->rng);
    ts_restart_meta_clear(&sim->meta);
    free(sim->cluster_ws);
    free(sim->error);
    free(sim);
}

/* The vesicle from a tape, as `trisurf --tape` starts a fresh run. */
static ts_status create_from_tape(ts_sim *sim, const ts_sim_def *def, FILE *err)
{
    ts_tape tape;
    pthread_mutex_lock(&tape_lock);
    int rc = def->tape_path ? ts_tape_load(def->tape_path, def->overrides, &tape, err)
                            : ts_tape_load_text(def->tape_name ? def->tape_name : "<tape text>", def->tape_text,
                                                def->overrides, &tape, err);
    pthread_mutex_unlock(&tape_lock);
    if (rc == TS_TAPE_IO_ERROR) return TS_ERR_IO;
    if (rc != TS_TAPE_OK) return TS_ERR_INPUT;
    ts_params *p = &tape.p;
    if (def->seed != 0) p->seed = def->seed;
    if (p->seed == 0) p->seed = clock_seed();
    ts_status st = TS_OK;
    sim->rng = ts_rng_create(p->seed);
    sim->meta.tape_text = strdup(tape.text ? tape.text : "");
    if (!sim->rng || !sim->meta.tape_text) {
        st = TS_ERR_NOMEM;
        goto out;
    }
    rc = ts_vesicle_create(&sim->v, p, sim->rng);
    if (rc != 0) {
        if (err) fprintf(err, "%s: error: cannot create the vesicle (%s)\n", tape.path,
                         rc == -1 ? "out of memory" : "bad parameters");
        st = rc == -1 ? TS_ERR_NOMEM : TS_ERR_INPUT;
        goto out;
    }
    if (ts_center(&sim->v) != 0) {
        st = TS_ERR_NOMEM;
        goto out;
    }
    ts_vesicle_set_targets(&sim->v);
    sim->meta.seed = p->seed;
    sim->meta.inititer = p->inititer;
    sim->meta.iteration_start = sim->v.count;
out:
    ts_tape_clear(&tape);
    return st;
}

static ts_status create_from_restart(ts_sim *sim, const char *path, FILE *err)
{
    sim->rng = ts_rng_create(1);
    if (!sim->rng) return TS_ERR_NOMEM;
    int rc = ts_restart_read(path, &sim->v, sim->rng, &sim->meta, err);
    if (rc == TS_RESTART_EIO) return TS_ERR_IO;
    if (rc == TS_RESTART_ENOMEM) return TS_ERR_NOMEM;
    if (rc != TS_RESTART_OK) return TS_ERR_FORMAT;
    if (!sim->meta.tape_text && !(sim->meta.tape_text = strdup(""))) return TS_ERR_NOMEM;
    return TS_OK;
}

static void copy_message(const ts_sim_def *def, const char *msg)
{
    if (!def || !def->error || def->error_size == 0) return;
    if (def->struct_size < offsetof(ts_sim_def, error_size) + sizeof def->error_size) return;
    size_t n = strlen(msg);
    if (n >= def->error_size) n = def->error_size - 1;
    memcpy(def->error, msg, n);
    def->error[n] = '\0';
}

static int count_sources(const ts_sim_def *d)
{
    return (d->tape_path != NULL) + (d->tape_text != NULL) + (d->restart_path != NULL);
}

ts_status ts_sim_create(const ts_sim_def *def, ts_sim **out)
{
    if (out) *out = NULL;
    const char *bad = NULL;
    if (!def) bad = "ts_sim_create: def is NULL";
    else if (def->struct_size < offsetof(ts_sim_def, error_size) + sizeof def->error_size)
        bad = "ts_sim_create: def->struct_size is too small (initialise def with ts_sim_default_def())";
    else if (!out) bad = "ts_sim_create: sim is NULL";
    else if (count_sources(def) != 1)
        bad = count_sources(def) == 0 ? "ts_sim_create: no source: set one of tape_path, tape_text, restart_path"
                                      : "ts_sim_create: several sources: set only one of tape_path, tape_text, "
                                        "restart_path";
    else if (def->restart_path && def->overrides && def->overrides[0])
        bad = "ts_sim_create: overrides cannot be applied to a restart file";
    if (bad) {
        copy_message(def, bad);
        return TS_ERR_ARGUMENT;
    }
    ts_sim *sim = calloc(1, sizeof *sim);
    if (!sim) {
        copy_message(def, "ts_sim_create: out of memory");
        return TS_ERR_NOMEM;
    }
    ts_api_msg msg;
    ts_api_msg_begin(&msg);
    ts_status st = def->restart_path ? create_from_restart(sim, def->restart_path, msg.fp)
                                     : create_from_tape(sim, def, msg.fp);
    if (st == TS_OK) {
        sim->cluster_ws = malloc(sizeof(int32_t) * (size_t)(2 * (int64_t)sim->v.m.nv));
        if (!sim->cluster_ws) st = TS_ERR_NOMEM;
    }
    char *text = ts_api_msg_end(&msg);
    if (st != TS_OK) {
        copy_message(def, text ? text : ts_strerror(st));
        free(text);
        /* a vesicle is allocated only on success of its creator, which frees it on failure */
        ts_rng_destroy(sim->rng);
        ts_restart_meta_clear(&sim->meta);
        if (sim->v.m.x) ts_vesicle_free(&sim->v);
        free(sim->cluster_ws);
        free(sim);
        return st;
    }
    free(text); /* notes of a successful tape (e.g. ignored keys) are not errors */
    *out = sim;
    return TS_OK;
}

/* The end of an outer iteration, as the program's run loop does it. */
static ts_status end_iteration(ts_sim *sim)
{
    ts_vesicle *v = &sim->v;
    if (ts_center(v) != 0) return ts_api_fail(sim, TS_ERR_NOMEM, "ts_sim_step: out of memory while centring");
    if (v->p.constvol == 0) v->V0 = v->volume;
    if (v->p.constarea == 0) v->A0 = v->total_area;
    sim->meta.next_iteration++;
    sim->meta.next_sweep = 0;
    sim->meta.iteration_start = v->count;
    return TS_OK;
}

/* Conversions scheduled (tape `convert` sections) at the start of the current iteration. */
static ts_status start_iteration(ts_sim *sim)
{
    ts_vesicle *v = &sim->v;
    for (int q = 0; q < v->p.nconversions; q++) {
        const ts_conversion *cv = &v->p.conversion[q];
        if (cv->at_iteration != sim->meta.next_iteration) continue;
        if (ts_population_convert(v, cv->from, cv->to, cv->fraction, sim->rng) < 0)
            return ts_api_fail(sim, TS_ERR_NOMEM, "ts_sim_step: out of memory in the conversion of iteration %ld",
                               sim->meta.next_iteration);
    }
    return TS_OK;
}

ts_status ts_sim_step(ts_sim *sim, long sweeps)
{
    if (!sim) return TS_ERR_ARGUMENT;
    ts_api_set_error(sim, NULL);
    if (sweeps < 0) return ts_api_fail(sim, TS_ERR_ARGUMENT, "ts_sim_step: negative sweep count %ld", sweeps);
    const long per = sim->v.p.mcsweeps > 0 ? sim->v.p.mcsweeps : 1;
    for (long k = 0; k < sweeps; k++) {
        ts_status st;
        if (sim->meta.next_sweep == 0 && (st = start_iteration(sim)) != TS_OK) return st;
        ts_sweep(&sim->v, sim->rng);
        sim->meta.sweeps_done++;
        if (++sim->meta.next_sweep >= per && (st = end_iteration(sim)) != TS_OK) return st;
    }
    return TS_OK;
}

static ts_status check_path(ts_sim *sim, const char *what, const char *path)
{
    if (!sim) return TS_ERR_ARGUMENT;
    ts_api_set_error(sim, NULL);
    if (!path || !path[0]) return ts_api_fail(sim, TS_ERR_ARGUMENT, "%s: no path given", what);
    return TS_OK;
}

ts_status ts_sim_write_vtu(ts_sim *sim, const char *path)
{
    ts_status st = check_path(sim, "ts_sim_write_vtu", path);
    if (st != TS_OK) return st;
    ts_api_msg msg;
    ts_api_msg_begin(&msg);
    int rc = ts_vtu_write_at(path, &sim->v, sim->meta.tape_text, sim->meta.seed, sim->meta.next_iteration,
                             (long)sim->meta.sweeps_done, msg.fp);
    char *text = ts_api_msg_end(&msg);
    if (rc == TS_VTU_OK) {
        free(text);
        return TS_OK;
    }
    ts_api_set_error(sim, text);
    if (!sim->error) ts_api_fail(sim, TS_ERR_IO, "%s: error: cannot write the snapshot", path);
    return rc == TS_VTU_ENOMEM ? TS_ERR_NOMEM : TS_ERR_IO;
}

ts_status ts_sim_write_restart(ts_sim *sim, const char *path)
{
    ts_status st = check_path(sim, "ts_sim_write_restart", path);
    if (st != TS_OK) return st;
    ts_api_msg msg;
    ts_api_msg_begin(&msg);
    int rc = ts_restart_write(path, &sim->v, sim->rng, &sim->meta, msg.fp);
    char *text = ts_api_msg_end(&msg);
    if (rc == TS_RESTART_OK) {
        free(text);
        return TS_OK;
    }
    ts_api_set_error(sim, text);
    if (!sim->error) ts_api_fail(sim, TS_ERR_IO, "%s: error: cannot write the restart file", path);
    return rc == TS_RESTART_ENOMEM ? TS_ERR_NOMEM : TS_ERR_IO;
}

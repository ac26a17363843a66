/* SPDX-License-Identifier: GPL-3.0-or-later
 * Fuzz target of ts_restart_read_mem: any bytes must give a return code, never a crash, a leak or a
 * partial load; whatever is accepted must be a state the core can run and the writer can reproduce. */
#include "fuzz_restart.h"

#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "restart.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

static void invariants(ts_vesicle *v, ts_rng *rng, ts_restart_meta *m)
{
    const char *why = NULL;
    if (ts_mesh_validate(&v->m, &why) != 0) abort();
    /* what was read re-encodes to a file that reads back to the same state: encoding the second read
     * gives the same bytes as encoding the first (the input itself may differ from both: the reader
     * accepts records and sections in any order, and the writer stamps its own version) */
    uint8_t *buf = NULL;
    size_t len = 0;
    if (ts_restart_encode(v, rng, m, &buf, &len) != TS_RESTART_OK) return; /* out of memory */
    ts_vesicle w;
    ts_restart_meta n;
    ts_rng *r2 = ts_rng_create(2);
    if (r2) {
        if (ts_restart_read_mem(buf, len, "re-encoded", &w, r2, &n, NULL) != TS_RESTART_OK) abort();
        uint8_t *buf2 = NULL;
        size_t len2 = 0;
        if (ts_restart_encode(&w, r2, &n, &buf2, &len2) == TS_RESTART_OK) {
            if (len2 != len || memcmp(buf, buf2, len) != 0) abort();
            free(buf2);
        }
        ts_vesicle_free(&w);
        ts_restart_meta_clear(&n);
        ts_rng_destroy(r2);
    }
    free(buf);
    /* the core runs on what the reader accepted */
    if (v->m.nv <= 2000) {
        ts_sweep(v, rng);
        if (ts_center(v) != 0) return;
        if (ts_mesh_validate(&v->m, &why) != 0) abort();
    }
}

int ts_fuzz_restart_one(const uint8_t *data, size_t size, FILE *err)
{
    ts_rng *rng = ts_rng_create(1);
    if (!rng) return -1;
    ts_vesicle v;
    ts_restart_meta m;
    int rc = ts_restart_read_mem(data, size, "fuzz input", &v, rng, &m, err);
    if (rc == TS_RESTART_OK) {
        invariants(&v, rng, &m);
    } else {
        /* never a partial load */
        static const ts_vesicle zv;
        static const ts_restart_meta zm;
        if (memcmp(&v, &zv, sizeof zv) != 0 || memcmp(&m, &zm, sizeof zm) != 0) abort();
    }
    ts_vesicle_free(&v);
    ts_restart_meta_clear(&m);
    ts_rng_destroy(rng);
    return rc;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ts_fuzz_restart_one(data, size, NULL);
    return 0;
}

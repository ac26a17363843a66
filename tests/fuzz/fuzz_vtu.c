/* SPDX-License-Identifier: GPL-3.0-or-later
 * Fuzz target of the VTU reader and the restore from a snapshot (ts_restore_vtu, with the default
 * parameters): any bytes must give a return code, never a crash, a hang or a leak; an accepted state is
 * a valid mesh on which a sweep runs. The input is written to a temporary file (the reader takes a path;
 * TS_FUZZ_VTU_DIR, default /tmp). */
#define _POSIX_C_SOURCE 200809L
#include "fuzz_targets.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mesh.h"
#include "params.h"
#include "restore_vtu.h"
#include "rng.h"
#include "sweep.h"
#include "vesicle.h"

int ts_fuzz_vtu_one(const uint8_t *data, size_t size, FILE *err)
{
    static char path[256];
    if (!path[0]) {
        const char *dir = getenv("TS_FUZZ_VTU_DIR");
        snprintf(path, sizeof path, "%s/ts_fuzz_vtu_%ld.vtu", dir ? dir : "/tmp", (long)getpid());
    }
    FILE *fp = fopen(path, "wb");
    if (!fp) return -1;
    if (size && fwrite(data, 1, size, fp) != size) {
        fclose(fp);
        return -1;
    }
    if (fclose(fp) != 0) return -1;
    ts_params p;
    ts_params_defaults(&p);
    ts_params_legacy_species(&p);
    ts_vesicle v;
    long it = 0;
    int rc = ts_restore_vtu(path, &p, &v, &it, err);
    remove(path);
    if (rc == TS_RESTORE_OK) {
        const char *why = NULL;
        if (ts_mesh_validate(&v.m, &why) != 0) abort();
        ts_rng *rng = ts_rng_create(1);
        if (rng && v.m.nv <= 200) { /* small states only: the reader is the target */
            ts_sweep(&v, rng);
            if (ts_mesh_validate(&v.m, &why) != 0) abort();
        }
        ts_rng_destroy(rng);
        ts_vesicle_free(&v);
    } else {
        static const ts_vesicle zv;
        if (memcmp(&v, &zv, sizeof zv) != 0) abort(); /* never a partial state */
    }
    return rc;
}

#ifdef TS_LIBFUZZER
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ts_fuzz_vtu_one(data, size, NULL);
    return 0;
}
#endif

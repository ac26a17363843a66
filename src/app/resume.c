/* SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include "resume.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "vtu.h"

/* A key that fixes the mesh, the population or the numbering of a run may not change between
 * segments; the others (run length, strengths, models) may. */
#define FORBID_INT(key, field)                                                                     \
    do {                                                                                           \
        if ((long long)old_p->field != (long long)new_p->field) {                                  \
            fprintf(err, "%s: error: key '%s' cannot change when continuing a run (run has %lld, tape has %lld)\n", \
                    tape_name, key, (long long)old_p->field, (long long)new_p->field);             \
            n++;                                                                                   \
        }                                                                                          \
    } while (0)
#define FORBID_REAL(key, field)                                                                    \
    do {                                                                                           \
        if (old_p->field != new_p->field) {                                                        \
            fprintf(err, "%s: error: key '%s' cannot change when continuing a run (run has %.17g, tape has %.17g)\n", \
                    tape_name, key, old_p->field, new_p->field);                                   \
            n++;                                                                                   \
        }                                                                                          \
    } while (0)

int ts_resume_check(const ts_params *old_p, const ts_params *new_p, const char *tape_name, FILE *err)
{
    int n = 0;
    FORBID_INT("nshell", nshell);
    FORBID_INT("number_of_vertices_with_c0", ncmc);
    FORBID_INT("inititer", inititer);
    FORBID_REAL("dmax", dmax);
    FORBID_INT("constvolswitch", constvol);
    FORBID_INT("constareaswitch", constarea);
    FORBID_INT("type_of_adhesion_model", adhesion_model);
    FORBID_INT("adhesion_switch", adhesion_on);
    FORBID_REAL("z_adhesion", z_adhesion);
    FORBID_REAL("adhesion_radius", adhesion_radius);
    FORBID_INT("allow_xy_plane_movement", allow_xy_movement);
    FORBID_INT("number of species", nspecies);
    for (int s = 1; s < old_p->nspecies && s < new_p->nspecies; s++) {
        if (old_p->species_count[s] != new_p->species_count[s]) {
            fprintf(err, "%s: error: the vertex count of species %d ('%s') cannot change when continuing a run\n",
                    tape_name, s, new_p->species[s].name);
            n++;
        }
    }
    if (new_p->seed != 0 && old_p->seed != 0 && old_p->seed != new_p->seed) {
        fprintf(err,
                "%s: error: key 'random_seed' cannot change when continuing a run (run has %llu, tape has %llu); "
                "the generator continues from its saved state\n",
                tape_name, (unsigned long long)old_p->seed, (unsigned long long)new_p->seed);
        n++;
    }
    return n;
}

int ts_resume_trim_statistics(const char *path, long next_iteration, FILE *err)
{
    FILE *in = fopen(path, "r");
    if (!in) return errno == ENOENT ? 0 : (fprintf(err, "trisurf: error: cannot read %s: %s\n", path, strerror(errno)), 1);
    ts_atomic_file out;
    if (ts_atomic_open(&out, path, err) != 0) {
        fclose(in);
        return 1;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int first = 1;
    while ((len = getline(&line, &cap, in)) > 0) {
        if (line[len - 1] != '\n') break; /* an incomplete last line left by a crash */
        if (!first) {
            const char *c = strchr(line, ',');
            long it = c ? strtol(c + 1, NULL, 10) : -1;
            if (it >= next_iteration || it < 0) continue;
        }
        first = 0;
        fwrite(line, 1, (size_t)len, out.fp);
    }
    free(line);
    int rd = ferror(in);
    fclose(in);
    if (rd) {
        ts_atomic_abort(&out);
        fprintf(err, "trisurf: error: cannot read %s\n", path);
        return 1;
    }
    return ts_atomic_commit(&out, err) ? 1 : 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "pvd.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "vtu.h"

int ts_pvd_write(const char *path, const char *const *files, const long *timesteps, int n, FILE *err)
{
    ts_atomic_file f;
    if (ts_atomic_open(&f, path, err) != TS_VTU_OK) return 1;
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
          "<Collection>\n",
          f.fp);
    for (int i = 0; i < n; i++) {
        fprintf(f.fp, "<DataSet timestep=\"%ld\" group=\"\" part=\"0\" file=\"", timesteps[i]);
        ts_xml_write_escaped(f.fp, files[i], strlen(files[i]), true);
        fputs("\"/>\n", f.fp);
    }
    fputs("</Collection>\n</VTKFile>\n", f.fp);
    return ts_atomic_commit(&f, err) == TS_VTU_OK ? 0 : 1;
}

size_t ts_pvd_legacy_times(char *const *names, long *times, size_t n, long inititer, long mcsweeps)
{
    size_t changed = 0;
    for (size_t i = 0; i < n; i++) {
        const char *s = names[i];
        if (strncmp(s, "timestep_", 9) != 0) continue;
        char *end;
        long k = strtol(s + 9, &end, 10);
        if (end == s + 9 || strcmp(end, ".vtu") != 0 || k < 0 || times[i] != k) continue;
        times[i] = (k + inititer + 1) * mcsweeps;
        changed++;
    }
    return changed;
}

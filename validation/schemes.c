/* SPDX-License-Identifier: GPL-3.0-or-later
 * The curvature schemes that the validation tool and the charts loop over. This is the one place to
 * extend when a scheme is added to enum ts_scheme (src/core/params.h): add one line below, with the
 * name the tape uses for it; every subcommand, CSV file and chart then includes it. */
#include <string.h>

#include "valid.h"

const ts_val_scheme ts_val_schemes[] = {
    {TS_SCHEME_COTAN, "cotangent"},
    {TS_SCHEME_COTAN_MIXED, "cotangent_mixed"},
    {TS_SCHEME_JULICHER, "julicher"},
};
const int ts_val_nschemes = (int)(sizeof ts_val_schemes / sizeof ts_val_schemes[0]);

int ts_val_scheme_find(const char *name)
{
    for (int k = 0; k < ts_val_nschemes; k++)
        if (strcmp(ts_val_schemes[k].name, name) == 0) return k;
    return -1;
}

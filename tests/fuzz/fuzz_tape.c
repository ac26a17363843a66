/* SPDX-License-Identifier: GPL-3.0-or-later
 * Fuzz target of the tape reader (ts_tape_load_text): any bytes must give a return code and messages,
 * never a crash, a hang or a leak. An input whose first byte is '!' carries -c overrides on its first
 * line ("!k=v,k=v\n"), the rest is the tape. An accepted tape must parse again from its effective text
 * to the same parameters (the text every output records). */
#include "fuzz_targets.h"

#include <stdlib.h>
#include <string.h>

#include "tape.h"

int ts_fuzz_tape_one(const uint8_t *data, size_t size, FILE *err)
{
    char *buf = malloc(size + 1);
    if (!buf) return -1;
    memcpy(buf, data, size);
    buf[size] = 0;
    if (strlen(buf) != size) { /* the program refuses a NUL byte before the reader (main.c) */
        free(buf);
        return TS_TAPE_BAD_INPUT;
    }
    const char *text = buf, *overrides = NULL;
    if (buf[0] == '!') {
        char *nl = strchr(buf, '\n');
        overrides = buf + 1;
        if (nl) {
            *nl = 0;
            text = nl + 1;
        } else {
            text = "";
        }
    }
    ts_tape t;
    int rc = ts_tape_load_text("fuzz.tape", text, overrides, &t, err);
    if (rc == TS_TAPE_OK) {
        ts_tape u;
        if (ts_tape_load_text("fuzz.tape (effective)", t.text, NULL, &u, NULL) != TS_TAPE_OK) abort();
        if (memcmp(&t.p, &u.p, sizeof t.p) != 0) abort();
        ts_tape_clear(&u);
    }
    ts_tape_clear(&t);
    free(buf);
    return rc;
}

#ifdef TS_LIBFUZZER
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ts_fuzz_tape_one(data, size, NULL);
    return 0;
}
#endif

/* SPDX-License-Identifier: GPL-3.0-or-later
 * Fuzz target of the restart-file reader (fuzz_restart.c), shared by the libFuzzer build and the plain
 * corpus driver (fuzz_main.c). */
#ifndef TS_TESTS_FUZZ_RESTART_H
#define TS_TESTS_FUZZ_RESTART_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Read data as a restart file; on success check the invariants (the restored mesh validates, re-encoding
 * and re-reading gives the same bytes, a sweep runs) and abort() if one fails. Returns the reader's code
 * (TS_RESTART_*), or -1 if the generator cannot be created. Messages go to err (may be NULL). */
int ts_fuzz_restart_one(const uint8_t *data, size_t size, FILE *err);

/* libFuzzer entry point: ts_fuzz_restart_one without messages; always returns 0. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif

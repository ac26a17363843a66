/* SPDX-License-Identifier: GPL-3.0-or-later
 * Fuzz targets of the tape reader (fuzz_tape.c) and the VTU reader (fuzz_vtu.c), shared by the libFuzzer
 * builds (-DTS_FUZZ=ON, Clang; TS_LIBFUZZER defines the entry point) and the plain corpus driver
 * (fuzz_main.c built with -DTS_FUZZ_TARGET=...). Each returns the reader's code, or -1 if the harness
 * itself failed (memory, temporary file), and abort()s if an invariant fails. */
#ifndef TS_TESTS_FUZZ_TARGETS_H
#define TS_TESTS_FUZZ_TARGETS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

int ts_fuzz_tape_one(const uint8_t *data, size_t size, FILE *err);
int ts_fuzz_vtu_one(const uint8_t *data, size_t size, FILE *err);

#ifdef TS_LIBFUZZER
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
#endif

#endif

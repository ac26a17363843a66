/* SPDX-License-Identifier: GPL-3.0-or-later
 * b64: base64 (RFC 4648 alphabet, '=' padding) for the binary DataArrays of VTK XML files.
 * Pure functions on caller-owned buffers; no allocation, no I/O. */
#ifndef TS_IO_B64_H
#define TS_IO_B64_H

#include <stddef.h>
#include <stdint.h>

/* Number of characters ts_b64_encode writes for n input bytes (no terminator). */
size_t ts_b64_encoded_size(size_t n);

/* Encode n bytes of in into out (at least ts_b64_encoded_size(n) chars; no terminator written).
 * Returns the number of characters written. */
size_t ts_b64_encode(const uint8_t *in, size_t n, char *out);

/* Decode a text of len characters into out (at least 3 * (len / 4) + 3 bytes). Whitespace is skipped.
 * Padding may occur inside the text: each 4-character group is decoded on its own, so a concatenation of
 * separately encoded pieces (how VTK stores a header before the data) decodes to the concatenated bytes.
 * Returns the number of bytes written, or (size_t)-1 on an invalid character or a truncated group. */
size_t ts_b64_decode(const char *in, size_t len, uint8_t *out);

#endif

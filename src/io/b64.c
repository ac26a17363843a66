/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "b64.h"

static const char b64_alphabet[64] = {
    'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H', 'I', 'J', 'K', 'L', 'M', 'N', 'O', 'P',
    'Q', 'R', 'S', 'T', 'U', 'V', 'W', 'X', 'Y', 'Z', 'a', 'b', 'c', 'd', 'e', 'f',
    'g', 'h', 'i', 'j', 'k', 'l', 'm', 'n', 'o', 'p', 'q', 'r', 's', 't', 'u', 'v',
    'w', 'x', 'y', 'z', '0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '+', '/'};

size_t ts_b64_encoded_size(size_t n)
{
    return 4 * ((n + 2) / 3);
}

size_t ts_b64_encode(const uint8_t *in, size_t n, char *out)
{
    size_t o = 0, i = 0;
    for (; i + 3 <= n; i += 3) {
        uint32_t w = (uint32_t)in[i] << 16 | (uint32_t)in[i + 1] << 8 | in[i + 2];
        out[o++] = b64_alphabet[w >> 18];
        out[o++] = b64_alphabet[(w >> 12) & 63];
        out[o++] = b64_alphabet[(w >> 6) & 63];
        out[o++] = b64_alphabet[w & 63];
    }
    if (n - i == 1) {
        uint32_t w = (uint32_t)in[i] << 16;
        out[o++] = b64_alphabet[w >> 18];
        out[o++] = b64_alphabet[(w >> 12) & 63];
        out[o++] = '=';
        out[o++] = '=';
    } else if (n - i == 2) {
        uint32_t w = (uint32_t)in[i] << 16 | (uint32_t)in[i + 1] << 8;
        out[o++] = b64_alphabet[w >> 18];
        out[o++] = b64_alphabet[(w >> 12) & 63];
        out[o++] = b64_alphabet[(w >> 6) & 63];
        out[o++] = '=';
    }
    return o;
}

/* Value of a base64 character, 64 for '=', -1 for whitespace, -2 for anything else. */
static int b64_value(char c)
{
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    if (c == '=') return 64;
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') return -1;
    return -2;
}

size_t ts_b64_decode(const char *in, size_t len, uint8_t *out)
{
    size_t o = 0;
    int group[4];
    int k = 0;
    for (size_t i = 0; i < len; i++) {
        int val = b64_value(in[i]);
        if (val == -1) continue;
        if (val == -2) return (size_t)-1;
        group[k++] = val;
        if (k < 4) continue;
        k = 0;
        /* Padding is allowed only as "xx==" or "xxx=". */
        if (group[0] == 64 || group[1] == 64 || (group[2] == 64 && group[3] != 64))
            return (size_t)-1;
        uint32_t w = (uint32_t)group[0] << 18 | (uint32_t)group[1] << 12;
        out[o++] = (uint8_t)(w >> 16);
        if (group[2] == 64) continue;
        w |= (uint32_t)group[2] << 6;
        out[o++] = (uint8_t)(w >> 8);
        if (group[3] == 64) continue;
        w |= (uint32_t)group[3];
        out[o++] = (uint8_t)w;
    }
    return k == 0 ? o : (size_t)-1;
}

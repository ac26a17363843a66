/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_sbuf: the growable string of the tape reader (token text, the effective tape text, the file
 * read into memory). Header-only. */
#ifndef TS_IO_TAPE_SBUF_H
#define TS_IO_TAPE_SBUF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct sbuf {
    char *s;
    size_t len, cap;
    bool oom;
};

static inline void sb_putn(struct sbuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (n >= SIZE_MAX / 2 - b->len) {
        b->oom = true;
        return;
    }
    size_t need = b->len + n + 1;
    if (need > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < need)
            cap *= 2;
        char *p = realloc(b->s, cap);
        if (!p) {
            b->oom = true;
            return;
        }
        b->s = p;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static inline void sb_puts(struct sbuf *b, const char *s)
{
    sb_putn(b, s, strlen(s));
}

static inline void sb_putc(struct sbuf *b, char c)
{
    sb_putn(b, &c, 1);
}

/* Make sure b->s is a (possibly empty) string. */
static inline char *sb_finish(struct sbuf *b)
{
    sb_putn(b, "", 0);
    if (b->oom) {
        free(b->s);
        b->s = NULL;
    }
    return b->s;
}

#endif

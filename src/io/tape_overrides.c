/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_overrides: the -c items and the effective text of tape_overrides.h. */
#include "tape_overrides.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tape_keys.h"
#include "tape_lex.h"
#include "tape_sbuf.h"

/* Split "k=v,k=v" into items; invalid items are reported and dropped. */
size_t tape_parse_overrides(struct load *ld, const char *s, struct override **out)
{
    *out = NULL;
    if (!s || !*s)
        return 0;
    size_t n = 0, cap = 0;
    struct override *ov = NULL;
    const struct origin cl = {0, true};
    while (*s) {
        const char *end = strchr(s, ',');
        if (!end)
            end = s + strlen(s);
        const char *a = s, *b = end;
        s = *end ? end + 1 : end;
        while (a < b && blank(*a))
            a++;
        while (b > a && blank(b[-1]))
            b--;
        if (a == b)
            continue; /* empty item: ignored, as the reference does */
        int len = (int)(b - a);
        const char *eq = memchr(a, '=', (size_t)(b - a));
        if (!eq) {
            tape_error_at(ld, cl, "tape option '%.*s' is not of the form key=value", len, a);
            continue;
        }
        const char *ke = eq, *vs = eq + 1;
        while (ke > a && blank(ke[-1]))
            ke--;
        while (vs < b && blank(*vs))
            vs++;
        if (ke == a) {
            tape_error_at(ld, cl, "tape option '%.*s' has no key", len, a);
            continue;
        }
        char key[64];
        if ((size_t)(ke - a) >= sizeof key) {
            tape_error_at(ld, cl, "unknown key in tape option '%.*s'", len, a);
            continue;
        }
        memcpy(key, a, (size_t)(ke - a));
        key[ke - a] = '\0';
        int k = tape_find_key(key);
        if (k < 0 && tape_find_section(key) >= 0) {
            tape_error_at(ld, cl,
                          "tape option '%.*s': '%s' is a section; -c cannot add or change sections "
                          "(edit the tape)",
                          len, a, key);
            continue;
        }
        if (k < 0 && tape_find_skey(key, IN_SP | IN_CV) >= 0) {
            tape_error_at(
                ld, cl,
                "tape option '%.*s': '%s' is a key of %s sections; -c changes global keys "
                "only (edit the tape)",
                len, a, key, tape_skey_sections(key));
            continue;
        }
        if (k < 0) {
            char ctx[96];
            snprintf(ctx, sizeof ctx, "tape option '%.*s'", len, a);
            tape_unknown_key(ld, cl, key, ctx);
            continue;
        }
        if (tape_key[k].type == VT_LIST) {
            tape_error_at(ld, cl,
                          "tape option '%.*s': %s is a list; -c cannot set it (edit the tape)", len,
                          a, key);
            continue;
        }
        if (vs == b) {
            tape_error_at(ld, cl, "tape option '%.*s' has no value", len, a);
            continue;
        }
        /* the value goes into the tape text: it must stay one word there */
        bool word = !(vs[0] == '/' && vs + 1 < b && vs[1] == '/');
        for (const char *c = vs; c < b; c++)
            word = word && tape_word_char((unsigned char)*c);
        if (!word) {
            tape_error_at(ld, cl,
                          "tape option '%.*s': the value must be one word, without blanks, quotes, "
                          "'//' or any of # = { } ( ) + , *",
                          len, a);
            continue;
        }
        if (n == cap) {
            size_t nc = cap ? 2 * cap : 8;
            struct override *p = realloc(ov, nc * sizeof *p);
            if (!p) {
                ld->oom = true;
                break;
            }
            ov = p;
            cap = nc;
        }
        struct sbuf item = {0};
        sb_putn(&item, key, strlen(key));
        sb_putc(&item, '=');
        sb_putn(&item, vs, (size_t)(b - vs));
        ov[n] = (struct override){k, sb_finish(&item), strlen(key), false};
        if (!ov[n].item) {
            ld->oom = true;
            break;
        }
        n++;
    }
    *out = ov;
    return n;
}

/* Apply the overrides to text (§9.3); set the line origins in ld. The new text, or NULL (oom). */
char *tape_apply_overrides(struct load *ld, const char *text, struct override *ov, size_t nov,
                           unsigned char **cmdline_line)
{
    int nlines = tape_count_lines(text);
    unsigned char *inside = calloc((size_t)nlines + 2, 1);
    *cmdline_line = NULL;
    if (!inside)
        return NULL;
    /* which lines start inside a block comment or a string: those never match */
    /* and lines that start inside a section or a list: -c sets global keys only */
    struct lexer lx = {.s = text, .line = 1, .inside = inside, .ninside = nlines};
    struct token t;
    int depth = 0, last = 1;
    do {
        tape_lex_raw(&lx, &t);
        for (int l = last + 1; l <= t.line && l <= nlines; l++)
            if (depth > 0)
                inside[l] = 1;
        if (t.line > last)
            last = t.line;
        if (t.kind == TK_LBRACE)
            depth++;
        else if (t.kind == TK_RBRACE && depth > 0)
            depth--;
        tape_tok_free(&t);
    } while (t.kind != TK_EOF);

    struct sbuf out = {0};
    int line = 1;
    for (const char *p = text; *p; line++) {
        const char *eol = strchr(p, '\n');
        const char *next = eol ? eol + 1 : p + strlen(p);
        const char *q = p;
        while (blank(*q))
            q++;
        int hit = -1;
        if (!inside[line]) {
            for (size_t j = 0; j < nov; j++) {
                const char *k = ov[j].item;
                size_t kl = ov[j].keylen;
                if (strncmp(q, k, kl) == 0 && strchr(" \t=\r\n", q[kl])) /* also matches '\0' */
                    hit = (int)j;
            }
        }
        if (hit >= 0) {
            for (size_t j = 0; j < nov; j++)
                if (ov[j].keylen == ov[hit].keylen &&
                    strncmp(ov[j].item, ov[hit].item, ov[j].keylen) == 0)
                    ov[j].matched = true;
            inside[line] = 2; /* reuse the array: 2 = replaced from the command line */
            sb_putn(&out, p, (size_t)(q - p));
            sb_puts(&out, ov[hit].item);
            sb_putc(&out, '\n');
        } else {
            sb_putn(&out, p, (size_t)(next - p));
            if (!eol && nov > 0)
                sb_putc(&out, '\n');
            inside[line] = 0;
        }
        p = next;
    }
    ld->file_lines = *text ? line - 1 : 0;
    for (size_t j = 0; j < nov; j++) {
        if (ov[j].matched)
            continue;
        ld->appended = true;
        sb_puts(&out, "#--tape-options added\n");
        sb_puts(&out, ov[j].item);
        sb_putc(&out, '\n');
    }
    for (int l = 1; l <= nlines; l++)
        inside[l] = inside[l] == 2;
    *cmdline_line = inside;
    ld->cmdline_line = inside;
    ld->nlines = nlines;
    return sb_finish(&out);
}

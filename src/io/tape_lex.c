/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_lex: the lexer of tape_lex.h. */
#include "tape_lex.h"

#include <stdarg.h>
#include <string.h>

#include "tape_sbuf.h"

bool tape_word_char(unsigned char c)
{
    return c != '\0' && !strchr(" \t\n\r#\"'={}()+,*", c);
}

static void lex_newline(struct lexer *lx, bool inside)
{
    lx->line++;
    if (inside && lx->inside && lx->line <= lx->ninside)
        lx->inside[lx->line] = 1;
}

static TS_PRINTF(3, 4) void lex_error(struct lexer *lx, int line, const char *fmt, ...)
{
    if (!lx->ld)
        return;
    va_list ap;
    va_start(ap, fmt);
    tape_vdiag(lx->ld, SEV_ERROR, tape_origin_of_line(lx->ld, line), fmt, ap);
    va_end(ap);
}

/* ${...} at s[i] (closed by a '}' somewhere later, as libconfuse's rule): skip it, count lines. */
static void lex_skip_env(struct lexer *lx, bool inside)
{
    int line = lx->line;
    lx->i += 2;
    while (lx->s[lx->i] != '}') {
        if (lx->s[lx->i] == '\n')
            lex_newline(lx, inside);
        lx->i++;
    }
    lx->i++;
    lex_error(lx, line,
              "environment variable substitution '${...}' is not allowed in a tape (a tape must "
              "be self-contained)");
}

static bool env_ahead(const struct lexer *lx)
{
    return lx->s[lx->i] == '$' && lx->s[lx->i + 1] == '{' && strchr(lx->s + lx->i + 2, '}');
}

static void lex_dq(struct lexer *lx, struct token *t, struct sbuf *b)
{
    static const char esc_from[] = "nrbfaetv";
    static const char esc_to[] = "\n\r\b\f\a\033\t\v";
    lx->i++;
    for (;;) {
        unsigned char c = (unsigned char)lx->s[lx->i];
        if (c == '\0') {
            lex_error(lx, t->line, "unterminated string (missing closing \")");
            t->bad = true;
            return;
        }
        if (c == '"') {
            lx->i++;
            return;
        }
        if (env_ahead(lx)) {
            lex_skip_env(lx, true);
            t->bad = true;
            continue;
        }
        if (c == '\n') {
            sb_putc(b, '\n');
            lex_newline(lx, true);
            lx->i++;
            continue;
        }
        if (c != '\\') {
            sb_putc(b, (char)c);
            lx->i++;
            continue;
        }
        unsigned char n = (unsigned char)lx->s[lx->i + 1];
        const char *e;
        if (n == '\n') {
            lex_newline(lx, true);
            lx->i += 2;
        } else if (n >= '0' && n <= '9') {
            /* flex longest match between \\[0-7]{1,3} and \\[0-9]+ */
            size_t d = 0, o = 0;
            while (lx->s[lx->i + 1 + d] >= '0' && lx->s[lx->i + 1 + d] <= '9')
                d++;
            while (o < 3 && lx->s[lx->i + 1 + o] >= '0' && lx->s[lx->i + 1 + o] <= '7')
                o++;
            if (d > o) {
                lex_error(lx, lx->line, "bad escape sequence '\\%.*s' in a string", (int)d,
                          lx->s + lx->i + 1);
                t->bad = true;
                lx->i += 1 + d;
            } else {
                unsigned v = 0;
                for (size_t k = 0; k < o; k++)
                    v = 8 * v + (unsigned)(lx->s[lx->i + 1 + k] - '0');
                if (v > 0xFF) {
                    lex_error(lx, lx->line, "invalid octal escape '\\%.*s' in a string", (int)o,
                              lx->s + lx->i + 1);
                    t->bad = true;
                } else {
                    sb_putc(b, (char)v);
                }
                lx->i += 1 + o;
            }
        } else if (n == 'x' && strchr("0123456789abcdefABCDEF", lx->s[lx->i + 2]) &&
                   lx->s[lx->i + 2] != '\0') {
            unsigned v = 0;
            size_t k = 0;
            while (k < 2 && lx->s[lx->i + 2 + k] != '\0' &&
                   strchr("0123456789abcdefABCDEF", lx->s[lx->i + 2 + k])) {
                char h = lx->s[lx->i + 2 + k];
                v = 16 * v + (unsigned)(h <= '9' ? h - '0' : (h | 0x20) - 'a' + 10);
                k++;
            }
            sb_putc(b, (char)v);
            lx->i += 2 + k;
        } else if (n != '\0' && (e = strchr(esc_from, n)) != NULL) {
            sb_putc(b, esc_to[e - esc_from]);
            lx->i += 2;
        } else if (n == '\0') {
            lx->i++;
        } else {
            sb_putc(b, (char)n);
            lx->i += 2;
        }
    }
}

static void lex_sq(struct lexer *lx, struct token *t, struct sbuf *b)
{
    lx->i++;
    for (;;) {
        char c = lx->s[lx->i];
        if (c == '\0') {
            lex_error(lx, t->line, "unterminated string (missing closing ')");
            t->bad = true;
            return;
        }
        if (c == '\'') {
            lx->i++;
            return;
        }
        if (c == '\n') {
            sb_putc(b, '\n');
            lex_newline(lx, true);
            lx->i++;
            continue;
        }
        if (c != '\\') {
            sb_putc(b, c);
            lx->i++;
            continue;
        }
        char n = lx->s[lx->i + 1];
        if (n == '\n') {
            lex_newline(lx, true);
            lx->i += 2;
        } else if (n == '\\' || n == '\'') {
            sb_putc(b, n);
            lx->i += 2;
        } else if (n == '\0') {
            lx->i++;
        } else {
            sb_putc(b, '\\');
            sb_putc(b, n);
            lx->i += 2;
        }
    }
}

void tape_lex_raw(struct lexer *lx, struct token *t)
{
    const char *s = lx->s;
    *t = (struct token){TK_EOF, lx->line, false, NULL};
    for (;;) {
        unsigned char c = (unsigned char)s[lx->i];
        t->line = lx->line;
        if (c == '\0')
            return;
        if (c == ' ' || c == '\t') {
            lx->i++;
            continue;
        }
        if (c == '\n') {
            lex_newline(lx, false);
            lx->i++;
            continue;
        }
        if (c == '#' || (c == '/' && s[lx->i + 1] == '/')) {
            while (s[lx->i] != '\0' && s[lx->i] != '\n')
                lx->i++;
            t->kind = TK_COMMENT;
            return;
        }
        if (c == '/' && s[lx->i + 1] == '*') {
            lx->i += 2;
            while (s[lx->i] != '\0' && !(s[lx->i] == '*' && s[lx->i + 1] == '/')) {
                if (s[lx->i] == '\n')
                    lex_newline(lx, true);
                lx->i++;
            }
            if (s[lx->i] == '\0') {
                lex_error(lx, t->line, "unterminated comment (missing */)");
                return;
            }
            lx->i += 2;
            t->kind = TK_COMMENT;
            return;
        }
        static const char punct[] = "{}()=,";
        static const tok_kind punct_kind[] = {TK_LBRACE, TK_RBRACE, TK_LPAREN,
                                              TK_RPAREN, TK_EQ,     TK_COMMA};
        const char *pp = strchr(punct, c);
        if (pp) {
            lx->i++;
            t->kind = punct_kind[pp - punct];
            return;
        }
        if (c == '+' && s[lx->i + 1] == '=') {
            lx->i += 2;
            t->kind = TK_PLUSEQ;
            return;
        }
        struct sbuf b = {0};
        if (c == '"' || c == '\'') {
            t->kind = TK_WORD;
            if (c == '"')
                lex_dq(lx, t, &b);
            else
                lex_sq(lx, t, &b);
            t->text = sb_finish(&b);
            if (!t->text && lx->ld)
                lx->ld->oom = true;
            return;
        }
        if (env_ahead(lx)) {
            lex_skip_env(lx, false);
            t->kind = TK_WORD;
            t->bad = true;
            t->text = sb_finish(&b);
            return;
        }
        if (tape_word_char(c)) {
            size_t start = lx->i;
            while (tape_word_char((unsigned char)s[lx->i]))
                lx->i++;
            sb_putn(&b, s + start, lx->i - start);
            t->kind = TK_WORD;
            t->text = sb_finish(&b);
            if (!t->text && lx->ld)
                lx->ld->oom = true;
            return;
        }
        lx->i++; /* '*', a lone '+', CR, ...: libconfuse skips them silently */
    }
}

void tape_lex_next(struct lexer *lx, struct token *t)
{
    if (lx->have_peek) {
        *t = lx->peek;
        lx->have_peek = false;
        return;
    }
    tape_lex_raw(lx, t);
}

const struct token *tape_lex_peek(struct lexer *lx)
{
    if (!lx->have_peek) {
        tape_lex_raw(lx, &lx->peek);
        lx->have_peek = true;
    }
    return &lx->peek;
}

void tape_tok_free(struct token *t)
{
    free(t->text);
    t->text = NULL;
}

int tape_count_lines(const char *s)
{
    int n = 1;
    for (; *s; s++)
        if (*s == '\n' && s[1] != '\0')
            n++;
    return n;
}

const char *tape_tok_name(tok_kind k)
{
    switch (k) {
    case TK_EOF: return "end of file";
    case TK_WORD: return "a word";
    case TK_COMMENT: return "a comment";
    case TK_LBRACE: return "'{'";
    case TK_RBRACE: return "'}'";
    case TK_LPAREN: return "'('";
    case TK_RPAREN: return "')'";
    case TK_EQ: return "'='";
    case TK_PLUSEQ: return "'+='";
    case TK_COMMA: return "','";
    }
    return "?";
}

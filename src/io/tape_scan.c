/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_scan: the scanner pass of tape_scan.h. */
#include "tape_scan.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "tape_lex.h"

struct origin tape_origin_of_key(const struct load *ld, const struct keyval *kv)
{
    return kv->set ? tape_origin_of_line(ld, kv->line) : (struct origin){0, false};
}

/* "at line N" or "on the command line": where kv was set. */
const char *tape_where_set(const struct load *ld, const struct keyval *kv, char *buf, size_t n)
{
    struct origin o = tape_origin_of_key(ld, kv);
    if (o.cmdline)
        snprintf(buf, n, "on the command line");
    else
        snprintf(buf, n, "at line %d", kv->line);
    return buf;
}

/* ------------------------------------------------------------------------------------------------
 * Values
 * ---------------------------------------------------------------------------------------------- */

static bool ascii_caseeq(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        unsigned char x = (unsigned char)*a, y = (unsigned char)*b;
        if (x >= 'A' && x <= 'Z')
            x = (unsigned char)(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z')
            y = (unsigned char)(y - 'A' + 'a');
        if (x != y)
            return false;
    }
    return *a == *b;
}

/* Convert text as libconfuse 3.3's cfg_setopt does (strtol base 0, strtod, true/false, yes/no,
 * on/off); an empty value is refused here although libconfuse takes "" as 0. Reports errors. */
static bool convert_spec(struct load *ld, const struct key_spec *ks, const char *text, int line,
                         union value *v)
{
    /* ';' is a word character for libconfuse: "count = 3;" has the value "3;" */
    size_t tl = strlen(text);
    const char *hint = tl > 1 && text[tl - 1] == ';' ? tape_semicolon_hint : "";
    char *end;
    switch (ks->type) {
    case VT_INT:
        errno = 0;
        v->i = strtol(text, &end, 0);
        if (*text == '\0' || *end != '\0') {
            tape_error_line(ld, line, "%s expects an integer, got '%s'%s", ks->name, text, hint);
            return false;
        }
        if (errno == ERANGE) {
            tape_error_line(ld, line, "%s = %s: integer out of range", ks->name, text);
            return false;
        }
        return true;
    case VT_FLOAT:
        errno = 0;
        v->f = strtod(text, &end);
        if (*text == '\0' || *end != '\0') {
            tape_error_line(ld, line, "%s expects a number, got '%s'%s", ks->name, text, hint);
            return false;
        }
        if (errno == ERANGE) {
            tape_error_line(ld, line, "%s = %s: number out of range", ks->name, text);
            return false;
        }
        return true;
    case VT_BOOL:
        if (ascii_caseeq(text, "true") || ascii_caseeq(text, "yes") || ascii_caseeq(text, "on")) {
            v->b = true;
            return true;
        }
        if (ascii_caseeq(text, "false") || ascii_caseeq(text, "no") || ascii_caseeq(text, "off")) {
            v->b = false;
            return true;
        }
        tape_error_line(ld, line, "%s expects true or false (or yes/no, on/off), got '%s'",
                        ks->name, text);
        return false;
    case VT_STR: v->s = text; return true;
    case VT_LIST: return false;
    }
    return false;
}

/* ------------------------------------------------------------------------------------------------
 * Statements
 * ---------------------------------------------------------------------------------------------- */

/* After an error at `line`: drop the rest of that line. */
static void resync(struct lexer *lx, int line)
{
    for (;;) {
        const struct token *p = tape_lex_peek(lx);
        if (p->kind == TK_EOF || p->line != line || (lx->in_section && p->kind == TK_RBRACE))
            return;
        struct token t;
        tape_lex_next(lx, &t);
        tape_tok_free(&t);
    }
}

/* Skip up to and including the token `close`, nesting braces. */
static void skip_group(struct lexer *lx, tok_kind close)
{
    int depth = 0;
    for (;;) {
        struct token t;
        tape_lex_next(lx, &t);
        tok_kind k = t.kind;
        tape_tok_free(&t);
        if (k == TK_EOF)
            return;
        if (k == TK_LBRACE && close == TK_RBRACE)
            depth++;
        else if (k == close && depth-- == 0)
            return;
    }
}

/* What follows an unknown name: skip `= value`, `= {list}`, `(args)` or `{section}` as libconfuse
 * does with IGNORE_UNKNOWN, to keep scanning. A following word is left alone: it is more likely
 * the next key than the title of an unknown section. */
static void skip_unknown(struct lexer *lx)
{
    const struct token *p = tape_lex_peek(lx);
    struct token t;
    if (p->kind == TK_EQ || p->kind == TK_PLUSEQ) {
        tape_lex_next(lx, &t);
        p = tape_lex_peek(lx);
        if (p->kind == TK_LBRACE) {
            tape_lex_next(lx, &t);
            skip_group(lx, TK_RBRACE);
        } else if (p->kind == TK_WORD) {
            tape_lex_next(lx, &t);
            tape_tok_free(&t);
        }
    } else if (p->kind == TK_LPAREN) {
        tape_lex_next(lx, &t);
        skip_group(lx, TK_RPAREN);
    } else if (p->kind == TK_LBRACE) {
        tape_lex_next(lx, &t);
        skip_group(lx, TK_RBRACE);
    }
}

static void free_table(struct scan_result *r)
{
    for (size_t j = 0; j < r->ntable; j++)
        free(r->table[j].text);
    r->ntable = 0;
}

void tape_scan_result_free(struct scan_result *r)
{
    if (!r)
        return;
    for (int k = 0; k < NKEYS; k++)
        free(r->vals[k].raw);
    for (size_t j = 0; j < r->nsecs; j++) {
        free(r->secs[j].title);
        for (int k = 0; k < NSKEYS; k++)
            free(r->secs[j].vals[k].raw);
    }
    free(r->secs);
    free_table(r);
    free(r->table);
    free(r);
}

/* Set kv from the value token (taking its text) and convert it with ks. */
static void set_keyval(struct load *ld, struct keyval *kv, const struct key_spec *ks, int line,
                       int seq, struct token *value)
{
    free(kv->raw);
    kv->raw = value->text;
    value->text = NULL;
    kv->set = true;
    kv->line = line;
    kv->seq = seq;
    kv->v = (union value){0};
    kv->valid = !value->bad && kv->raw && convert_spec(ld, ks, kv->raw, line, &kv->v);
}

static void record(struct load *ld, struct scan_result *r, int key, int line, int seq,
                   struct token *value)
{
    set_keyval(ld, &r->vals[key], &tape_key[key], line, seq, value);
    if (tape_key[key].kind == KIND_LEGACY) {
        bool seen = false;
        for (int j = 0; j < r->nlegacy; j++)
            seen |= r->legacy[j] == key;
        if (!seen && r->nlegacy < 4) {
            if (r->nlegacy == 0)
                r->legacy_line = line;
            r->legacy[r->nlegacy++] = key;
        }
    }
}

/* A statement went wrong after the key at key_line: drop the offending token and the rest of its
 * line if it is on the key's line; a token on a later line starts the next statement. */
static void drop_rest(struct lexer *lx, int key_line)
{
    if (tape_lex_peek(lx)->line == key_line)
        resync(lx, key_line);
}

/* `key` `=` seen up to the key; the value follows. Returns true with *v the value token, else
 * reports and recovers. */
static bool scan_assignment(struct load *ld, struct lexer *lx, const char *name, int line,
                            struct token *v)
{
    const struct token *p = tape_lex_peek(lx);
    struct token t;
    if (p->kind != TK_EQ) {
        if (p->kind == TK_PLUSEQ)
            tape_error_line(ld, line, "%s takes one value: '+=' (append) is not allowed", name);
        else
            tape_error_line(ld, line, "expected '=' after %s, got %s", name,
                            tape_tok_name(p->kind));
        drop_rest(lx, line);
        return false;
    }
    tape_lex_next(lx, &t);
    p = tape_lex_peek(lx);
    if (p->kind != TK_WORD) {
        if (p->kind == TK_LBRACE) {
            tape_error_line(ld, line, "%s takes one value, not a list", name);
            tape_lex_next(lx, &t);
            skip_group(lx, TK_RBRACE);
        } else {
            tape_error_line(ld, line, "missing value after '%s =' (got %s)", name,
                            tape_tok_name(p->kind));
            drop_rest(lx, line);
        }
        return false;
    }
    tape_lex_next(lx, v);
    return true;
}

static bool push_item(struct load *ld, struct scan_result *r, struct token *t)
{
    if (r->ntable == r->captable) {
        size_t cap = r->captable ? 2 * r->captable : 8;
        struct list_item *n = realloc(r->table, cap * sizeof *n);
        if (!n) {
            ld->oom = true;
            return false;
        }
        r->table = n;
        r->captable = cap;
    }
    r->table[r->ntable++] = (struct list_item){t->text, t->line};
    t->text = NULL;
    return true;
}

/* binding_table = {"a:b=w", ...} (or one string without braces); libconfuse also accepts a
 * trailing comma. The last assignment wins. */
static void scan_list(struct load *ld, struct lexer *lx, struct scan_result *r, int key, int line,
                      int seq)
{
    const char *name = tape_key[key].name;
    const struct token *p = tape_lex_peek(lx);
    struct token t;
    if (p->kind != TK_EQ) {
        if (p->kind == TK_PLUSEQ)
            tape_error_line(ld, line, "%s: '+=' (append) is not allowed; give the whole list",
                            name);
        else
            tape_error_line(ld, line, "expected '=' after %s, got %s", name,
                            tape_tok_name(p->kind));
        drop_rest(lx, line);
        return;
    }
    tape_lex_next(lx, &t);
    free_table(r);
    struct keyval *kv = &r->vals[key];
    free(kv->raw);
    *kv = (struct keyval){.set = true, .valid = true, .line = line, .seq = seq};
    p = tape_lex_peek(lx);
    if (p->kind == TK_WORD) {
        tape_lex_next(lx, &t);
        kv->valid = !t.bad;
        push_item(ld, r, &t);
        tape_tok_free(&t);
        return;
    }
    if (p->kind != TK_LBRACE) {
        tape_error_line(ld, line, "missing value after '%s =' (got %s)", name,
                        tape_tok_name(p->kind));
        kv->valid = false;
        drop_rest(lx, line);
        return;
    }
    tape_lex_next(lx, &t);
    bool want_item = true; /* an item (or '}') is expected next */
    for (;;) {
        tape_lex_next(lx, &t);
        if (t.kind == TK_COMMENT) {
            /* libconfuse 3.3 returns comments as tokens and refuses them inside a list */
            tape_error_line(ld, t.line,
                            "%s: a comment cannot be inside the list (only between assignments)",
                            name);
            kv->valid = false;
            skip_group(lx, TK_RBRACE);
            return;
        }
        if (t.kind == TK_EOF) {
            tape_error_line(ld, line, "unterminated list after '%s =' (missing '}')", name);
            kv->valid = false;
            return;
        }
        if (t.kind == TK_RBRACE)
            return;
        if (t.kind == TK_WORD && want_item) {
            kv->valid = kv->valid && !t.bad;
            push_item(ld, r, &t);
            tape_tok_free(&t);
            want_item = false;
            continue;
        }
        if (t.kind == TK_COMMA && !want_item) {
            want_item = true;
            continue;
        }
        tape_error_line(
            ld, t.line,
            "%s: unexpected %s in the list; write the entries as quoted strings separated "
            "by commas: {\"a:b=1.0\", \"a:a=2\"}",
            name, tape_tok_name(t.kind));
        tape_tok_free(&t);
        kv->valid = false;
        skip_group(lx, TK_RBRACE);
        return;
    }
}

static struct section *push_section(struct load *ld, struct scan_result *r)
{
    if (r->nsecs == r->capsecs) {
        size_t cap = r->capsecs ? 2 * r->capsecs : 8;
        struct section *n = realloc(r->secs, cap * sizeof *n);
        if (!n) {
            ld->oom = true;
            return NULL;
        }
        r->secs = n;
        r->capsecs = cap;
    }
    struct section *s = &r->secs[r->nsecs++];
    memset(s, 0, sizeof *s);
    return s;
}

/* After the keyword of a section: `NAME {` (species) or `{` (convert), the body and `}`. */
static void scan_section(struct load *ld, struct lexer *lx, struct scan_result *r, sec_kind kind,
                         int line, int *seq)
{
    const char *kw = tape_sec_names[kind];
    const struct token *p = tape_lex_peek(lx);
    struct token t;
    char *title = NULL;
    int title_line = line;
    if (p->kind == TK_EQ || p->kind == TK_PLUSEQ) {
        tape_error_line(ld, line, "'%s' is a section, not a key: write %s", kw,
                        kind == SEC_SPECIES ? "species NAME { count = ... }"
                                            : "convert { from = ... }");
        skip_unknown(lx);
        return;
    }
    if (kind == SEC_SPECIES) {
        if (p->kind == TK_WORD) {
            tape_lex_next(lx, &t);
            title = t.text;
            title_line = t.line;
            t.text = NULL;
            p = tape_lex_peek(lx);
        } else {
            tape_error_line(ld, line, "a species section needs a name: species NAME { ... }");
        }
    } else if (p->kind == TK_WORD) {
        tape_error_line(ld, line, "a convert section has no name: convert { from = ... }");
        tape_lex_next(lx, &t);
        tape_tok_free(&t);
        p = tape_lex_peek(lx);
    }
    if (p->kind != TK_LBRACE) {
        tape_error_line(ld, title_line, "expected '{' after '%s%s%s', got %s", kw, title ? " " : "",
                        title ? title : "", tape_tok_name(p->kind));
        free(title);
        drop_rest(lx, title_line);
        return;
    }
    tape_lex_next(lx, &t);
    struct section *s = push_section(ld, r);
    if (!s) {
        free(title);
        return;
    }
    s->kind = kind;
    s->line = line;
    s->title = title;
    s->title_line = title_line;
    char where[96];
    if (title)
        snprintf(where, sizeof where, "species '%.40s'", title);
    else
        snprintf(where, sizeof where, "%s section", kw);
    const bool outer = lx->in_section;
    lx->in_section = true;
    for (;;) {
        tape_lex_next(lx, &t);
        if (t.kind == TK_COMMENT)
            continue;
        if (t.kind == TK_EOF) {
            tape_error_line(ld, line, "unterminated %s (missing '}')", where);
            break;
        }
        if (t.kind == TK_RBRACE)
            break;
        if (t.kind != TK_WORD) {
            tape_error_line(ld, t.line, "unexpected %s in %s where a key was expected",
                            tape_tok_name(t.kind), where);
            if (t.kind == TK_LBRACE)
                skip_group(lx, TK_RBRACE);
            else
                resync(lx, t.line);
            continue;
        }
        int kline = t.line;
        if (tape_find_section(t.text) >= 0) {
            tape_error_line(ld, kline, "a %s section cannot be inside %s", t.text, where);
            tape_tok_free(&t);
            if (tape_lex_peek(lx)->kind == TK_WORD) {
                tape_lex_next(lx, &t);
                tape_tok_free(&t);
            }
            skip_unknown(lx);
            continue;
        }
        int key = tape_find_skey(t.text, 1u << kind);
        if (key < 0) {
            if (!t.bad)
                tape_unknown_section_key(ld, kline, kind, t.text, where);
            tape_tok_free(&t);
            skip_unknown(lx);
            continue;
        }
        tape_tok_free(&t);
        struct token v;
        if (scan_assignment(ld, lx, tape_skey[key].name, kline, &v)) {
            /* push_section may not move s: sections do not nest */
            set_keyval(ld, &s->vals[key], &tape_skey[key], kline, (*seq)++, &v);
            tape_tok_free(&v);
        }
    }
    lx->in_section = outer;
}

void tape_scan(struct load *ld, const char *text, struct scan_result *r)
{
    struct lexer lx = {.s = text, .line = 1, .ld = ld};
    int seq = 0;
    for (;;) {
        struct token t;
        tape_lex_next(&lx, &t);
        if (t.kind == TK_EOF)
            break;
        if (t.kind == TK_COMMENT)
            continue;
        if (t.kind != TK_WORD) {
            tape_error_line(ld, t.line, "unexpected %s where a key was expected",
                            tape_tok_name(t.kind));
            resync(&lx, t.line);
            continue;
        }
        int line = t.line;
        int sec = t.bad ? -1 : tape_find_section(t.text);
        if (sec >= 0) {
            tape_tok_free(&t);
            scan_section(ld, &lx, r, (sec_kind)sec, line, &seq);
            continue;
        }
        int key = tape_find_key(t.text);
        if (key < 0) {
            if (!t.bad)
                tape_unknown_key(ld, tape_origin_of_line(ld, line), t.text, NULL);
            tape_tok_free(&t);
            skip_unknown(&lx);
            continue;
        }
        tape_tok_free(&t);
        if (tape_key[key].type == VT_LIST) {
            scan_list(ld, &lx, r, key, line, seq++);
            continue;
        }
        struct token v;
        if (scan_assignment(ld, &lx, tape_key[key].name, line, &v)) {
            record(ld, r, key, line, seq++, &v);
            tape_tok_free(&v);
        }
    }
    if (lx.have_peek)
        tape_tok_free(&lx.peek);
}

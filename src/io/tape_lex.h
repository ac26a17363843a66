/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_lex: the tape's tokens, by libconfuse 3.3's lexer rules for what a flat tape can contain:
 *   blanks; newline; `#...` and `//...` to the end of the line; `/ * ... * /`; { } ( ) = += , ;
 *   "..." with C escapes; '...' with \\ and \' ; ${VAR} (refused here: a tape must be
 *   self-contained); an unquoted word = a run of characters other than blank, newline, CR and
 *   # " ' = { } ( ) + , * ; any other character ('*', a lone '+', CR) is skipped.
 * Unlike libconfuse it counts lines truly (3.3 miscounts after every comment). */
#ifndef TS_IO_TAPE_LEX_H
#define TS_IO_TAPE_LEX_H

#include <stdbool.h>
#include <stddef.h>

#include "tape_diag.h"

typedef enum {
    TK_EOF,
    TK_WORD, /* unquoted or quoted string: a key or a value */
    TK_COMMENT,
    TK_LBRACE,
    TK_RBRACE,
    TK_LPAREN,
    TK_RPAREN,
    TK_EQ,
    TK_PLUSEQ,
    TK_COMMA
} tok_kind;

struct token {
    tok_kind kind;
    int line;
    bool bad;   /* TK_WORD already diagnosed (bad escape, ${...}, unterminated) */
    char *text; /* TK_WORD: the decoded text (owned) */
};

struct lexer {
    const char *s;
    size_t i;
    int line;
    struct load *ld;       /* NULL: scan silently */
    unsigned char *inside; /* optional: inside[l] = 1 if line l starts inside a comment/string */
    int ninside;
    bool have_peek;
    struct token peek;
    bool in_section; /* error recovery stops at a '}' (the end of the section) */
};

static inline bool blank(char c)
{
    return c == ' ' || c == '\t';
}

/* A character an unquoted word may contain. */
bool tape_word_char(unsigned char c);
/* The next token (no peeking); errors go to lx->ld unless it is NULL. t->text is owned by the
 * caller. */
void tape_lex_raw(struct lexer *lx, struct token *t);
/* The next token, after a peeked one if there is one. */
void tape_lex_next(struct lexer *lx, struct token *t);
/* The token tape_lex_next will return (owned by the lexer). */
const struct token *tape_lex_peek(struct lexer *lx);
void tape_tok_free(struct token *t);
/* "a word", "'='", "end of file", ... for messages. */
const char *tape_tok_name(tok_kind k);
/* Lines of s (a final newline does not start a line). */
int tape_count_lines(const char *s);

#endif

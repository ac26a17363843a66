/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_confuse: libconfuse's parse of the tape, and its agreement with the scanner's. */
#include "tape_confuse.h"

#include <confuse.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* cfg_t has no user pointer. The load context rides in the simple-value pointer of a hidden
 * CFGT_PTR option: cfg_init copies it with the option, libconfuse never dereferences it (no default
 * for simple options, and a PTR option without a parse callback refuses any value). */
#define CTX_OPT_NAME "ts tape context"

static struct load *lc_context_of(cfg_t *cfg)
{
    for (cfg_opt_t *o = cfg ? cfg->opts : NULL; o && o->name; o++)
        if (o->type == CFGT_PTR && strcmp(o->name, CTX_OPT_NAME) == 0)
            return (struct load *)(void *)o->simple_value.ptr;
    return NULL;
}

static void lc_error(cfg_t *cfg, const char *fmt, va_list ap)
{
    struct load *ld = lc_context_of(cfg);
    if (!ld)
        return;
    ld->lc_errors++;
    if (!ld->lc_report)
        return;
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    /* libconfuse 3.3 counts lines wrongly after comments: its line is only a hint */
    tape_error_at(ld, (struct origin){0, false}, "libconfuse: %s (near line %d by its count)", msg,
                  cfg->line);
}

static bool same_value(value_type t, const union value *a, const union value *b)
{
    switch (t) {
    case VT_INT: return a->i == b->i;
    case VT_FLOAT: return a->f == b->f || (isnan(a->f) && isnan(b->f));
    case VT_BOOL: return a->b == b->b;
    case VT_STR: return strcmp(a->s, b->s) == 0;
    case VT_LIST: return false;
    }
    return false;
}

static cfg_opt_t lc_opt(const struct key_spec *ks)
{
    const char *n = ks->name;
    switch (ks->type) {
    case VT_INT: return (cfg_opt_t)CFG_INT(n, 0, CFGF_NODEFAULT);
    case VT_FLOAT: return (cfg_opt_t)CFG_FLOAT(n, 0, CFGF_NODEFAULT);
    case VT_BOOL: return (cfg_opt_t)CFG_BOOL(n, cfg_false, CFGF_NODEFAULT);
    case VT_STR: return (cfg_opt_t)CFG_STR(n, 0, CFGF_NODEFAULT);
    case VT_LIST: return (cfg_opt_t)CFG_STR_LIST(n, 0, CFGF_NODEFAULT);
    }
    return (cfg_opt_t)CFG_END();
}

static cfg_opt_t lc_ctx_opt(struct load *ld)
{
    cfg_opt_t o = CFG_PTR_CB(CTX_OPT_NAME, 0, CFGF_NODEFAULT, NULL, NULL);
    o.simple_value.ptr = (void **)(void *)ld;
    return o;
}

/* The scanner's kv and libconfuse's option o must agree; then libconfuse's value is kept (for
 * numbers: both convert with the same C functions, so this is a consistency check). */
static void lc_agree(struct load *ld, struct keyval *kv, const struct key_spec *ks, cfg_opt_t *o,
                     const char *what)
{
    bool set = o && cfg_opt_size(o) > 0;
    union value v = {0};
    if (set) {
        switch (ks->type) {
        case VT_INT: v.i = cfg_opt_getnint(o, 0); break;
        case VT_FLOAT: v.f = cfg_opt_getnfloat(o, 0); break;
        case VT_BOOL: v.b = cfg_opt_getnbool(o, 0) == cfg_true; break;
        case VT_STR: {
            const char *str = cfg_opt_getnstr(o, 0);
            v.s = str ? str : "";
            break;
        }
        case VT_LIST: break;
        }
    }
    if (kv->set != set || (set && !same_value(ks->type, &kv->v, &v))) {
        tape_error_at(ld, tape_origin_of_line(ld, kv->set ? kv->line : 0),
                      "internal error: the tape scanner and libconfuse disagree on %s%s%s (please "
                      "report this tape)",
                      ks->name, what ? " in " : "", what ? what : "");
        return;
    }
    if (set && ks->type != VT_STR)
        kv->v = v;
}

static void lc_agree_sections(struct load *ld, cfg_t *cfg, struct scan_result *sr, sec_kind kind)
{
    const char *kw = tape_sec_names[kind];
    unsigned n = cfg_size(cfg, kw), i = 0;
    for (size_t j = 0; j < sr->nsecs; j++) {
        struct section *s = &sr->secs[j];
        if (s->kind != kind)
            continue;
        cfg_t *sec = i < n ? cfg_getnsec(cfg, kw, i) : NULL;
        i++;
        const char *title = sec ? cfg_title(sec) : NULL;
        bool same =
            sec && (kind != SEC_SPECIES || (title && s->title && strcmp(title, s->title) == 0));
        if (!same) {
            tape_error_at(
                ld, tape_origin_of_line(ld, s->line),
                "internal error: the tape scanner and libconfuse disagree on the %s sections "
                "(please report this tape)",
                kw);
            return;
        }
        char what[96];
        snprintf(what, sizeof what, "%s section %u", kw, i);
        for (int k = 0; k < NSKEYS; k++)
            if (tape_skey_in[k] & (1u << kind))
                lc_agree(ld, &s->vals[k], &tape_skey[k], cfg_getopt(sec, tape_skey[k].name), what);
    }
    if (i != n)
        tape_error_at(
            ld, (struct origin){0, false},
            "internal error: the tape scanner found %u %s sections, libconfuse %u (please "
            "report this tape)",
            i, kw, n);
}

/* Parse with libconfuse; if compare, check that it agrees with the scanner's sr and keep its
 * values. Returns 0 ok, 1 parse error, -1 file error (errno set), -2 out of memory. */
int tape_lc_parse(struct load *ld, const char *path, const char *text, struct scan_result *sr,
                  bool compare)
{
    cfg_opt_t sub[NSECKINDS][NSKEYS + 2];
    for (int kind = 0; kind < NSECKINDS; kind++) {
        int n = 0;
        for (int k = 0; k < NSKEYS; k++)
            if (tape_skey_in[k] & (1u << kind))
                sub[kind][n++] = lc_opt(&tape_skey[k]);
        sub[kind][n++] = lc_ctx_opt(ld);
        sub[kind][n] = (cfg_opt_t)CFG_END();
    }
    cfg_opt_t opts[NKEYS + NSECKINDS + 2];
    for (int k = 0; k < NKEYS; k++)
        opts[k] = lc_opt(&tape_key[k]);
    opts[NKEYS + SEC_SPECIES] = (cfg_opt_t)CFG_SEC(tape_sec_names[SEC_SPECIES], sub[SEC_SPECIES],
                                                   CFGF_MULTI | CFGF_TITLE | CFGF_NO_TITLE_DUPES);
    opts[NKEYS + SEC_CONVERT] =
        (cfg_opt_t)CFG_SEC(tape_sec_names[SEC_CONVERT], sub[SEC_CONVERT], CFGF_MULTI);
    opts[NKEYS + NSECKINDS] = lc_ctx_opt(ld);
    opts[NKEYS + NSECKINDS + 1] = (cfg_opt_t)CFG_END();

    cfg_t *cfg = cfg_init(opts, CFGF_NONE);
    if (!cfg)
        return -2;
    cfg_set_error_function(cfg, lc_error);
    errno = 0; /* cfg_setopt tests errno == ERANGE without clearing it */
    int rc = path ? cfg_parse(cfg, path) : cfg_parse_buf(cfg, text);
    int saved_errno = errno;
    int ret = rc == CFG_SUCCESS ? 0 : rc == CFG_FILE_ERROR ? -1 : 1;
    if (ret == 0 && compare) {
        for (int k = 0; k < NKEYS; k++) {
            cfg_opt_t *o = cfg_getopt(cfg, tape_key[k].name);
            if (tape_key[k].type != VT_LIST) {
                lc_agree(ld, &sr->vals[k], &tape_key[k], o, NULL);
                continue;
            }
            /* the list: same items */
            unsigned n = o ? cfg_opt_size(o) : 0;
            bool same = n == sr->ntable;
            for (unsigned j = 0; same && j < n; j++) {
                const char *item = cfg_opt_getnstr(o, j);
                same = item && sr->table[j].text && strcmp(item, sr->table[j].text) == 0;
            }
            if (!same)
                tape_error_at(
                    ld, tape_origin_of_line(ld, sr->vals[k].set ? sr->vals[k].line : 0),
                    "internal error: the tape scanner and libconfuse disagree on %s (please "
                    "report this tape)",
                    tape_key[k].name);
        }
        for (int kind = 0; kind < NSECKINDS; kind++)
            lc_agree_sections(ld, cfg, sr, (sec_kind)kind);
    }
    cfg_free(cfg);
    errno = saved_errno;
    return ret;
}

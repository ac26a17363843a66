/* SPDX-License-Identifier: GPL-3.0-or-later
 * tape_keys: the tables of tape_keys.h and their lookups. */
#include "tape_keys.h"
#include "tape.h"

#include <string.h>

#define KEY_SPEC(id, name, type, field, kind, rule, lo, hi, set, text)                             \
    {name, type, field, kind, rule, lo, hi, set, text},
const struct key_spec tape_key[NKEYS] = {TAPE_KEYS(KEY_SPEC)};

#define KEY_NAME(id, name, ...) name,
const char *const tape_key_names[NKEYS + 1] = {TAPE_KEYS(KEY_NAME) NULL};

/* Compile-time check that each key's value type fits the field it is stored in. */
#define STORE_OF_(st, off) (st)
#define STORE_OF(...) STORE_OF_(__VA_ARGS__)
#define TYPE_FITS(vt, st)                                                                          \
    ((st) == ST_NONE || ((vt) == VT_INT && (st) != ST_DOUBLE) ||                                   \
     ((vt) == VT_FLOAT && (st) == ST_DOUBLE) || ((vt) == VT_BOOL && (st) == ST_BOOL))
#define KEY_CHECK(id, name, type, field, ...)                                                      \
    _Static_assert(TYPE_FITS(type, STORE_OF(field)), "tape key " name ": field of the wrong type");
TAPE_KEYS(KEY_CHECK)

/* Names used by other trisurf-ng versions (reference-model.md §10.2): exact-match hints. */
static const struct {
    const char *name, *use;
} RENAMED[] = {
    {"volume_switch", "constvolswitch"},
    {"area_switch", "constareaswitch"},
    {"pressure_switch", "pswitch"},
    {"adhesion_model", "type_of_adhesion_model"},
    {"adhesion_geometry", "type_of_adhesion_model"},
    {"adhesion_z", "z_adhesion"},
    {"allow_center_mass_movement", "allow_xy_plane_movement"},
    {"vicsek_model", "force_model"},
    {"seed", "random_seed"},
};

const char *tape_renamed(const char *name)
{
    for (size_t r = 0; r < sizeof RENAMED / sizeof RENAMED[0]; r++)
        if (strcmp(name, RENAMED[r].name) == 0)
            return RENAMED[r].use;
    return NULL;
}

const char *const *ts_tape_keys(void)
{
    return tape_key_names;
}

int tape_find_key(const char *name)
{
    for (int k = 0; k < NKEYS; k++)
        if (strcmp(tape_key[k].name, name) == 0)
            return k;
    return -1;
}

const char *const tape_sec_names[NSECKINDS] = {"species", "convert"};

#define SKEY_SPEC(id, name, type, st, in, rule, lo, hi, set)                                       \
    {name, type, st, 0, KIND_MODEL, rule, lo, hi, set, NULL},
const struct key_spec tape_skey[NSKEYS] = {SECTION_KEYS(SKEY_SPEC)};
#define SKEY_IN(id, name, type, st, in, ...) in,
const unsigned tape_skey_in[NSKEYS] = {SECTION_KEYS(SKEY_IN)};

int tape_find_skey(const char *name, unsigned sections)
{
    for (int k = 0; k < NSKEYS; k++)
        if ((tape_skey_in[k] & sections) && strcmp(tape_skey[k].name, name) == 0)
            return k;
    return -1;
}

/* "species", "convert" or "species and convert": the sections a key belongs to. */
const char *tape_skey_sections(const char *name)
{
    int k = tape_find_skey(name, IN_SP | IN_CV);
    if (k < 0)
        return "no";
    unsigned in = tape_skey_in[k];
    return in == (IN_SP | IN_CV) ? "species and convert" : in == IN_CV ? "convert" : "species";
}

int tape_find_section(const char *name)
{
    for (int k = 0; k < NSECKINDS; k++)
        if (strcmp(tape_sec_names[k], name) == 0)
            return k;
    return -1;
}

void tape_store(ts_params *p, int key, const union value *v)
{
    const struct key_spec *ks = &tape_key[key];
    char *dst = (char *)p + ks->offset;
    switch (ks->store) {
    case ST_NONE: break;
    case ST_INT: {
        int x = (int)v->i;
        memcpy(dst, &x, sizeof x);
        break;
    }
    case ST_LONG: memcpy(dst, &v->i, sizeof v->i); break;
    case ST_DOUBLE: memcpy(dst, &v->f, sizeof v->f); break;
    case ST_BOOL: {
        bool x = ks->type == VT_BOOL ? v->b : v->i != 0;
        memcpy(dst, &x, sizeof x);
        break;
    }
    case ST_U64: {
        uint64_t x = (uint64_t)v->i;
        memcpy(dst, &x, sizeof x);
        break;
    }
    }
}

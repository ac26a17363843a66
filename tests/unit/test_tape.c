/* SPDX-License-Identifier: GPL-3.0-or-later
 * Tape reader: the reference tape, defaults, libconfuse syntax, every bad tape under
 * tests/data/tapes/bad (each with an .expect file), -c overrides, unreadable files, and agreement
 * of the tape scanner with libconfuse on generated tapes. */
#define _POSIX_C_SOURCE 200809L

#include "harness.h"
#include "tape.h"

#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define TAPES TS_TEST_DATA "/tapes"

struct run {
    int rc;
    char *err; /* everything written to the diagnostics stream */
    ts_tape t;
};

static struct run run_file(const char *path, const char *overrides)
{
    struct run r = {0};
    size_t len = 0;
    FILE *e = open_memstream(&r.err, &len);
    r.rc = ts_tape_load(path, overrides, &r.t, e);
    fclose(e);
    return r;
}

static struct run run_text(const char *name, const char *text, const char *overrides)
{
    struct run r = {0};
    size_t len = 0;
    FILE *e = open_memstream(&r.err, &len);
    r.rc = ts_tape_load_text(name, text, overrides, &r.t, e);
    fclose(e);
    return r;
}

static void run_free(struct run *r)
{
    free(r->err);
    ts_tape_clear(&r->t);
}

static int count(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *p = hay; (p = strstr(p, needle)) != NULL; p += strlen(needle))
        n++;
    return n;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    int c;
    while ((c = fgetc(f)) != EOF)
        fputc(c, m);
    fclose(m);
    fclose(f);
    return buf;
}

/* The text of line n (1-based) of s, in buf. */
static const char *line_of(const char *s, int n, char *buf, size_t size)
{
    for (int i = 1; i < n && s; i++) {
        s = strchr(s, '\n');
        if (s)
            s++;
    }
    if (!s)
        return "";
    size_t k = strcspn(s, "\n");
    if (k >= size)
        k = size - 1;
    memcpy(buf, s, k);
    buf[k] = '\0';
    return buf;
}

/* True if the only output is the one legacy-keys note (or nothing). */
static bool no_errors(const struct run *r)
{
    return r->rc == 0 && count(r->err, "error") == 0;
}

static void test_reference_tape(void)
{
    const char *path = TAPES "/good/reference-fb86a41.tape";
    struct run r = run_file(path, NULL);
    CHECK_MSG(no_errors(&r), "rc %d: %s", r.rc, r.err);
    const ts_params *p = &r.t.p;
    CHECK(p->nshell == 10);
    CHECK_NEAR(p->dmax, 1.7, 0, 0);
    CHECK_NEAR(p->dmin_interspecies, 1.2, 0, 0);
    CHECK_NEAR(p->kappa, 28.5, 0, 0);
    CHECK_NEAR(p->kappa2, 0.0, 0, 0);
    CHECK_NEAR(p->stepsize, 0.15, 0, 0);
    CHECK(!p->pressure_on);
    CHECK_NEAR(p->pressure, 0.1, 0, 0);
    CHECK(p->constvol == 0);
    CHECK_NEAR(p->constvolprecision, 1e-14, 0, 0);
    CHECK(p->constarea == 0);
    CHECK(!p->stretch_on);
    CHECK_NEAR(p->xkA0, 1.0, 0, 0);
    CHECK(p->ncmc == 50);
    CHECK_NEAR(p->c0, 0.5, 0, 0);
    CHECK_NEAR(p->w, 1.0, 0, 0);
    CHECK_NEAR(p->f, 1.0, 0, 0);
    CHECK(p->bond_model == 0);
    CHECK(p->curvature_model == 0);
    CHECK(p->force_model == TS_FORCE_NORMAL);
    CHECK_NEAR(p->vicsek_strength, 0.1, 0, 0);
    CHECK_NEAR(p->vicsek_radius, 4.0, 0, 0);
    CHECK(p->adhesion_model == TS_ADH_NONE);
    CHECK(!p->adhesion_on);
    CHECK_NEAR(p->adhesion_cutoff, 1.0, 0, 0);
    CHECK_NEAR(p->adhesion_strength, 1.0, 0, 0);
    CHECK_NEAR(p->adhesion_radius, 5.0, 0, 0);
    CHECK_NEAR(p->z_adhesion, -15.771934, 0, 0);
    CHECK(!p->allow_xy_movement);
    CHECK(!p->force_balance_z);
    CHECK(p->mcsweeps == 1000);
    CHECK(p->inititer == 0);
    CHECK(p->iterations == 100);
    CHECK(!p->quiet);
    CHECK(p->seed == 0); /* absent: default */
    CHECK(p->spherical_harmonics_coefficients == 0);
    CHECK(p->nxmax == 100 && p->nymax == 100 && p->nzmax == 100);
    /* the legacy keys give species 0 (membrane) and 1 (cmc), as ts_params_legacy_species does */
    CHECK(p->nspecies == 2);
    ts_params legacy = *p;
    ts_params_legacy_species(&legacy);
    CHECK(memcmp(&legacy, p, sizeof legacy) == 0);
    CHECK(strcmp(p->species[1].name, "cmc") == 0 && p->species[1].type == TS_TYPE_CMC);
    CHECK(p->species_count[1] == 50 && p->species_count[0] == 0);
    CHECK_NEAR(p->species[1].c0, 0.5, 0, 0);
    CHECK_NEAR(p->species[1].kappa, 28.5, 0, 0);
    CHECK_NEAR(p->species[1].vicsek_radius, 4.0, 0, 0);
    CHECK(p->nconversions == 0);
    /* the text is the file, byte for byte, and the path is kept */
    char *file = read_all(path);
    CHECK(file && r.t.text && strcmp(file, r.t.text) == 0);
    CHECK(r.t.path && strcmp(r.t.path, path) == 0);
    free(file);
    /* notes only, no error: each key the program accepts but does not act on is named in exactly
     * one of them (issue 22), one note per reason at the first of its keys; and the pressure that
     * pswitch = 0 switches off */
    CHECK_MSG(count(r.err, "\n") == 5 && count(r.err, ": note: ") == 5, "%s", r.err);
    static const char *const notes[] = {
        "reference-fb86a41.tape:7: note: keys dmin_interspecies, nmono, k_spring, internal_poly, "
        "nfono, xi, R_nucleusY, R_nucleusZ, plane_d, plane_F are accepted and ignored (polymers, "
        "filaments, a nucleus and plane confinement are not simulated)\n",
        "reference-fb86a41.tape:17: note: pressure = 0.1 is set but pswitch = 0: the pressure "
        "term is off\n",
        "reference-fb86a41.tape:21: note: key constvolprecision is accepted and ignored (it is the "
        "tolerance of constvolswitch = 1, which is not supported)\n",
        "reference-fb86a41.tape:56: note: keys nxmax, nymax, nzmax are accepted and ignored (the "
        "self-avoidance hash has no box)\n",
        "reference-fb86a41.tape:84: note: keys multiprocessing, smp_cores, cluster_nodes, "
        "distributed_processes are accepted and ignored (single-core program)\n"};
    for (size_t k = 0; k < sizeof notes / sizeof *notes; k++)
        CHECK_MSG(strstr(r.err, notes[k]) != NULL, "missing %s in:\n%s", notes[k], r.err);
    /* the switches of the features that are not simulated are 0 there: acted on, not named */
    static const char *const switches[] = {"npoly", "nfil", "R_nucleus,", "R_nucleusX",
                                           "plane_confinement_switch"};
    for (size_t k = 0; k < sizeof switches / sizeof *switches; k++)
        CHECK_MSG(strstr(r.err, switches[k]) == NULL, "%s named in:\n%s", switches[k], r.err);
    run_free(&r);
}

static void test_field_tape(void)
{
    struct run r = run_file(TAPES "/good/nshell4-cmc12.tape", NULL);
    CHECK_MSG(no_errors(&r), "%s", r.err);
    CHECK(r.t.p.nshell == 4);
    CHECK(r.t.p.ncmc == 12);
    CHECK_NEAR(r.t.p.c0, 1.0, 0, 0);
    CHECK_NEAR(r.t.p.kappa, 20.0, 0, 0);
    CHECK(r.t.p.mcsweeps == 200);
    CHECK(r.t.p.iterations == 2);
    CHECK(r.t.p.seed == 3);
    run_free(&r);
}

static void test_defaults(void)
{
    ts_params d;
    ts_params_defaults(&d);
    ts_params_legacy_species(&d); /* the tape reader always fills the species table */

    struct run r = run_text("empty", "", NULL);
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "rc %d: %s", r.rc, r.err);
    CHECK(memcmp(&r.t.p, &d, sizeof d) == 0);
    CHECK(r.t.text && r.t.text[0] == '\0');
    run_free(&r);

    /* a missing key gets its default; the others what the tape says */
    r = run_text("one", "nshell = 5\n", NULL);
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "rc %d: %s", r.rc, r.err);
    d.nshell = 5;
    CHECK(memcmp(&r.t.p, &d, sizeof d) == 0);
    CHECK(r.t.p.nspecies == 2 && r.t.p.species_count[1] == 50);
    CHECK(r.t.p.adhesion_model == TS_ADH_NONE); /* not the reference's code default 1 */
    CHECK_NEAR(r.t.p.w, 1.5, 0, 0);
    CHECK_NEAR(r.t.p.f, 0.7, 0, 0);
    CHECK(r.t.p.mcsweeps == 200000);
    run_free(&r);
}

static void test_syntax_variants(void)
{
    struct run r = run_file(TAPES "/good/syntax_variants.tape", NULL);
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "rc %d: %s", r.rc, r.err);
    CHECK(r.t.p.nshell == 10);
    CHECK(r.t.p.mcsweeps == 8);
    CHECK_NEAR(r.t.p.kappa, 30.0, 0, 0);
    CHECK_NEAR(r.t.p.c0, -0.75, 0, 0);
    CHECK_NEAR(r.t.p.dmax, 1.7, 0, 0);
    CHECK_NEAR(r.t.p.stepsize, 0.2, 0, 0);
    CHECK_NEAR(r.t.p.w, 3.25, 0, 0); /* repeated key: the last wins */
    CHECK(r.t.p.quiet);
    CHECK_NEAR(r.t.p.f, 0.1, 0, 0);
    CHECK_NEAR(r.t.p.z_adhesion, -15.771934, 0, 0); /* last line, no final newline */
    run_free(&r);

    /* floats take integers; int keys refuse reals; no final newline after an error either */
    r = run_text("t", "xk0 = 20\nnshell = 12", NULL);
    CHECK(r.rc == 0 && r.t.p.nshell == 12);
    CHECK_NEAR(r.t.p.kappa, 20.0, 0, 0);
    run_free(&r);
    r = run_text("t", "xk0 = 20\nnshell = 1.0e1", NULL);
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:2: error: nshell expects an integer, got '1.0e1'"),
              "%s", r.err);
    run_free(&r);

    /* libconfuse silently drops everything after an unterminated comment; we refuse it */
    r = run_text("t", "nshell = 5\n/* open\nxk0 = 1\n", NULL);
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:2: error: unterminated comment (missing */)"), "%s",
              r.err);
    run_free(&r);
}

static void test_all_keys(void)
{
    const char *const *keys = ts_tape_keys();
    char *text = read_all(TAPES "/good/all_keys.tape");
    CHECK(text != NULL);
    if (!text)
        return;
    int n = 0;
    for (; keys[n]; n++) {
        /* listed once, and set in all_keys.tape */
        for (int j = 0; j < n; j++)
            CHECK_MSG(strcmp(keys[j], keys[n]) != 0, "%s listed twice", keys[n]);
        char pat[80];
        snprintf(pat, sizeof pat, "\n%s = ", keys[n]);
        CHECK_MSG(strstr(text, pat) != NULL, "%s not in all_keys.tape", keys[n]);
    }
    CHECK(n == 62); /* §10.2 (53), the adhesion_cutoff alias, the 4 legacy keys, binding,
                       binding_table, curvature_scheme and prevent_obtuse */
    /* every key of reference-model.md §10.2 */
    static const char *const ref[] = {
        "nshell", "dmax", "dmin_interspecies", "xk0", "xk2", "stepsize", "pswitch", "pressure",
        "constvolswitch", "constvolprecision", "constareaswitch", "stretchswitch", "xkA0",
        "npoly", "nmono", "k_spring", "internal_poly", "nfil", "nfono", "xi", "R_nucleus",
        "R_nucleusX", "R_nucleusY", "R_nucleusZ", "nxmax", "nymax", "nzmax", "mcsweeps",
        "inititer", "iterations", "quiet", "spherical_harmonics_coefficients",
        "number_of_vertices_with_c0", "c0", "w", "F", "bond_model", "curvature_model",
        "force_model", "vicsek_strength", "vicsek_radius", "type_of_adhesion_model",
        "adhesion_switch", "adhesion_cuttoff", "adhesion_strength", "adhesion_radius",
        "z_adhesion", "allow_xy_plane_movement", "force_balance_along_z_axis",
        "plane_confinement_switch", "plane_d", "plane_F", "random_seed"};
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        bool found = false;
        for (int k = 0; keys[k]; k++)
            found |= strcmp(keys[k], ref[i]) == 0;
        CHECK_MSG(found, "%s missing from ts_tape_keys()", ref[i]);
    }

    struct run r = run_text("all_keys.tape", text, NULL);
    CHECK_MSG(r.rc == 0 && count(r.err, "error") == 0, "rc %d: %s", r.rc, r.err);
    const ts_params *p = &r.t.p;
    CHECK(p->nshell == 12);
    CHECK_NEAR(p->dmax, 1.65, 0, 0);
    CHECK_NEAR(p->dmin_interspecies, 1.1, 0, 0);
    CHECK_NEAR(p->kappa, 25, 0, 0);
    CHECK_NEAR(p->kappa2, -3.5, 0, 0);
    CHECK_NEAR(p->stepsize, 0.12, 0, 0);
    CHECK(p->pressure_on);
    CHECK_NEAR(p->pressure, 0.25, 0, 0);
    CHECK(p->constvol == 2);
    CHECK_NEAR(p->constvolprecision, 1e-10, 0, 0);
    CHECK(p->constarea == 2);
    CHECK(p->stretch_on);
    CHECK_NEAR(p->xkA0, 2.5, 0, 0);
    CHECK(p->ncmc == 100);
    CHECK_NEAR(p->c0, -0.25, 0, 0);
    CHECK_NEAR(p->w, 2.5, 0, 0);
    CHECK_NEAR(p->f, 0.4, 0, 0);
    CHECK(p->bond_model == TS_BOND_TABLE);
    CHECK(p->nspecies == 2);
    CHECK_NEAR(p->bind_table[1][1], 2.5, 0, 0);
    CHECK_NEAR(p->bind_table[0][1], 0.5, 0, 0);
    CHECK_NEAR(p->bind_table[1][0], 0.5, 0, 0);
    CHECK_NEAR(p->bind_table[0][0], 0.0, 0, 0);
    CHECK(p->curvature_model == 2);
    CHECK(p->scheme == TS_SCHEME_JULICHER);
    CHECK(p->prevent_obtuse);
    CHECK(p->force_model == TS_FORCE_VICSEK_INVERSE);
    CHECK_NEAR(p->vicsek_strength, 0.5, 0, 0);
    CHECK_NEAR(p->vicsek_radius, 8, 0, 0);
    CHECK(p->adhesion_model == TS_ADH_SPHERE);
    CHECK(p->adhesion_on);
    CHECK_NEAR(p->adhesion_cutoff, 0.75, 0, 0); /* adhesion_cutoff comes after adhesion_cuttoff */
    CHECK_NEAR(p->adhesion_strength, 0.25, 0, 0);
    CHECK_NEAR(p->adhesion_radius, 12, 0, 0);
    CHECK_NEAR(p->z_adhesion, -9.5, 0, 0);
    CHECK(p->allow_xy_movement);
    CHECK(p->force_balance_z);
    CHECK(p->mcsweeps == 5000);
    CHECK(p->inititer == 3);
    CHECK(p->iterations == 40);
    CHECK(p->quiet);
    CHECK(p->seed == 123456789u);
    CHECK(p->spherical_harmonics_coefficients == 6);
    CHECK(p->nxmax == 60 && p->nymax == 70 && p->nzmax == 80);
    run_free(&r);
    free(text);

    /* the alias order decides: the spelling set last wins */
    r = run_text("t", "adhesion_cutoff = 2\nadhesion_cuttoff = 3\n", NULL);
    CHECK(r.rc == 0);
    CHECK_NEAR(r.t.p.adhesion_cutoff, 3, 0, 0);
    run_free(&r);
}

/* Runs every tests/data/tapes/bad/NAME.tape and checks it against NAME.expect:
 *   rc N | errors N | notes N | overrides TEXT | contains TEXT | lacks TEXT  ('#': comment) */
static void check_expect(const char *tape, const char *expect)
{
    FILE *f = fopen(expect, "r");
    CHECK_MSG(f != NULL, "%s: %s", expect, strerror(errno));
    if (!f)
        return;
    char line[1024], overrides[256] = "";
    long pos = ftell(f);
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "overrides ", 10) == 0)
            snprintf(overrides, sizeof overrides, "%.*s", (int)strcspn(line + 10, "\n"), line + 10);
    fseek(f, pos, SEEK_SET);
    struct run r = run_file(tape, overrides[0] ? overrides : NULL);
    int checks = 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        int n;
        if (line[0] == '#' || line[0] == '\0' || strncmp(line, "overrides ", 10) == 0)
            continue;
        checks++;
        if (sscanf(line, "rc %d", &n) == 1)
            CHECK_MSG(r.rc == n, "%s: rc %d, expected %d", tape, r.rc, n);
        else if (sscanf(line, "errors %d", &n) == 1)
            CHECK_MSG(count(r.err, ": error: ") == n, "%s: expected %d errors:\n%s", tape, n,
                      r.err);
        else if (sscanf(line, "notes %d", &n) == 1)
            CHECK_MSG(count(r.err, ": note: ") == n, "%s: expected %d notes:\n%s", tape, n, r.err);
        else if (strncmp(line, "contains ", 9) == 0)
            CHECK_MSG(strstr(r.err, line + 9) != NULL, "%s: missing \"%s\" in:\n%s", tape,
                      line + 9, r.err);
        else if (strncmp(line, "lacks ", 6) == 0)
            CHECK_MSG(strstr(r.err, line + 6) == NULL, "%s: unexpected \"%s\" in:\n%s", tape,
                      line + 6, r.err);
        else
            CHECK_MSG(false, "%s: bad line \"%s\"", expect, line);
    }
    fclose(f);
    CHECK_MSG(checks >= 2, "%s: too few expectations", expect);
    /* a failed load leaves the tape cleared */
    if (r.rc != 0)
        CHECK(r.t.text == NULL && r.t.path == NULL && r.t.p.nshell == 0);
    /* every line of the output is a diagnostic in GCC form, command-line ones first, then in
     * line order */
    int last = -1;
    for (const char *s = r.err; *s; s = strchr(s, '\n') + 1) {
        size_t n = strlen(tape);
        int at = 0;
        if (strncmp(s, "<command-line>: ", 16) == 0) {
            CHECK_MSG(last < 0, "%s: command-line diagnostic after a tape one", tape);
        } else {
            bool gcc_form = strncmp(s, tape, n) == 0 && s[n] == ':' &&
                            sscanf(s + n + 1, "%d", &at) == 1 && at >= 1;
            CHECK_MSG(gcc_form, "%s: not a diagnostic line: %.*s", tape, (int)strcspn(s, "\n"), s);
            CHECK_MSG(at >= last, "%s: line %d after line %d", tape, at, last);
            last = at;
        }
        if (!strchr(s, '\n'))
            break;
    }
    run_free(&r);
}

static void test_bad_tapes(void)
{
    DIR *d = opendir(TAPES "/bad");
    CHECK(d != NULL);
    if (!d)
        return;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".tape") != 0)
            continue;
        char tape[512], expect[512];
        snprintf(tape, sizeof tape, "%s/bad/%s", TAPES, e->d_name);
        snprintf(expect, sizeof expect, "%s/bad/%.*s.expect", TAPES, (int)(len - 5), e->d_name);
        check_expect(tape, expect);
        n++;
    }
    closedir(d);
    CHECK_MSG(n >= 17, "only %d bad tapes found", n);
}

static void test_messages_carry_name(void)
{
    /* ts_tape_load_text cites the name it is given, with the line */
    struct run r = run_text("restart.vtu", "# tape from a VTU\nnshell = 0\ndmxa = 2\n", NULL);
    CHECK(r.rc == 2);
    CHECK_MSG(strstr(r.err, "restart.vtu:2: error: nshell = 0 is out of range") != NULL, "%s",
              r.err);
    CHECK_MSG(strstr(r.err, "restart.vtu:3: error: unknown key 'dmxa'; did you mean 'dmax'?"), "%s",
              r.err);
    CHECK(r.t.text == NULL && r.t.path == NULL);
    run_free(&r);

    /* case and typos: suggestions; nonsense: none */
    r = run_text("t", "Nshell = 5\nf = 1\nxyzzy_plugh = 1\n", NULL);
    CHECK(strstr(r.err, "t:1: error: unknown key 'Nshell'; did you mean 'nshell'?") != NULL);
    CHECK(strstr(r.err, "t:2: error: unknown key 'f'; did you mean 'F'?") != NULL);
    CHECK_MSG(strstr(r.err, "t:3: error: unknown key 'xyzzy_plugh' (the accepted keys") != NULL,
              "%s", r.err);
    run_free(&r);

    /* libconfuse 3.3 counts lines wrongly after comments; our lines are the true ones */
    r = run_text("t", "# one\n// two\n/* three\n four */\nbogus = 1\n", NULL);
    CHECK_MSG(strstr(r.err, "t:5: error: unknown key 'bogus'") != NULL, "%s", r.err);
    CHECK(count(r.err, "\n") == 1);
    run_free(&r);
}

static void test_notes(void)
{
    /* one note for all legacy keys, at the first; also on success */
    struct run r =
        run_text("t", "nshell=5\nsmp_cores=2\nmultiprocessing=none\nsmp_cores=3\n", NULL);
    CHECK(r.rc == 0);
    CHECK_MSG(strcmp(r.err, "t:2: note: keys smp_cores, multiprocessing are accepted and ignored "
                            "(single-core program)\n") == 0,
              "%s", r.err);
    run_free(&r);
    r = run_text("t", "cluster_nodes=2\n", NULL);
    CHECK_MSG(strstr(r.err, "t:1: note: key cluster_nodes is accepted and ignored") != NULL, "%s",
              r.err);
    run_free(&r);

    /* an adhesion model without the switch is legal, but said */
    r = run_text("t", "nshell=5\ntype_of_adhesion_model=1\n", NULL);
    CHECK(r.rc == 0 && r.t.p.adhesion_model == TS_ADH_STEP && !r.t.p.adhesion_on);
    CHECK_MSG(strcmp(r.err, "t:2: note: adhesion model 1 is set but adhesion_switch = 0: "
                            "adhesion is off\n") == 0,
              "%s", r.err);
    run_free(&r);
    r = run_text("t", "type_of_adhesion_model=1\nadhesion_switch=1\n", NULL);
    CHECK(r.rc == 0 && r.err[0] == '\0' && r.t.p.adhesion_on);
    run_free(&r);
}

static void test_overrides_apply(void)
{
    const char *good = "# tape\nnshell = 10\n  dmax=1.7 # c\n/* nshell = 3\nnshell = 3 */\n"
                       "#nshell = 4\nxk0 = 20";
    struct run r = run_text("t", good, "nshell=5, dmax=1.9,c0=-0.3,,random_seed=7");
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "rc %d: %s", r.rc, r.err);
    CHECK(r.t.p.nshell == 5);
    CHECK_NEAR(r.t.p.dmax, 1.9, 0, 0);
    CHECK_NEAR(r.t.p.c0, -0.3, 0, 0);
    CHECK(r.t.p.seed == 7);
    CHECK_NEAR(r.t.p.kappa, 20, 0, 0);
    const char *want = "# tape\nnshell=5\n  dmax=1.9\n/* nshell = 3\nnshell = 3 */\n#nshell = 4\n"
                       "xk0 = 20\n#--tape-options added\nc0=-0.3\n#--tape-options added\n"
                       "random_seed=7\n";
    CHECK_MSG(r.t.text && strcmp(r.t.text, want) == 0, "text:\n%s", r.t.text);
    run_free(&r);

    /* a key that is a prefix of another key matches only itself */
    r = run_text("t", "R_nucleusX = 0\nR_nucleus = 0\n", "R_nucleus=0");
    CHECK(r.rc == 0 && r.t.text && strcmp(r.t.text, "R_nucleusX = 0\nR_nucleus=0\n") == 0);
    run_free(&r);

    /* the same key twice: the last wins, both in values and in the text */
    r = run_text("t", "nshell = 10\n", "nshell=4,nshell=6");
    CHECK(r.rc == 0 && r.t.p.nshell == 6);
    CHECK(r.t.text && strcmp(r.t.text, "nshell=6\n") == 0);
    run_free(&r);

    /* an override replaces a bad line: the reference semantics */
    r = run_text("t", "nshell = 3.5\n", "nshell=4");
    CHECK(r.rc == 0 && r.t.p.nshell == 4);
    run_free(&r);

    /* on a file: the text is the file with the overrides; lines keep their numbers */
    const char *path = TAPES "/good/reference-fb86a41.tape";
    r = run_file(path, "xk0=20,random_seed=11");
    CHECK(r.rc == 0);
    CHECK_NEAR(r.t.p.kappa, 20, 0, 0);
    CHECK(r.t.p.seed == 11);
    char *file = read_all(path);
    char a[256], b[256];
    CHECK(file && r.t.text && count_lines(r.t.text) == count_lines(file) + 2);
    CHECK(strcmp(line_of(r.t.text, 9, a, sizeof a), "xk0=20") == 0);
    CHECK(strcmp(line_of(file, 9, b, sizeof b), "xk0=28.5") == 0);
    CHECK(strcmp(line_of(r.t.text, 10, a, sizeof a), line_of(file, 10, b, sizeof b)) == 0);
    run_free(&r);
    free(file);

    /* a tape error keeps its file line with overrides; bad override values cite the command line */
    r = run_text("t", "nshell = 10\n\n\ndmax = 0.5\n", "nshell=0,stepsize=2");
    CHECK(r.rc == 2);
    CHECK_MSG(strstr(r.err, "t:4: error: dmax = 0.5 is out of range") != NULL, "%s", r.err);
    CHECK(strstr(r.err, "<command-line>: error: nshell = 0 is out of range (allowed: 1 <= nshell "
                        "<= 1000)") != NULL);
    CHECK(strstr(r.err, "<command-line>: error: stepsize = 2 is out of range") != NULL);
    CHECK(count(r.err, "error") == 3);
    /* command-line diagnostics come first */
    CHECK(strncmp(r.err, "<command-line>: ", 16) == 0);
    run_free(&r);
}

static void test_overrides_bad(void)
{
    const char *tape = "nshell = 10\n";
    struct run r = run_text("t", tape, "nshell");
    CHECK(r.rc == 2);
    CHECK_MSG(strstr(r.err, "<command-line>: error: tape option 'nshell' is not of the form "
                            "key=value") != NULL,
              "%s", r.err);
    CHECK(r.t.text == NULL);
    run_free(&r);

    r = run_text("t", tape, "dmx=1.5");
    CHECK(r.rc == 2);
    CHECK_MSG(strstr(r.err, "<command-line>: error: unknown key 'dmx' in tape option 'dmx=1.5'; "
                            "did you mean 'dmax'?") != NULL,
              "%s", r.err);
    run_free(&r);

    r = run_text("t", tape, "dmax=0.9");
    CHECK(r.rc == 2);
    CHECK_MSG(strstr(r.err, "<command-line>: error: dmax = 0.9 is out of range (allowed: 1 < dmax "
                            "<= 10)") != NULL,
              "%s", r.err);
    run_free(&r);

    r = run_text("t", tape, "nshell=3.5");
    CHECK(r.rc == 2 && strstr(r.err, "<command-line>: error: nshell expects an integer, got "
                                     "'3.5'") != NULL);
    run_free(&r);

    r = run_text("t", tape, "c0=1e+3,w= ,=2,F=a b,constvolswitch=1");
    CHECK(r.rc == 2);
    CHECK(strstr(r.err, "<command-line>: error: tape option 'c0=1e+3': the value must be one word")
          != NULL);
    CHECK(strstr(r.err, "<command-line>: error: tape option 'w=' has no value") != NULL);
    CHECK(strstr(r.err, "<command-line>: error: tape option '=2' has no key") != NULL);
    CHECK(strstr(r.err, "<command-line>: error: tape option 'F=a b': the value must be one word")
          != NULL);
    CHECK(strstr(r.err, "<command-line>: error: constvolswitch = 1 (compensating move)") != NULL);
    CHECK_MSG(count(r.err, "error") == 5, "%s", r.err);
    run_free(&r);

    /* NULL, empty and blank-only overrides are no overrides */
    r = run_text("t", tape, "");
    CHECK(r.rc == 0 && strcmp(r.t.text, tape) == 0);
    run_free(&r);
    r = run_text("t", tape, " , ,");
    CHECK(r.rc == 0 && strcmp(r.t.text, tape) == 0);
    run_free(&r);
}

static void test_unreadable(void)
{
    const char *path = TAPES "/no-such-directory/missing.tape";
    struct run r = run_file(path, NULL);
    CHECK(r.rc == 1);
    char want[512];
    snprintf(want, sizeof want, "%s: error: cannot open tape: %s\n", path, strerror(ENOENT));
    CHECK_MSG(strcmp(r.err, want) == 0, "%s", r.err);
    CHECK(r.t.text == NULL && r.t.path == NULL);
    run_free(&r);

    /* a directory opens but does not read */
    r = run_file(TAPES, NULL);
    CHECK_MSG(r.rc == 1 && strstr(r.err, "cannot read tape") != NULL, "rc %d: %s", r.rc, r.err);
    run_free(&r);

    /* a NUL byte is bad input, with its line */
    char tmpl[] = "/tmp/ts_tape_nul_XXXXXX";
    FILE *f = NULL;
    int fd = mkstemp(tmpl);
    if (fd >= 0)
        f = fdopen(fd, "wb");
    CHECK(f != NULL);
    if (f) {
        fwrite("nshell=5\nxk0=2\0\n", 1, 17, f);
        fclose(f);
        r = run_file(tmpl, NULL);
        CHECK(r.rc == 2);
        CHECK_MSG(strstr(r.err, ":2: error: the tape contains a NUL byte") != NULL, "%s", r.err);
        run_free(&r);
        remove(tmpl);
    }

    /* clearing is idempotent */
    ts_tape t = {0};
    ts_tape_clear(&t);
    ts_tape_clear(NULL);
    CHECK(t.text == NULL);
}

static void test_species_tape(void)
{
    const char *path = TAPES "/good/two_species.tape";
    struct run r = run_file(path, NULL);
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "rc %d: %s", r.rc, r.err);
    const ts_params *p = &r.t.p;
    CHECK(p->nspecies == 3);
    /* species 0: the bare membrane, with the tape's xk0 and adhesion_strength */
    const ts_species *m = &p->species[0];
    CHECK(strcmp(m->name, "membrane") == 0 && m->type == TS_TYPE_BARE);
    CHECK_NEAR(m->kappa, 28.5, 0, 0);
    CHECK_NEAR(m->kappa2, 0, 0, 0);
    CHECK_NEAR(m->adhesion, 0.75, 0, 0);
    CHECK(m->c0 == 0 && m->w == 0 && m->f == 0);
    /* species 1 in order of appearance; unset keys default to the tape's global values */
    const ts_species *a = &p->species[1];
    CHECK(strcmp(a->name, "convex") == 0 && a->type == TS_TYPE_CMC);
    CHECK_NEAR(a->c0, 0.8, 0, 0);
    CHECK_NEAR(a->w, 2, 0, 0);
    CHECK_NEAR(a->f, 0.5, 0, 0);
    CHECK_NEAR(a->kappa, 28.5, 0, 0);
    CHECK_NEAR(a->kappa2, -0.5, 0, 0);
    CHECK_NEAR(a->adhesion, 0.75, 0, 0);
    CHECK(a->force_model == TS_FORCE_PROPORTIONAL);
    CHECK_NEAR(a->vicsek_strength, 0.25, 0, 0);
    CHECK_NEAR(a->vicsek_radius, 6, 0, 0);
    CHECK(a->inhibitor == TS_INHIBITOR_BY_C0);
    const ts_species *b = &p->species[2];
    CHECK(strcmp(b->name, "concave") == 0 && b->type == 45);
    CHECK_NEAR(b->c0, -0.5, 0, 0);
    CHECK_NEAR(b->w, 2.5, 0, 0);
    CHECK_NEAR(b->f, 0, 0, 0);
    CHECK_NEAR(b->kappa, 30, 0, 0);
    CHECK_NEAR(b->adhesion, 0, 0, 0);
    CHECK(b->force_model == TS_FORCE_NORMAL);
    CHECK(b->inhibitor == TS_INHIBITOR_YES);
    /* counts: fraction 0.25 of N = 82 is 20.5, rounded to 21; species 0 is "the rest" */
    CHECK(p->species_count[0] == 0);
    CHECK_MSG(p->species_count[1] == 21, "%d", p->species_count[1]);
    CHECK(p->species_count[2] == 10);
    CHECK(p->ncmc == 31);
    /* binding table: symmetric, unlisted pairs 0 */
    CHECK(p->bond_model == TS_BOND_TABLE);
    CHECK_NEAR(p->bind_table[1][2], 0.5, 0, 0);
    CHECK_NEAR(p->bind_table[2][1], 0.5, 0, 0);
    CHECK_NEAR(p->bind_table[1][1], 1.5, 0, 0);
    CHECK_NEAR(p->bind_table[2][0], 0.25, 0, 0);
    CHECK_NEAR(p->bind_table[0][2], 0.25, 0, 0);
    CHECK_NEAR(p->bind_table[2][2], 0, 0, 0);
    CHECK_NEAR(p->bind_table[0][0], 0, 0, 0);
    CHECK_NEAR(p->bind_table[0][1], 0, 0, 0);
    for (int i = 0; i < TS_MAX_SPECIES; i++)
        for (int j = 0; j < TS_MAX_SPECIES; j++)
            CHECK(p->bind_table[i][j] == p->bind_table[j][i]);
    /* the conversion */
    CHECK(p->nconversions == 1);
    CHECK(p->conversion[0].from == 1 && p->conversion[0].to == 2);
    CHECK_NEAR(p->conversion[0].fraction, 0.5, 0, 0);
    CHECK(p->conversion[0].at_iteration == 3);
    /* the core accepts the table */
    CHECK(ts_params_check_species(p, NULL) == NULL);
    run_free(&r);

    /* global overrides keep working: nshell rescales the fraction (N = 127: 31.75 -> 32), xk0
     * changes the membrane and the species without their own xk0; lines inside sections are never
     * replaced (the concave xk0 line stays) */
    r = run_file(path, "nshell=5,xk0=20");
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "rc %d: %s", r.rc, r.err);
    p = &r.t.p;
    CHECK(p->species_count[1] == 32 && p->species_count[2] == 10);
    CHECK_NEAR(p->species[0].kappa, 20, 0, 0);
    CHECK_NEAR(p->species[1].kappa, 20, 0, 0);
    CHECK_NEAR(p->species[2].kappa, 30, 0, 0);
    CHECK(r.t.text && strstr(r.t.text, "\n    xk0 = 30\n") && strstr(r.t.text, "\nxk0=20\n") &&
          !strstr(r.t.text, "#--tape-options added"));
    run_free(&r);

    /* a global key that only appears inside a section is appended, not put into the section */
    r = run_file(path, "w=3");
    CHECK(r.rc == 2);
    CHECK_MSG(strstr(r.err, "<command-line>: error: w set on the command line while species "
                            "sections define the CMC (line 16)") != NULL,
              "%s", r.err);
    run_free(&r);
}

static void test_species_counts(void)
{
    /* fraction rounds to nearest: N = 5*10^2+2 = 502; 0.1 -> 50.2 -> 50; 0.301 -> 151.1 -> 151;
     * exactly N in total is allowed; count 0 is allowed */
    const char *tape = "nshell = 10\n"
                       "species a {\n fraction = 0.1\n c0 = 1\n w = 1\n F = 1\n}\n"
                       "species b {\n fraction = 0.301\n c0 = -1\n w = 1\n F = 0\n}\n"
                       "species c {\n count = 301\n c0 = 0\n w = 0\n F = 0\n}\n"
                       "species d {\n count = 0\n c0 = 0\n w = 0\n F = 0\n}\n";
    struct run r = run_text("t", tape, NULL);
    CHECK_MSG(r.rc == 0, "%s", r.err);
    CHECK(r.t.p.nspecies == 5);
    CHECK(r.t.p.species_count[1] == 50 && r.t.p.species_count[2] == 151);
    CHECK(r.t.p.species_count[3] == 301 && r.t.p.species_count[4] == 0);
    CHECK(r.t.p.ncmc == 502);
    /* no default c0/w/F from the legacy keys, and the default ncmc 50 is not checked against N */
    run_free(&r);
    r = run_text("t", "nshell = 1\nspecies a {\n fraction = 1\n c0 = 1\n w = 1\n F = 1\n}\n", NULL);
    CHECK_MSG(r.rc == 0 && r.t.p.species_count[1] == 7, "%s", r.err);
    run_free(&r);
    /* one more vertex overlaps */
    r = run_text("t", "nshell = 1\nspecies a {\n fraction = 1\n c0 = 1\n w = 1\n F = 1\n}\n"
                      "species b {\n count = 1\n c0 = 1\n w = 1\n F = 1\n}\n",
                 NULL);
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:8: error: species 'b' (1 vertices): the species counts "
                                         "add up to 8, more than the N = 5*nshell^2+2 = 7 "
                                         "vertices (nshell = 1): overlapping counts"),
              "%s", r.err);
    run_free(&r);
    /* the same tape fits with -c nshell=2 */
    r = run_text("t", "nshell = 1\nspecies a {\n fraction = 0.5\n c0 = 1\n w = 1\n F = 1\n}\n"
                      "species b {\n count = 10\n c0 = 1\n w = 1\n F = 1\n}\n",
                 "nshell=2");
    CHECK_MSG(r.rc == 0 && r.t.p.species_count[1] == 11 && r.t.p.species_count[2] == 10, "%s",
              r.err);
    run_free(&r);
}

static void test_binding_modes(void)
{
    static const struct {
        const char *tape;
        int model;
    } cases[] = {
        {"binding = universal\n", TS_BOND_UNIVERSAL},
        {"binding = type\n", TS_BOND_EXCLUSIVE_TYPE},
        {"binding = exclusive\n", TS_BOND_EXCLUSIVE_SPECIES},
        {"binding = table\n", TS_BOND_TABLE},
        {"bond_model = 2\n", TS_BOND_EXCLUSIVE_SPECIES},
        {"bond_model = 3\nbinding = \"table\"\n", TS_BOND_TABLE}, /* consistent: fine */
        {"bond_model = 1\nbinding = type\n", TS_BOND_EXCLUSIVE_TYPE},
        {"", TS_BOND_UNIVERSAL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        struct run r = run_text("t", cases[i].tape, NULL);
        CHECK_MSG(r.rc == 0 && r.t.p.bond_model == cases[i].model, "[%s] rc %d model %d: %s",
                  cases[i].tape, r.rc, r.t.p.bond_model, r.err);
        run_free(&r);
    }
    /* an empty table in table mode is legal, and said */
    struct run r = run_text("t", "binding = table\n", NULL);
    CHECK_MSG(strstr(r.err, "t:1: note: the bond model is the table (binding = table) but "
                            "binding_table has no entry: no two vertices bind"),
              "%s", r.err);
    run_free(&r);
    /* the legacy species are named membrane and cmc; one string is a list of one; -c binding */
    r = run_text("t", "binding_table = 'cmc:cmc=1.25'\n", "binding=table");
    CHECK_MSG(r.rc == 0 && r.t.p.bond_model == TS_BOND_TABLE, "%s", r.err);
    CHECK_NEAR(r.t.p.bind_table[1][1], 1.25, 0, 0);
    CHECK_NEAR(r.t.p.bind_table[0][1], 0, 0, 0);
    run_free(&r);
    /* the last assignment of binding_table wins */
    r = run_text("t", "binding = table\nbinding_table = {\"cmc:cmc=1\"}\n"
                      "binding_table = {\"membrane:cmc=2\"}\n",
                 NULL);
    CHECK(r.rc == 0);
    CHECK_NEAR(r.t.p.bind_table[1][1], 0, 0, 0);
    CHECK_NEAR(r.t.p.bind_table[1][0], 2, 0, 0);
    run_free(&r);
    /* a conflicting -c bond_model is cited on the command line */
    r = run_text("t", "binding = exclusive\n", "bond_model=0");
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:1: error: binding = exclusive (bond_model 2) disagrees "
                                         "with bond_model = 0 set on the command line"),
              "%s", r.err);
    run_free(&r);
}

/* curvature_scheme by name (docs/tape.md), prevent_obtuse 0 or 1 */
static void test_curvature_schemes(void)
{
    static const struct {
        const char *tape, *override;
        ts_scheme scheme;
        bool obtuse;
    } cases[] = {
        {"", NULL, TS_SCHEME_COTAN, false},
        {"curvature_scheme = cotangent\n", NULL, TS_SCHEME_COTAN, false},
        {"curvature_scheme = cotangent_mixed\n", NULL, TS_SCHEME_COTAN_MIXED, false},
        {"curvature_scheme = \"julicher\"\nprevent_obtuse = 1\n", NULL, TS_SCHEME_JULICHER, true},
        {"curvature_scheme = julicher\ncurvature_scheme = cotangent_mixed\n", NULL, TS_SCHEME_COTAN_MIXED, false},
        {"prevent_obtuse = 1\nprevent_obtuse = 0\n", NULL, TS_SCHEME_COTAN, false},
        {"curvature_scheme = cotangent\n", "curvature_scheme=julicher", TS_SCHEME_JULICHER, false},
        {"nshell = 5\n", "prevent_obtuse=1", TS_SCHEME_COTAN, true},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        struct run r = run_text("t", cases[i].tape, cases[i].override);
        CHECK_MSG(r.rc == 0 && r.t.p.scheme == cases[i].scheme && r.t.p.prevent_obtuse == cases[i].obtuse,
                  "[%s] rc %d scheme %d prevent_obtuse %d: %s", cases[i].tape, r.rc, (int)r.t.p.scheme,
                  (int)r.t.p.prevent_obtuse, r.err);
        run_free(&r);
    }
    struct run r = run_text("t", "nshell = 5\ncurvature_scheme = meyer\n", NULL);
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:2: error: curvature_scheme = meyer is not allowed (allowed values: "
                                         "cotangent, cotangent_mixed, julicher)"),
              "%s", r.err);
    run_free(&r);
    r = run_text("t", "prevent_obtuse = 2\n", NULL);
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:1: error: prevent_obtuse = 2 is not allowed (allowed values: 0, 1)"),
              "%s", r.err);
    run_free(&r);
    r = run_text("t", "curvature_scheme = 1\n", NULL);
    CHECK_MSG(r.rc == 2 && strstr(r.err, "t:1: error: curvature_scheme"), "%s", r.err);
    run_free(&r);
    /* notes where a scheme breaks: dmax >= 2 with the circumcentric area; flips with prevent_obtuse */
    r = run_text("t", "nshell = 5\ndmax = 2.0\n", NULL);
    CHECK_MSG(r.rc == 0 && strstr(r.err, "t:2: note: dmax = 2 >= 2 with curvature_scheme = cotangent: ") &&
                  count(r.err, ": note: ") == 1,
              "%s", r.err);
    run_free(&r);
    static const char *const quiet[] = {"dmax = 1.99\n", "dmax = 2.5\ncurvature_scheme = julicher\n",
                                        "dmax = 2.5\ncurvature_scheme = cotangent_mixed\n"};
    for (size_t i = 0; i < sizeof quiet / sizeof *quiet; i++) {
        r = run_text("t", quiet[i], NULL);
        CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "[%s] %s", quiet[i], r.err);
        run_free(&r);
    }
    r = run_text("t", "dmax = 2.5\nprevent_obtuse = 1\n", NULL);
    CHECK_MSG(r.rc == 0 && strstr(r.err, "t:2: note: prevent_obtuse = 1: ") && count(r.err, ": note: ") == 1, "%s",
              r.err);
    run_free(&r);
}

static void test_conversions(void)
{
    /* conversions on a legacy tape use the names membrane and cmc; the order is kept */
    const char *tape = "iterations = 10\n"
                       "convert {\n from = cmc\n to = membrane\n fraction = 1\n"
                       " at_iteration = 0\n}\n"
                       "convert {\n from = membrane\n to = cmc\n fraction = 0.01\n"
                       " at_iteration = 9\n}\n";
    struct run r = run_text("t", tape, NULL);
    CHECK_MSG(r.rc == 0 && r.err[0] == '\0', "%s", r.err);
    CHECK(r.t.p.nconversions == 2);
    CHECK(r.t.p.conversion[0].from == 1 && r.t.p.conversion[0].to == 0);
    CHECK(r.t.p.conversion[0].at_iteration == 0);
    CHECK_NEAR(r.t.p.conversion[0].fraction, 1, 0, 0);
    CHECK(r.t.p.conversion[1].from == 0 && r.t.p.conversion[1].to == 1);
    CHECK(r.t.p.conversion[1].at_iteration == 9);
    run_free(&r);
    /* the run control may come from -c: the note uses the effective values */
    r = run_text("t", tape, "iterations=5,inititer=2");
    CHECK_MSG(r.rc == 0 && strstr(r.err, "t:12: note: convert at_iteration = 9: the run has 7 "
                                         "iterations"),
              "%s", r.err);
    run_free(&r);
}

/* Random tapes with sections and lists, built from pieces libconfuse accepts or refuses: the
 * scanner must never accept what libconfuse refuses or reads differently. */
static void test_sections_agree_with_libconfuse(void)
{
    static const char *const titles[] = {"a", "b", "\"c\"", "'a'", "", "{", "x y", "membrane"};
    static const char *const skeys[] = {"count", "fraction", "c0", "w", "F", "xk0", "type",
                                        "inhibitor", "from", "to", "at_iteration", "\"c0\"",
                                        "nshell", "bogus"};
    static const char *const vals[] = {"1",    "0",     "0.5",   "\"2\"", "auto", "yes", "a",
                                       "'b'",  "16",    "1e3",   "-1",    "3;",   "{1}", "",
                                       "0x10", "\"a\"", "no",    "1.5",   "}",    "nan"};
    static const char *const seps[] = {" ", "\n", " # c\n", " /* c */ ", ",", "\t", ";"};
    static const char *const items[] = {"\"a:b=1\"", "\"a:a=0.5\"", "'b:membrane=2'", "x",
                                        "\"a:b\"",   "",           "\"a:c=1\""};
    uint64_t s = 7;
#define PICK(a)                                                                                    \
    a[(s = s * 6364136223846793005u + 1442695040888963407u, (s >> 33) % (sizeof a / sizeof *a))]
    int accepted = 0, disagreements = 0;
    for (int it = 0; it < 3000; it++) {
        char buf[4096] = "nshell = 4\n";
        int nsec = 1 + (int)((s >> 41) % 3);
        for (int j = 0; j < nsec; j++) {
            int kind = (int)((s >> 20) % 4);
            (void)PICK(seps);
            if (kind == 3) {
                strcat(buf, "binding_table = {");
                int n = (int)((s >> 37) % 4);
                for (int k = 0; k < n; k++) {
                    strcat(buf, PICK(items));
                    strcat(buf, k + 1 < n ? PICK(seps) : "");
                }
                strcat(buf, "}\nbinding = table\n");
                continue;
            }
            strcat(buf, kind == 2 ? "convert " : "species ");
            if (kind != 2) {
                strcat(buf, PICK(titles));
                strcat(buf, " ");
            }
            strcat(buf, "{\n");
            int m = (int)((s >> 35) % 7);
            for (int k = 0; k < m; k++) {
                strcat(buf, PICK(skeys));
                strcat(buf, " = ");
                strcat(buf, PICK(vals));
                strcat(buf, PICK(seps));
            }
            if ((s >> 50) % 8 != 0)
                strcat(buf, "}\n");
        }
        struct run r = run_text("gen", buf, NULL);
        accepted += r.rc == 0;
        bool bad = strstr(r.err, "internal error") || strstr(r.err, "libconfuse");
        if (bad && disagreements++ < 5)
            CHECK_MSG(false, "tape [%s]:\n%s", buf, r.err);
        run_free(&r);
    }
#undef PICK
    CHECK(disagreements == 0);
    CHECK_MSG(accepted > 20, "only %d generated tapes accepted", accepted);
}

/* Tapes built from libconfuse-valid pieces: whenever our scanner accepts one, libconfuse must
 * accept it with the same values (else load() reports an "internal error"), and libconfuse must
 * never find an error the scanner missed (reported as "libconfuse: ..."). */
static void test_scanner_agrees_with_libconfuse(void)
{
    static const char *const keys[] = {"nshell", "dmax", "quiet", "multiprocessing", "c0",
                                       "xk0",    "F",    "mcsweeps", "\"c0\"", "'w'", "bogus"};
    static const char *const vals[] = {
        "10",   "3",       "0x1F",   "010",  "-2",   "+5",  "1e3",    "\"7\"",    "'4'",
        "\"1.5\"", "\"a\\nb\"", "\"\\x41\"", "'a\\'b'", "true", "no", "YES", "Off", "0.15",
        "1.7",  "x//y",    "/x",     "1.5e-1", "\"\\062\"", "' 3'", "0X10", ".5", "\"1\\\n2\"",
        "nan",  "{",       "\"\"",   "#",    "/**/", "(",   "\"\\18\"", "${X}"};
    static const char *const seps[] = {" ", "\n", " # c\n", " // c\n", " /* c */ ", "/* m\nl */\n",
                                       "\r\n", "\t", " * ", " + ", "", ",", "}"};
    static const char *const eqs[] = {"=", " = ", " =\n", "/* x */=", "+=", "", " "};
    uint64_t s = 20240601;
#define PICK(a)                                                                                    \
    a[(s = s * 6364136223846793005u + 1442695040888963407u, (s >> 33) % (sizeof a / sizeof *a))]
    int accepted = 0, disagreements = 0;
    for (int it = 0; it < 4000; it++) {
        char buf[2048] = "";
        int m = 1 + (int)((s >> 40) % 6);
        for (int j = 0; j < m; j++) {
            strcat(buf, PICK(keys));
            strcat(buf, PICK(eqs));
            strcat(buf, PICK(vals));
            strcat(buf, PICK(seps));
        }
        struct run r = run_text("gen", buf, NULL);
        accepted += r.rc == 0;
        bool bad = strstr(r.err, "internal error") || strstr(r.err, "libconfuse");
        if (bad && disagreements++ < 5)
            CHECK_MSG(false, "tape [%s]:\n%s", buf, r.err);
        run_free(&r);
    }
#undef PICK
    CHECK(disagreements == 0);
    CHECK_MSG(accepted > 20, "only %d generated tapes accepted", accepted);
}

TEST_MAIN("tape", test_reference_tape, test_field_tape, test_defaults, test_syntax_variants,
          test_all_keys, test_bad_tapes, test_messages_carry_name, test_notes, test_overrides_apply,
          test_overrides_bad, test_unreadable, test_scanner_agrees_with_libconfuse,
          test_species_tape, test_species_counts, test_binding_modes, test_curvature_schemes, test_conversions,
          test_sections_agree_with_libconfuse)

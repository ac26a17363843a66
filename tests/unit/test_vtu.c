/* SPDX-License-Identifier: GPL-3.0-or-later
 * VTU, PVD and statistics output: the file decodes (independently of src/io's reader) to exactly the
 * state in memory, is byte-identical when written twice, escapes the tape, is replaced atomically;
 * the reader decodes the field's ASCII files; the statistics CSV has its columns. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <zlib.h>

#include "clusters.h"
#include "harness.h"
#include "pvd.h"
#include "rng.h"
#include "stats.h"
#include "sweep.h"
#include "vesicle.h"
#include "vtu.h"

/* The field's snapshot, in shared/ beside the project root (../shared/README.md). */
#define FIELD_VTU_REL TS_SOURCE_DIR "/../shared/data/field-vtu/nshell4-cmc12.vtu"
#define FIELD_VTU_ABS "/work/shared/data/field-vtu/nshell4-cmc12.vtu"

static int make_vesicle(ts_vesicle *v)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 3;
    p.ncmc = 10;
    p.seed = 1234;
    ts_rng *rng = ts_rng_create(p.seed);
    if (!rng) return -1;
    int rc = ts_vesicle_create(v, &p, rng);
    /* a few sweeps: positions off the lattice, flipped bonds with arbitrary end order */
    for (int s = 0; rc == 0 && s < 3; s++) ts_sweep(v, rng);
    ts_rng_destroy(rng);
    return rc;
}

/* ---- an independent decoder of VTK's compressed inline binary (strict: padding only at the end of
 * each of the two base64 pieces, header and data) */

static int b64val(char c)
{
    const char *a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char *p = c ? strchr(a, c) : NULL;
    return p ? (int)(p - a) : -1;
}

/* Decode exactly len characters (a multiple of 4, padding only at the end); -1 on error. */
static long strict_b64(const char *s, size_t len, unsigned char *out)
{
    if (len % 4) return -1;
    long o = 0;
    for (size_t i = 0; i < len; i += 4) {
        int pad = (s[i + 2] == '=') + (s[i + 3] == '=');
        if (pad && i + 4 != len) return -1;
        if (s[i + 3] != '=' && s[i + 2] == '=') return -1;
        int v[4];
        for (int k = 0; k < 4 - pad; k++)
            if ((v[k] = b64val(s[i + k])) < 0) return -1;
        for (int k = 4 - pad; k < 4; k++) v[k] = 0;
        uint32_t w = (uint32_t)v[0] << 18 | (uint32_t)v[1] << 12 | (uint32_t)v[2] << 6 | (uint32_t)v[3];
        out[o++] = (unsigned char)(w >> 16);
        if (pad < 2) out[o++] = (unsigned char)(w >> 8);
        if (pad < 1) out[o++] = (unsigned char)w;
    }
    return o;
}

static uint64_t le64(const unsigned char *p)
{
    uint64_t x = 0;
    for (int k = 7; k >= 0; k--) x = x << 8 | p[k];
    return x;
}

/* Decoded bytes of a binary DataArray node, or NULL. */
static unsigned char *decode_node(xmlNodePtr node, size_t *nbytes)
{
    xmlChar *c = xmlNodeGetContent(node);
    const char *s = (const char *)c;
    size_t len = strlen(s);
    unsigned char h[24];
    unsigned char *out = NULL, *hdr = NULL, *data = NULL;
    if (len < 32 || strict_b64(s, 32, h) != 24) goto done;
    uint64_t nblocks = le64(h), bsize = le64(h + 8), last = le64(h + 16);
    size_t hbytes = 8 * (3 + (size_t)nblocks);
    size_t hchars = 4 * ((hbytes + 2) / 3);
    if (len < hchars) goto done;
    hdr = malloc(hchars);
    data = malloc(len);
    if (!hdr || !data || strict_b64(s, hchars, hdr) != (long)hbytes) goto done;
    long dlen = strict_b64(s + hchars, len - hchars, data);
    if (dlen < 0) goto done;
    size_t total = nblocks ? (size_t)((nblocks - 1) * bsize + (last ? last : bsize)) : 0;
    out = malloc(total + 1);
    size_t src = 0, dst = 0;
    for (uint64_t b = 0; out && b < nblocks; b++) {
        uLongf want = (uLongf)((b + 1 == nblocks && last) ? last : bsize);
        uLongf got = want;
        uint64_t cs = le64(hdr + 24 + 8 * b);
        if (src + cs > (size_t)dlen || uncompress(out + dst, &got, data + src, (uLong)cs) != Z_OK ||
            got != want) {
            free(out);
            out = NULL;
            break;
        }
        src += cs;
        dst += want;
    }
    if (out && src != (size_t)dlen) {
        free(out);
        out = NULL;
    }
    *nbytes = total;
done:
    free(hdr);
    free(data);
    xmlFree(c);
    return out;
}

static xmlNodePtr find(xmlNodePtr n, const char *elem, const char *name)
{
    for (; n; n = n->next) {
        if (n->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)n->name, elem) == 0) {
            xmlChar *a = xmlGetProp(n, (const xmlChar *)"Name");
            bool ok = !name || (a && strcmp((const char *)a, name) == 0);
            xmlFree(a);
            if (ok) return n;
        }
        xmlNodePtr r = find(n->children, elem, name);
        if (r) return r;
    }
    return NULL;
}

static long attr_long(xmlNodePtr n, const char *attr)
{
    xmlChar *a = xmlGetProp(n, (const xmlChar *)attr);
    long x = a ? strtol((const char *)a, NULL, 10) : -1;
    xmlFree(a);
    return x;
}

/* The array's bytes equal expect[0..nbytes) exactly. */
static bool array_equals(xmlDocPtr doc, const char *name, const void *expect, size_t nbytes)
{
    xmlNodePtr n = find(xmlDocGetRootElement(doc), "DataArray", name);
    if (!n) {
        fprintf(stderr, "array %s missing\n", name);
        return false;
    }
    size_t got = 0;
    unsigned char *b = decode_node(n, &got);
    bool ok = b && got == nbytes && memcmp(b, expect, nbytes) == 0;
    if (!ok) fprintf(stderr, "array %s differs (%zu bytes, expected %zu)\n", name, got, nbytes);
    free(b);
    return ok;
}

/* Field `offset` (nc doubles) of every vertex record, gathered into out (nc nv doubles). */
static const double *rec_field(const ts_vesicle *v, size_t offset, int nc, double *out)
{
    for (int32_t i = 0; i < v->m.nv; i++)
        memcpy(out + (size_t)nc * (size_t)i, (const char *)&v->vr[i] + offset, sizeof(double) * (size_t)nc);
    return out;
}

static bool host_little_endian(void)
{
    uint16_t x = 1;
    unsigned char c;
    memcpy(&c, &x, 1);
    return c == 1;
}

static const char tape[] = "# a comment with < and & and ]]> and \"quotes\"\r\n"
                           "nshell=3\n\tc0=0.5  # tab, UTF-8 \xc4\x8d\n";

static void vtu_decodes_to_state(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    if (!host_little_endian()) return;
    const char *path = ts_test_path("timestep_000007.vtu");
    CHECK(ts_vtu_write(path, &v, tape, 1234, 7, stderr) == 0);
    CHECK(access(ts_test_path("timestep_000007.vtu.tmp"), F_OK) != 0);

    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_HUGE);
    CHECK(doc != NULL);
    if (!doc) return;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    CHECK(strcmp((const char *)root->name, "VTKFile") == 0);
    xmlChar *ht = xmlGetProp(root, (const xmlChar *)"header_type");
    CHECK(ht && strcmp((const char *)ht, "UInt64") == 0);
    xmlFree(ht);
    xmlNodePtr piece = find(root, "Piece", NULL);
    CHECK(piece && attr_long(piece, "NumberOfPoints") == v.m.nv);
    CHECK(piece && attr_long(piece, "NumberOfCells") == v.m.nb + v.m.nt);
    xmlNodePtr ts = find(root, "trisurf", NULL);
    CHECK(ts && attr_long(ts, "nvtx") == v.m.nv && attr_long(ts, "seed") == 1234 &&
          attr_long(ts, "iteration") == 7);

    const size_t nv = (size_t)v.m.nv, nb = (size_t)v.m.nb, nt = (size_t)v.m.nt;
    CHECK(array_equals(doc, "Koordinate tock", v.m.x, 24 * nv));

    int64_t *conn = malloc(sizeof *conn * (2 * nb + 3 * nt));
    int64_t *offs = malloc(sizeof *offs * (nb + nt));
    uint8_t *types = malloc(nb + nt);
    size_t k = 0;
    for (size_t b = 0; b < nb; b++) conn[k++] = v.m.bond[b][0], conn[k++] = v.m.bond[b][1];
    for (size_t c = 0; c < nb + nt; c++) {
        offs[c] = (c ? offs[c - 1] : 0) + (c < nb ? 2 : 3);
        types[c] = c < nb ? 3 : 5;
    }
    /* connectivity: the bonds as stored, then triangle t with the corners of v.m.tri[t], wound
     * outward (checked geometrically in vtu_paraview_view) */
    size_t cbytes = 0;
    xmlNodePtr cnode = find(root, "DataArray", "connectivity");
    unsigned char *cb = cnode ? decode_node(cnode, &cbytes) : NULL;
    CHECK(cb && cbytes == sizeof *conn * (2 * nb + 3 * nt));
    if (cb && cbytes == sizeof *conn * (2 * nb + 3 * nt)) {
        CHECK(memcmp(cb, conn, sizeof *conn * k) == 0);
        bool same_corners = true;
        for (size_t t = 0; t < nt; t++) {
            int64_t c3[3];
            memcpy(c3, cb + sizeof *conn * (k + 3 * t), sizeof c3);
            for (int j = 0; j < 3; j++)
                same_corners &= c3[j] == v.m.tri[t][0] || c3[j] == v.m.tri[t][1] || c3[j] == v.m.tri[t][2];
            same_corners &= c3[0] != c3[1] && c3[1] != c3[2] && c3[0] != c3[2];
        }
        CHECK(same_corners);
        memcpy(conn + k, cb + sizeof *conn * k, sizeof *conn * 3 * nt);
        k += 3 * nt;
    }
    free(cb);
    CHECK(array_equals(doc, "offsets", offs, sizeof *offs * (nb + nt)));
    CHECK(array_equals(doc, "types", types, nb + nt));

    int64_t *idx = malloc(sizeof *idx * nv);
    int32_t *i32 = malloc(sizeof *i32 * nv);
    double *d = malloc(sizeof *d * (nb + nt > 3 * nv ? nb + nt : 3 * nv));
    for (size_t i = 0; i < nv; i++) idx[i] = (int64_t)i;
    CHECK(array_equals(doc, "vertices_idx", idx, 8 * nv));
    for (size_t i = 0; i < nv; i++) i32[i] = v.type[i];
    CHECK(array_equals(doc, "type", i32, 4 * nv));
    for (size_t i = 0; i < nv; i++) i32[i] = v.species[i];
    CHECK(array_equals(doc, "species", i32, 4 * nv));
    CHECK(array_equals(doc, "spontaneous_curvature", rec_field(&v, offsetof(ts_vrec, c0), 1, d), 8 * nv));
    CHECK(array_equals(doc, "bonding_strength", v.w, 8 * nv));
    CHECK(array_equals(doc, "direct_force", v.f, 8 * nv));
    /* adhesion, the Gaussian term and stretching are off in this tape: their arrays are left out */
    CHECK(!find(root, "DataArray", "adhesion_strength") && !find(root, "DataArray", "adhesion_energy"));
    CHECK(!find(root, "DataArray", "second_curvature") && !find(root, "DataArray", "second_bending_modulus"));
    CHECK(!find(root, "DataArray", "stretching_energy"));
    CHECK(array_equals(doc, "curvature", rec_field(&v, offsetof(ts_vrec, curv), 1, d), 8 * nv));
    CHECK(array_equals(doc, "bending_modulus", rec_field(&v, offsetof(ts_vrec, kappa), 1, d), 8 * nv));
    CHECK(array_equals(doc, "bending_energy", rec_field(&v, offsetof(ts_vrec, ebend), 1, d), 8 * nv));
    CHECK(array_equals(doc, "normal", rec_field(&v, offsetof(ts_vrec, normal), 3, d), 24 * nv));
    CHECK(array_equals(doc, "force", v.fdir, 24 * nv));
    CHECK(array_equals(doc, "vertex_area", rec_field(&v, offsetof(ts_vrec, area), 1, d), 8 * nv));
    for (size_t i = 0; i < nv; i++) d[i] = v.vr[i].curv / (2.0 * v.vr[i].area);
    CHECK(array_equals(doc, "mean_curvature", d, 8 * nv));
    for (size_t c = 0; c < nb + nt; c++) d[c] = c < nb ? v.ebind[c] : 0.0;
    CHECK(array_equals(doc, "bonding_energy", d, 8 * (nb + nt)));

    /* topology for restores: ring sizes, rings and stars in cyclic order */
    for (size_t i = 0; i < nv; i++) i32[i] = v.m.nn[i];
    CHECK(array_equals(doc, "ring_size", i32, 4 * nv));
    int32_t *ring = malloc(sizeof *ring * nv * TS_MAX_VALENCE);
    int32_t *star = malloc(sizeof *star * nv * TS_MAX_VALENCE);
    k = 0;
    for (size_t i = 0; i < nv; i++)
        for (int32_t j = 0; j < v.m.nn[i]; j++, k++) ring[k] = v.m.ring[i][j], star[k] = v.m.star[i][j];
    CHECK(array_equals(doc, "ring", ring, 4 * k));
    CHECK(array_equals(doc, "triangle_star", star, 4 * k));

    xmlNodePtr cv = find(root, "constant_volume", NULL);
    xmlChar *cvt = cv ? xmlNodeGetContent(cv) : NULL;
    CHECK(cvt && strtod((const char *)cvt, NULL) == v.V0);
    xmlFree(cvt);
    xmlNodePtr ca = find(root, "constant_area", NULL);
    xmlChar *cat = ca ? xmlNodeGetContent(ca) : NULL;
    CHECK(cat && strtod((const char *)cat, NULL) == v.A0);
    xmlFree(cat);
    xmlFreeDoc(doc);

    /* the reader in src/io agrees */
    double *vals = NULL;
    size_t n = 0;
    int nc = 0;
    CHECK(ts_vtu_read_array(path, "Points", &vals, &n, &nc, stderr) == 0);
    CHECK(n == nv && nc == 3 && vals && memcmp(vals, v.m.x, 24 * nv) == 0);
    free(vals);
    CHECK(ts_vtu_read_array(path, "connectivity", &vals, &n, &nc, stderr) == 0);
    bool same = n == 2 * nb + 3 * nt && nc == 1;
    for (size_t i = 0; same && i < n; i++) same = vals[i] == (double)conn[i];
    CHECK(same);
    free(vals);
    CHECK(ts_vtu_read_array(path, "type", &vals, &n, &nc, stderr) == 0);
    same = n == nv;
    for (size_t i = 0; same && i < n; i++) same = vals[i] == v.type[i];
    CHECK(same);
    free(vals);
    CHECK(ts_vtu_read_array(path, "no_such_array", &vals, &n, &nc, NULL) == TS_VTU_ENOTFOUND);
    CHECK(vals == NULL);
    ts_vtu_reader *r = NULL;
    CHECK(ts_vtu_open(&r, path, stderr) == 0);
    char *s = NULL;
    CHECK(r && ts_vtu_attribute(r, "trisurf", "seed", &s, stderr) == 0 && s && strcmp(s, "1234") == 0);
    free(s);
    ts_vtu_close(r);

    free(conn);
    free(offs);
    free(types);
    free(idx);
    free(i32);
    free(d);
    free(ring);
    free(star);
    ts_vesicle_free(&v);
}

/* Decoded Int64/Int32/Float64 DataArray of our binary file as doubles (via the decoder above). */
static double *decoded(xmlDocPtr doc, const char *name, const char *type, size_t *n)
{
    xmlNodePtr node = find(xmlDocGetRootElement(doc), "DataArray", name);
    size_t nbytes = 0;
    unsigned char *b = node ? decode_node(node, &nbytes) : NULL;
    if (!b) return NULL;
    size_t es = strcmp(type, "Int32") == 0 ? 4 : 8;
    *n = nbytes / es;
    double *out = malloc(sizeof *out * (*n + 1));
    for (size_t i = 0; out && i < *n; i++) {
        if (es == 4) {
            int32_t x;
            memcpy(&x, b + 4 * i, 4);
            out[i] = x;
        } else if (strcmp(type, "Int64") == 0) {
            int64_t x;
            memcpy(&x, b + 8 * i, 8);
            out[i] = (double)x;
        } else {
            memcpy(&out[i], b + 8 * i, 8);
        }
    }
    free(b);
    return out;
}

/* Text of the FieldData array called name, or NULL (xmlFree it). */
static xmlChar *field_text(xmlDocPtr doc, const char *name)
{
    xmlNodePtr fd = find(xmlDocGetRootElement(doc), "FieldData", NULL);
    xmlNodePtr a = fd ? find(fd->children, "DataArray", name) : NULL;
    return a ? xmlNodeGetContent(a) : NULL;
}

static int32_t uf_find(int32_t *up, int32_t i)
{
    while (up[i] != i) i = up[i] = up[up[i]];
    return i;
}

/* What ParaView is told and what it computes: Scalars and Normals declared; the triangles wound
 * outward (counter-clockwise seen from outside: (b - a) x (c - a) points away from the centre), so
 * normals generated from them agree with `normal`; FieldData with the time, the iteration and the
 * species names; cluster_id the connected components of the CMC through bonds. */
static void vtu_paraview_view(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    if (!host_little_endian()) return;
    const char *path = ts_test_path("timestep_000007.vtu");
    CHECK(ts_vtu_write_at(path, &v, tape, 1234, 7, 123456, stderr) == 0);
    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_HUGE);
    CHECK(doc != NULL);
    if (!doc) return;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    xmlNodePtr pd = find(root, "PointData", NULL);
    xmlChar *sc = pd ? xmlGetProp(pd, (const xmlChar *)"Scalars") : NULL;
    xmlChar *no = pd ? xmlGetProp(pd, (const xmlChar *)"Normals") : NULL;
    CHECK(sc && strcmp((const char *)sc, "species") == 0);
    CHECK(no && strcmp((const char *)no, "normal") == 0);
    xmlFree(sc);
    xmlFree(no);

    const size_t nv = (size_t)v.m.nv, nb = (size_t)v.m.nb, nt = (size_t)v.m.nt;
    size_t nc = 0, nn = 0, np = 0;
    double *conn = decoded(doc, "connectivity", "Int64", &nc);
    double *normal = decoded(doc, "normal", "Float64", &nn);
    double *x = decoded(doc, "Koordinate tock", "Float64", &np);
    CHECK(conn && nc == 2 * nb + 3 * nt && normal && nn == 3 * nv && x && np == 3 * nv);
    if (conn && nc == 2 * nb + 3 * nt && normal && nn == 3 * nv && x && np == 3 * nv) {
        double centre[3] = {0, 0, 0};
        for (size_t i = 0; i < nv; i++)
            for (int k = 0; k < 3; k++) centre[k] += x[3 * i + k] / (double)nv;
        double *vn = calloc(3 * nv, sizeof *vn); /* sum of the file's face normals at each vertex */
        size_t outward = 0;
        for (size_t t = 0; t < nt; t++) {
            const double *c3 = conn + 2 * nb + 3 * t;
            const double *a = x + 3 * (size_t)c3[0], *b = x + 3 * (size_t)c3[1], *c = x + 3 * (size_t)c3[2];
            double u[3], w[3], n[3], g[3];
            for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], w[k] = c[k] - a[k], g[k] = (a[k] + b[k] + c[k]) / 3 - centre[k];
            n[0] = u[1] * w[2] - u[2] * w[1];
            n[1] = u[2] * w[0] - u[0] * w[2];
            n[2] = u[0] * w[1] - u[1] * w[0];
            outward += n[0] * g[0] + n[1] * g[1] + n[2] * g[2] > 0;
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 3; k++) vn[3 * (size_t)c3[j] + k] += n[k];
        }
        CHECK_MSG(outward == nt, "%zu of %zu triangles wound outward", outward, nt);
        size_t agree = 0;
        for (size_t i = 0; i < nv; i++)
            agree += vn[3 * i] * normal[3 * i] + vn[3 * i + 1] * normal[3 * i + 1] + vn[3 * i + 2] * normal[3 * i + 2] > 0;
        CHECK_MSG(agree == nv, "generated normals agree with `normal` at %zu of %zu vertices", agree, nv);
        free(vn);
    }
    free(conn);
    free(normal);
    free(x);

    /* FieldData */
    xmlChar *t = field_text(doc, "TimeValue"), *sw = field_text(doc, "sweeps"), *it = field_text(doc, "iteration");
    CHECK(t && strtod((const char *)t, NULL) == 123456.0);
    CHECK(sw && strtol((const char *)sw, NULL, 10) == 123456);
    CHECK(it && strtol((const char *)it, NULL, 10) == 7);
    xmlFree(t);
    xmlFree(sw);
    xmlFree(it);
    xmlChar *names = field_text(doc, "species_names");
    CHECK(names != NULL);
    if (names) {
        /* byte values, each name ended by a 0 */
        char got[TS_MAX_SPECIES][64];
        int ns = 0;
        size_t len = 0;
        char *s = (char *)names, *end;
        for (long c; ns < TS_MAX_SPECIES && (c = strtol(s, &end, 10), end != s); s = end) {
            if (c == 0) got[ns++][len] = '\0', len = 0;
            else if (len < 63) got[ns][len++] = (char)c;
        }
        CHECK(ns == v.p.nspecies);
        for (int k = 0; k < ns && k < v.p.nspecies; k++) CHECK(strcmp(got[k], v.p.species[k].name) == 0);
        CHECK(ns == 2 && strcmp(got[0], "membrane") == 0 && strcmp(got[1], "cmc") == 0);
        xmlFree(names);
    }
    /* the reader in src/io gives a String array's bytes */
    double *bytes = NULL;
    size_t nbytes = 0;
    int ncomp = 0;
    CHECK(ts_vtu_read_array(path, "species_names", &bytes, &nbytes, &ncomp, stderr) == 0);
    const char want[] = "membrane\0cmc"; /* and the final 0 */
    bool same = bytes && nbytes == sizeof want && ncomp == 1;
    for (size_t q = 0; same && q < nbytes; q++) same = bytes[q] == (double)(unsigned char)want[q];
    CHECK(same);
    free(bytes);

    /* cluster_id: -1 bare; the same id iff joined through bonds between CMC (union-find here);
     * ids 0, 1, ... in the order of each cluster's lowest vertex */
    size_t ncid = 0;
    double *cid = decoded(doc, "cluster_id", "Int32", &ncid);
    CHECK(cid && ncid == nv);
    if (cid && ncid == nv) {
        int32_t *up = malloc(sizeof *up * nv);
        for (size_t i = 0; i < nv; i++) up[i] = (int32_t)i;
        for (size_t b = 0; b < nb; b++) {
            int32_t i = v.m.bond[b][0], j = v.m.bond[b][1];
            if (v.species[i] && v.species[j]) up[uf_find(up, i)] = uf_find(up, j);
        }
        bool ok = true;
        double next = 0;
        for (size_t i = 0; i < nv; i++) {
            if (!v.species[i]) {
                ok &= cid[i] == -1;
                continue;
            }
            if (cid[i] == next) next++;
            ok &= cid[i] >= 0 && cid[i] < next;
            for (size_t j = 0; j < i; j++)
                if (v.species[j]) ok &= (uf_find(up, (int32_t)i) == uf_find(up, (int32_t)j)) == (cid[i] == cid[j]);
        }
        CHECK(ok);
        CHECK_MSG(next >= 2 && next < 10, "%g clusters: the test needs several, some of more than one CMC", next);
        free(up);
    }
    free(cid);
    xmlFreeDoc(doc);
    ts_vesicle_free(&v);
}

/* With adhesion, the Gaussian term and stretching on, their arrays are written; without any force,
 * direct_force and force are not (nor Vectors="force"). ts_vtu_write (no sweep count) writes no time. */
static void vtu_arrays_follow_tape(void)
{
    ts_params p;
    ts_params_defaults(&p);
    p.nshell = 3;
    p.ncmc = 6;
    p.seed = 77;
    p.f = 0.0;
    p.adhesion_on = true;
    p.adhesion_model = TS_ADH_STEP;
    p.z_adhesion = -100.0;
    p.adhesion_strength = 2.5;
    p.curvature_model = 2;
    p.stretch_on = true;
    ts_rng *rng = ts_rng_create(p.seed);
    ts_vesicle v;
    CHECK(rng && ts_vesicle_create(&v, &p, rng) == 0);
    ts_rng_destroy(rng);
    const char *path = ts_test_path("a.vtu");
    CHECK(ts_vtu_write(path, &v, NULL, 77, 0, stderr) == 0);
    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_HUGE);
    CHECK(doc != NULL);
    if (!doc) return;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    const size_t nv = (size_t)v.m.nv, nb = (size_t)v.m.nb, nt = (size_t)v.m.nt;
    CHECK(array_equals(doc, "adhesion_strength", v.adw, 8 * nv));
    CHECK(array_equals(doc, "adhesion_energy", v.eadh, 8 * nv));
    CHECK(array_equals(doc, "second_curvature", v.gauss, 8 * nv));
    CHECK(array_equals(doc, "second_bending_modulus", v.kappa2, 8 * nv));
    double *d = malloc(sizeof *d * (nb + nt));
    for (size_t c = 0; c < nb + nt; c++) d[c] = c < nb ? 0.0 : v.estretch[c - nb];
    CHECK(array_equals(doc, "stretching_energy", d, 8 * (nb + nt)));
    free(d);
    CHECK(!find(root, "DataArray", "direct_force") && !find(root, "DataArray", "force"));
    xmlNodePtr pd = find(root, "PointData", NULL);
    xmlChar *vec = pd ? xmlGetProp(pd, (const xmlChar *)"Vectors") : NULL;
    CHECK(pd && vec == NULL);
    xmlFree(vec);
    xmlChar *t = field_text(doc, "TimeValue"), *it = field_text(doc, "iteration");
    CHECK(t == NULL && it != NULL);
    xmlFree(t);
    xmlFree(it);
    xmlFreeDoc(doc);
    ts_vesicle_free(&v);
}

static void tape_round_trip(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    const char *path = ts_test_path("tape.vtu");
    CHECK(ts_vtu_write(path, &v, tape, 1, 0, stderr) == 0);
    char *text = NULL;
    CHECK(ts_vtu_read_tape(path, &text, stderr) == 0);
    CHECK(text && strcmp(text, tape) == 0);
    free(text);
    /* no raw ']]>' or '<' from the tape in the file */
    char *file = ts_test_slurp(path, NULL);
    CHECK(file && !strstr(file, "]]>") && !strstr(file, "< and"));
    free(file);
    /* NULL tape: an empty element */
    CHECK(ts_vtu_write(path, &v, NULL, 1, 0, stderr) == 0);
    CHECK(ts_vtu_read_tape(path, &text, stderr) == 0);
    CHECK(text && text[0] == '\0');
    free(text);
    /* a tape byte that is not UTF-8 still gives a well-formed file (as the Latin-1 character) */
    CHECK(ts_vtu_write(path, &v, "x=1 # \xe8\x01\n", 1, 0, stderr) == 0);
    CHECK(ts_vtu_read_tape(path, &text, stderr) == 0);
    CHECK(text && strcmp(text, "x=1 # \xc3\xa8\xef\xbf\xbd\n") == 0);
    free(text);
    ts_vesicle_free(&v);
}

static void byte_identical_and_nonfinite(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    const char *a = ts_test_path("a.vtu"), *b = ts_test_path("b.vtu");
    CHECK(ts_vtu_write(a, &v, tape, 99, 3, stderr) == 0);
    CHECK(ts_vtu_write(b, &v, tape, 99, 3, stderr) == 0);
    size_t la = 0, lb = 0;
    char *fa = ts_test_slurp(a, &la), *fb = ts_test_slurp(b, &lb);
    CHECK(fa && fb && la == lb && memcmp(fa, fb, la) == 0);
    free(fa);
    free(fb);
    /* overwriting an existing file works (rename over it) and leaves no temporary */
    CHECK(ts_vtu_write(a, &v, tape, 99, 3, stderr) == 0);
    CHECK(access(ts_test_path("a.vtu.tmp"), F_OK) != 0);

    v.vr[2].ebend = NAN;
    v.m.x[1][0] = INFINITY;
    CHECK(ts_vtu_write(a, &v, tape, 99, 3, stderr) == 0);
    double *vals = NULL;
    size_t n = 0;
    int nc = 0;
    CHECK(ts_vtu_read_array(a, "bending_energy", &vals, &n, &nc, stderr) == 0);
    CHECK(vals && n == (size_t)v.m.nv && vals[2] == 0.0 && vals[3] == v.vr[3].ebend);
    free(vals);
    CHECK(ts_vtu_read_array(a, "Points", &vals, &n, &nc, stderr) == 0);
    CHECK(vals && vals[3] == 0.0 && vals[4] == v.m.x[1][1]);
    free(vals);
    ts_vesicle_free(&v);
}

static void unwritable_path(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    const char *path = ts_test_path("no-such-dir/timestep_000000.vtu");
    FILE *err = tmpfile();
    CHECK(err != NULL);
    if (!err) return;
    CHECK(ts_vtu_write(path, &v, tape, 1, 0, err) == 1);
    const char *files[] = {"x.vtu"};
    const long steps[] = {0};
    CHECK(ts_pvd_write(ts_test_path("no-such-dir/out.pvd"), files, steps, 1, err) == 1);
    ts_stats st;
    CHECK(ts_stats_open(&st, ts_test_path("no-such-dir/statistics.csv"), NULL, false, err) == 1);
    rewind(err);
    char msg[2048] = {0};
    size_t got = fread(msg, 1, sizeof msg - 1, err);
    fclose(err);
    CHECK(got > 0 && strstr(msg, path) != NULL);
    CHECK(strstr(msg, "out.pvd") != NULL && strstr(msg, "statistics.csv") != NULL);
    /* a directory in the way of the rename is an error too, and the temporary is removed */
    const char *dir = ts_test_path("adir.vtu");
    CHECK(mkdir(dir, 0755) == 0);
    CHECK(ts_vtu_write(dir, &v, tape, 1, 0, NULL) == 1);
    CHECK(access(ts_test_path("adir.vtu.tmp"), F_OK) != 0);
    ts_vesicle_free(&v);
}

static void write_bytes(const char *path, const char *buf, size_t len)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return;
    fwrite(buf, 1, len, fp);
    fclose(fp);
}

static void reader_rejects_corrupt(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    const char *path = ts_test_path("corrupt.vtu");
    CHECK(ts_vtu_write(path, &v, tape, 1, 0, stderr) == 0);
    size_t len = 0;
    char *file = ts_test_slurp(path, &len);
    CHECK(file != NULL);
    if (!file) return;
    double *vals = NULL;
    size_t n = 0;
    int nc = 0;
    /* truncated: not well-formed XML */
    write_bytes(path, file, len / 2);
    CHECK(ts_vtu_read_array(path, "Points", &vals, &n, &nc, NULL) == TS_VTU_EIO && !vals);
    /* one character of the compressed data changed: the zlib check fails */
    char *data = strstr(file, "Name=\"Koordinate tock\" NumberOfComponents=\"3\" format=\"binary\">");
    CHECK(data != NULL);
    if (data) {
        data = strchr(data, '>') + 1 + 100;
        *data = *data == 'A' ? 'B' : 'A';
        write_bytes(path, file, len);
        CHECK(ts_vtu_read_array(path, "Points", &vals, &n, &nc, NULL) == TS_VTU_EFORMAT && !vals);
        /* a character that is not base64 */
        *data = '*';
        write_bytes(path, file, len);
        CHECK(ts_vtu_read_array(path, "Points", &vals, &n, &nc, NULL) == TS_VTU_EFORMAT && !vals);
    }
    /* a missing file */
    CHECK(ts_vtu_read_array(ts_test_path("missing.vtu"), "Points", &vals, &n, &nc, NULL) == TS_VTU_EIO);
    free(file);
    ts_vesicle_free(&v);
}

static void pvd_lists_files(void)
{
    const char *files[] = {"timestep_000000.vtu", "timestep_000001.vtu", "a&b.vtu"};
    const long steps[] = {0, 1, 5};
    const char *path = ts_test_path("output.pvd");
    CHECK(ts_pvd_write(path, files, steps, 3, stderr) == 0);
    CHECK(access(ts_test_path("output.pvd.tmp"), F_OK) != 0);
    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
    CHECK(doc != NULL);
    if (!doc) return;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    xmlChar *type = xmlGetProp(root, (const xmlChar *)"type");
    CHECK(type && strcmp((const char *)type, "Collection") == 0);
    xmlFree(type);
    int k = 0;
    for (xmlNodePtr n = find(root, "DataSet", NULL); n; n = n->next) {
        if (n->type != XML_ELEMENT_NODE) continue;
        xmlChar *f = xmlGetProp(n, (const xmlChar *)"file");
        CHECK(k < 3 && f && strcmp((const char *)f, files[k]) == 0);
        CHECK(k < 3 && attr_long(n, "timestep") == steps[k]);
        xmlFree(f);
        k++;
    }
    CHECK(k == 3);
    xmlFreeDoc(doc);
    CHECK(ts_pvd_write(path, files, steps, 0, stderr) == 0); /* empty collection */

    /* frame times of a restart file of 61a84eb (snapshot numbers) become sweeps done: inititer 2,
     * mcsweeps 50, snapshot k after (k + 3) * 50 sweeps; times already in sweeps are kept */
    char f0[] = "timestep_000000.vtu", f1[] = "timestep_000001.vtu", f2[] = "timestep_000002.vtu",
         f3[] = "other.vtu";
    char *names[] = {f0, f1, f2, f3};
    long times[] = {0, 1, 250, 3};
    CHECK(ts_pvd_legacy_times(names, times, 4, 2, 50) == 2);
    CHECK(times[0] == 150 && times[1] == 200 && times[2] == 250 && times[3] == 3);
    CHECK(ts_pvd_legacy_times(names, times, 4, 2, 50) == 0);
}

static void field_vtu(void)
{
    const char *field = access(FIELD_VTU_REL, R_OK) == 0 ? FIELD_VTU_REL : FIELD_VTU_ABS;
    if (access(field, R_OK) != 0) {
        fprintf(stderr, "skipping: %s not readable\n", FIELD_VTU_REL);
        return;
    }
    double *vals = NULL;
    size_t n = 0;
    int nc = 0;
    CHECK(ts_vtu_read_array(field, "Points", &vals, &n, &nc, stderr) == 0);
    CHECK(n == 82 && nc == 3);
    free(vals);
    CHECK(ts_vtu_read_array(field, "type", &vals, &n, &nc, stderr) == 0);
    int n47 = 0, n4 = 0;
    for (size_t i = 0; vals && i < n; i++) n47 += vals[i] == 47.0, n4 += vals[i] == 4.0;
    CHECK(n == 82 && nc == 1 && n47 == 12 && n4 == 70);
    free(vals);
    CHECK(ts_vtu_read_array(field, "connectivity", &vals, &n, &nc, stderr) == 0);
    CHECK(n == 2 * 240 + 3 * 160);
    free(vals);
    CHECK(ts_vtu_read_array(field, "normal", &vals, &n, &nc, stderr) == 0);
    CHECK(n == 82 && nc == 3 && vals && fabs(vals[2] - 9.99025852968194794e-01) < 1e-16);
    free(vals);
    char *t = NULL;
    CHECK(ts_vtu_read_tape(field, &t, stderr) == 0);
    CHECK(t && strstr(t, "nshell=4\n") && strstr(t, "number_of_vertices_with_c0=12"));
    free(t);
}

static size_t count_char(const char *s, char c)
{
    size_t n = 0;
    for (; *s; s++) n += *s == c;
    return n;
}

static void statistics_csv(void)
{
    ts_vesicle v;
    CHECK(make_vesicle(&v) == 0);
    char header[2048];
    size_t hl = ts_stats_header(&v.p, header, sizeof header);
    CHECK(hl == strlen(header) && hl < sizeof header);
    static const char lead[] = "Epoch,OuterLoop,VertexMoveSucessRate,BondFlipSuccessRate,Volume,Area,"
                               "lamdba1,lambda2,lambda3,E_total,E_bending,E_binding,E_adhesion,"
                               "E_pressure,E_stretching,W_active,cmc_clusters,cmc_mean_cluster_size,"
                               "cmc_largest_cluster,vertex_attempts,";
    CHECK(strncmp(header, lead, sizeof lead - 1) == 0);
    CHECK(strstr(header, ",vertex_attempts,vertex_accepted,vertex_rej_bond_length,") != NULL);
    CHECK(strstr(header, ",flip_rej_metropolis,flip_rej_obtuse,") != NULL);
    CHECK(hl > 13 && strcmp(header + hl - 13, ",wall_seconds") == 0); /* measures between (test_measures.c) */
    CHECK(header[hl - 1] != ',');

    const char *path = ts_test_path("statistics.csv");
    ts_stats st;
    CHECK(ts_stats_open(&st, path, &v.p, false, stderr) == 0);
    ts_stats_extra x = {.start = v.count, .wall_seconds = 0.25};
    x.start.vertex_attempts -= 10;
    x.start.vertex_result[TS_MOVE_ACCEPTED] -= 4;
    x.start.flip_attempts -= 8;
    x.start.flip_result[TS_REJ_METROPOLIS] -= 8;
    CHECK(ts_stats_row(&st, &v, 5, 1700000000, &x, stderr) == 0);
    CHECK(ts_stats_close(&st, stderr) == 0);

    char *file = ts_test_slurp(path, NULL);
    CHECK(file != NULL);
    if (!file) return;
    char *nl = strchr(file, '\n');
    CHECK(nl && (size_t)(nl - file) == hl && strncmp(file, header, hl) == 0);
    char *row = nl + 1;
    CHECK(count_char(row, '\n') == 1);
    *strchr(row, '\n') = '\0';
    CHECK(count_char(row, ',') == count_char(header, ','));
    CHECK(strncmp(row, "1700000000,5,0.40000000000000002,0,", 35) == 0);
    /* Volume column */
    char *p = row;
    for (int c = 0; c < 4; c++) p = strchr(p, ',') + 1;
    CHECK(strtod(p, NULL) == v.volume);
    CHECK(strstr(row, ",10,4,") != NULL);
    /* cluster columns 17-19 are those of ts_clusters on the same state (10 CMC) */
    {
        int32_t ws[2 * 47];
        ts_cluster_stats cs;
        CHECK(v.m.nv == 47);
        ts_clusters(&v.m, v.species, ws, &cs);
        CHECK(cs.ncmc == 10 && cs.nclusters >= 1 && cs.nclusters <= 10);
        char *q = row;
        for (int c = 0; c < 16; c++) q = strchr(q, ',') + 1;
        char *end;
        CHECK(strtol(q, &end, 10) == cs.nclusters && *end == ',');
        CHECK(strtod(end + 1, &end) == cs.mean && *end == ',');
        CHECK(strtol(end + 1, &end, 10) == cs.largest && *end == ',');
    }
    size_t rl = strlen(row);
    CHECK(rl > 9 && strcmp(row + rl - 9, ",0.250000") == 0);
    free(file);

    /* append: keeps the rows, drops a partial last line, writes no second header */
    FILE *fp = fopen(path, "a");
    fputs("1700000001,6,0.5", fp);
    fclose(fp);
    CHECK(ts_stats_open(&st, path, &v.p, true, stderr) == 0);
    CHECK(ts_stats_row(&st, &v, 6, 1700000002, NULL, stderr) == 0);
    CHECK(ts_stats_close(&st, stderr) == 0);
    file = ts_test_slurp(path, NULL);
    CHECK(file && count_char(file, '\n') == 3 && strstr(file, "\n1700000002,6,") &&
          !strstr(file, "1700000001"));
    free(file);

    /* append to a missing file writes the header */
    const char *p2 = ts_test_path("statistics2.csv");
    CHECK(ts_stats_open(&st, p2, &v.p, true, stderr) == 0);
    CHECK(ts_stats_close(&st, stderr) == 0);
    file = ts_test_slurp(p2, NULL);
    CHECK(file && strlen(file) == hl + 1);
    free(file);

    /* append to a file with other columns (the field's) is refused */
    const char *p3 = ts_test_path("statistics3.csv");
    fp = fopen(p3, "w");
    fputs("Epoch,OuterLoop,VertexMoveSucessRate,BondFlipSuccessRate,Volume,Area,lamdba1,lambda2,"
          "lambda3,Kc(2-9),Kc(6-9),Kc(2-end),Kc(3-6),\n",
          fp);
    fclose(fp);
    FILE *err = tmpfile();
    CHECK(ts_stats_open(&st, p3, &v.p, true, err) == 2);
    CHECK(st.fp == NULL);
    if (err) fclose(err);
    ts_vesicle_free(&v);
}

static void cleanup(void)
{
    static const char *const names[] = {
        "timestep_000007.vtu", "tape.vtu",        "a.vtu",           "b.vtu",       "output.pvd",
        "statistics.csv",      "statistics2.csv", "statistics3.csv", "adir.vtu.tmp",
        "corrupt.vtu"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) remove(ts_test_path(names[i]));
    rmdir(ts_test_path("adir.vtu"));
    CHECK(rmdir(ts_test_tmpdir()) == 0); /* nothing else was left behind */
}

static void setup(void)
{
    snprintf(ts_test_tmpdir(), TS_TEST_TMPDIR_LEN, "/tmp/test_vtu.XXXXXX");
    CHECK(mkdtemp(ts_test_tmpdir()) != NULL);
}

TEST_MAIN("vtu", setup, vtu_decodes_to_state, vtu_paraview_view, vtu_arrays_follow_tape, tape_round_trip, byte_identical_and_nonfinite,
          unwritable_path, reader_rejects_corrupt, pvd_lists_files, field_vtu, statistics_csv, cleanup)

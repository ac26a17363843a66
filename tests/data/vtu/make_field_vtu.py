#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Write nshell2-field.vtu: a small snapshot in the field simulator's VTU layout.

Written from the format description only (reference-model.md §1.1, §1.2, §2.2, §6.3 and §9.2), not
from our code and not from a field file: the subdivided pentagonal bipyramid with nshell = 2
(N = 22), positions perturbed deterministically, a few bond flips done the way §6.3 describes (so the
rings no longer start at their lowest neighbour, and <tristar> is no longer aligned with <vtxn>, as in
real field files), three CMC of two kinds, ASCII arrays with %.17e, type as Int64, <tria>, <trianeigh>,
<vtxn idx>, <tristar idx>, <constant_volume>, <constant_area>.

Arrays that a restore recomputes and does not read (curvature, second_curvature, bending_energy,
spontaneous_deviator, director, bonding_energy) hold zeros; normal and force hold what §2.2 and §8.1
define (outward vertex normal; force = normal for the active CMC, g = 1).

Usage: python3 make_field_vtu.py > nshell2-field.vtu   (pure Python 3, no modules beyond the standard
library; the output is a function of this script only).
"""
import math
import random
import sys

NSHELL = 2
A = 1.2
DMAX = 1.7
XK0 = 20.0


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def dist2(a, b):
    d = sub(a, b)
    return dot(d, d)


# --- §1.1 vertex layout ---------------------------------------------------------------------------
n = NSHELL
N = 5 * n * n + 2
xl0 = A / (2 * math.sin(math.pi / 5))
z0 = math.sqrt(A * A - xl0 * xl0)
x = [None] * N
x[0] = [0.0, 0.0, n * z0]
for i in range(1, n + 1):
    s = 1 + 5 * i * (i - 1) // 2
    r = i * xl0
    corners = [[r * math.sin(2 * math.pi * k / 5), r * math.cos(2 * math.pi * k / 5)] for k in range(5)]
    for k in range(5):
        c0, c1 = corners[k], corners[(k + 1) % 5]
        for j in range(i):
            t = j / i
            x[s + k * i + j] = [c0[0] + t * (c1[0] - c0[0]), c0[1] + t * (c1[1] - c0[1]), z0 * (n - i)]
for m in range(1 + 5 * n * (n + 1) // 2, N):
    mir = x[N - 1 - m]
    x[m] = [mir[0], mir[1], -mir[2]]

# --- §1.1 connectivity: neighbours at distance a, rings clockwise seen from outside (§2.2) ---------
ring = []
for v in range(N):
    nb = [u for u in range(N) if 0.001 < dist2(x[u], x[v]) < A * A + 0.001]
    # the bipyramid is star-shaped about the origin: the outward direction at v is x[v] itself
    out = x[v]
    ln = math.sqrt(dot(out, out))
    nrm = [c / ln for c in out]
    e1 = sub([1.0, 0.0, 0.0], [nrm[0] * nrm[0], nrm[0] * nrm[1], nrm[0] * nrm[2]])
    if dot(e1, e1) < 1e-6:
        e1 = sub([0.0, 1.0, 0.0], [nrm[1] * nrm[0], nrm[1] * nrm[1], nrm[1] * nrm[2]])
    e2 = cross(nrm, e1)
    # clockwise seen from outside = decreasing angle about the outward normal
    nb.sort(key=lambda u: -math.atan2(dot(sub(x[u], x[v]), e2), dot(sub(x[u], x[v]), e1)))
    lo = nb.index(min(nb))
    ring.append(nb[lo:] + nb[:lo])  # the ring starts with the lowest-index neighbour
for v in range(N):
    for j in range(len(ring[v])):
        a, b = ring[v][j], ring[v][(j + 1) % len(ring[v])]
        assert dot(cross(sub(x[a], x[v]), sub(x[b], x[v])), x[v]) < 0  # points inward
bonds = []
for v in range(N):
    for u in ring[v]:
        if u > v:
            bonds.append([v, u])
tria = []
for v in range(N):
    r = ring[v]
    for j in range(len(r)):
        p, q = r[j], r[(j + 1) % len(r)]
        if p > v and q > v:
            tria.append([v, p, q])  # (p - v) x (q - v) points inward: the triangle is inward
assert len(bonds) == 3 * (N - 2) and len(tria) == 2 * (N - 2)


def tri_of(v, p, q):
    for t, T in enumerate(tria):
        for k in range(3):
            if T[k] == v and T[(k + 1) % 3] == p and T[(k + 2) % 3] == q:
                return t
    return -1


tristar = [[tri_of(v, ring[v][j], ring[v][(j + 1) % len(ring[v])]) for j in range(len(ring[v]))] for v in range(N)]

# --- bond flips as in §6.3 --------------------------------------------------------------------------
def flip(b):
    it, k = bonds[b]
    r = ring[it]
    j = r.index(k)
    km, kp = r[j - 1], r[(j + 1) % len(r)]
    if km in ring[kp] or len(ring[it]) <= 4 or len(ring[k]) <= 4:
        return False
    if len(ring[km]) >= 10 or len(ring[kp]) >= 10 or dist2(x[km], x[kp]) > DMAX * DMAX:
        return False
    lm = tri_of(it, km, k)
    lp = tri_of(it, k, kp)
    assert lm >= 0 and lp >= 0
    tria[lm][tria[lm].index(it)] = kp  # (it, km, k) -> (kp, km, k)
    tria[lp][tria[lp].index(k)] = km  # (it, k, kp) -> (it, km, kp)
    ring[it].remove(k)
    ring[k].remove(it)
    ring[km].insert(ring[km].index(k) + 1, kp)
    ring[kp].insert(ring[kp].index(it) + 1, km)
    tristar[km].append(lp)
    tristar[kp].append(lm)
    tristar[it].remove(lm)
    tristar[k].remove(lp)
    bonds[b] = [km, kp]
    return True


# --- a deterministic random walk within the hard constraints, with bond flips ----------------------
# (no energy: any move or flip that keeps bond lengths in (1, dmax], self-avoidance and valence 4..10 is
# taken; on the flat lattice no flip is possible, since the opposite diagonal is 1.2 sqrt 3 > dmax)
rng = random.Random(20240611)


def move(v):
    trial = [c + rng.uniform(-0.1, 0.1) for c in x[v]]
    if all(1.0 < dist2(trial, x[u]) <= DMAX * DMAX for u in ring[v]) and all(
        dist2(trial, x[u]) > 1.0 for u in range(N) if u != v
    ):
        x[v] = trial


flipped = 0
for sweep in range(400):
    for v in range(N):
        move(v)
    if sweep >= 20 and flipped < 5:
        flipped += flip(rng.randrange(len(bonds)))
    if flipped >= 5 and sweep >= 60:
        break
assert flipped >= 5, flipped

# consistency of what we are about to write
for v in range(N):
    r = ring[v]
    assert sorted(tristar[v]) == sorted(tri_of(v, r[j], r[(j + 1) % len(r)]) for j in range(len(r)))
    for u in r:
        assert 1.0 < dist2(x[u], x[v]) <= DMAX * DMAX
    assert 4 <= len(r) <= 10
for v in range(N):
    for u in range(v):
        assert dist2(x[u], x[v]) > 1.0


def trianeigh(t):
    """Neighbour triangles across (v0,v2), (v0,v1), (v1,v2) (§1.1 step 5)."""
    T = tria[t]
    res = []
    for e in ((T[0], T[2]), (T[0], T[1]), (T[1], T[2])):
        for s, S in enumerate(tria):
            if s != t and e[0] in S and e[1] in S:
                res.append(s)
    return res


# --- population (§1.2): bare type 4; CMC type 47; two kinds of CMC ---------------------------------
ptype = [4] * N
c0 = [0.0] * N
w = [0.0] * N
f = [0.0] * N
for v in (3, 11):
    ptype[v], c0[v], w[v], f[v] = 47, 1.0, 1.0, 1.0
ptype[16], c0[16], w[16], f[16] = 47, -0.5, 1.0, 0.5
adw = [1.0] * N
xk = [XK0] * N
xk2 = [0.0] * N

# geometry for normal, volume and area (§2.2)
tnorm = []
vol = area = 0.0
for a, b, c in tria:
    cr = cross(sub(x[b], x[a]), sub(x[c], x[a]))
    ln = math.sqrt(dot(cr, cr))
    tnorm.append([q / ln for q in cr])
    area += 0.5 * ln
    vol += -dot(x[a], cross(x[b], x[c])) / 6.0
assert vol > 0
normal = []
for v in range(N):
    s = [0.0, 0.0, 0.0]
    for t in tristar[v]:
        s = [s[k] - tnorm[t][k] for k in range(3)]
    ln = math.sqrt(dot(s, s))
    normal.append([q / ln for q in s])
force = [normal[v] if ptype[v] & 2 else [0.0, 0.0, 0.0] for v in range(N)]

# --- the file (§9.2) --------------------------------------------------------------------------------
TAPE = """####### Vesicle definitions ###########
nshell=2
dmax=1.7
dmin_interspecies=1.2
xk0=20
stepsize=0.15
pswitch = 0
pressure=0.1
constvolswitch=0
constvolprecision=1e-14
constareaswitch=0
stretchswitch=0
xkA0=1.0
npoly=0
nmono=20
mcsweeps=10
inititer=0
iterations=1
quiet=true
number_of_vertices_with_c0=3
c0=1.0
w=1.0
F=1.0
bond_model=0
curvature_model=0
xk2=0
force_model=0
type_of_adhesion_model=0
adhesion_switch=0
adhesion_strength=1.0
random_seed=7
"""


def e17(q):
    return "%.17e" % q


def out(s):
    sys.stdout.write(s)


out('<?xml version="1.0"?>\n')
out('<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" compressor="vtkZLibDataCompressor">\n')
out("<dumpdate>Tue Jun 11 12:00:00 2024\n</dumpdate>\n")
out("<tape>" + TAPE + "</tape>\n")
out('<trisurf nvtx="%d" npoly="0" nmono="0" compressed="false" seed="7">\n' % N)
out("<tria>" + " ".join("%d %d %d" % tuple(T) for T in tria) + " </tria>\n")
out("<trianeigh>" + " ".join(" ".join(str(s) for s in trianeigh(t)) for t in range(len(tria))) + " </trianeigh>\n")
for v in range(N):
    out('<vtxn idx="%d">' % v + "".join("%d " % u for u in ring[v]) + "</vtxn>")
for v in range(N):
    out('<tristar idx="%d">' % v + "".join("%d " % t for t in tristar[v]) + "</tristar>")
out("<constant_volume>%s</constant_volume><constant_area>%s</constant_area></trisurf>\n" % (e17(vol), e17(area)))
out(" <UnstructuredGrid>\n")
out('<Piece NumberOfPoints="%d" NumberOfCells="%d">\n' % (N, len(bonds) + len(tria)))
out('<PointData Scalars="vertices_idx" Vectors="force">\n')


def scalar(typ, name, vals, fmt):
    out('<DataArray type="%s" Name="%s" format="ascii">' % (typ, name) + "".join(fmt(q) + " " for q in vals) + "</DataArray>\n")


def vector(name, vals):
    out('<DataArray type="Float64" Name="%s" NumberOfComponents="3" format="ascii">' % name)
    for q in vals:
        out("%s %s %s\n" % (e17(q[0]), e17(q[1]), e17(q[2])))
    out("</DataArray>\n")


zeros = [0.0] * N
scalar("Int64", "vertices_idx", range(N), str)
scalar("Int64", "type", ptype, str)
scalar("Float64", "spontaneous_curvature", c0, e17)
scalar("Float64", "bonding_strength", w, e17)
scalar("Float64", "direct_force", f, e17)
scalar("Float64", "adhesion_strength", adw, e17)
scalar("Float64", "spontaneous_deviator", zeros, e17)
scalar("Float64", "curvature", zeros, e17)
scalar("Float64", "second_curvature", zeros, e17)
scalar("Float64", "bending_modulus", xk, e17)
scalar("Float64", "second_bending_modulus", xk2, e17)
scalar("Float64", "bending_energy", zeros, e17)
vector("normal", normal)
vector("force", force)
vector("director", [[0.0, 0.0, 0.0]] * N)
out("</PointData>\n<CellData>\n")
scalar("Float64", "bonding_energy", [0.0] * (len(bonds) + len(tria)), e17)
out("</CellData>\n<Points>\n")
vector("Koordinate tock", x)
out("</Points>\n<Cells>\n")
out('<DataArray type="Int64" Name="connectivity" format="ascii">')
out("".join("%d %d\n" % tuple(B) for B in bonds))
out("".join("%d %d %d\n" % tuple(T) for T in tria))
out("</DataArray>\n")
offs = [2 * (k + 1) for k in range(len(bonds))] + [2 * len(bonds) + 3 * (k + 1) for k in range(len(tria))]
out('<DataArray type="Int64" Name="offsets" format="ascii">' + "".join("%d " % o for o in offs) + "</DataArray>\n")
out('<DataArray type="UInt8" Name="types" format="ascii">\n' + "".join("3 " for _ in bonds) + "".join("5 " for _ in tria) + "</DataArray>\n")
out("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")

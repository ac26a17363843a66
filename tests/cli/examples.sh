#!/bin/sh
# CLI: every tape in examples/ runs for a few sweeps at nshell 4 (only the size, the length and the
# seed are overridden; the Fig. 8 substrate is moved under the small vesicle), exits 0, reports no
# error and writes its outputs; each VTU's species array holds the counts the tape asks for; each
# tape names its figure and is listed in examples/README.md.
# Usage: examples.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
nshell=4
# the bottom apex of the initial vesicle is at -nshell*z0, z0 = 0.6308773: -2.5235 at nshell 4
opts="nshell=$nshell,mcsweeps=3,iterations=2,quiet=true,random_seed=5"
have_python=0
command -v python3 >/dev/null 2>&1 && have_python=1

# Species counts in a VTU against the tape: species k (k >= 1, in the order of the tape's species
# sections) must hold `count` or round(fraction * N) vertices, species 0 the rest.
check_species() {
    python3 - "$1" "$2" "$nshell" <<'PY'
import base64, re, struct, sys, zlib
tape, vtu, nshell = sys.argv[1], sys.argv[2], int(sys.argv[3])
n = 5 * nshell * nshell + 2
want, cur = [], None
for line in open(tape):
    line = line.split('#')[0]
    if re.match(r'\s*species\s+\S+', line):
        want.append(None)
        cur = len(want) - 1
        continue
    m = re.match(r'\s*(count|fraction)\s*=\s*(\S+)', line)
    if m and cur is not None:
        want[cur] = int(m.group(2)) if m.group(1) == 'count' else int(float(m.group(2)) * n + 0.5)
    if '}' in line:
        cur = None
text = open(vtu).read()
m = re.search(r'<DataArray type="Int32" Name="species" format="binary">\s*([^<]*?)\s*</DataArray>',
              text)
if not m:
    sys.exit('no species array in ' + vtu)
b64 = m.group(1)
nb = struct.unpack('<Q', base64.b64decode(b64[:32])[:8])[0]
hlen = 4 * -(-(3 + nb) * 8 // 3)
head = struct.unpack('<%dQ' % (3 + nb), base64.b64decode(b64[:hlen]))
data = base64.b64decode(b64[hlen:])
raw, off = b'', 0
for size in head[3:]:
    raw += zlib.decompress(data[off:off + size])
    off += size
sp = struct.unpack('<%di' % (len(raw) // 4), raw)
if len(sp) != n:
    sys.exit('%s: %d species values, expected N = %d' % (vtu, len(sp), n))
got = [sp.count(k) for k in range(len(want) + 1)]
expect = [n - sum(want)] + want
if got != expect or len(set(sp) - set(range(len(want) + 1))) != 0:
    sys.exit('%s: species counts %s, expected %s' % (vtu, got, expect))
PY
}

count=0
for tape in "$src"/examples/*.tape; do
    name=$(basename "$tape" .tape)
    head -n 1 "$tape" | grep -q '^# Fig' || fail "$name: the first line does not name the figure"
    grep -q "^| \`$name.tape\` |" "$src/examples/README.md" ||
        fail "$name: not listed in examples/README.md"
    o=$opts
    grep -q '^z_adhesion' "$tape" && o="$o,z_adhesion=-2.53"
    "$exe" --tape "$tape" -d "$tmp/$name" -c "$o" >"$tmp/$name.out" 2>"$tmp/$name.err"; rc=$?
    [ $rc -eq 0 ] || fail "$name: exit $rc: $(cat "$tmp/$name.err")"
    if grep -q 'error' "$tmp/$name.err"; then fail "$name: $(cat "$tmp/$name.err")"; fi
    # the substrate moved under the small vesicle is in contact: no far-substrate note
    if grep -q 'z_adhesion = .* below the lowest vertex' "$tmp/$name.err"; then fail "$name: $(cat "$tmp/$name.err")"; fi
    for f in timestep_000000.vtu timestep_000001.vtu output.pvd statistics.csv; do
        [ -s "$tmp/$name/$f" ] || fail "$name: no $f"
    done
    if [ $have_python -eq 1 ] && grep -q '^species ' "$tape"; then
        check_species "$tape" "$tmp/$name/timestep_000000.vtu" || fail "$name: species counts"
    fi
    count=$((count + 1))
done
[ $count -ge 10 ] || fail "only $count example tapes"

# the Fig. 8 tape at a smaller nshell without moving its substrate: a note that names the tape, the
# gap and the z_adhesion that would start it in contact; the run itself goes on (exit 0)
"$exe" --tape "$src/examples/fig8-adhesion-universal.tape" -d "$tmp/far" -c "$opts" >/dev/null 2>"$tmp/far.err" ||
    fail "far substrate: exit $?: $(cat "$tmp/far.err")"
grep -q "fig8-adhesion-universal.tape: note: z_adhesion = -18.93 is 16.4 below the lowest vertex of the starting vesicle (z = -2.524)" \
    "$tmp/far.err" || fail "far substrate note: $(cat "$tmp/far.err")"

# a species tape with a bad override: exit 2, the message, no output folder
"$exe" --tape "$src/examples/fig8-adhesion-universal.tape" -d "$tmp/bad" -c "$opts,count=5" \
    >"$tmp/bad.out" 2>"$tmp/bad.err"; rc=$?
[ $rc -eq 2 ] || fail "bad override: exit $rc, expected 2"
grep -q "^<command-line>: error: tape option 'count=5': 'count' is a key of species sections" \
    "$tmp/bad.err" || fail "bad override: $(cat "$tmp/bad.err")"
[ ! -e "$tmp/bad" ] || fail "bad override: the output folder was created"
[ $have_python -eq 1 ] || echo "note: python3 not found, species counts not checked"
exit 0

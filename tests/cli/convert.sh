#!/bin/sh
# Mid-run conversion in the run loop: applied once, at its iteration, recorded on the console and in
# the snapshots' species array; a run stopped after the conversion and continued does not convert again
# and ends byte-identical to an uninterrupted run.
# Usage: convert.sh TRISURF TESTS_DIR SOURCE_DIR
set -u
exe=$1; tests=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tape=$tests/data/runs/convert.tape
"$exe" --tape "$tape" -d "$tmp/a" >"$tmp/out" 2>"$tmp/err" || fail "run: $(cat "$tmp/err")"
[ "$(grep -c 'converted 12 vertices' "$tmp/out")" -eq 1 ] || fail "expected one conversion of 12 vertices: $(cat "$tmp/out")"
grep 'converted' "$tmp/out" | grep -q 'iteration 2:' || fail "conversion not at iteration 2"
# species counts in the snapshots before and after (the species array is compressed: decode it)
count() { python3 - "$1" <<'PY'
import sys, re, base64, zlib, struct
t = open(sys.argv[1]).read()
m = re.search(r'<DataArray[^>]*Name="species"[^>]*>\s*([^<]*)</DataArray>', t)
if not m: print("none"); sys.exit()
h = re.search(r'<VTKFile[^>]*header_type="UInt64"', t)
data = m.group(1).strip()
nb = struct.unpack('<Q', base64.b64decode(data[:12])[:8])[0]
hl = 8 * (3 + nb); he = 4 * ((hl + 2) // 3)
hdr = struct.unpack('<%dQ' % (3 + nb), base64.b64decode(data[:he]))
raw = base64.b64decode(data[he:]); out = b''; o = 0
for c in hdr[3:]:
    out += zlib.decompress(raw[o:o + c]); o += c
v = struct.unpack('<%di' % (len(out) // 4), out)
print(v.count(1), v.count(2))
PY
}
[ "$(count "$tmp/a/timestep_000001.vtu")" = "24 0" ] || fail "before the conversion: $(count "$tmp/a/timestep_000001.vtu")"
[ "$(count "$tmp/a/timestep_000002.vtu")" = "12 12" ] || fail "after the conversion: $(count "$tmp/a/timestep_000002.vtu")"
# stop after the conversion with a signal, continue: no second conversion, same files
"$exe" --tape "$tape" -d "$tmp/b" >"$tmp/out1" 2>&1 &
pid=$!
while [ ! -e "$tmp/b/timestep_000003.vtu" ]; do sleep 0.05; done
kill -TERM $pid; wait $pid
"$exe" --tape "$tape" -d "$tmp/b" >"$tmp/out2" 2>&1 || fail "continuation: $(cat "$tmp/out2")"
[ "$(cat "$tmp/out1" "$tmp/out2" | grep -c converted)" -eq 1 ] || fail "converted twice across a restart"
for f in "$tmp"/a/timestep_*.vtu "$tmp/a/dump.bin"; do
    cmp -s "$f" "$tmp/b/$(basename "$f")" || fail "$(basename "$f") differs after stop and continue"
done
echo ok

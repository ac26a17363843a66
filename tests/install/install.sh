#!/bin/sh
# The installed tree works for a program outside the project. cmake --install into a temporary prefix;
# the expected files are there; libtrisurf.so's SONAME is libtrisurf.so.<TRISURF_ABI_VERSION> and it
# exports exactly the functions trisurf.h declares with TRISURF_API; the installed trisurf runs. Then
# the prefix is moved (the CMake package and the .pc file must be relocatable) and consumer.c is built
# four ways: find_package(trisurf) with trisurf::trisurf and trisurf::trisurf_static, pkg-config shared
# and static (no libtrisurf.so needed at run time); each runs small.tape and checks what it reads. The
# example of docs/api.md builds and runs.
# Usage: sh install.sh BUILD_DIR SOURCE_DIR CMAKE CC
set -eu
build=$1 src=$(cd "$2" && pwd) cmake=$3 cc=$4
here=$src/tests/install
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install.sh: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }
pc=$(find "$tmp/prefix" -name trisurf.pc)
[ -n "$pc" ] || fail "no trisurf.pc installed"
libdir=$(dirname "$(dirname "$pc")")
rel=${libdir#"$tmp/prefix/"}
abi=$(sed -n 's/^#define TRISURF_ABI_VERSION \([0-9]*\)$/\1/p' "$src/include/trisurf/trisurf.h")
for f in bin/trisurf include/trisurf/trisurf.h "$rel/libtrisurf.a" "$rel/libtrisurf.so" "$rel/libtrisurf.so.$abi" \
         "$rel/cmake/trisurf/trisurfConfig.cmake" "$rel/cmake/trisurf/trisurfConfigVersion.cmake" \
         "$rel/cmake/trisurf/trisurfTargets.cmake" "$rel/cmake/trisurf/trisurfStaticTargets.cmake"; do
    [ -e "$tmp/prefix/$f" ] || fail "not installed: $f"
done
# nothing of src/ is installed
[ "$(find "$tmp/prefix/include" -type f | wc -l)" = "$(ls "$src"/include/trisurf/*.h | wc -l)" ] || fail "extra headers installed"
"$tmp/prefix/bin/trisurf" --version | grep -q "^trisurf " || fail "the installed trisurf does not run"

so=$tmp/prefix/$rel/libtrisurf.so
if command -v objdump >/dev/null 2>&1; then
    objdump -p "$so" | grep -q "SONAME *libtrisurf.so.$abi\$" || fail "SONAME is not libtrisurf.so.$abi"
fi
if command -v nm >/dev/null 2>&1; then
    nm -D --defined-only "$so" | awk '{print $3}' | sed 's/@.*//' | grep -v '^TRISURF_' | sort >"$tmp/exported"
    sed -n 's/^TRISURF_API [^(]*[ *]\([A-Za-z_0-9]*\)(.*/\1/p' "$src/include/trisurf/trisurf.h" | sort >"$tmp/declared"
    [ -s "$tmp/declared" ] || fail "no TRISURF_API declaration found in trisurf.h"
    diff "$tmp/declared" "$tmp/exported" >&2 || fail "libtrisurf.so exports other symbols than trisurf.h declares (< declared, > exported)"
fi

# relocate the prefix
mv "$tmp/prefix" "$tmp/moved"
prefix=$tmp/moved
libdir=$prefix/$rel

run() { # NAME EXE
    mkdir -p "$tmp/w-$1"
    "$2" "$here/small.tape" "$tmp/w-$1" || fail "consumer ($1) failed"
}

"$cmake" -S "$here/consumer" -B "$tmp/cb" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_BUILD_TYPE=Release >"$tmp/cb.log" 2>&1 || { cat "$tmp/cb.log" >&2; fail "find_package(trisurf) project does not configure"; }
"$cmake" --build "$tmp/cb" >"$tmp/cbb.log" 2>&1 || { cat "$tmp/cbb.log" >&2; fail "find_package(trisurf) project does not build"; }
run cmake-shared "$tmp/cb/consumer"
run cmake-static "$tmp/cb/consumer_static"

export PKG_CONFIG_PATH="$libdir/pkgconfig"
pkg-config --exists trisurf || fail "pkg-config does not find trisurf"
hv() { sed -n "s/^#define TRISURF_VERSION_$1 \\([0-9]*\\)\$/\\1/p" "$src/include/trisurf/trisurf.h"; }
[ "$(pkg-config --modversion trisurf)" = "$(hv MAJOR).$(hv MINOR).$(hv PATCH)" ] || fail "trisurf.pc's version is not the header's"
# shellcheck disable=SC2046
"$cc" -std=c11 -Wall -Wextra -pedantic -Werror -o "$tmp/pc-shared" "$here/consumer.c" \
    $(pkg-config --cflags --libs trisurf) -Wl,-rpath,"$libdir" -lm || fail "pkg-config shared build failed"
run pkg-shared "$tmp/pc-shared"
libs=$(pkg-config --static --libs trisurf | sed "s|-ltrisurf|$libdir/libtrisurf.a|")
# shellcheck disable=SC2046,SC2086
"$cc" -std=c11 -Wall -Wextra -pedantic -Werror -o "$tmp/pc-static" "$here/consumer.c" \
    $(pkg-config --cflags trisurf) $libs || fail "pkg-config static build failed"
if command -v ldd >/dev/null 2>&1 && ldd "$tmp/pc-static" | grep -q libtrisurf; then fail "the static build needs libtrisurf.so"; fi
run pkg-static "$tmp/pc-static"
# The example of docs/api.md, verbatim: it builds against the installed tree and runs.
sed -n '/^```c$/,/^```$/p' "$src/docs/api.md" | sed '1d;$d' >"$tmp/example.c"
[ -s "$tmp/example.c" ] || fail "no C example in docs/api.md"
# shellcheck disable=SC2046
"$cc" -std=c11 -Wall -Wextra -pedantic -Werror -o "$tmp/example" "$tmp/example.c" \
    $(pkg-config --cflags --libs trisurf) -Wl,-rpath,"$libdir" || fail "the example of docs/api.md does not build"
mkdir -p "$tmp/w-example"
ln -s "$src/tapes" "$tmp/w-example/tapes"
(cd "$tmp/w-example" && ./../example >example.out) || fail "the example of docs/api.md fails"
[ "$(grep -c '^A = .* clusters ' "$tmp/w-example/example.out")" = 10 ] && [ -s "$tmp/w-example/dump.bin" ] &&
    [ -s "$tmp/w-example/last.vtu" ] || fail "the example of docs/api.md did not print 10 rows and write its files"
echo "install.sh: installed tree OK (find_package shared/static, pkg-config shared/static, relocated prefix, the docs/api.md example)"

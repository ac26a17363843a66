#!/bin/sh
# The public headers stand alone: each compiles by itself as C11 and (if a C++ compiler is given) as
# C++11, with -Wall -Wextra -pedantic as errors and no include path but the system's; and each includes
# only headers of the C standard library (no "quoted" project header, nothing from src/).
# Usage: sh header_alone.sh INCLUDE_DIR CC [CXX]
set -eu
inc=$1 cc=$2 cxx=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
std='assert.h complex.h ctype.h errno.h fenv.h float.h inttypes.h iso646.h limits.h locale.h math.h setjmp.h
signal.h stdalign.h stdarg.h stdatomic.h stdbool.h stddef.h stdint.h stdio.h stdlib.h stdnoreturn.h string.h
tgmath.h threads.h time.h uchar.h wchar.h wctype.h'
fail=0
n=0
for h in "$inc"/trisurf/*.h; do
    n=$((n + 1))
    name=trisurf/$(basename "$h")
    # includes: <trisurf/...> or the C standard library only
    for i in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*\(.*\)$/\1/p' "$h" | tr -d ' '); do
        case $i in
        \<trisurf/*\>) ;;
        \<*\>) b=${i#<}; b=${b%>}
               case " $(echo $std) " in *" $b "*) ;; *) echo "$name: includes $i, not a C standard header" >&2; fail=1 ;; esac ;;
        *) echo "$name: includes $i (only <...> standard headers may appear in include/)" >&2; fail=1 ;;
        esac
    done
    printf '#include <%s>\n#include <%s>\nint main(void) { return 0; }\n' "$name" "$name" >"$tmp/t.c"
    "$cc" -std=c11 -Wall -Wextra -pedantic -Werror -I"$inc" -c "$tmp/t.c" -o "$tmp/t.o" || { echo "$name: does not compile alone as C11" >&2; fail=1; }
    if [ -n "$cxx" ]; then
        cp "$tmp/t.c" "$tmp/t.cpp"
        "$cxx" -std=c++11 -Wall -Wextra -pedantic -Werror -I"$inc" -c "$tmp/t.cpp" -o "$tmp/t.o" || { echo "$name: does not compile alone as C++11" >&2; fail=1; }
        # extern "C": the functions keep their C names
        if command -v nm >/dev/null 2>&1; then
            printf '#include <%s>\nint f(void);\nint f(void) { return ts_version_number(); }\n' "$name" >"$tmp/u.cpp"
            if grep -q ts_version_number "$h"; then
                "$cxx" -std=c++11 -I"$inc" -c "$tmp/u.cpp" -o "$tmp/u.o"
                nm "$tmp/u.o" | grep -q ' U ts_version_number$' || { echo "$name: no extern \"C\" (mangled names)" >&2; fail=1; }
            fi
        fi
    fi
done
[ "$n" -gt 0 ] || { echo "no header in $inc/trisurf" >&2; exit 1; }
[ "$fail" = 0 ] && echo "$n public header(s) compile alone as C11${cxx:+ and C++11}"
exit $fail

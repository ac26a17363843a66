#!/bin/sh
# The reliability catalogue (issue 19): every line of cases.tsv is a hostile or odd input, or a fault,
# with the exit code and a substring of the message trisurf must give, and checks that nothing was
# lost or half-written. Usage: run.sh TRISURF TESTS_DIR PROJECT_DIR [CASE-ID...]
#
# cases.tsv: tab-separated, '#' lines are comments, '-' is an empty field. Columns:
#   id       name of the case (its folder under the temporary directory)
#   setup    shell commands run in the case's empty folder before trisurf (helpers below)
#   args     trisurf's arguments (evaluated by the shell: quotes and < redirections work)
#   exit     expected exit code
#   message  a substring (grep -F) of trisurf's standard output + error, or '-'
#   checks   comma-separated: same (every file there before the run is unchanged), kept (every file
#            there before is still somewhere in the folder, maybe moved to previous-N), nonew (no file
#            was created, the lock and empty folders apart), '-' for none. Always: no *.tmp is left.
#   post     a shell command run in the case's folder after trisurf that must succeed, or '-'
#
# Helpers for setup: tape NAME [key=value...] writes a small quick tape (nshell 4, 2 iterations of
# 20 sweeps) with the given lines appended (a key given replaces the base line, key=DROP removes it); run DIR [ARGS] runs
# that tape (t.tape, made if absent) into DIR and must succeed; cut_to FILE BYTES truncates; poke FILE
# OFFSET BYTE writes one byte (decimal value); $EXE, $SRC, $TESTS as given.
set -u
abs() { case $1 in /*) echo "$1";; *) echo "$(pwd)/$1";; esac; }
EXE=$(abs "$1"); TESTS=$(abs "$2"); SRC=$(abs "$3")
shift 3
export EXE TESTS SRC
here=$(cd "$(dirname "$0")" && pwd)
table=$here/cases.tsv
# on tmpfs when there is one: every run syncs its files, which on a slow disk is most of the time
if [ -d /dev/shm ] && [ -w /dev/shm ]; then tmp=$(mktemp -d -p /dev/shm); else tmp=$(mktemp -d); fi
trap 'rm -rf "$tmp"' EXIT
TAB=$(printf '\t')

tape() {
    name=$1; shift
    : > "$name"
    for kv in nshell=4 mcsweeps=20 iterations=2 inititer=0 quiet=true random_seed=3 number_of_vertices_with_c0=6 c0=0.5 w=1 F=0.5; do
        k=${kv%%=*}; skip=0
        for o in "$@"; do [ "${o%%=*}" = "$k" ] && skip=1; done
        [ $skip -eq 0 ] && echo "$kv" >> "$name"
    done
    for o in "$@"; do [ "${o#*=}" = DROP ] || echo "$o" >> "$name"; done
}
run() {
    d=$1; shift
    [ -f t.tape ] || tape t.tape
    "$EXE" --tape t.tape -d "$d" "$@" >/dev/null 2>run.err || { echo "setup run into $d failed: $(cat run.err)" >&2; return 1; }
    rm -f run.err
}
cut_to() { truncate -s "$2" "$1"; }
poke() { printf "$(printf '\\%03o' "$3")" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null; }
# checksums of the files below a folder (files over 20 MB, sparse ones made by the cases: by size)
sums() {
    (cd "$1" && find . -type f ! -name .lock | LC_ALL=C sort | while read -r f; do
        if [ -n "$(find "$f" -size +20M)" ]; then s="size:$(wc -c < "$f")"; else s=$(cksum < "$f" | tr ' ' :); fi
        printf '%s %s\n' "$s" "$f"
    done)
}

pass=0; failed=0; total=0
while IFS="$TAB" read -r id setup args code msg checks post; do
    case $id in ''|'#'*) continue;; esac
    if [ $# -gt 0 ]; then
        want=0; for w in "$@"; do [ "$w" = "$id" ] && want=1; done
        [ $want -eq 1 ] || continue
    fi
    total=$((total + 1))
    t0=$(date +%s%N)
    d=$tmp/$id
    mkdir -p "$d"
    why=
    [ "$setup" = - ] && setup=:
    ( cd "$d" && eval "$setup" ) > "$tmp/$id.setup" 2>&1 || why="setup failed: $(tail -3 "$tmp/$id.setup")"
    if [ -z "$why" ]; then
        sums "$d" > "$tmp/$id.before"
        find "$d" -type f ! -name .lock | LC_ALL=C sort > "$tmp/$id.files"
        ( cd "$d" && eval "timeout 120 \"\$EXE\" $args" ) > "$tmp/$id.out" 2>&1
        rc=$?
        if [ "$rc" = 124 ]; then why="timed out (a hang)"
        elif [ "$rc" != "$code" ]; then why="exit $rc, expected $code"
        elif [ "$msg" != - ] && ! grep -qF -- "$msg" "$tmp/$id.out"; then why="message '$msg' not found"
        fi
    fi
    if [ -z "$why" ]; then
        left=$(find "$d" -name '*.tmp' | head -3)
        [ -n "$left" ] && why="half-written files left: $left"
    fi
    if [ -z "$why" ]; then
        sums "$d" > "$tmp/$id.after"
        for c in $(echo "$checks" | tr , ' '); do
            case $c in
            -) ;;
            same)
                while read -r sum f; do
                    grep -qxF "$sum $f" "$tmp/$id.after" || { why="$f changed or vanished"; break; }
                done < "$tmp/$id.before";;
            kept)
                while read -r sum f; do
                    cut -d' ' -f1 "$tmp/$id.after" | grep -qxF "$sum" || { why="the content of $f was lost"; break; }
                done < "$tmp/$id.before";;
            nonew)
                new=$(find "$d" -type f ! -name .lock | LC_ALL=C sort | comm -13 "$tmp/$id.files" - | head -3)
                [ -n "$new" ] && why="files written: $new";;
            *) why="unknown check '$c' in the table";;
            esac
            [ -n "$why" ] && break
        done
    fi
    if [ -z "$why" ] && [ "$post" != - ]; then
        OUT=$tmp/$id.out; export OUT
        ( cd "$d" && eval "$post" ) > "$tmp/$id.post" 2>&1 || why="post-check failed: $post: $(tail -2 "$tmp/$id.post")"
    fi
    if [ -n "$why" ]; then
        failed=$((failed + 1))
        echo "FAIL $id: $why" >&2
        echo "  args: $args" >&2
        sed 's/^/  | /' "$tmp/$id.out" 2>/dev/null | head -8 >&2
    else
        pass=$((pass + 1))
    fi
    rm -rf "$d"
    [ -n "${CATALOGUE_TIMES:-}" ] && echo "$id $(( ($(date +%s%N) - t0) / 1000000 )) ms"
done < "$table"
echo "catalogue: $pass of $total cases passed"
[ $total -gt 0 ] && [ $failed -eq 0 ]

#!/bin/sh
# CI of issue 19 (reliability): the libFuzzer targets of the restart, tape and VTU readers, built with
# Clang under ASan + UBSan, and their short smoke runs (ctest label fuzz: the corpus replays and
# fuzz.*_libfuzzer). The catalogue of hostile inputs and aggressive-but-legal tapes (cli.catalogue)
# already runs under the sanitizers in .ci/run's sanitizer pass. Skipped without clang.
set -eu
cd "$(dirname "$0")/.."
if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
# Clang and its fuzzer/sanitizer runtimes from Debian (a fresh machine has clang-format and clang-tidy only).
if ! command -v clang >/dev/null 2>&1 || ! dpkg -s libclang-rt-14-dev >/dev/null 2>&1; then
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev \
        >/dev/null || echo "rel.sh: clang could not be installed"
fi
if ! command -v clang >/dev/null 2>&1; then
    echo "rel.sh: no clang: the libFuzzer smoke runs are skipped"
    exit 0
fi
CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTS_FUZZ=ON -DTS_MULTIVERSION=OFF >/dev/null
cmake --build build-fuzz -j2 --target fuzz_restart fuzz_tape fuzz_vtu fuzz_restart_replay fuzz_tape_replay \
    fuzz_vtu_replay
TS_FUZZ_VTU_DIR=${TMPDIR:-/tmp} ctest --test-dir build-fuzz -L fuzz --output-on-failure

#!/bin/sh
# ctest case cli.catalogue: the reliability catalogue of issue 19 (tests/catalogue/cases.tsv).
# Usage: catalogue.sh TRISURF TESTS_DIR SOURCE_DIR
exec sh "$3/tests/catalogue/run.sh" "$1" "$2" "$3"

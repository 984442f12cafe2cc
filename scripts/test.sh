#!/usr/bin/env bash
# Builds contacto and runs its whole test suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"${CONTACTO_JOBS:-$(nproc)}"

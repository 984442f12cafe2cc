#!/usr/bin/env bash
# Configures and builds contacto (Release, tests, benchmarks and CLI) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${CONTACTO_JOBS:-$(nproc)}
options=()
# Only when asked (.ci/run): an unset variable leaves the build folder's own choice alone.
[[ -n "${CONTACTO_TEST_VIEWER:-}" ]] && options+=(-DCONTACTO_TEST_VIEWER="$CONTACTO_TEST_VIEWER")
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCONTACTO_BUILD_BENCHMARKS=ON "${options[@]}" >/dev/null
cmake --build build -j"$jobs"

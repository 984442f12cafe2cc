#!/usr/bin/env bash
# Configures and builds contacto (Release, tests, benchmarks and CLI) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${CONTACTO_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCONTACTO_BUILD_BENCHMARKS=ON >/dev/null
cmake --build build -j"$jobs"

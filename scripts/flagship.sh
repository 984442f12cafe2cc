#!/usr/bin/env bash
# The flagship example (see README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
./build/apps/contacto --help

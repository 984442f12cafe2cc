#!/usr/bin/env bash
# Newcomer's one command: install missing Debian packages, build, run the flagship example.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
bash scripts/flagship.sh

#!/usr/bin/env bash
# Regenerates the evidence of docs/results.md: the Sec. II demonstration, the formulation
# comparison on every shipped scenario, the feasibility frontiers (mu and sole scale) and the
# scaling study, then the figures (docs/figures/*.png) and docs/results.md itself.
#
#   ./scripts/results.sh [BUILD_DIR]      (default: build; configured Release if missing)
#
# Raw tables go to docs/results/ (Markdown, CSV, JSON per study). Runtime: about 15-30 minutes on
# the 2-core machine (the frontier bisections dominate). Set QUICK=1 for coarse tolerances.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$BUILD" -j2 --target contacto_cli example_sec2_two_link
CLI="$BUILD/apps/contacto"
OUT="$ROOT/docs/results"
mkdir -p "$OUT" "$ROOT/docs/figures"

MU_TOL=0.005; SCALE_TOL=0.01; REPEATS=3
if [ "${QUICK:-0}" = 1 ]; then MU_TOL=0.05; SCALE_TOL=0.05; REPEATS=1; fi

SCENARIOS=(hrp2_double_support hrp2_single_support hrp2_sway jvrc1_double_support jvrc1_single_support jvrc1_sway)
FILES=()
for s in "${SCENARIOS[@]}"; do FILES+=("$ROOT/examples/$s.yaml"); done

echo "== Sec. II two-link arm"
"$BUILD/examples/example_sec2_two_link" > "$OUT/sec2_two_link.txt"

echo "== formulation comparison"
for s in "${SCENARIOS[@]}"; do
  "$CLI" compare "$ROOT/examples/$s.yaml" --out "$OUT/compare/$s" --quiet > /dev/null
done

echo "== feasibility frontier: mu"
"$CLI" frontier "${FILES[@]}" --out "$OUT/frontier" --parameter mu --lower 0.02 --upper 1.5 \
  --tolerance "$MU_TOL" --quiet > /dev/null
echo "== feasibility frontier: sole scale"
"$CLI" frontier "${FILES[@]}" --out "$OUT/frontier" --parameter scale --lower 0.02 --upper 1.5 \
  --tolerance "$SCALE_TOL" --quiet > /dev/null

echo "== scaling"
"$CLI" scaling --out "$OUT/scaling" --intervals-scenario "$ROOT/examples/hrp2_double_support.yaml" \
  --points-scenarios "$ROOT/examples/hrp2_single_support.yaml" "$ROOT/examples/hrp2_double_support.yaml" \
  "$ROOT/data/study/hrp2_double_support_hand.yaml" --spans 5 --intervals 5,10,20,40,80 --points-intervals 20 \
  --repeats "$REPEATS" --quiet > /dev/null

echo "== figures and docs/results.md"
"$PY" "$ROOT/scripts/plot_results.py" "$OUT" "$ROOT/docs/figures"
"$PY" "$ROOT/scripts/make_results_md.py" "$OUT" "$ROOT/docs/results.md"
echo "done: docs/results.md, docs/figures/, docs/results/"

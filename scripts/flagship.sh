#!/usr/bin/env bash
# The flagship example (README.md): the paper's double-support example on HRP-2 -- the robot
# lowers its CoM by 10 cm from half-sitting; contact forces at the 8 sole corners that satisfy
# Newton-Euler and the friction cones at every instant -- then an independent re-check of the
# written files. Outputs and figures in out/hrp2_double_support/.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/hrp2_double_support}
./build/apps/contacto solve examples/hrp2_double_support.yaml --out "$OUT"
./build/apps/contacto check "$OUT"
echo
echo "Figures: $OUT/cone_ratio.png (|f_t| / (mu f_n) per point, limit 1; paper Fig. 5)"
echo "         $OUT/contact_forces.png (forces in the sole frames; paper Fig. 7)"

#!/usr/bin/env bash
# Regenerates the evidence of docs/results.md: the Sec. II demonstration, the formulation
# comparison on every shipped scenario, the feasibility frontiers (mu and sole scale), the
# scaling study and the certificate study (scripts/certify_study.py), then the figures
# (docs/figures/*.png) and docs/results.md itself.
#
#   ./scripts/results.sh [BUILD_DIR]      (default: build; configured Release if missing)
#   QUICK=1 ./scripts/results.sh          coarse bisection, lower iteration caps, no repeats
#   ONLY=certify ./scripts/results.sh     only the listed stages (comma-separated: sec2, compare,
#                                         frontier_mu, frontier_scale, frontier_mu_rerun, scaling,
#                                         certify, trajectory, trajectory_formulations, trajectory_formulations_free),
#                                         then the figures and docs/results.md from all
#                                         the raw tables present; run.json keeps the other stages'
#                                         entries and records which stages this run redid
#
# Raw tables go to docs/results/<study>/ (Markdown, CSV, JSON per study; one contacto output folder each). Every solve is bounded by an
# iteration cap and a CPU / wall-clock limit (a solve reaching one is "not solved", with its
# status). Measured on the 2-core shared machine: QUICK about 10 min, full about 30-40 min
# (docs/results/run.json records the run's own stage times).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
CORES=$(getconf _NPROCESSORS_ONLN)
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1  # one core per solve: the machine is shared
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$BUILD" -j2 --target contacto_cli example_sec2_two_link
CLI="$BUILD/apps/contacto"
OUT="$ROOT/docs/results"
# No blanket removal: each study's output folder under docs/results/ is replaced by contacto itself,
# which only replaces folders it wrote (marker .contacto-output, README.md "Output folders").
mkdir -p "$OUT" "$ROOT/docs/figures"

# Bisection: geometric, relative tolerance REL (mu in [0.0005, 0.7], the shipped scenarios' mu
# being the top; sole scale in [0.02, 1], 1 being the shipped soles). Caps per solve: ITER
# iterations, LIMIT seconds (CPU and wall clock); full: 500 = the scenarios' own cap (the exchange
# strategy of the continuous formulations needs ~350 iterations on the sway motions). QUICK caps
# are too low for those: expect "none" there. compare keeps the scenarios' own caps (500).
MODE=full; REL=0.05; ITER=500; LIMIT=60; REPEATS=3
if [ "${QUICK:-0}" = 1 ]; then MODE=quick; REL=0.2; ITER=150; LIMIT=15; REPEATS=1; fi
LIMITS=(--max-iterations "$ITER" --time-limit "$LIMIT")

SCENARIOS=(hrp2_double_support hrp2_single_support hrp2_sway jvrc1_double_support jvrc1_single_support jvrc1_sway)
FILES=()
for s in "${SCENARIOS[@]}"; do FILES+=("$ROOT/examples/$s.yaml"); done

STAGES=()
T0=$SECONDS
want() {  # want STAGE: true unless ONLY is set and does not list STAGE
  [ -z "${ONLY:-}" ] || [[ ",$ONLY," == *",$1,"* ]]
}
stage() {  # stage NAME: records the time since the previous stage
  STAGES+=("\"$1\": $((SECONDS - T0))")
  T0=$SECONDS
}

if want sec2; then
echo "== Sec. II two-link arm"
"$BUILD/examples/example_sec2_two_link" > "$OUT/sec2_two_link.txt"
stage sec2
fi

if want compare; then
echo "== formulation comparison"
for s in "${SCENARIOS[@]}"; do
  "$CLI" compare "$ROOT/examples/$s.yaml" --out "$OUT/compare/$s" --time-limit "$LIMIT" > /dev/null
done
stage compare
fi

if want frontier_mu; then
echo "== feasibility frontier: mu"
"$CLI" frontier "${FILES[@]}" --out "$OUT/frontier_mu" --parameter mu --lower 0.0005 --upper 0.7 \
  --tolerance 1e-6 --relative-tolerance "$REL" "${LIMITS[@]}" > /dev/null
stage frontier_mu
fi
if want frontier_scale; then
echo "== feasibility frontier: sole scale"
"$CLI" frontier "${FILES[@]}" --out "$OUT/frontier_scale" --parameter scale --lower 0.02 --upper 1.0 \
  --tolerance 1e-6 --relative-tolerance "$REL" "${LIMITS[@]}" > /dev/null
stage frontier_scale
fi

# Removes a folder contacto wrote (marker .contacto-output, nothing but the files it lists); refuses
# anything else, like contacto itself.
remove_contacto_output() {
  local dir=$1 marker=$1/.contacto-output f
  [ -e "$dir" ] || return 0
  if [ -L "$dir" ] || [ ! -f "$marker" ] || [ "$(head -n1 "$marker")" != "contacto-output 1" ]; then
    echo "results.sh: $dir is not a contacto output folder; delete it yourself" >&2
    exit 2
  fi
  for f in "$dir"/* "$dir"/.[!.]*; do
    [ -e "$f" ] || [ -L "$f" ] || continue
    [ "$f" = "$marker" ] && continue
    if [ -L "$f" ] || [ ! -f "$f" ] || ! grep -qxF "file $(basename "$f")" "$marker"; then
      echo "results.sh: $dir holds $(basename "$f"), which contacto did not write; delete it yourself" >&2
      exit 2
    fi
  done
  grep '^file ' "$marker" | cut -c6- | while IFS= read -r f; do rm -f -- "$dir/$f"; done
  rm -f -- "$marker"
  rmdir -- "$dir"
}

if ! want frontier_mu_rerun; then
  :  # kept as it is
elif [ "$MODE" = full ]; then
  # Near its frontier the exchange loop of continuous-min needs more than the common cap: the same
  # mu bisection with 3000 iterations / 150 s per solve (docs/results.md, Addendum).
  echo "== feasibility frontier: mu, continuous-min with a 3000-iteration cap"
  "$CLI" frontier "${FILES[@]}" --out "$OUT/frontier_rerun" --parameter mu --lower 0.0005 --upper 0.7 \
    --tolerance 1e-6 --relative-tolerance "$REL" --formulations continuous-min --max-iterations 3000 \
    --time-limit 150 > /dev/null
  stage frontier_mu_rerun
else
  remove_contacto_output "$OUT/frontier_rerun"  # a full run's addendum does not belong to a quick run
fi

if want scaling; then
echo "== scaling"
"$CLI" scaling --out "$OUT/scaling" --intervals-scenario "$ROOT/examples/hrp2_double_support.yaml" \
  --points-scenarios "$ROOT/examples/hrp2_single_support.yaml" "$ROOT/examples/hrp2_double_support.yaml" \
  "$ROOT/data/study/hrp2_double_support_hand.yaml" --spans 5 --intervals 5,10,20,40,80 --points-intervals 20 \
  --repeats "$REPEATS" "${LIMITS[@]}" > /dev/null
stage scaling
fi

if want certify; then
echo "== certificate (contacto certify): every shipped scenario, K = 3 / 5 / 7, pieces, tightness, the mu frontier"
"$PY" "$ROOT/scripts/certify_study.py" "$CLI" "$ROOT/examples" "$OUT/certify" "$OUT/frontier_mu/frontier_mu.csv" > /dev/null
stage certify
fi

if want trajectory; then
echo "== trajectory optimization (motion.optimized): solve, then contacto check, per shipped example"
mkdir -p "$OUT/trajectory"
for f in "$ROOT"/examples/*_trajopt.yaml "$ROOT/examples/hrp2_sway_repair.yaml"; do
  name=$(basename "$f" .yaml)
  start=$(date +%s.%N)
  set +e
  /usr/bin/time -f "%U %S %e" -o "$OUT/trajectory/$name.time" "$CLI" solve "$f" --out "$OUT/trajectory/$name" --quiet \
    > "$OUT/trajectory/$name.solve.txt" 2>&1
  echo "exit $?" >> "$OUT/trajectory/$name.solve.txt"
  "$CLI" check "$OUT/trajectory/$name" > "$OUT/trajectory/$name.check.txt" 2>&1
  echo "exit $?" >> "$OUT/trajectory/$name.check.txt"
  set -e
done
# The repair's imposed motion, diagnosed per instant (exit 3: infeasible as imposed).
set +e
"$CLI" diagnose "$ROOT/examples/hrp2_sway_wide_infeasible.yaml" --out "$OUT/trajectory/hrp2_sway_wide_infeasible" \
  --no-figures --quiet > "$OUT/trajectory/hrp2_sway_wide_infeasible.diagnose.txt" 2>&1
echo "exit $?" >> "$OUT/trajectory/hrp2_sway_wide_infeasible.diagnose.txt"
set -e
stage trajectory
fi

# formulation_variants EXAMPLE OUTDIR SPECS: variants of examples/EXAMPLE.yaml in OUTDIR (data paths
# made absolute): constraints.formulation and samples_per_interval, and a 1800 s CPU limit (hull's
# ~15000 rows: the default 300 s was not enough); each solved, CPU by /usr/bin/time, pinned to one core.
formulation_variants() {
  local example=$1 FD=$2 spec form samples v
  mkdir -p "$FD"
  for spec in $3; do
    form=${spec%:*}; samples=${spec#*:}
    v=$form; [ "$form" = sampled ] && v=sampled-$samples
    sed -e "s|\.\./data/|$ROOT/data/|g" -e "s|^  friction: cone|  friction: cone\n  formulation: $form\n  samples_per_interval: $samples|" \
      -e "s|^solver:|solver:\n  time_limit: 1800|" \
      "$ROOT/examples/$example.yaml" > "$FD/${example%_trajopt}_$v.yaml"
    set +e
    /usr/bin/time -f "%U %S %e" -o "$FD/$v.time" taskset -c 1 "$CLI" solve "$FD/${example%_trajopt}_$v.yaml" --out "$FD/$v" --quiet \
      > "$FD/$v.solve.txt" 2>&1
    echo "exit $?" >> "$FD/$v.solve.txt"
    set -e
  done
}

if want trajectory_formulations; then
echo "== trajectory formulations: the HRP-2 squat with continuous-min, sampled (S = 2, 4) and hull"
formulation_variants hrp2_squat_trajopt "$OUT/trajectory_formulations" "${TF_SPECS:-continuous-min:1 sampled:2 sampled:4 hull:1}"
stage trajectory_formulations
fi

if want trajectory_formulations_free; then
echo "== trajectory formulations, duration free: the HRP-2 fast squat with continuous-min, sampled (S = 2, 4) and hull"
formulation_variants hrp2_fast_squat_trajopt "$OUT/trajectory_formulations_free" "${TF_SPECS:-continuous-min:1 sampled:2 sampled:4 hull:1}"
stage trajectory_formulations_free
fi

IFS=,
if [ -z "${ONLY:-}" ]; then
cat > "$OUT/run.json" <<JSON
{"mode": "$MODE", "commit": "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)", "relative_tolerance": $REL, "max_iterations": $ITER, "time_limit_s": $LIMIT,
 "repeats": $REPEATS, "cores": $CORES, "stage_time_s": {${STAGES[*]}}}
JSON
else  # a partial run: the other stages' record stays, this run's stages are updated and listed
  "$PY" - "$OUT/run.json" "{${STAGES[*]}}" "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)" "$ONLY" <<'PYEOF'
import json, os, sys
path, stages, commit, only = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3], sys.argv[4]
run = json.load(open(path)) if os.path.exists(path) else {}
run.setdefault("stage_time_s", {}).update(stages)
run.setdefault("partial_runs", []).append({"stages": only.split(","), "commit": commit})
tmp = path + ".tmp"
with open(tmp, "w") as f:
    json.dump(run, f)
os.replace(tmp, path)
PYEOF
fi
unset IFS

echo "== figures and docs/results.md"
if [ "${ONLY:-}" != certify ]; then  # the certificate section has no figures: a certify-only run leaves them
  "$PY" "$ROOT/scripts/plot_results.py" "$OUT" "$ROOT/docs/figures"
fi
"$PY" "$ROOT/scripts/make_results_md.py" "$OUT" "$ROOT/docs/results.md"
echo "done: docs/results.md, docs/figures/, docs/results/ (${SECONDS} s)"

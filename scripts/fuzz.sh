#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan; build-fuzz/) and runs them.
#   ./scripts/fuzz.sh smoke          CTest smoke run: each harness 5 s on the shipped files
#   ./scripts/fuzz.sh run SECONDS    each harness SECONDS on the shipped files, two at a time,
#                                    summaries in build-fuzz/fuzz-runs/ (docs/reliability.md)
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-smoke}
jobs=${CONTACTO_JOBS:-$(nproc)}
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCONTACTO_FUZZ=ON \
  -DCONTACTO_BUILD_TESTS=OFF -DCONTACTO_BUILD_APPS=OFF -DCONTACTO_BUILD_EXAMPLES=OFF "${launcher[@]}" > /dev/null
cmake --build build-fuzz -j"$jobs" --target contacto_fuzzers
case $mode in
  smoke)
    ctest --test-dir build-fuzz -L fuzz --output-on-failure -j"$jobs"
    ;;
  run)
    seconds=${2:?seconds}
    mkdir -p build-fuzz/fuzz-runs
    # The seeds of each harness, as CTest passes them (fuzz/CMakeLists.txt).
    ctest --test-dir build-fuzz -L fuzz --show-only=json-v1 > build-fuzz/fuzz-runs/tests.json
    /usr/bin/python3 - "$seconds" <<'PY'
import json, subprocess, sys
seconds = sys.argv[1]
tests = json.load(open("build-fuzz/fuzz-runs/tests.json"))["tests"]
cmds = []
for t in tests:
    c = t["command"]
    c[2] = seconds  # run_fuzzer.sh FUZZER SECONDS SEEDS...
    cmds.append((t["name"].replace("_smoke", ""), c))
running = []
for name, c in cmds:
    running.append((name, subprocess.Popen(c, stdout=open("build-fuzz/fuzz-runs/%s.txt" % name, "w"),
                                           stderr=subprocess.STDOUT)))
    if len(running) == 2:
        for n, p in running:
            print(n, "exit", p.wait(), flush=True)
        running = []
for n, p in running:
    print(n, "exit", p.wait(), flush=True)
PY
    ;;
  *) echo "usage: $0 smoke | run SECONDS" >&2; exit 2 ;;
esac

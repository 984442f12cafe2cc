#!/usr/bin/env bash
# Installs the Debian 12 packages contacto needs (only those missing). Uses sudo when not root.
#   bash scripts/install-deps.sh            the build, the tests, the figures
#   bash scripts/install-deps.sh --fuzz     also clang and its compiler-rt (libFuzzer, sanitizers) for
#                                           -DCONTACTO_FUZZ=ON (same with CONTACTO_FUZZ=1 in the environment)
# libopenblas0-serial replaces the reference BLAS/LAPACK behind IPOPT's MUMPS through Debian's
# alternatives: about 20 % less CPU per force solve (docs/benchmarks.md, "BLAS"). pybind11 and
# python3's numpy / pytest: the Python bindings and their tests (python/README.md).
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev coinor-libipopt-dev liburdfdom-dev
          libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
          python3-matplotlib libopenblas0-serial
          pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest)
# Headless Chromium only for the viewer's browser test (CONTACTO_TEST_VIEWER=ON, as in .ci/run).
[[ "${CONTACTO_TEST_VIEWER:-OFF}" == ON ]] && packages+=(chromium)
if [[ "${1:-}" == "--fuzz" || "${CONTACTO_FUZZ:-0}" == "1" ]]; then
  packages+=(clang libclang-rt-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[[ $(id -u) -eq 0 ]] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"

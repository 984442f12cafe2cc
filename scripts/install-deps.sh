#!/usr/bin/env bash
# Installs the Debian 12 packages contacto needs (only those missing). Uses sudo when not root.
# libopenblas0-serial replaces the reference BLAS/LAPACK behind IPOPT's MUMPS through Debian's
# alternatives: about 20 % less CPU per force solve (docs/benchmarks.md, "BLAS").
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev coinor-libipopt-dev liburdfdom-dev
          libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
          python3-matplotlib libopenblas0-serial)
# Headless Chromium only for the viewer's browser test (CONTACTO_TEST_VIEWER=ON, as in .ci/run).
[[ "${CONTACTO_TEST_VIEWER:-OFF}" == ON ]] && packages+=(chromium)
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

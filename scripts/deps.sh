#!/usr/bin/env bash
# Installs the Debian 12 packages vfit needs (only those missing). Needs root or sudo.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build git pkg-config
  libeigen3-dev libsuitesparse-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libassimp-dev libtinyobjloader-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev libnanoflann-dev libstb-dev libxtensor-dev
  libosmesa6-dev libopenblas0-pthread
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-dev python3-numpy python3-pytest pybind11-dev
  slurm-wlm munge libcpp-httplib-dev chromium
)
# Node.js and npm for the fitting page's JavaScript (three.js, puppeteer-core): Debian's, unless
# a node and npm are already on PATH.
command -v npm >/dev/null || PACKAGES+=(nodejs npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} Debian packages present"
else
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# The page's npm packages, pinned by web/package-lock.json (three.js; puppeteer-core for its test).
web=$(cd "$(dirname "$0")/../web" && pwd)
if [ ! -d "$web/node_modules/three" ] || [ "$web/package-lock.json" -nt "$web/node_modules" ]; then
  echo "deps: npm ci in web/"
  npm ci --prefix "$web" --no-audit --no-fund --loglevel=error
fi

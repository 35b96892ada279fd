#!/usr/bin/env bash
# Install and export (issue 16): `cmake --install` into a fresh prefix, then a tiny consumer
# project built against it with find_package(vfit) runs on the installed data, and the installed
# vfit binary finds its data beside its prefix.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cmake --install "$BUILD" --prefix "$T/prefix" >/dev/null
for f in lib/libvfit_core.a lib/libvfit_pipeline.a include/vfit/core/mesh.hpp include/vfit/fit/garment_fit.hpp \
         bin/vfit lib/cmake/vfit/vfitConfig.cmake share/vfit/data/makehuman/README.md share/vfit/patterns/tshirt.json; do
  [ -e "$T/prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
cmake -S "$SRC/tests/install/consumer" -B "$T/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$T/prefix" >/dev/null
cmake --build "$T/build" >/dev/null
out=$(env -u VFIT_DATA_DIR -u VFIT_PATTERN_DIR "$T/build/consumer")
echo "$out"
grep -qF "data $T/prefix/share/vfit/data" <<<"$out" || { echo "FAIL: the consumer does not use the installed data"; exit 1; }
grep -q "body 13380 vertices" <<<"$out" || { echo "FAIL: no body"; exit 1; }
grep -q "tshirt M [0-9]* welded vertices" <<<"$out" || { echo "FAIL: no garment"; exit 1; }
ver=$(cd "$T" && env -u VFIT_DATA_DIR -u VFIT_PATTERN_DIR "$T/prefix/bin/vfit" --version)
echo "$ver"
grep -qF "data: $T/prefix/share/vfit/data" <<<"$ver" || { echo "FAIL: the installed vfit does not find its data"; exit 1; }
(cd "$T" && env -u VFIT_DATA_DIR "$T/prefix/bin/vfit" body --height 1.60 --bust 84 -o "$T/b.obj" >/dev/null)
[ -s "$T/b.obj" ] || { echo "FAIL: the installed vfit cannot make a body"; exit 1; }
echo "install + find_package(vfit) consumer: ok"

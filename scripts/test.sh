#!/usr/bin/env bash
# README command 2: install what is missing, build in Release, run the whole test suite.
# Extra arguments go to ctest (e.g. -L fast). With VFIT_SANITIZE=1 the suite is built once more
# with AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ and run there (the
# labelled-fast tests and the reader fuzzing unless arguments say otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
if [ -n "${VFIT_SANITIZE:-}" ]; then
  GEN=()
  command -v ninja >/dev/null && GEN=(-G Ninja)
  if [ ! -f build-asan/CMakeCache.txt ]; then
    cmake -S . -B build-asan "${GEN[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVFIT_BUILD_BENCH=OFF -DVFIT_BUILD_PYTHON=OFF \
      -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  fi
  cmake --build build-asan -j "${VFIT_JOBS:-2}"
  cd build-asan
  if [ $# -gt 0 ]; then
    ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "${VFIT_JOBS:-2}" "$@"
    exit
  fi
  # The labelled-fast tests, then the reader fuzzing (labelled slow: it is selected by name).
  ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "${VFIT_JOBS:-2}" -L fast
  ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -R '^Fuzz\.'
  exit
fi
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${VFIT_JOBS:-2}" "$@"

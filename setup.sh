#!/usr/bin/env bash
# taxi set-up on Debian: installs the missing packages, builds, then
#   ./setup.sh         runs the main job: the built-in YF-16 taxiing over a repair mat (out/)
#   ./setup.sh test    runs every test with ctest
# Options through the environment: BUILD_DIR (default build), JOBS (default nproc),
# CI=true turns warnings into errors.
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-main}"
case "$mode" in main|test) ;; *) echo "usage: $0 [test]" >&2; exit 2 ;; esac

packages=(cmake g++ make pkg-config libeigen3-dev libsuitesparse-dev libsundials-dev libhdf5-dev
          libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev libceres-dev libfftw3-dev
          python3-matplotlib python3-h5py python3-numpy python3-scipy
          pybind11-dev python3-pybind11 python3-pytest  # the Python module taxi (docs/python.md)
          openmpi-bin libopenmpi-dev  # OpenMPI: the optional MPI sweep (-DTAXI_MPI=ON, .ci/run)
          ccache)  # the MPI build of .ci/run then compiles only what MPI changes
# The tests' extra: clang's libFuzzer for the fuzz targets (fuzz/run.sh, run by .ci/run).
# xarray with h5netcdf: the test that every result file opens without phony dimensions.
[ "$mode" = test ] && packages+=(clang-14 libfuzzer-14-dev python3-xarray python3-h5netcdf)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
# ccache: a rebuild, or a second build of the same sources with other options (the MPI variant
# in .ci/run), reuses every object whose compile line is the same.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTAXI_WERROR="$werror" "${launcher[@]}" >/dev/null

if [ "$mode" = test ]; then
  cmake --build "$build" -j "$jobs"
  ctest --test-dir "$build" --output-on-failure -j "$jobs"
else
  # The main job needs the program and the Python module (docs/python.md: PYTHONPATH=$build/python);
  # the tests and benchmarks are built by `./setup.sh test`.
  cmake --build "$build" -j "$jobs" --target taxi taxi_python
  mkdir -p out
  "$build/app/taxi" info
  # Main job: 25 m/s over the AM-2-like repair mat (1.5 in, 4 ft ramps, 70 ft flat), 4.31 s.
  "$build/app/taxi" run -o out/yf16_repair_mat.h5 --plot
  # Second job (15-20 s on 2 cores): the unlocked-gear shaker FRF at 10 mm, 391 lines; with the
  # YF-16's strut friction most lines are measured in time (README, "What it does not model (yet)").
  "$build/app/taxi" frf --config unlocked -o out/yf16_unlocked_frf.h5
  "$build/app/taxi" plot out/yf16_unlocked_frf.h5 -o out/yf16_unlocked_frf.png
  echo "main job done: out/yf16_repair_mat.h5 + .png (taxi run), out/yf16_unlocked_frf.h5 + .png (taxi frf)" >&2
fi

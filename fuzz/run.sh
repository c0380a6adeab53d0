#!/usr/bin/env bash
# Builds the fuzz targets with clang (libFuzzer, ASan, UBSan) into build-fuzz and runs each for
# SECONDS seconds (default 60) on a scratch copy of its seed corpus; nothing in the repository
# is changed. Every target runs; the script exits non-zero when one of them found a crash, a
# sanitizer report, a timeout or an out-of-memory, and prints the path of the input that caused it.
#   fuzz/run.sh [SECONDS]            every target
#   FUZZ_TARGETS="uff csv_table" fuzz/run.sh 300
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_WORK_DIR (default: a new temporary
# directory, kept when a target fails so the input can be looked at), CC / CXX (clang-14).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
seconds="${1:-60}"
build="${FUZZ_BUILD_DIR:-build-fuzz}"
targets=(${FUZZ_TARGETS:-case_loader csv_table uff profile_spec sweep_spec measured})
work="${FUZZ_WORK_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/taxi-fuzz-run.XXXXXX")}"
mkdir -p "$work"
work="$(realpath "$work")"  # absolute: fuzz_profile_spec changes its working directory

start=$(date +%s)
# ccache where it is installed (a developer's rebuilds); CI has none and builds cold.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 with line tables only: the sanitizers' usual level, and the build (the longest part of a
# short run) is a third faster than at -O2 -g; asserts stay on (a failed one is a bug too).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DTAXI_FUZZ=ON -DTAXI_WERROR=ON \
  -DTAXI_BUILD_TESTS=OFF -DTAXI_BUILD_BENCH=OFF \
  -DCMAKE_C_COMPILER="${CC:-clang-14}" -DCMAKE_CXX_COMPILER="${CXX:-clang++-14}" "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")
echo "fuzz: build took $(($(date +%s) - start)) s"

# Seeds of one target into dir: files copied flat (libFuzzer reads one directory level).
copy_seeds() {
  local dir="$1"
  shift
  local f
  for f in "$@"; do
    # Big samples (a 1 MB UFF) slow every mutation down and add little coverage.
    [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 65536 ] && cp "$f" "$dir/$(echo "${f#"$root"/}" | tr '/ ' '__')"
  done
  return 0
}

# A case file with its CSV tables in the case loader's input layout (fuzz_support.hpp):
# case.toml with its CSV paths reduced to plain names, then "--- name.csv" and each table.
case_seed() {
  local toml="$1" out="$2" dir csv
  dir="$(dirname "$toml")"
  sed -E 's#(file *= *")[^"]*/([^"/]+")#\1\2#' "$toml" >"$out"
  for csv in $(grep -oE 'file *= *"[^"]+\.csv"' "$toml" | sed -E 's/.*"(.*)"/\1/'); do
    [ -f "$dir/$csv" ] || continue
    printf -- '--- %s\n' "$(basename "$csv")" >>"$out"
    cat "$dir/$csv" >>"$out"
  done
}

seed_corpus() {
  local target="$1" dir="$2" f
  mkdir -p "$dir"
  case "$target" in
    case_loader)
      for f in cases/*/*.toml; do case_seed "$f" "$dir/$(echo "$f" | tr '/' '_')"; done ;;
    csv_table) copy_seeds "$dir" cases/*/*.csv ;;
    uff) copy_seeds "$dir" tests/data/uff/* fuzz/corpus/uff/* ;;
    profile_spec) copy_seeds "$dir" fuzz/corpus/profile_spec/* ;;
    sweep_spec) copy_seeds "$dir" fuzz/corpus/sweep_spec/* ;;
    measured) ;;  # the generator's valid file is the empty input
  esac
  # Inputs that once crashed a target (regression tests' data) are seeds too.
  copy_seeds "$dir" tests/data/fuzz/"$target"/*
}

# One target: its output goes to $work/<target>.out (printed when it ends), its status is the
# function's. The targets run side by side, as many at once as there are cores (libFuzzer uses
# one each), so that the whole run takes SECONDS per pair of targets on the 2-core CI machine.
fuzz_one() {
  local target="$1" corpus artifacts t0
  corpus="$work/corpus/$target"
  artifacts="$work/artifacts/$target/"
  rm -rf "$corpus" "$artifacts"
  mkdir -p "$artifacts"
  seed_corpus "$target" "$corpus"
  local opts=()
  [ -f "fuzz/$target.dict" ] && opts=(-dict="$root/fuzz/$target.dict")
  # The measured target's input drives a generator: full-length inputs from the start, or a short
  # run spends its time on files built from a few bytes.
  [ "$target" = measured ] && opts+=(-len_control=0 -max_len=1024)
  echo "fuzz: $target for ${seconds} s ($(ls "$corpus" | wc -l) seeds)"
  t0=$(date +%s)
  # LeakSanitizer stays on: a reader that leaks on an error path leaks on every bad file.
  # The targets' scratch directories (fuzz_support.hpp) go under the work directory, removed with it.
  mkdir -p "$work/tmp/$target"
  if ! TMPDIR="$work/tmp/$target" "$build/fuzz/fuzz_$target" "$corpus" "${opts[@]}" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts" >"$work/$target.log" 2>&1; then
    tail -n 60 "$work/$target.log"
    echo "fuzz: $target FAILED; the input that caused it:"
    ls -1 "$artifacts"* 2>/dev/null || echo "  (no input saved: see $work/$target.log)"
    echo "fuzz: rerun it with: $build/fuzz/fuzz_$target <input>; log: $work/$target.log"
    return 1
  fi
  echo "fuzz: $target ok in $(($(date +%s) - t0)) s: $(grep -E '^(stat::number_of_executed_units|cov:|#[0-9]+.*DONE)' \
    "$work/$target.log" | tail -n 1)"
}

status=0
parallel="${FUZZ_JOBS:-$(nproc)}"
declare -A pid_target=()
finish_one() {
  # Waits for any running target, prints its output, records a failure.
  local done_pid rc=0
  wait -n -p done_pid "${!pid_target[@]}" || rc=$?
  cat "$work/${pid_target[$done_pid]}.out"
  [ "$rc" -eq 0 ] || status=1
  unset "pid_target[$done_pid]"
}
for target in "${targets[@]}"; do
  while ((${#pid_target[@]} >= parallel)); do finish_one; done
  fuzz_one "$target" >"$work/$target.out" 2>&1 &
  pid_target[$!]="$target"
done
while ((${#pid_target[@]} > 0)); do finish_one; done
echo "fuzz: total $(($(date +%s) - start)) s"
if [ "$status" -eq 0 ] && [ -z "${FUZZ_WORK_DIR:-}" ]; then rm -rf "$work"; fi
exit "$status"

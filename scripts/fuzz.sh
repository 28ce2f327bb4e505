#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# tests/fuzz/) and fuzzes each for SECONDS (default 60), starting from its seed corpus
# tests/fuzz/corpus/TARGET. Fails (status 1) on any crash, sanitizer report, leak,
# timeout (one input running > 10 s) or out-of-memory (> 2 GiB) in any target; the input
# that triggered it is left in BUILD/fuzz-artifacts/TARGET/ and its path printed.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# TARGET: config, packing, frame (the default set), frame_bytes (raw bytes into the frame
# reader: not in the default set, as it finds memory errors inside libhdf5 1.10.8 itself
# within a minute; see tests/fuzz/README.md).
#
# Environment: GCM_FUZZ_BUILD_DIR (default build/fuzz), GCM_FUZZ_BUILD_JOBS (default 2).
# New inputs found while fuzzing go to BUILD/fuzz-corpus/TARGET (kept between runs, never
# into the source tree; copy interesting ones into tests/fuzz/corpus/TARGET by hand).
# Reproduce a finding: BUILD/tests/fuzz/gcm_fuzz_TARGET ARTIFACT
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
if [[ $# -gt 0 ]]; then shift; fi
if ! [[ $seconds =~ ^[0-9]+$ ]] || [[ $seconds -lt 1 ]]; then
  echo "fuzz.sh: SECONDS must be a whole number >= 1, got '$seconds'" >&2
  exit 2
fi
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(config packing frame); fi
for target in "${targets[@]}"; do
  if [[ ! -d tests/fuzz/corpus/$target ]]; then
    echo "fuzz.sh: unknown target '$target' (config, packing, frame, frame_bytes)" >&2
    exit 2
  fi
done

build=${GCM_FUZZ_BUILD_DIR:-build/fuzz}
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGCM_BUILD_FUZZERS=ON -DGCM_BUILD_TESTS=ON >/dev/null
cmake --build "$build" -j "${GCM_FUZZ_BUILD_JOBS:-2}" \
  --target "${targets[@]/#/gcm_fuzz_}"

# Raw frames are HDF5 files of about 10 KiB; the other inputs are small.
declare -A max_len=([config]=8192 [packing]=8192 [frame]=4096 [frame_bytes]=65536)

# allocator_may_return_null: libhdf5 asks malloc for absurd sizes when a corrupt file
# says so, and handles the NULL (an InputError follows); io's own huge allocations would
# still end in an uncaught std::bad_alloc, which libFuzzer reports.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Leaks inside libhdf5 on corrupt files, documented in the file.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp}
failed=()
summary=()
for target in "${targets[@]}"; do
  corpus=$build/fuzz-corpus/$target
  artifacts=$build/fuzz-artifacts/$target/
  log=$build/fuzz-$target.log
  mkdir -p "$corpus" "$artifacts"
  echo "fuzz.sh: $target for $seconds s (log $log)"
  status=0
  "$build/tests/fuzz/gcm_fuzz_$target" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="${max_len[$target]}" -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$corpus" "tests/fuzz/corpus/$target" >"$log" 2>&1 &
  pid=$!
  wait "$pid" || status=$?
  # The target's input files (tests/fuzz/fuzz_input_file.hpp), left behind by a crash.
  rm -f "/dev/shm/gcm-fuzz-$pid."* "${TMPDIR:-/tmp}/gcm-fuzz-$pid."*
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  took=$(sed -n 's/^stat::.*//; s/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\2/p' "$log" | tail -1)
  summary+=("$target: ${runs:-?} executions in ${took:-?} s, status $status")
  if [[ $status -ne 0 ]]; then
    failed+=("$target")
    echo "fuzz.sh: $target FAILED (status $status); the end of its log:" >&2
    tail -40 "$log" >&2
    ls -1 "$artifacts" | sed "s|^|fuzz.sh: artifact $artifacts|" >&2
  fi
done

printf 'fuzz.sh: %s\n' "${summary[@]}"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: no findings"

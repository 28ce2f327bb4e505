#!/usr/bin/env bash
# Reference tables (README "Reference tables"): small deterministic runs whose gcm-analyze
# report is committed under reports/reference/ and checked in CI.
#
#   scripts/reference.sh --check       simulate every reports/reference/configs/*.json, analyse,
#                                      compare every number with the committed report; then
#                                      --check-comparison
#   scripts/reference.sh --regenerate  simulate, analyse, overwrite the committed report.json,
#                                      tables.md and tables.tex (on purpose: commit them with
#                                      the reason), and COMPARISON.md from the new report.json
#   scripts/reference.sh --simulate NAME   only simulate configs/NAME.json into WORK/NAME
#   scripts/reference.sh --check-comparison   only check that the committed COMPARISON.md
#                                      (the report against the paper's tables,
#                                      scripts/compare-paper.py) is what the committed
#                                      report.json gives now (seconds, no build needed)
#   scripts/reference.sh --regenerate-comparison   only rewrite COMPARISON.md from the
#                                      committed report.json (after a change to
#                                      compare-paper.py or data/paper/tables.json)
#
# Options:
#   --build DIR     build tree with apps/gcm-simulate, apps/gcm-analyze and
#                   tests/reference/gcm_reference_compare (default build/release); the
#                   environment variables GCM_SIMULATE, GCM_ANALYZE, GCM_REFERENCE_COMPARE
#                   override single programs (ctest sets them), PYTHON the Python 3 that
#                   runs compare-paper.py (default python3)
#   --work DIR      where the runs and the fresh report go (default BUILD/reference-work)
#   --jobs J        simulations run at the same time (default 2)
#   --threads N     threads of each gcm-simulate (default 1) and of gcm-analyze (default 2);
#                   results do not depend on either
#   --no-simulate   reuse the complete runs already in WORK (ctest: simulated by the
#                   gcm_reference.simulate.* tests)
#   --rel R --abs A tolerance of the check (default rel 1e-6, abs 1e-12: see docs/design.md §6)
#
# Exit status: 0 done / the same within the tolerance, 1 a run failed or the report differs,
# 2 bad usage.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
reference=$root/reports/reference

usage() {  # the header above; --help: stdout, exit 0; bad usage: stderr, exit 2
  local text
  text=$(sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//')
  if (($1 == 0)); then echo "$text"; else echo "$text" >&2; fi
  exit "$1"
}

mode="" simulate_one="" build="" work="" threads="" jobs=2 simulate=1 rel=1e-6 abs=1e-12
while (($#)); do
  case $1 in
    --check | --regenerate | --check-comparison | --regenerate-comparison) mode=${1#--} ;;
    --simulate) mode=simulate; simulate_one=${2:?--simulate needs a NAME}; shift ;;
    --build) build=${2:?--build needs a DIR}; shift ;;
    --work) work=${2:?--work needs a DIR}; shift ;;
    --threads) threads=${2:?--threads needs N}; shift ;;
    --jobs) jobs=${2:?--jobs needs J}; shift ;;
    --no-simulate) simulate=0 ;;
    --rel) rel=${2:?--rel needs a number}; shift ;;
    --abs) abs=${2:?--abs needs a number}; shift ;;
    -h | --help) usage 0 ;;
    *) echo "reference: unknown argument '$1'" >&2; usage 2 ;;
  esac
  shift
done
[[ -n $mode ]] || usage 2
# A config name, not a path: the run directory WORK/NAME is removed before simulating.
[[ -z $simulate_one || $simulate_one =~ ^[A-Za-z0-9][A-Za-z0-9_-]*$ ]] || {
  echo "reference: --simulate: '$simulate_one' is not a config name (configs/NAME.json)" >&2
  exit 2
}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "reference: --jobs: expected a whole number >= 1" >&2; exit 2; }
simulate_threads=${threads:-1}
analyze_threads=${threads:-2}
# OpenMP threads spin while they wait, which wastes shared cores (docs/design.md §4).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
# Absolute paths: gcm-analyze runs inside WORK.
build=$(realpath -m "${build:-$root/build/release}")
work=$(realpath -m "${work:-$build/reference-work}")
simulate_exe=$(realpath -m "${GCM_SIMULATE:-$build/apps/gcm-simulate}")
analyze_exe=$(realpath -m "${GCM_ANALYZE:-$build/apps/gcm-analyze}")
compare_exe=$(realpath -m "${GCM_REFERENCE_COMPARE:-$build/tests/reference/gcm_reference_compare}")
python=${PYTHON:-python3}

# The runs, in the order of the report: the configs' names, sorted (Hertz runs first).
names=()
for config in "$reference"/configs/*.json; do
  [[ -f $config ]] && names+=("$(basename "$config" .json)")
done
((${#names[@]})) || { echo "reference: no configs in $reference/configs" >&2; exit 2; }

need() {
  [[ -x $1 ]] || { echo "reference: $1 not found: build first (cmake --build --preset release)" >&2; exit 2; }
}

run_simulation() {  # NAME: gcm-simulate's progress goes to stdout
  local name=$1 config=$reference/configs/$1.json start=$SECONDS
  [[ -f $config ]] || { echo "reference: no config $config" >&2; return 2; }
  need "$simulate_exe"
  mkdir -p "$work"
  rm -rf -- "${work:?}/$name"
  echo "reference: simulating $name ($config, $simulate_threads thread(s))"
  if ! "$simulate_exe" --config "$config" --out "$work/$name" --threads "$simulate_threads"; then
    echo "reference: gcm-simulate failed on $name (see $work/$name/run.json)" >&2
    return 1
  fi
  echo "reference: $name simulated in $((SECONDS - start)) s"
}

# COMPARISON.md: the committed report against the paper's tables (data/paper/tables.json),
# with the header that says what these runs are. OUT: the file to write.
write_comparison() {
  command -v "$python" >/dev/null || {
    echo "reference: $python not found: compare-paper.py needs Python 3 (set PYTHON)" >&2
    return 2
  }
  "$python" "$root/scripts/compare-paper.py" "$reference/report.json" \
    "$root/data/paper/tables.json" --out "$1" \
    --title "gcm reference runs (800 spheres) against the paper's tables" \
    --preamble "$reference/comparison-header.md"
}

check_comparison() {  # the committed COMPARISON.md against a fresh one from report.json
  local fresh status=0
  fresh=$(mktemp)
  write_comparison "$fresh" || status=$?
  if ((status == 0)) && ! cmp -s "$reference/COMPARISON.md" "$fresh"; then
    echo "reference: $reference/COMPARISON.md is not what the committed report.json gives" \
      "(committed < > fresh); if the change is intended: scripts/reference.sh" \
      "--regenerate-comparison, review, commit" >&2
    diff "$reference/COMPARISON.md" "$fresh" | head -n 40 >&2 || true
    status=1
  fi
  rm -f -- "$fresh"
  ((status == 0)) && echo "reference: COMPARISON.md is up to date with report.json"
  return "$status"
}

if [[ $mode == simulate ]]; then
  run_simulation "$simulate_one"
  exit
fi
if [[ $mode == check-comparison ]]; then
  check_comparison
  exit
fi
if [[ $mode == regenerate-comparison ]]; then
  write_comparison "$reference/COMPARISON.md"
  echo "reference: wrote $reference/COMPARISON.md from the committed report.json"
  exit
fi

start=$SECONDS
if ((simulate)); then
  # Up to --jobs simulations at a time, each logging to WORK/NAME.log.
  mkdir -p "$work"
  for name in "${names[@]}"; do
    while (($(jobs -pr | wc -l) >= jobs)); do wait -n || true; done
    run_simulation "$name" >"$work/$name.log" 2>&1 &
    echo "reference: started $name (log $work/$name.log)"
  done
  wait
  failed=0
  for name in "${names[@]}"; do
    if grep -q "^reference: $name simulated in" "$work/$name.log"; then
      tail -n 1 "$work/$name.log"
    else
      failed=1
      echo "--- $name did not complete:"
      tail -n 20 "$work/$name.log"
    fi
  done
  ((failed == 0)) || { echo "reference: a simulation failed" >&2; exit 1; }
  echo "reference: simulations done in $((SECONDS - start)) s"
else
  for name in "${names[@]}"; do
    grep -q '"status": *"complete"' "$work/$name/run.json" 2>/dev/null || {
      echo "reference: $work/$name is not a complete run (simulate it first)" >&2
      exit 1
    }
  done
fi

# Relative run names (cd into WORK): the report's paths do not depend on where WORK is.
need "$analyze_exe"
analysis_start=$SECONDS
rm -rf -- "${work:?}/report"
(cd "$work" && "$analyze_exe" "${names[@]}" --out report --no-plots --quiet --threads "$analyze_threads")
echo "reference: analysed in $((SECONDS - analysis_start)) s"

case $mode in
  regenerate)
    cp "$work/report/report.json" "$work/report/tables.md" "$work/report/tables.tex" "$reference/"
    write_comparison "$reference/COMPARISON.md"
    echo "reference: wrote $reference/report.json, tables.md, tables.tex, COMPARISON.md" \
      "($((SECONDS - start)) s)"
    echo "reference: review the change (git diff reports/reference) and commit it with the reason"
    ;;
  check)
    need "$compare_exe"
    status=0
    "$compare_exe" "$reference" "$work/report" --rel "$rel" --abs "$abs" || status=$?
    comparison=0
    check_comparison || comparison=$?
    ((status != 0 || comparison == 0)) || status=$comparison
    echo "reference: check done in $((SECONDS - start)) s"
    exit "$status"
    ;;
esac

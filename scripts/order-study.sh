#!/usr/bin/env bash
# The order study (reports/order-study/README.md): does crystallisation explain why gcm's
# coordination and pressure laws differ from the paper's? Two 4,000-sphere Hertz beds,
# nu = 0.35, in a die scaled with N^(1/3) from the paper's (4.642 mm), 60 steps to
# rho = 1: monodisperse (R = 0.125 mm, it orders from the walls) and uniformly
# polydisperse R in [0.1125, 0.1375] mm (+-10 %, it stays amorphous). Simulates both
# (resuming runs already there), analyses them with gcm-analyze into
# reports/order-study/ (report.json, tables.md, tables.tex, plots/: structure.png is the
# crystal-like fraction against rho).
#
#   scripts/order-study.sh [--build DIR] [--work DIR] [--threads N]
#
# COST: about 10 minutes of one core per run on the 2-core development host, the two
# runs one after the other.
#   --build DIR   build tree with apps/gcm-simulate and apps/gcm-analyze (default
#                 build/release)
#   --work DIR    where the runs go (default BUILD/order-study-work)
#   --threads N   threads of gcm-simulate and gcm-analyze (default 1; results do not
#                 depend on it)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
study=$root/reports/order-study
build= work= threads=1
while (($#)); do
  case $1 in
    --build) build=${2:?--build needs a directory}; shift ;;
    --work) work=${2:?--work needs a directory}; shift ;;
    --threads) threads=${2:?--threads needs a number}; shift ;;
    -h | --help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "order-study: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ $threads =~ ^[1-9][0-9]*$ ]] || { echo "order-study: --threads: expected a whole number >= 1" >&2; exit 2; }
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
build=$(realpath -m "${build:-$root/build/release}")
work=$(realpath -m "${work:-$build/order-study-work}")
for exe in gcm-simulate gcm-analyze; do
  [[ -x $build/apps/$exe ]] || { echo "order-study: $build/apps/$exe not found: build first" >&2; exit 2; }
done
mkdir -p "$work"
names=(monodisperse polydisperse)
for name in "${names[@]}"; do
  resume=()
  [[ -f $work/$name/run.json ]] && resume=(--resume)
  echo "order-study: simulating $name"
  "$build/apps/gcm-simulate" --config "$study/configs/$name.json" --out "$work/$name" \
    --threads "$threads" --heartbeat 300 "${resume[@]}" || {
    echo "order-study: gcm-simulate failed on $name (see $work/$name/run.json)" >&2
    exit 1
  }
done
# Relative names (cd into WORK): the report's paths are the run names.
(cd "$work" && "$build/apps/gcm-analyze" "${names[@]}" --out "$study" --threads "$threads") ||
  { echo "order-study: gcm-analyze failed" >&2; exit 1; }
echo "order-study: wrote $study/report.json, tables.md, tables.tex and plots/"

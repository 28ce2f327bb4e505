#!/usr/bin/env bash
# Which differences from the paper shrink with the bed? The paper's protocol (configs of
# data/configs/) at several sizes, the die scaled by (N / 40,000)^(1/3) as
# reproduce-paper.sh --spheres does (scripts/scaled-config.py), one bed seed; all runs are
# analysed together and scripts/finite-size-table.py tabulates every fitted parameter
# against the die's diameter in particle diameters, with the paper's value beside it, and
# writes one plot per parameter.
#
#   [RUNS=/tmp/gcm-finite-size] [THREADS=1] [BUILD=build/release] [SEED=1]
#   [SIZES="5000 10000 20000 40000"] [CONFIGS="paper-hertz-nu035 paper-hertz-nu045"]
#   [SIMULATE=1] scripts/finite-size-study.sh OUT_DIR
#
# Runs go one after the other, smallest first, into RUNS/NAME-N-seedSEED (the naming of
# ensemble-study.sh, so a run made there, or linked there, is used as it is). Resumable: a
# complete run is kept, a stopped one resumed; kill the script at any time and start it
# again. SIMULATE=0 analyses the runs that exist (complete or not) without simulating.
# OUT_DIR gets report.json, tables.md, tables.tex, plots/ (gcm-analyze), COMPARISON.md
# (compare-paper.py) and FINITE-SIZE.md with finite-size/ (the parameter table and its
# plots). Cost (bench/RESULTS.md, rounds 17-20; one core): about 10 minutes per Hertz run
# at 5,000 spheres, 17-40 at 10,000, and a nonlocal run 3-4 times a Hertz one; 40,000 does
# not finish in a session today (issue 25).
set -euo pipefail
cd "$(dirname "$0")/.."
(($# == 1)) || { echo "usage: scripts/finite-size-study.sh OUT_DIR (see the header)" >&2; exit 2; }
out=$1
runs=${RUNS:-/tmp/gcm-finite-size}
threads=${THREADS:-1}
build=${BUILD:-build/release}
seed=${SEED:-1}
sizes=${SIZES:-5000 10000 20000 40000}
configs=${CONFIGS:-paper-hertz-nu035 paper-hertz-nu045}
simulate=${SIMULATE:-1}
for binary in "$build/apps/gcm-simulate" "$build/apps/gcm-analyze"; do
  [[ -x $binary ]] || { echo "finite-size-study: $binary missing: build the release preset" >&2; exit 1; }
done
[[ $seed =~ ^[0-9]+$ ]] || { echo "finite-size-study: SEED '$seed' is not a non-negative integer" >&2; exit 2; }
for n in $sizes; do
  [[ $n =~ ^[0-9]+$ ]] || { echo "finite-size-study: size '$n' is not a positive integer" >&2; exit 2; }
done
for name in $configs; do
  [[ -f data/configs/$name.json ]] || { echo "finite-size-study: no config data/configs/$name.json" >&2; exit 2; }
done
mkdir -p "$runs" "$out"
status_of() {
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$1/run.json" \
    2>/dev/null || echo none
}
dirs=()
failed=0
for n in $sizes; do
  for name in $configs; do
    run="$runs/$name-$n-seed$seed"
    if [[ $simulate != 0 && $(status_of "$run") != complete ]]; then
      python3 scripts/scaled-config.py "data/configs/$name.json" "$run.json" "$n" "bed.seed=$seed"
      resume=(); [[ -d $run ]] && resume=(--resume)
      echo "finite-size-study: running $run ($(date +%H:%M))" >&2
      "$build/apps/gcm-simulate" --config "$run.json" --out "$run" --threads "$threads" --quiet \
        "${resume[@]}" || { echo "finite-size-study: $run failed" >&2; failed=1; }
    fi
    [[ -f $run/run.json ]] && dirs+=("$run")
  done
done
((${#dirs[@]} > 0)) || { echo "finite-size-study: no runs in $runs" >&2; exit 1; }
"$build/apps/gcm-analyze" "${dirs[@]}" --out "$out" --threads "$threads" --quiet
python3 scripts/compare-paper.py "$out/report.json" data/paper/tables.json \
  --title "gcm against the paper: the protocol at $(echo "$sizes" | wc -w) sizes" \
  --out "$out/COMPARISON.md"
python3 scripts/finite-size-table.py "$out/report.json" data/paper/tables.json \
  --out "$out/FINITE-SIZE.md" --plots "$out/finite-size"
echo "finite-size-study: report in $out (FINITE-SIZE.md, COMPARISON.md)" >&2
exit "$failed"

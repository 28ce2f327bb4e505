#!/usr/bin/env bash
# How much of a fitted law is the realisation? The paper's protocol (a config of
# data/configs/, default the Hertz nu = 0.35 one) scaled to N spheres (die scaled as
# reproduce-paper.sh --spheres does) is run on several ballistic beds that differ only in
# the seed, and all runs are analysed together: gcm-analyze groups them as one ensemble
# and reports each parameter's spread over the seeds beside the fits' own intervals
# (report.json "ensembles", tables.md "Realisations"); compare-paper.py then compares the
# paper with the ensemble (its mean, and the 95 % prediction interval of one realisation).
#
#   [RUNS=/tmp/gcm-ensemble] [THREADS=1] [BUILD=build/release]
#   [CONFIG=data/configs/paper-hertz-nu035.json]
#   scripts/ensemble-study.sh N OUT_DIR SEED...
#
# Resumable: a complete run is kept, a stopped one resumed. A run directory already at
# RUNS/NAME-N-seedS (NAME the config's file name without .json) is used as it is, so a run
# made elsewhere (e.g. by tolerance-study.sh with the default criterion) can be linked in.
# OUT_DIR gets report.json, tables.md, tables.tex, plots/ and COMPARISON.md (headed by
# OUT_DIR/comparison-header.md when it exists).
set -euo pipefail
cd "$(dirname "$0")/.."
(($# >= 3)) || { echo "usage: scripts/ensemble-study.sh N OUT_DIR SEED..." >&2; exit 2; }
spheres=$1
out=$2
shift 2
runs=${RUNS:-/tmp/gcm-ensemble}
threads=${THREADS:-1}
build=${BUILD:-build/release}
config=${CONFIG:-data/configs/paper-hertz-nu035.json}
for binary in "$build/apps/gcm-simulate" "$build/apps/gcm-analyze"; do
  [[ -x $binary ]] || { echo "ensemble-study: $binary missing: build the release preset" >&2; exit 1; }
done
[[ -f $config ]] || { echo "ensemble-study: no config $config" >&2; exit 2; }
name=$(basename "$config" .json)
mkdir -p "$runs" "$out"
dirs=()
for seed in "$@"; do
  [[ $seed =~ ^[0-9]+$ ]] || { echo "ensemble-study: seed '$seed' is not a non-negative integer" >&2; exit 2; }
  run="$runs/$name-$spheres-seed$seed"
  dirs+=("$run")
  status=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" \
    "$run/run.json" 2>/dev/null || echo none)
  [[ $status == complete ]] && continue
  python3 scripts/scaled-config.py "$config" "$run.json" "$spheres" "bed.seed=$seed"
  resume=(); [[ -d $run ]] && resume=(--resume)
  echo "ensemble-study: running $run" >&2
  "$build/apps/gcm-simulate" --config "$run.json" --out "$run" --threads "$threads" --quiet \
    "${resume[@]}"
done
"$build/apps/gcm-analyze" "${dirs[@]}" --out "$out" --quiet
# OUT_DIR/comparison-header.md, when there is one, says what the runs are.
preamble=(); [[ -f $out/comparison-header.md ]] && preamble=(--preamble "$out/comparison-header.md")
python3 scripts/compare-paper.py "$out/report.json" data/paper/tables.json \
  --title "gcm against the paper: $# realisations of $name at $spheres spheres" \
  "${preamble[@]}" --out "$out/COMPARISON.md"
echo "ensemble-study: report in $out (tables.md: Realisations; COMPARISON.md)" >&2

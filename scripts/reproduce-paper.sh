#!/usr/bin/env bash
# The paper at full scale (issue 7): simulates the four 40,000-sphere runs of
# data/configs/paper-*.json (Gonzalez & Cuitino: Hertz and nonlocal, nu = 0.35 and 0.45,
# ballistic bed with seed 1, 125 load steps to rho = 1), analyses them with gcm-analyze into
# reports/paper/ (report.json, tables.md, tables.tex, plots/), and compares the report with
# the paper's tables and findings (scripts/compare-paper.py, data/paper/tables.json) into
# reports/paper/COMPARISON.md.
#
#   scripts/reproduce-paper.sh [--runs DIR] [--threads N] [--build DIR] [--out DIR]
#                              [--skip-jamming] [--spheres N] [--no-simulate] [--no-plots]
#
# COST: HOURS PER RUN. With --skip-jamming the Hertz runs took 2.75 hours (nu = 0.35) and
# 3.1 hours (nu = 0.45) of frame seconds (bench/RESULTS.md, rounds 12-13); the uniform
# schedule is not measured whole.
# Measured on the 2-core development machine:
# steps 1-39 of the Hertz nu = 0.35 run take 6 minutes and step 40 (rho 0.622, where the
# bed unjams on the harmonic surrogate) 18 minutes; the steps after it, where the bed
# jams, creep through rearrangements for hundreds of thousands of relaxation iterations
# (bench/RESULTS.md, rounds 7-9: step 41, rho 0.625, took 2 hours and 1.1 million
# iterations on two cores, and ended unjammed; step 42, rho 0.6275, where the bed jams,
# another 507,000, round 11). The same schedule at 10,000 spheres runs to rho = 1 in 43
# minutes on one core, two thirds of it at the jamming point. At 40,000 spheres steps
# 1-41 alone take 2.5 hours, so a Hertz run takes many hours and, on a machine that does
# not outlast a working session, more than one session (--resume below). The nonlocal
# runs cost more: a relaxation iteration at 40,000 spheres is 2-4 Hertz ones (round 12).
# Start it in the background (nohup, tmux) and expect the four runs to take a long time.
# --skip-jamming runs data/configs/paper-NAME-skip.json instead:
# the same runs with the jamming window (rho 0.6225-0.6415, steps 41-46) crossed in one
# step (compaction.skip), which took 81,604 relaxation iterations (14 minutes on one
# core) where steps 41-42 of the uniform schedule take 1.6 million (bench/RESULTS.md, "From
# the README (moved)"; the window was measured on the Hertz nu = 0.35 run).
#
# Resumable: the runs are RUNS/hertz-nu035, RUNS/hertz-nu045, RUNS/nonlocal-nu035 and
# RUNS/nonlocal-nu045, simulated one after the other; when a run directory exists,
# gcm-simulate gets --resume and continues from its last complete frame (a complete run
# returns at once). Kill the script at any time and start it again with the same --runs.
# A run that fails does not stop the others; the failed run is analysed up to its last
# frame (the comparison's run table shows its status) and the script exits 1 at the end.
#
# Options:
#   --runs DIR      run directories (default /tmp/gcm-paper; /tmp may not survive a reboot:
#                   choose a lasting place for runs that take hours)
#   --threads N     threads of gcm-simulate and gcm-analyze (default: all cores, nproc)
#   --build DIR     build tree with apps/gcm-simulate and apps/gcm-analyze (default
#                   build/release); GCM_SIMULATE, GCM_ANALYZE override single programs,
#                   PYTHON the Python 3 that runs compare-paper.py (default python3)
#   --out DIR       where the report and COMPARISON.md go (default reports/paper)
#   --skip-jamming  the -skip configs, in run directories RUNS/NAME-skip (a protocol
#                   variant: COMPARISON.md says so)
#   --spheres N     the same study with N spheres instead of 40,000 (100 to 1,000,000): the
#                   configs are the paper's with particles.count N and the die scaled by
#                   (N / 40,000)^(1/3), which keeps the bed's aspect; they are written to
#                   RUNS/configs/ and COMPARISON.md says so; default --out reports/paper-N.
#                   A finite-size check, not the paper's scale (bench/RESULTS.md, round 17,
#                   has the times of 10,000-sphere runs)
#   --no-simulate   analyse and compare the runs already in RUNS (complete or not)
#   --no-plots      gcm-analyze --no-plots (no gnuplot needed)
#
# Exit status: 0 done, 1 a run, the analysis or the comparison failed, 2 bad usage or a
# missing program.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

usage() {  # the header above; --help: stdout, exit 0; bad usage: stderr, exit 2
  local text
  text=$(sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//')
  if (($1 == 0)); then echo "$text"; else echo "$text" >&2; fi
  exit "$1"
}

runs=/tmp/gcm-paper build="" out="" threads="" simulate=1 plots=1 variant="" spheres=40000
# The value of option $1 (exit 2 when it has none).
value() {
  [[ $# -ge 2 && -n $2 ]] || { echo "reproduce-paper: $1 needs a value" >&2; exit 2; }
  echo "$2"
}
while (($#)); do
  case $1 in
    --runs) runs=$(value "$@"); shift ;;
    --threads) threads=$(value "$@"); shift ;;
    --build) build=$(value "$@"); shift ;;
    --out) out=$(value "$@"); shift ;;
    --skip-jamming) variant=-skip ;;
    --spheres) spheres=$(value "$@"); shift ;;
    --no-simulate) simulate=0 ;;
    --no-plots) plots=0 ;;
    -h | --help) usage 0 ;;
    *) echo "reproduce-paper: unknown argument '$1'" >&2; usage 2 ;;
  esac
  shift
done
threads=${threads:-$(nproc)}
[[ $threads =~ ^[1-9][0-9]*$ ]] || { echo "reproduce-paper: --threads: expected a whole number >= 1" >&2; exit 2; }
[[ $spheres =~ ^[1-9][0-9]{2,6}$ ]] && ((spheres <= 1000000)) || {
  echo "reproduce-paper: --spheres: expected a whole number from 100 to 1000000" >&2
  exit 2
}
# OpenMP threads spin while they wait, which wastes shared cores (docs/design.md §4).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
build=$(realpath -m "${build:-$root/build/release}")
runs=$(realpath -m "$runs")
default_out=$root/reports/paper
((spheres == 40000)) || default_out=$root/reports/paper-$spheres
out=$(realpath -m "${out:-$default_out}")
simulate_exe=$(realpath -m "${GCM_SIMULATE:-$build/apps/gcm-simulate}")
analyze_exe=$(realpath -m "${GCM_ANALYZE:-$build/apps/gcm-analyze}")
python=${PYTHON:-python3}

need() {
  [[ -x $1 ]] || { echo "reproduce-paper: $1 not found: build first (cmake --build --preset release)" >&2; exit 2; }
}
((simulate == 0)) || need "$simulate_exe"
need "$analyze_exe"
command -v "$python" >/dev/null || {
  echo "reproduce-paper: $python not found: compare-paper.py needs Python 3 (set PYTHON)" >&2
  exit 2
}

# The runs, Hertz first (the cheaper ones, and the nonlocal pressure fits hold their K_H,
# beta_H): configs data/configs/paper-NAME.json (scaled copies in RUNS/configs with
# --spheres), run directories RUNS/NAME (NAME ending in -skip with --skip-jamming).
configs=$root/data/configs
((spheres == 40000)) || configs=$runs/configs
names=()
for law_nu in hertz-nu035 hertz-nu045 nonlocal-nu035 nonlocal-nu045; do
  name=$law_nu$variant
  names+=("$name")
  [[ -f $root/data/configs/paper-$name.json ]] || {
    echo "reproduce-paper: no config $root/data/configs/paper-$name.json" >&2
    exit 2
  }
  if ((spheres != 40000 && simulate)); then
    mkdir -p "$configs"
    # The die as bench/macro.sh scales it, so that its runs resume here.
    "$python" "$root/scripts/scaled-config.py" "$root/data/configs/paper-$name.json" \
      "$configs/paper-$name.json" "$spheres" || exit 2
  fi
done

start=$SECONDS
failed=()
if ((simulate)); then
  mkdir -p "$runs"
  for name in "${names[@]}"; do
    config=$configs/paper-$name.json
    resume=()
    [[ -d $runs/$name ]] && resume=(--resume)
    echo "reproduce-paper: simulating $name ($config, $threads thread(s)${resume:+, resumed})"
    run_start=$SECONDS
    if "$simulate_exe" --config "$config" --out "$runs/$name" --threads "$threads" "${resume[@]}"; then
      echo "reproduce-paper: $name done in $((SECONDS - run_start)) s"
    else
      echo "reproduce-paper: gcm-simulate failed on $name (see $runs/$name/run.json);" \
        "the other runs go on" >&2
      failed+=("$name")
    fi
  done
fi

# Every run that has a run.json (a failed or unfinished run is analysed up to its last
# frame); relative names (cd into RUNS) so that the report's paths are the run names.
present=()
for name in "${names[@]}"; do
  if [[ -f $runs/$name/run.json ]]; then
    present+=("$name")
    grep -q '"status": *"complete"' "$runs/$name/run.json" ||
      echo "reproduce-paper: note: $name is not complete: analysed up to its last frame" >&2
  else
    echo "reproduce-paper: $runs/$name has no run.json: left out of the report" >&2
    failed+=("$name")
  fi
done
((${#present[@]})) || { echo "reproduce-paper: no runs in $runs to analyse" >&2; exit 1; }
analyze_flags=(--threads "$threads")
((plots)) || analyze_flags+=(--no-plots)
mkdir -p "$out"
echo "reproduce-paper: analysing ${present[*]} into $out"
analysis_start=$SECONDS
(cd "$runs" && "$analyze_exe" "${present[@]}" --out "$out" "${analyze_flags[@]}") || {
  echo "reproduce-paper: gcm-analyze failed" >&2
  exit 1
}
echo "reproduce-paper: analysed in $((SECONDS - analysis_start)) s"

preamble=$(mktemp)
trap 'rm -f -- "$preamble"' EXIT
title="gcm at the paper's scale (40,000 spheres) against the paper's tables"
if ((spheres == 40000)); then
  cat >"$preamble" <<'EOF'
Generated by `scripts/reproduce-paper.sh`: the four runs of `data/configs/paper-*.json`
(40,000 spheres, the paper's configuration), analysed by gcm-analyze into `report.json`
beside this file, compared with the paper's numbers in `data/paper/tables.json`.
EOF
else
  title="gcm with $spheres spheres (the paper's bed scaled down) against the paper's tables"
  cat >"$preamble" <<EOF
Generated by \`scripts/reproduce-paper.sh --spheres $spheres\`: the four runs of
\`data/configs/paper-*.json\` with $spheres spheres instead of 40,000 and the die scaled by
($spheres / 40,000)^(1/3), the same aspect in a smaller bed: a finite-size check, not the
paper's scale. Analysed by gcm-analyze into \`report.json\` beside this file, compared with
the paper's numbers in \`data/paper/tables.json\`.
EOF
fi
if [[ -n $variant ]]; then
  cat >>"$preamble" <<'EOF'

**Protocol variant (`--skip-jamming`):** the runs of `data/configs/paper-*-skip.json`, which
cross the jamming window (rho 0.6225-0.6415, the paper's steps 41-46) in one load step
(`compaction.skip`); their frames inside the window are missing, and the quasi-static path
after it is not the uniform schedule's.
EOF
fi
"$python" "$root/scripts/compare-paper.py" "$out/report.json" "$root/data/paper/tables.json" \
  --title "$title" \
  --preamble "$preamble" --out "$out/COMPARISON.md" || {
  echo "reproduce-paper: compare-paper.py failed" >&2
  exit 1
}
echo "reproduce-paper: wrote $out/COMPARISON.md ($((SECONDS - start)) s in all)"
if ((${#failed[@]})); then
  echo "reproduce-paper: incomplete: ${failed[*]} (run again with the same --runs to resume)" >&2
  exit 1
fi

#!/usr/bin/env bash
# The fixed replay set of the equilibrium solver: load steps of the paper's beds (scaled
# to N spheres as reproduce-paper.sh --spheres does), replayed by every strategy asked
# for, one Markdown row per step and strategy.
#
#   [RUNS=/tmp/gcm-replay] [CONFIGS="hertz-nu035 ..."] [STRATEGIES="fire_newton ..."]
#   (a strategy may name its preconditioner: preconditioned_lbfgs:incomplete_cholesky)
#   [THREADS=1] [SIMULATE=binary] [REPLAY=binary] bench/replay-set.sh SIZES...
#
# 1. For each size and config (data/configs/paper-NAME.json, default hertz-nu035): the
#    reference run RUNS/NAME-N, made with the fire_newton strategy and resumed if a previous
#    call was stopped (the set is made by this script, never committed).
# 2. Its steps: the first with rho >= 0.58 (unloaded), the four that cross jamming (two
#    before the jamming frame, the last one far from the relative criterion, to one
#    after it), the first that starts from a frame on the relative criterion, the first
#    at rho >= 0.70 and at 0.85, and the last (rho = 1).
# 3. Each step replayed from the reference run's previous frame by each strategy; a step
#    that starts unloaded (gcm-step-replay says so) only by fire_newton when it is listed
#    first, since the others hand such steps to it
#    (gcm-step-replay --strategy), with the force evaluations, Newton steps,
#    factorisations, FIRE iterations, final residual, wall time and digest.
# A frame is "loaded" when it met the relative criterion (residual <= force_tolerance).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-/tmp/gcm-replay}
read -r -a configs <<< "${CONFIGS:-hertz-nu035}"
read -r -a strategies <<< "${STRATEGIES:-fire_newton preconditioned_lbfgs}"
threads=${THREADS:-1}
simulate=${SIMULATE:-build/release/apps/gcm-simulate}
replay=${REPLAY:-build/release/bench/gcm-step-replay}
(($#)) || { echo "usage: bench/replay-set.sh SIZES... (e.g. 10000 40000)" >&2; exit 2; }
for binary in "$simulate" "$replay"; do
  [[ -x $binary ]] || { echo "replay-set: $binary missing: build the release preset" >&2; exit 1; }
done
mkdir -p "$runs"
echo "| spheres | config | step | rho | strategy | status | evaluations | Newton | factorisations | FIRE | residual | seconds | digest |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in "$@"; do
  for name in "${configs[@]}"; do
    run="$runs/$name-$n"
    # The set stays the same whatever the default strategy becomes.
    python3 scripts/scaled-config.py "data/configs/paper-$name.json" "$run.json" "$n" \
      solver.strategy=fire_newton
    status=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" \
      "$run/run.json" 2>/dev/null || echo none)
    if [[ $status != complete ]]; then
      resume=(); [[ -d $run ]] && resume=(--resume)
      "$simulate" --config "$run.json" --out "$run" --threads "$threads" --quiet "${resume[@]}" >&2
    fi
    steps=$(python3 - "$run/run.json" <<'PY'
import json, sys
info = json.load(open(sys.argv[1]))
frames = info["frames"]
# A frame met the relative criterion (residual <= force_tolerance: the solver starts the
# next step from it as loaded) or only the absolute floor (unloaded: the relative
# residual stays above force_tolerance). The jamming point: the last frame far from the
# relative criterion (residual > 1e-3), the bed unjammed.
tolerance = info["config"]["solver"]["force_tolerance"]
loaded = [f["residual"] <= tolerance for f in frames]
jamming = max(k for k, f in enumerate(frames) if f["residual"] > 1e-3)
pick = set()
unloaded = [k for k in range(1, jamming) if frames[k]["relative_density"] >= 0.58]
if unloaded: pick.add(unloaded[0])
pick.update(range(max(1, jamming - 2), min(jamming + 2, len(frames))))
# The first step that starts from a frame on the relative criterion after jamming (the
# solver may still count it unloaded: its mean force x force_tolerance below the floor).
pick.add(next(k for k in range(jamming + 1, len(frames)) if loaded[k - 1]))
for rho in (0.70, 0.85):
    pick.add(next(k for k, f in enumerate(frames) if f["relative_density"] >= rho))
pick.add(len(frames) - 1)
print(" ".join(str(k) for k in sorted(pick)))
PY
)
    for step in $steps; do
      start=""
      for strategy in "${strategies[@]}"; do
        if [[ $start == unloaded && $strategy != fire_newton ]]; then
          echo "| $n | $name | $step | | $strategy | starts unloaded: fire_newton's row | | | | | | | |"
          continue
        fi
        options=(--strategy "${strategy%%:*}")
        [[ $strategy == *:* ]] && options+=(--preconditioner "${strategy#*:}")
        line=$("$replay" "$run" "$step" --threads "$threads" "${options[@]}" 2>/dev/null |
               tail -1) || true
        [[ $line =~ \|\ start\ ([a-z]+) ]] && start=${BASH_REMATCH[1]}
        python3 - "$n" "$name" "$strategy" "$line" <<'PY'
import re, sys
n, name, strategy, line = sys.argv[1:]
def grab(pattern, default="?"):
    match = re.search(pattern, line)
    return match.group(1) if match else default
fields = [grab(r"^step (\d+)"), grab(r"-> ([0-9.]+)"), strategy, grab(r": (\w+) \|"),
          grab(r"evaluations (\d+)"), grab(r"Newton (\d+)"), grab(r"factorisations (\d+)"),
          grab(r"FIRE (\d+)"), grab(r"residual ([0-9.e+-]+)"), grab(r"\| ([0-9.]+) s \| digest"),
          grab(r"digest ([0-9a-f]+)")]
print("| " + " | ".join([n, name] + fields) + " |")
PY
      done
    done
  done
done

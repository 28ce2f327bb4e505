#!/usr/bin/env bash
# Solver A/B on an ensemble: 800 deposited spheres (the paper's material, a 2.9472 mm die:
# the bed of the creep test in tests/solver/equilibrium_test.cpp), 10 Hertz steps to
# rho 0.72 through the jamming point, for seeds 1-8. Prints, per seed and summed, the
# Newton, CG and FIRE iterations of all steps, read from run.json. Counts, not seconds:
# they do not depend on the machine's load, so a change to the solver can be judged on a
# busy machine. A single run is a lottery at this size (rounding alone moved the sum by
# 20 % in round 9 of bench/RESULTS.md): compare sums over the ensemble.
# Usage: bench/ensemble.sh [SOLVER_JSON]   e.g. bench/ensemble.sh '{"relaxation_target": 1e-3}'
#   SIMULATE=path/to/gcm-simulate (default: the release build), SEEDS="1 2 3", OUT=dir.
set -euo pipefail
cd "$(dirname "$0")/.."
simulate=${SIMULATE:-build/release/apps/gcm-simulate}
out=${OUT:-/tmp/gcm-ensemble}
seeds=${SEEDS:-1 2 3 4 5 6 7 8}
solver=${1:-"{}"}
[[ -x $simulate ]] || { echo "build the release preset first (or set SIMULATE)" >&2; exit 1; }
python3 -c '
import json, sys
try: sys.exit(0 if isinstance(json.loads(sys.argv[1]), dict) else 1)
except ValueError: sys.exit(1)' "$solver" ||
  { echo "SOLVER_JSON must be a JSON object, got: $solver" >&2; exit 2; }
mkdir -p "$out"
for seed in $seeds; do
  name="$out/seed-$seed"
  python3 - "$seed" "$solver" > "$name.json" <<'PY'
import json, sys
seed, solver = int(sys.argv[1]), json.loads(sys.argv[2])
print(json.dumps({
    "particles": {"count": 800, "radius": 1.25e-4,
                  "materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
    "die": {"diameter": 0.0029472}, "bed": {"method": "ballistic", "seed": seed},
    "law": {"type": "hertz"}, "compaction": {"steps": 10, "final_relative_density": 0.72},
    "solver": {"force_tolerance": 1e-9, **solver}, "output": {"every": 1, "vtk": False}}))
PY
  rm -rf "$name"
  "$simulate" --config "$name.json" --out "$name" --threads 1 --quiet || true
done
python3 - "$out" $seeds <<'PY'
import json, sys
out, seeds = sys.argv[1], sys.argv[2:]
keys = ("iterations", "linear_iterations", "relaxation_iterations", "seconds")
total = dict.fromkeys(keys, 0)
print("| seed | status | Newton | CG | FIRE | seconds |")
print("|---|---|---|---|---|---|")
for seed in seeds:
    info = json.load(open(f"{out}/seed-{seed}/run.json"))
    steps = [f for f in info["frames"] if f["step"] > 0]
    sums = {k: sum(f.get(k, 0) for f in steps) for k in keys}
    for k in keys:
        total[k] += sums[k]
    print(f"| {seed} | {info['status']} ({len(steps)} steps) | {sums['iterations']} | "
          f"{sums['linear_iterations']} | {sums['relaxation_iterations']} | {sums['seconds']:.1f} |")
print(f"| sum | | {total['iterations']} | {total['linear_iterations']} | "
      f"{total['relaxation_iterations']} | {total['seconds']:.1f} |")
PY

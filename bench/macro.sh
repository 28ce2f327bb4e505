#!/usr/bin/env bash
# Macro benchmark: full compactions (deposit + 125 steps to rho = 1) at 5k, 10k and 40k
# spheres, Hertz and nonlocal, the paper's material (R 0.125 mm, E 7 GPa, nu 0.35) in a
# die scaled so that every bed has the aspect of the paper's (40,000 spheres, 10 mm).
# Writes a Markdown table to stdout (and the runs under $OUT, default /tmp/gcm-macro).
# Usage: [LAWS="hertz nonlocal"] [THREADS=0] [SIMULATE=binary] bench/macro.sh [SIZES...]
#   e.g. LAWS=nonlocal THREADS=1 bench/macro.sh 5000   (THREADS 0: all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-/tmp/gcm-macro}
sizes=("$@")
((${#sizes[@]})) || sizes=(5000 10000 40000)
read -r -a laws <<< "${LAWS:-hertz nonlocal}"
threads=${THREADS:-0}
simulate=${SIMULATE:-build/release/apps/gcm-simulate}
[[ -x $simulate ]] || { echo "build the release preset first" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "needs /usr/bin/time (apt-get install time)" >&2; exit 1; }
mkdir -p "$out"
echo "| spheres | law | status | wall time (s) | s/step | Newton/step | CG/step | FIRE/step | fixed-point/step | peak RSS (MiB) | threads |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  diameter=$(python3 -c "print(0.01 * ($n / 40000) ** (1 / 3))")
  for law in "${laws[@]}"; do
    name="$out/$law-$n"
    cat > "$name.json" <<JSON
{"particles": {"count": $n, "radius": 1.25e-4,
               "materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
 "die": {"diameter": $diameter}, "bed": {"method": "ballistic", "seed": 1},
 "law": {"type": "$law"}, "compaction": {"steps": 125, "final_relative_density": 1.0}, "solver": {"threads": $threads}}
JSON
    rm -rf "$name"
    /usr/bin/time -v "$simulate" --config "$name.json" --out "$name" --quiet 2> "$name.time" || true
    python3 - "$name" "$n" "$law" <<'PY'
import json, re, sys
run, n, law = sys.argv[1:]
info = json.load(open(run + "/run.json"))
text = open(run + ".time").read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (.*)", text).group(1)
parts = [float(p) for p in wall.split(":")]
seconds = sum(p * 60 ** k for k, p in enumerate(reversed(parts)))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)) / 1024
steps = [f for f in info["frames"] if f["step"] > 0]
# CG and FIRE counts are in run.json since they were recorded (0 before).
per = lambda key: sum(f.get(key, 0) for f in steps) / max(1, len(steps))
print(f"| {n} | {law} | {info['status']} ({len(steps)} steps) | {seconds:.1f} | {per('seconds'):.3f} | "
      f"{per('iterations'):.1f} | {per('linear_iterations'):.0f} | {per('relaxation_iterations'):.0f} | "
      f"{per('nonlocal_iterations'):.1f} | {rss:.0f} | {info['provenance']['threads']} |")
PY
  done
done

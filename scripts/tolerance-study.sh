#!/usr/bin/env bash
# Does the equilibrium criterion change the paper's laws? The paper's Hertz protocol
# (data/configs/paper-hertz-nu035.json) scaled to N spheres (die scaled as
# reproduce-paper.sh --spheres does) is run with the criterion loosened by decades, each
# analysed by gcm-analyze, and the fitted parameters are tabulated against the criterion.
#
#   [RUNS=/tmp/gcm-tolerance] [THREADS=1] [BUILD=build/release]
#   scripts/tolerance-study.sh N OUT_DIR
#
# Criteria (relative force_tolerance, absolute_force_floor in E R^2): the default
# (1e-9, 1e-12); the floor alone raised to 1e-10 (what the design allows where no
# statistic moves beyond its interval); then both loosened by decades, (1e-6, 1e-9),
# (1e-4, 1e-7) and (1e-2, 1e-6) (1e-6 is the largest floor the config accepts).
# Resumable: a complete run is kept, a stopped one resumed. OUT_DIR gets one gcm-analyze
# report per criterion (OUT_DIR/tolT-floorF/) and tolerance.md, the table of fitted
# parameters with their 95 % intervals, wall times and force evaluations per step.
set -euo pipefail
cd "$(dirname "$0")/.."
(($# == 2)) || { echo "usage: scripts/tolerance-study.sh N OUT_DIR" >&2; exit 2; }
spheres=$1
out=$2
runs=${RUNS:-/tmp/gcm-tolerance}
threads=${THREADS:-1}
build=${BUILD:-build/release}
for binary in "$build/apps/gcm-simulate" "$build/apps/gcm-analyze"; do
  [[ -x $binary ]] || { echo "tolerance-study: $binary missing: build the release preset" >&2; exit 1; }
done
mkdir -p "$runs" "$out"
criteria=("1e-9 1e-12" "1e-9 1e-10" "1e-6 1e-9" "1e-4 1e-7" "1e-2 1e-6")
for criterion in "${criteria[@]}"; do
  read -r tolerance floor <<< "$criterion"
  run="$runs/hertz-$spheres-tol$tolerance-floor$floor"
  python3 scripts/scaled-config.py data/configs/paper-hertz-nu035.json "$run.json" "$spheres" \
    "solver.force_tolerance=$tolerance" "solver.absolute_force_floor=$floor"
  status=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" \
    "$run/run.json" 2>/dev/null || echo none)
  if [[ $status != complete ]]; then
    resume=(); [[ -d $run ]] && resume=(--resume)
    echo "tolerance-study: running $run" >&2
    "$build/apps/gcm-simulate" --config "$run.json" --out "$run" --threads "$threads" --quiet \
      "${resume[@]}"
  fi
  report="$out/tol$tolerance-floor$floor"
  # A report newer than its run is kept.
  if [[ ! $report/report.json -nt $run/run.json ]]; then
    "$build/apps/gcm-analyze" "$run" --out "$report" > /dev/null
  fi
done
python3 - "$runs" "$out" "$spheres" "${criteria[@]}" <<'PY'
import json, statistics, sys
runs, out, spheres = sys.argv[1], sys.argv[2], sys.argv[3]
criteria = [c.split() for c in sys.argv[4:]]
names = ["rho_c", "Z_c", "Z_0", "theta", "K_H", "beta_H"]

def find_fits(report):
    """Each parameter by name, from the first fit that has it (coordination before the
    punch pressure): (value, low, high, status)."""
    found = {}
    def walk(node):
        if isinstance(node, dict):
            params = node.get("parameters")
            if isinstance(params, dict):
                for key, p in params.items():
                    if isinstance(p, dict) and "value" in p:
                        interval = p.get("ci95") or [None, None]
                        status = "held" if p.get("held") else node.get("status", "")
                        found.setdefault(key, (p["value"], interval[0], interval[1], status))
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)
    walk(report)
    return found

def cell(fit):
    if fit is None:
        return "-"
    value, low, high, status = fit
    text = f"{value:.4g}"
    if low is not None and high is not None and status != "held":
        text += f" [{low:.4g}, {high:.4g}]"
    if status and status != "converged":
        text += f" ({status})"
    return text

lines = [f"# Fitted laws against the equilibrium criterion ({spheres} spheres, Hertz, nu 0.35)",
         "",
         "Made by scripts/tolerance-study.sh. Each row: the paper's protocol scaled to "
         f"{spheres} spheres, solved to max |net force| <= force_tolerance x mean contact "
         "force or the absolute floor (x E R^2); values with their 95 % intervals.",
         "",
         "| force_tolerance | floor (E R^2) | " + " | ".join(names) +
         " | solver time (s) | force evaluations per step (median, max) | last rho |",
         "|" + "---|" * (len(names) + 5)]
for tolerance, floor in criteria:
    run = f"{runs}/hertz-{spheres}-tol{tolerance}-floor{floor}"
    report = json.load(open(f"{out}/tol{tolerance}-floor{floor}/report.json"))
    fits = find_fits(report)
    manifest = json.load(open(f"{run}/run.json"))
    frames = manifest["frames"]
    evaluations = [f["iterations"] + f["relaxation_iterations"] for f in frames[1:]]
    seconds = f"{sum(f['seconds'] for f in frames[1:]):.0f}"
    lines.append(f"| {tolerance} | {floor} | " +
                 " | ".join(cell(fits.get(n)) for n in names) +
                 f" | {seconds} | {statistics.median(evaluations):.0f}, {max(evaluations)} | "
                 f"{frames[-1]['relative_density']:.4f} |")
open(f"{out}/tolerance.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY

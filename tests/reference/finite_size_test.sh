#!/usr/bin/env bash
# gcm_reference.finite_size_table: scripts/finite-size-table.py puts each run's fitted
# parameters in the column of its die diameter in particle diameters (from its run.json and
# the report's mean radius), sorted by size, with the paper's value beside them; it refuses
# a run without run.json with exit status 2. A report of two hand-made runs, no simulation.
# Usage: finite_size_test.sh PYTHON REPOSITORY_ROOT
set -euo pipefail
python=$1
root=$2
dir=$(mktemp -d)
trap 'rm -rf -- "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$python" - "$dir" <<'PY'
import json, os, sys
d = sys.argv[1]
def run(name, count, diameter, k_h):
    os.makedirs(os.path.join(d, name))
    with open(os.path.join(d, name, "run.json"), "w") as f:
        json.dump({"config": {"die": {"diameter": diameter}, "bed": {"seed": 1}}}, f)
    par = lambda v, lo, hi: {"value": v, "stderr": 0.1, "ci95": [lo, hi], "ci95_percent": 1,
                             "held": False}
    return {"path": os.path.join(d, name), "law": "hertz", "poisson_ratio": 0.35,
            "role": "analysed",
            "frames": [{"particles": count, "mean_radius": 1.25e-4, "converged": True,
                        "relative_density": 0.8,
                        "pressure": {"punch": 2.0e6, "die_wall": 1.5e6}}],
            "fits": {"coordination": {"status": "converged", "parameters": {
                         "rho_c": {"value": 0.61, "stderr": None, "ci95": [0.60, 0.62],
                                   "ci95_percent": 1.6, "held": False}}},
                     "pressure_punch": {"status": "converged",
                                        "parameters": {"K_H": par(k_h, k_h - 5e7, k_h + 5e7)}},
                     "neighbours": {"status": "no_convergence", "parameters": {}}}}
# Written largest first: the table must sort by size.
report = {"generator": "test", "runs": [run("big", 10000, 0.0063, 1.7e9),
                                        run("small", 5000, 0.005, 1.9e9)]}
with open(os.path.join(d, "report.json"), "w") as f:
    json.dump(report, f)
PY
status=0
"$python" "$root/scripts/finite-size-table.py" "$dir/report.json" "$root/data/paper/tables.json" \
  --out "$dir/table.md" --plots "$dir/plots" 2>"$dir/stderr" || status=$?
((status == 0)) || { fail "exit $status"; cat "$dir/stderr"; }
expect_line() {  # expect_line TEXT: table.md has a line with TEXT
  if grep -qF -- "$1" "$dir/table.md"; then echo "ok: $1"; else fail "table lacks '$1'"; fi
}
expect_line "| parameter | D/2R = 20.0 (5,000 spheres, seed 1) | D/2R = 25.2 (10,000 spheres, seed 1) | paper |"
expect_line "| rho_c | 0.61 ± 0.01 | 0.61 ± 0.01 | 0.5878 |"
expect_line "| K_H (punch) | 1900 ± 50 | 1700 ± 50 | 1301 ± 3.9 |"
expect_line "| PW/PP at rho 0.8 | 0.75 | 0.75 | --- |"
if grep -q "^| N_c" "$dir/table.md"; then fail "a parameter no run has got a row"; else echo "ok: no N_c row"; fi
[[ -f $dir/plots/K_H_punch.dat && -f $dir/plots/K_H_punch.gp ]] || fail "no K_H_punch plot files"
if [[ -f $dir/plots/K_H_punch.dat ]] && ! grep -q "^20 1900 1850 1950$" "$dir/plots/K_H_punch.dat"; then
  fail "K_H_punch.dat lacks the 5,000-sphere point"; cat "$dir/plots/K_H_punch.dat"
fi

rm "$dir/small/run.json"
status=0
"$python" "$root/scripts/finite-size-table.py" "$dir/report.json" "$root/data/paper/tables.json" \
  --out "$dir/table2.md" 2>"$dir/stderr" || status=$?
if ((status != 2)) || ! grep -q "^finite-size-table: cannot read .*small/run.json" "$dir/stderr"; then
  fail "a run without run.json: exit $status, expected 2 and a message naming the file"
  cat "$dir/stderr"
else
  echo "ok: a run without run.json refused"
fi
[[ ! -e $dir/table2.md ]] || fail "a refused input wrote a table"
((failures == 0)) || { echo "$failures failure(s)"; exit 1; }
echo "all finite-size table checks passed"

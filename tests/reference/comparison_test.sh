#!/usr/bin/env bash
# gcm_reference.comparison_rejects_malformed: scripts/compare-paper.py refuses missing and
# malformed inputs with a message and exit status 2 (1 when the output cannot be written),
# and lists what a report lacks as missing instead of skipping it.
# Usage: comparison_test.sh PYTHON REPOSITORY_ROOT
set -euo pipefail
python=$1
root=$2
script=$root/scripts/compare-paper.py
tables=$root/data/paper/tables.json
report=$root/reports/reference/report.json
dir=$(mktemp -d)
trap 'rm -rf -- "$dir"' EXIT

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect STATUS MESSAGE DESCRIPTION ARGS...: compare-paper.py ARGS must exit STATUS and,
# when MESSAGE is not empty, print "compare-paper: ...MESSAGE..." on stderr.
expect() {
  local status=$1 message=$2 what=$3 got=0
  shift 3
  "$python" "$script" "$@" >"$dir/stdout" 2>"$dir/stderr" || got=$?
  if ((got != status)); then
    fail "$what: exit $got, expected $status"
    cat "$dir/stderr"
  elif [[ -n $message ]] && ! grep -qF -- "$message" "$dir/stderr"; then
    fail "$what: stderr lacks '$message':"
    cat "$dir/stderr"
  elif [[ -n $message ]] && ! grep -q '^compare-paper: ' "$dir/stderr"; then
    fail "$what: stderr does not start with 'compare-paper: '"
  else
    echo "ok: $what (exit $got)"
  fi
}

# report EDIT: a small report, edited by the Python expression EDIT on `r` (the parsed JSON).
report() {
  "$python" - "$1" >"$dir/report.json" <<'EOF'
import json, sys
r = {"format": "gcm-report", "format_version": 1, "parameters": {"eps_tol": 5e-05, "gap_radii": 4},
     "runs": [{"path": "hertz-nu035", "law": "hertz", "poisson_ratio": 0.35,
               "frames": [{"step": 0, "relative_density": 0.5}], "fits": {}}]}
exec(sys.argv[1])
json.dump(r, sys.stdout)
EOF
}

expect 2 "" "no arguments (usage)"
expect 2 "no such file" "a missing report" "$dir/nowhere.json" "$tables"
expect 2 "no such file" "missing tables" "$report" "$dir/nowhere.json"
expect 2 "is a directory" "a directory for the report" "$dir" "$tables"
printf '{"format": "gcm-report", "runs": [' >"$dir/truncated.json"
expect 2 "malformed JSON" "a truncated report" "$dir/truncated.json" "$tables"
head -c 5000 "$report" >"$dir/head.json"
expect 2 "malformed JSON" "the first 5000 bytes of the reference report" "$dir/head.json" "$tables"
printf '[1, 2, 3]\n' >"$dir/array.json"
expect 2 "top level: expected an object" "a JSON array" "$dir/array.json" "$tables"

report 'r["format"] = "gcm-run"'
expect 2 'format: expected "gcm-report"' "another format" "$dir/report.json" "$tables"
report 'r["format_version"] = 2'
expect 2 "format_version: expected 1" "another format version" "$dir/report.json" "$tables"
report 'del r["runs"]'
expect 2 "runs: missing key" "no runs" "$dir/report.json" "$tables"
report 'r["runs"] = {}'
expect 2 "runs: expected array" "runs not an array" "$dir/report.json" "$tables"
report 'del r["runs"][0]["law"]'
expect 2 "runs[0].law: missing key" "a run without law" "$dir/report.json" "$tables"
report 'r["runs"][0]["law"] = "hooke"'
expect 2 'runs[0].law: expected "hertz" or "nonlocal"' "an unknown law" "$dir/report.json" "$tables"
report 'r["runs"][0]["poisson_ratio"] = "0.35"'
expect 2 "runs[0].poisson_ratio: expected number" "nu as a string" "$dir/report.json" "$tables"
report 'del r["runs"][0]["fits"]'
expect 2 "runs[0].fits: missing key" "a run without fits" "$dir/report.json" "$tables"
report 'del r["runs"][0]["frames"][0]["relative_density"]'
expect 2 "runs[0].frames[0].relative_density: missing key" "a frame without density" \
  "$dir/report.json" "$tables"

"$python" -c 'import json,sys; t=json.load(open(sys.argv[1])); del t["findings"]; json.dump(t, open(sys.argv[2], "w"))' \
  "$tables" "$dir/tables.json"
expect 2 "findings: missing key" "tables without findings" "$report" "$dir/tables.json"
"$python" -c 'import json,sys; t=json.load(open(sys.argv[1])); t["tables"][1]["rows"][0]["parameters"][0]["unit"]="GPa"; json.dump(t, open(sys.argv[2], "w"))' \
  "$tables" "$dir/tables.json"
expect 2 "tables[1].rows[0].parameters[0].unit" "a unit the script does not know" \
  "$report" "$dir/tables.json"

# A report without runs is valid: every paper parameter is listed as missing, every
# finding as not checkable.
report 'r["runs"] = []'
expect 0 "" "a report without runs" "$dir/report.json" "$tables"
params=$("$python" -c 'import json,sys; t=json.load(open(sys.argv[1])); print(sum(len(r["parameters"]) for x in t["tables"] for r in x["rows"]))' "$tables")
missing=$(grep -c '| missing: no \(hertz\|nonlocal\) run with nu = ' "$dir/stdout" || true)
((missing == params)) || fail "a report without runs: $missing missing rows, expected $params"
grep -q "Compared 0 of" "$dir/stdout" || fail "a report without runs: no 'Compared 0 of' summary"
if grep -q '| agrees\|| disagrees' "$dir/stdout"; then
  fail "a report without runs: a finding was judged without data"
fi
# A run whose fits did not converge: its parameters are missing with the fit's status.
report 'r["runs"][0]["fits"] = {"coordination": {"status": "no_convergence", "message": "iteration limit", "parameters": {}}}'
expect 0 "" "an unconverged fit" "$dir/report.json" "$tables"
grep -q "missing: fit 'coordination' of hertz-nu035: status no_convergence: iteration limit" \
  "$dir/stdout" || fail "an unconverged fit: not listed as missing with its status"
grep -q "missing: no fit 'neighbours' in run hertz-nu035" "$dir/stdout" ||
  fail "an absent fit: not listed as missing"

# A run of an ensemble: gcm's side is the ensemble mean with the prediction half-width of
# one realisation (0.61 -+ 0.05 here), not the run's own fit.
report 'r["runs"][0]["fits"] = {"coordination": {"status": "converged", "parameters": {"theta": {"value": 0.9, "ci95": [0.89, 0.91], "held": False}}}}
r["ensembles"] = [{"runs": ["hertz-nu035", "b"], "seeds": [1, 2], "parameters": {"coordination": {"theta": {"realisations": 5, "mean": 0.61, "prediction_ci95": [0.56, 0.66], "fit_ci95_half_width": 0.01}}}}]'
expect 0 "" "an ensemble" "$dir/report.json" "$tables"
grep -q "ensemble of 5 (seeds 1, 2) | .* | 0.6100 ± 0.050 (one realisation of 5; one fit ± 0.010) | +0.1091 | +2.18" \
  "$dir/stdout" || fail "an ensemble: its mean and prediction half-width are not gcm's side"
report 'r["ensembles"] = [{"parameters": {}}]'
expect 2 "ensembles[0].runs: missing key" "an ensemble without runs" "$dir/report.json" "$tables"

# Output: written atomically, and an unwritable one is exit 1 with nothing left behind.
expect 0 "" "--out FILE" "$report" "$tables" --out "$dir/out.md"
[[ -s $dir/out.md ]] || fail "--out FILE: nothing written"
expect 1 "cannot write" "--out into a missing directory" "$report" "$tables" --out "$dir/no/out.md"
[[ ! -e $dir/no ]] || fail "--out into a missing directory: something was created"
if compgen -G "$dir/.compare-paper-*" >/dev/null; then fail "a temporary file was left"; fi
# Deterministic: the same bytes twice.
"$python" "$script" "$report" "$tables" >"$dir/again.md"
cmp -s "$dir/out.md" "$dir/again.md" || fail "two runs on the same input differ"

((failures == 0)) || { echo "$failures case(s) failed"; exit 1; }
echo "all cases passed"

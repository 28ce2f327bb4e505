#!/usr/bin/env bash
# gcm_reference.reproduce_scaled_configs: scripts/reproduce-paper.sh --spheres N writes the
# paper's four configs with N spheres and the die scaled by (N / 40,000)^(1/3), everything
# else unchanged, and refuses a count outside [100, 1000000] with exit status 2. No
# simulation: gcm-simulate is /bin/false (every run fails, so the script exits 1 after it
# wrote the configs).
# Usage: reproduce_test.sh PYTHON REPOSITORY_ROOT
set -euo pipefail
python=$1
root=$2
dir=$(mktemp -d)
trap 'rm -rf -- "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run() {  # run ARGS...: the script with programs that do nothing; sets $status
  status=0
  GCM_SIMULATE=/bin/false GCM_ANALYZE=/bin/true PYTHON=$python \
    bash "$root/scripts/reproduce-paper.sh" "$@" >"$dir/stdout" 2>"$dir/stderr" || status=$?
}

for bad in 99 1000001 0 -5 1e4 abc ""; do
  run --spheres "$bad" --runs "$dir/bad"
  if ((status != 2)) || ! grep -q 'reproduce-paper: --spheres' "$dir/stderr"; then
    fail "--spheres '$bad': exit $status, expected 2 and a message naming --spheres"
    cat "$dir/stderr"
  else
    echo "ok: --spheres '$bad' refused"
  fi
done
[[ ! -e $dir/bad ]] || fail "a refused --spheres created the runs directory"

for spheres in 100 10000; do
  run --spheres "$spheres" --runs "$dir/runs-$spheres" --no-plots
  ((status == 1)) || fail "--spheres $spheres with a failing gcm-simulate: exit $status, expected 1"
  if "$python" - "$root/data/configs" "$dir/runs-$spheres/configs" "$spheres" <<'PY'; then
import json, math, pathlib, sys
source, target, spheres = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), int(sys.argv[3])
names = [f"paper-{law}-nu0{nu}.json" for law in ("hertz", "nonlocal") for nu in ("35", "45")]
for name in names:
    paper, scaled = json.loads((source / name).read_text()), json.loads((target / name).read_text())
    assert scaled["particles"]["count"] == spheres, name
    ratio = scaled["die"]["diameter"] / paper["die"]["diameter"]
    expected = (spheres / paper["particles"]["count"]) ** (1 / 3)
    assert math.isclose(ratio, expected, rel_tol=1e-14), (name, ratio, expected)
    for config in (paper, scaled):
        del config["particles"]["count"], config["die"]["diameter"]
    assert paper == scaled, name
print("configs scaled as expected")
PY
    echo "ok: --spheres $spheres configs"
  else
    fail "--spheres $spheres: the configs are not the paper's scaled"
  fi
done
# The macro benchmark's 10,000-sphere die, so that its runs resume in the study.
"$python" -c "import json, sys; d = json.load(open(sys.argv[1]))['die']['diameter']; \
assert d == 0.01 * (10000 / 40000) ** (1 / 3), d" "$dir/runs-10000/configs/paper-hertz-nu035.json" ||
  fail "the 10,000-sphere die differs from bench/macro.sh's"

((failures == 0)) || { echo "$failures failure(s)"; exit 1; }
echo "all passed"

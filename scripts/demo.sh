#!/usr/bin/env bash
# Sets up (Debian packages), builds, and runs the built-in demo end to end:
# deposit a bed of 2,000 spheres, compact it, and analyse the run.
# Usage: scripts/demo.sh [OUT_DIR] (default: runs/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/demo}
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
rm -rf "$out"
./build/release/apps/gcm-simulate --config data/configs/demo.json --out "$out/run"
if [[ -x ./build/release/apps/gcm-analyze ]]; then
  ./build/release/apps/gcm-analyze "$out/run" --out "$out/report"
  echo "demo: report in $out/report (report.json, tables.md, plots/)"
else
  echo "demo: run in $out/run (run.json, frames/)"
fi

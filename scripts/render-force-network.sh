#!/usr/bin/env bash
# Renders the strong force network of a run as a PNG, headless, with ParaView's pvbatch
# (Debian packages paraview, python3-paraview and, without a display, xvfb).
# Usage: scripts/render-force-network.sh RUN_DIR OUT.png [--rho 0.8] [--rho-tolerance 0.01]
#            [--ratio 2.5] [--width 1000] [--wall-contacts] [--all-spheres]
# Exports RUN_DIR/vtk first (gcm-export-vtk: $GCM_EXPORT_VTK, PATH or build/release) when
# the run has no VTK series yet. pvbatch: $PVBATCH or PATH. Fails (non-zero, a message on
# stderr) without pvbatch, without a frame within --rho-tolerance of --rho, or when that
# frame carries no contact above the ratio; scripts/render-force-network.py --help.
set -euo pipefail
usage() { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//' >&2; }
if (($# < 2)); then
  usage
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
run_dir=$1
out=$2
shift 2
say() { echo "render-force-network: $*" >&2; }
if [[ ! -f "$run_dir/run.json" ]]; then
  say "$run_dir: no run.json (not a run directory)"
  exit 2
fi
if [[ ! -d "$(dirname "$out")" ]]; then
  say "$out: the directory $(dirname "$out") does not exist"
  exit 2
fi
pvbatch=${PVBATCH:-pvbatch}
if ! command -v "$pvbatch" >/dev/null; then
  say "pvbatch not found (apt-get install paraview python3-paraview, or set PVBATCH)"
  exit 2
fi
if [[ ! -f "$run_dir/vtk/contacts.pvd" ]]; then
  exporter=${GCM_EXPORT_VTK:-}
  if [[ -z $exporter ]]; then
    exporter=$(command -v gcm-export-vtk || true)
  fi
  if [[ -z $exporter && -x $here/../build/release/apps/gcm-export-vtk ]]; then
    exporter=$here/../build/release/apps/gcm-export-vtk
  fi
  if [[ -z $exporter ]]; then
    say "$run_dir has no vtk/ and gcm-export-vtk was not found (build it, or set GCM_EXPORT_VTK)"
    exit 2
  fi
  "$exporter" "$run_dir"
fi
# Debian's pvbatch renders through X (no EGL/OSMesa build): without a display it aborts
# with "bad X server connection", so it then runs on a private Xvfb. -noreset matters: an
# X server resets when its last client disconnects, pvbatch opens and closes several
# connections while it starts, and one that arrives during a reset is dropped: without
# -noreset (xvfb-run's default) about one start in two aborted here, with DISPLAY set.
# -displayfd picks a free display and reports it once the server accepts connections.
# 24-bit depth, for the colour map.
if [[ -n ${DISPLAY:-} ]]; then
  exec "$pvbatch" "$here/render-force-network.py" "$run_dir" "$out" "$@"
fi
if ! command -v Xvfb >/dev/null; then
  say "no DISPLAY and no Xvfb (apt-get install xvfb)"
  exit 2
fi
scratch=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1920x1200x24 -nolisten tcp -noreset 3>"$scratch/display" \
  2>"$scratch/xvfb.log" &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null; wait "$xvfb_pid" 2>/dev/null; rm -rf "$scratch"' EXIT
for ((tries = 0; tries < 150; ++tries)); do
  [[ -s $scratch/display ]] && break
  if ! kill -0 "$xvfb_pid" 2>/dev/null; then
    say "Xvfb did not start:"
    cat "$scratch/xvfb.log" >&2
    exit 1
  fi
  sleep 0.2
done
if [[ ! -s $scratch/display ]]; then
  say "Xvfb not ready after 30 s"
  exit 1
fi
status=0
DISPLAY=:$(head -n 1 "$scratch/display") "$pvbatch" "$here/render-force-network.py" "$run_dir" \
  "$out" "$@" || status=$?
exit "$status"

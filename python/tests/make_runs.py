"""Makes the runs the Python tests read: gcm-simulate on the two configs of data/ (the
example bed of 400 spheres, 6 load steps, Hertz nu = 0.35 and 0.45) and gcm-analyze on
both. Run by ctest (tests/python/CMakeLists.txt) and, when GCM_TEST_RUNS is not set, by
conftest.py with the programs of build/release.

    python3 make_runs.py GCM_SIMULATE GCM_ANALYZE OUT_DIR
"""

import shutil
import subprocess
import sys
from pathlib import Path

CONFIGS = Path(__file__).resolve().parent / "data"
RUNS = ("hertz-nu035", "hertz-nu045")


def make_runs(simulate: Path, analyze: Path, out: Path) -> Path:
    """Writes OUT/hertz-nu035, OUT/hertz-nu045 (run directories) and OUT/report."""
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    for name in RUNS:
        subprocess.run([str(simulate), "--quiet", "--config",
                        str(CONFIGS / f"{name}.json"), "--out", str(out / name)], check=True)
    subprocess.run([str(analyze), *(str(out / name) for name in RUNS), "--out", str(out / "report"),
                    "--no-plots", "--quiet", "--threads", "1"], check=True)
    return out


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    make_runs(Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]))

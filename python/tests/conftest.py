"""Fixtures: the runs made by gcm-simulate and gcm-analyze (make_runs.py).

ctest makes them first and sets GCM_TEST_RUNS to their directory; run alone,
`python3 -m pytest python/` makes them with build/release/apps/ (skipping, with the
reason, when that has not been built).
"""

import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPOSITORY = HERE.parents[1]
sys.path.insert(0, str(HERE))

from make_runs import make_runs  # noqa: E402


@pytest.fixture(scope="session")
def runs_dir(tmp_path_factory) -> Path:
    """Holds hertz-nu035/ and hertz-nu045/ (run directories) and report/report.json."""
    if "GCM_TEST_RUNS" in os.environ:
        return Path(os.environ["GCM_TEST_RUNS"])
    apps = REPOSITORY / "build" / "release" / "apps"
    simulate, analyze = apps / "gcm-simulate", apps / "gcm-analyze"
    if not (simulate.exists() and analyze.exists()):
        pytest.skip(f"GCM_TEST_RUNS is not set and {apps} has no gcm-simulate and gcm-analyze "
                    "(build first, or run the tests with ctest)")
    return make_runs(simulate, analyze, tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="session")
def run_path(runs_dir) -> Path:
    return runs_dir / "hertz-nu035"


@pytest.fixture(scope="session")
def report_path(runs_dir) -> Path:
    return runs_dir / "report" / "report.json"


@pytest.fixture(scope="session")
def reference_report_path() -> Path:
    """The committed report of four full runs: converged fits with intervals."""
    return REPOSITORY / "reports" / "reference" / "report.json"

"""Read gcm's files from Python: run directories and gcm-analyze reports.

    import gcm
    run = gcm.open_run("runs/hertz")         # run.json + frames/*.h5 of gcm-simulate
    run.frames                                # one row per frame (pandas DataFrame)
    run.frame(12).particles.position          # (N, 3) numpy array, m, read on first use
    report = gcm.open_report("report")        # report.json of gcm-analyze
    report.frames[["label", "relative_density", "coordination.mean"]]

The package reads the formats (io/include/gcm/io/*.hpp, docs/report-format.md) and
computes nothing: every statistic comes from gcm-analyze.
"""

from .errors import FormatError
from .frame import DIE_WALL, LOWER_PUNCH, UPPER_PUNCH, Contacts, Frame, Particles
from .report import Report, open_report
from .run import Run, open_run

__all__ = [
    "DIE_WALL",
    "LOWER_PUNCH",
    "UPPER_PUNCH",
    "Contacts",
    "FormatError",
    "Frame",
    "Particles",
    "Report",
    "Run",
    "open_report",
    "open_run",
]

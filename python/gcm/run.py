"""A run directory of gcm-simulate: run.json (the manifest) and frames/*.h5.

run.json (io/include/gcm/io/run_manifest.hpp, format "gcm-run" version 1): status,
message, provenance, units, materials, the resolved config and one record per finished
frame, by increasing step.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from .errors import FormatError, read_json_document
from .frame import Frame

FORMAT = "gcm-run"
FORMAT_VERSION = 1


def open_run(path) -> "Run":
    """Opens a run directory (or its run.json). Raises FormatError for a manifest that is
    not gcm-run version 1, FileNotFoundError when there is none."""
    return Run(path)


class Run:
    """The manifest of a run, read at once, and its frames, read when asked for."""

    def __init__(self, path):
        path = Path(path)
        self.path = path.parent if path.name == "run.json" else path
        self.manifest_path = self.path / "run.json"
        manifest = read_json_document(self.manifest_path, FORMAT, FORMAT_VERSION)
        for key in ("status", "config", "frames", "materials"):
            if key not in manifest:
                raise FormatError(f"{self.manifest_path}: {key}: missing")
        self.manifest = manifest
        self._frames = {}

    def __repr__(self) -> str:
        return f"gcm.Run({str(self.path)!r}, {self.status}, {len(self)} frames)"

    @property
    def config(self) -> dict:
        """The resolved config (every default filled in), as JSON: config["law"]["type"]."""
        return self.manifest["config"]

    @property
    def status(self) -> str:
        """'complete', 'failed' or 'running'."""
        return self.manifest["status"]

    @property
    def message(self) -> str:
        """Why the run failed; '' otherwise."""
        return self.manifest.get("message", "")

    @property
    def provenance(self) -> dict:
        return self.manifest.get("provenance", {})

    @property
    def materials(self) -> pd.DataFrame:
        """One row per material (index: the material index the frames store):
        young_modulus (Pa), poisson_ratio."""
        table = pd.DataFrame(self.manifest["materials"])
        return table.set_index("index") if "index" in table else table

    @property
    def frames(self) -> pd.DataFrame:
        """One row per finished frame (index: step): relative_density, z_lower, z_upper
        (m), upper_punch_force, lower_punch_force, wall_force (N), iteration counts,
        residual (inf where run.json has null), converged, seconds, file, checksum."""
        table = pd.DataFrame(self.manifest["frames"])
        if table.empty:
            return table
        table["residual"] = [math.inf if value is None else value for value in table["residual"]]
        return table.set_index("step", drop=False).rename_axis(None)

    @property
    def steps(self) -> list[int]:
        return [record["step"] for record in self.manifest["frames"]]

    def __len__(self) -> int:
        return len(self.manifest["frames"])

    def frame(self, step: int) -> Frame:
        """The frame of load step `step` (0: the bed before the first step); its data are
        read on first use. KeyError when the run has no such frame."""
        if step not in self._frames:
            record = next((r for r in self.manifest["frames"] if r["step"] == step), None)
            if record is None:
                have = f"steps {self.steps[0]} to {self.steps[-1]}" if self.steps else "no frames"
                raise KeyError(
                    f"{self.manifest_path}: no frame of step {step} (the run has {have})")
            self._frames[step] = Frame(self.path / record["file"], record.get("checksum"))
        return self._frames[step]

    def __iter__(self):
        """The frames in step order."""
        return (self.frame(step) for step in self.steps)

"""One frame file of a run (frames/frame-NNNNNN.h5), read lazily.

Layout (io/include/gcm/io/frame_io.hpp, format "gcm-frame" version 1, SI units): root
attributes step, relative_density, z_lower, z_upper, die_radius (m), residual, law,
converged; particles/position [N, 3], radius [N], material [N]; contacts/i, j, overlap,
nonlocal, force, radius [M].
"""

from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

from .errors import FormatError

FORMAT = "gcm-frame"
FORMAT_VERSION = 1

# Contact partner ids of the walls (core/include/gcm/core/die.hpp): j < 0 is a wall.
LOWER_PUNCH = -1
UPPER_PUNCH = -2
DIE_WALL = -3

_ATTRIBUTES = ("step", "relative_density", "z_lower", "z_upper", "die_radius", "residual",
               "law", "converged")
_CONTACT_FIELDS = ("i", "j", "overlap", "nonlocal", "force", "radius")


@dataclasses.dataclass(frozen=True)
class Particles:
    """The N spheres of a frame; row k of every array is particle k."""

    position: np.ndarray  # (N, 3) float64, centres, m
    radius: np.ndarray  # (N,) float64, m, > 0
    material: np.ndarray  # (N,) int32, index into Run.materials

    def __len__(self) -> int:
        return len(self.radius)

    def table(self) -> pd.DataFrame:
        """Columns x, y, z, radius, material; one row per particle."""
        return pd.DataFrame({"x": self.position[:, 0], "y": self.position[:, 1],
                             "z": self.position[:, 2], "radius": self.radius,
                             "material": self.material})


@dataclasses.dataclass(frozen=True)
class Contacts:
    """The M active contacts of a frame (g + gNL > 0), pairs once, walls included."""

    i: np.ndarray  # (M,) int32, a particle
    j: np.ndarray  # (M,) int32, a particle > i, or LOWER_PUNCH, UPPER_PUNCH, DIE_WALL
    overlap: np.ndarray  # (M,) float64, g, m
    nonlocal_: np.ndarray  # (M,) float64, gNL, m (0 under Hertz); "nonlocal" in the file
    force: np.ndarray  # (M,) float64, P, N, >= 0
    radius: np.ndarray  # (M,) float64, contact radius a, m, >= 0

    def __len__(self) -> int:
        return len(self.i)

    @property
    def is_wall(self) -> np.ndarray:
        """True where the partner j is a wall."""
        return self.j < 0

    def table(self) -> pd.DataFrame:
        """Columns i, j, overlap, nonlocal, force, radius; one row per contact."""
        return pd.DataFrame({"i": self.i, "j": self.j, "overlap": self.overlap,
                             "nonlocal": self.nonlocal_, "force": self.force,
                             "radius": self.radius})


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


class Frame:
    """A frame file; attributes, particles and contacts are read on first use."""

    def __init__(self, path: Path, checksum: str | None = None):
        self.path = Path(path)
        self._checksum = checksum
        self._attributes: dict | None = None
        self._particles: Particles | None = None
        self._contacts: Contacts | None = None

    def __repr__(self) -> str:
        return f"gcm.Frame({str(self.path)!r})"

    def _fail(self, what: str) -> FormatError:
        return FormatError(f"{self.path}: {what}")

    def _open(self) -> h5py.File:
        try:
            return h5py.File(self.path, "r")
        except OSError as error:
            raise self._fail(f"cannot open as HDF5 ({error})") from error

    def _dataset(self, file: h5py.File, name: str, shape: tuple) -> np.ndarray:
        if name not in file:
            raise self._fail(f"dataset {name}: missing")
        values = np.asarray(file[name][()])
        if values.shape != shape:
            raise self._fail(
                f"dataset {name}: expected shape {list(shape)}, got {list(values.shape)}")
        return values

    @property
    def attributes(self) -> dict:
        """The root attributes: step, relative_density, z_lower, z_upper, die_radius (m),
        residual, law (str), converged (bool)."""
        if self._attributes is None:
            with self._open() as file:
                found = file.attrs
                if _text(found.get("format", "")) != FORMAT:
                    raise self._fail(f"attribute format: expected '{FORMAT}'")
                if int(found.get("format_version", -1)) != FORMAT_VERSION:
                    raise self._fail(f"attribute format_version: expected {FORMAT_VERSION}, "
                                     f"got {found.get('format_version')}")
                missing = [name for name in _ATTRIBUTES if name not in found]
                if missing:
                    raise self._fail(f"attribute {missing[0]}: missing")
                attributes = {name: found[name] for name in _ATTRIBUTES}
            attributes["step"] = int(attributes["step"])
            attributes["law"] = _text(attributes["law"])
            attributes["converged"] = bool(attributes["converged"])
            for name in ("relative_density", "z_lower", "z_upper", "die_radius", "residual"):
                attributes[name] = float(attributes[name])
            self._attributes = attributes
        return self._attributes

    @property
    def step(self) -> int:
        return self.attributes["step"]

    @property
    def particles(self) -> Particles:
        if self._particles is None:
            with self._open() as file:
                if "particles/radius" not in file:
                    raise self._fail("dataset particles/radius: missing")
                n = file["particles/radius"].shape[0]
                self._particles = Particles(
                    position=self._dataset(file, "particles/position", (n, 3)),
                    radius=self._dataset(file, "particles/radius", (n,)),
                    material=self._dataset(file, "particles/material", (n,)))
        return self._particles

    @property
    def contacts(self) -> Contacts:
        if self._contacts is None:
            with self._open() as file:
                if "contacts/i" not in file:
                    raise self._fail("dataset contacts/i: missing")
                m = file["contacts/i"].shape[0]
                values = {name: self._dataset(file, f"contacts/{name}", (m,))
                          for name in _CONTACT_FIELDS}
            values["nonlocal_"] = values.pop("nonlocal")
            self._contacts = Contacts(**values)
        return self._contacts

    def checksum_matches(self) -> bool:
        """True when the file's SHA-256 is the one run.json recorded (False without one)."""
        if self._checksum is None:
            return False
        digest = hashlib.sha256()
        with open(self.path, "rb") as file:
            for block in iter(lambda: file.read(1 << 20), b""):
                digest.update(block)
        return digest.hexdigest() == self._checksum

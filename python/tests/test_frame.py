"""gcm.Frame on files written here with h5py in the layout of frame_io.hpp: empty
datasets (a bed without contacts) and the errors for files of another kind."""

import h5py
import numpy as np
import pytest

import gcm


def write_frame(path, contacts=0, format_name="gcm-frame", version=1):
    with h5py.File(path, "w") as file:
        attributes = {"format": format_name, "format_version": np.int32(version),
                      "step": np.int32(4), "relative_density": 0.5, "z_lower": 0.0,
                      "z_upper": 1e-3, "die_radius": 1e-3, "residual": np.inf, "law": "hertz",
                      "converged": np.uint8(1)}
        for name, value in attributes.items():
            file.attrs[name] = value
        file["particles/position"] = np.zeros((2, 3))
        file["particles/radius"] = np.full(2, 1e-4)
        file["particles/material"] = np.zeros(2, dtype=np.int32)
        for name in ("i", "j"):
            file[f"contacts/{name}"] = np.zeros(contacts, dtype=np.int32)
        for name in ("overlap", "nonlocal", "force", "radius"):
            file[f"contacts/{name}"] = np.zeros(contacts)


def test_a_frame_without_contacts_has_empty_arrays(tmp_path):
    write_frame(tmp_path / "frame.h5")
    frame = gcm.Frame(tmp_path / "frame.h5")
    assert frame.step == 4 and frame.attributes["residual"] == np.inf
    assert len(frame.contacts) == 0 and frame.contacts.force.shape == (0,)
    assert frame.contacts.table().empty
    assert len(frame.particles) == 2


@pytest.mark.parametrize("format_name, version, message", [
    ("gcm-run", 1, "attribute format: expected 'gcm-frame'"),
    ("gcm-frame", 2, "attribute format_version: expected 1, got 2"),
])
def test_another_format_is_refused_naming_the_attribute(tmp_path, format_name, version, message):
    write_frame(tmp_path / "frame.h5", format_name=format_name, version=version)
    with pytest.raises(gcm.FormatError, match=message):
        gcm.Frame(tmp_path / "frame.h5").attributes


def test_mismatched_shapes_name_the_dataset(tmp_path):
    write_frame(tmp_path / "frame.h5", contacts=3)
    with h5py.File(tmp_path / "frame.h5", "a") as file:
        del file["contacts/force"]
        file["contacts/force"] = np.zeros(2)
    with pytest.raises(gcm.FormatError, match=r"dataset contacts/force: expected shape \[3\]"):
        gcm.Frame(tmp_path / "frame.h5").contacts


def test_a_text_file_is_not_a_frame(tmp_path):
    (tmp_path / "frame.h5").write_text("not HDF5")
    with pytest.raises(gcm.FormatError, match="frame.h5: cannot open as HDF5"):
        gcm.Frame(tmp_path / "frame.h5").particles

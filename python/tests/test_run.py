"""gcm.open_run on a run made by gcm-simulate (conftest.py): the manifest, the frame
records and the frames' arrays agree with each other and with the bed that went in."""

import json
import shutil

import numpy as np
import pytest

import gcm
from conftest import REPOSITORY


@pytest.fixture(scope="module")
def run(run_path):
    return gcm.open_run(run_path)


def test_config_is_the_resolved_config_of_run_json(run, run_path):
    manifest = json.loads((run_path / "run.json").read_text())
    assert run.config == manifest["config"]
    assert run.config["law"]["type"] == "hertz"
    assert run.config["compaction"]["steps"] == 6
    assert run.config["bed"]["path"].endswith("data/example/bed.csv")
    assert run.status == "complete" and run.message == ""
    assert list(run.materials.columns) == ["young_modulus", "poisson_ratio"]
    assert run.materials.loc[0, "poisson_ratio"] == 0.35


def test_frame_records_are_a_table_by_step(run):
    frames = run.frames
    assert len(run) == 7 and run.steps == list(range(7))
    assert list(frames.index) == run.steps
    for column in ("relative_density", "z_lower", "z_upper", "upper_punch_force",
                   "lower_punch_force", "wall_force", "iterations", "residual", "converged",
                   "file", "checksum"):
        assert column in frames.columns, column
    assert frames["relative_density"].is_monotonic_increasing
    assert frames["relative_density"].iloc[-1] == pytest.approx(0.68)
    assert frames["converged"].iloc[1:].all()
    assert frames["upper_punch_force"].iloc[-1] > 0.0
    assert frames["residual"].dtype == float


def test_frame_zero_holds_the_imported_bed(run):
    bed = np.loadtxt(REPOSITORY / "data" / "example" / "bed.csv", delimiter=",", skiprows=1)
    particles = run.frame(0).particles
    assert len(particles) == 400
    assert particles.position.shape == (400, 3) and particles.position.dtype == np.float64
    np.testing.assert_array_equal(particles.position, bed[:, :3])
    np.testing.assert_array_equal(particles.radius, bed[:, 3])
    assert (particles.material == 0).all()
    assert list(particles.table().columns) == ["x", "y", "z", "radius", "material"]


def test_contacts_agree_with_the_records(run):
    last = run.frame(run.steps[-1])
    record = run.frames.loc[run.steps[-1]]
    contacts = last.contacts
    assert len(contacts) > 0
    pairs = ~contacts.is_wall
    assert (contacts.j[pairs] > contacts.i[pairs]).all()
    assert set(np.unique(contacts.j[contacts.is_wall])) <= {gcm.LOWER_PUNCH, gcm.UPPER_PUNCH,
                                                            gcm.DIE_WALL}
    assert (contacts.force >= 0).all() and (contacts.radius >= 0).all()
    assert (contacts.nonlocal_ == 0).all(), "Hertz: no nonlocal term"
    upper = contacts.force[contacts.j == gcm.UPPER_PUNCH].sum()
    assert upper == pytest.approx(record["upper_punch_force"], rel=1e-12)
    assert list(contacts.table().columns) == ["i", "j", "overlap", "nonlocal", "force", "radius"]
    attributes = last.attributes
    assert attributes["step"] == last.step == run.steps[-1]
    assert attributes["relative_density"] == record["relative_density"]
    assert attributes["law"] == "hertz" and attributes["converged"] is True
    assert attributes["die_radius"] == pytest.approx(0.00125)


def test_frames_iterate_in_step_order_and_match_their_checksums(run):
    frames = list(run)
    assert [frame.step for frame in frames] == run.steps
    assert all(frame.checksum_matches() for frame in frames)


def test_frames_are_read_only_when_asked_for(run_path, tmp_path):
    copy = tmp_path / "run"
    shutil.copytree(run_path, copy)
    (copy / "frames" / "frame-000003.h5").unlink()
    run = gcm.open_run(copy / "run.json")
    assert len(run) == 7
    assert len(run.frame(2).particles) == 400
    with pytest.raises(gcm.FormatError, match="frame-000003.h5: cannot open"):
        run.frame(3).particles


def test_unknown_step_and_foreign_manifest_are_refused(run, tmp_path):
    with pytest.raises(KeyError, match="no frame of step 99"):
        run.frame(99)
    (tmp_path / "run.json").write_text('{"format": "something-else", "format_version": 1}')
    with pytest.raises(gcm.FormatError, match="run.json: format: expected 'gcm-run'"):
        gcm.open_run(tmp_path)

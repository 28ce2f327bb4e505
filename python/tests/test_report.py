"""gcm.open_report on the report gcm-analyze made of the two test runs, and on the
committed reference report (converged fits with intervals)."""

import json
import math

import pandas as pd
import pytest

import gcm

STATUSES = {"converged", "singular", "too_few_points", "no_convergence", "invalid_input"}
LAWS = {"coordination", "neighbours", "pressure_punch", "pressure_wall", "alpha_pp"}


@pytest.fixture(scope="module")
def report(report_path):
    return gcm.open_report(report_path.parent)


def test_runs_are_one_row_each_in_command_line_order(report):
    runs = report.runs
    assert list(runs["label"]) == ["Hertz, nu = 0.35", "Hertz, nu = 0.45"]
    assert list(runs["run"]) == [0, 1]
    assert list(runs["status"]) == ["complete", "complete"]
    assert "jamming.threshold" in runs.columns


def test_frames_match_the_runs_they_came_from(report, runs_dir):
    frames = report.frames
    assert len(frames) == 14
    for column in ("step", "relative_density", "converged", "coordination.mean",
                   "coordination.bulk_particles", "pressure.punch", "forces.pp.mean",
                   "structure.crystal_fraction"):
        assert column in frames.columns, column
    assert not any(column.startswith("distributions") for column in frames.columns)
    for index, name in enumerate(("hertz-nu035", "hertz-nu045")):
        records = gcm.open_run(runs_dir / name).frames
        mine = frames[frames["run"] == index]
        assert list(mine["step"]) == list(records["step"])
        assert list(mine["relative_density"]) == list(records["relative_density"])
    assert frames["coordination.mean"].dtype == float


def test_every_law_has_a_status_and_parameters_only_when_fitted(report):
    fits = report.fits
    for run in (0, 1):
        assert set(fits[fits["run"] == run]["fit"]) == LAWS
    assert set(fits["status"]) <= STATUSES
    unfitted = fits[~fits["status"].isin({"converged", "singular"})]
    assert unfitted["parameter"].isna().all() and unfitted["value"].isna().all()


def test_reference_report_gives_values_and_intervals(reference_report_path):
    report = gcm.open_report(reference_report_path)
    coordination = report.law(0, "coordination")
    assert set(coordination["status"]) == {"converged"}
    assert list(coordination.index) == ["rho_c", "Z_c", "Z_0", "theta"]
    for name, row in coordination.iterrows():
        assert row["ci95_low"] <= row["value"] <= row["ci95_high"], name
        assert row["held"] in (True, False)
    assert report.law("Hertz, nu = 0.35", "coordination").equals(coordination)
    runs = report.runs
    assert runs.loc[0, "hertz_reference"] is None  # JSON null stays None in a text column
    frames = report.frames
    assert len(frames) == 80
    # JSON null is NaN in numeric columns (the mean of an empty network).
    assert math.isnan(frames.loc[0, "forces.pp.mean"])
    distributions = report.distribution_fits
    assert {"step", "distribution", "estimator", "status", "parameter", "value"} <= set(
        distributions.columns)
    assert set(distributions["estimator"]) == {"likelihood", "histogram"}


def test_ensembles_are_a_row_per_parameter(tmp_path):
    document = {"format": "gcm-report", "format_version": 1, "runs": [], "ensembles": [
        {"label": "Hertz, nu = 0.35", "runs": ["a", "b", "c"], "seeds": [1, 2, 3],
         "parameters": {"coordination": {"rho_c": {
             "realisations": 3, "held": 0, "mean": 0.61, "std_dev": 0.01, "min": 0.6,
             "max": 0.62, "mean_ci95": [0.585, 0.635], "prediction_ci95": [0.56, 0.66],
             "fit_ci95_half_width": None}}}}]}
    path = tmp_path / "report.json"
    path.write_text(json.dumps(document))
    table = gcm.open_report(path).ensembles
    assert list(table["parameter"]) == ["rho_c"]
    row = table.iloc[0]
    assert row["runs"] == 3 and row["realisations"] == 3
    assert row["prediction_ci95_low"] == 0.56 and row["prediction_ci95_high"] == 0.66
    assert pd.isna(row["fit_ci95_half_width"])


def test_a_report_without_ensembles_has_an_empty_table(report):
    assert report.ensembles.empty


def test_foreign_report_is_refused(tmp_path):
    (tmp_path / "report.json").write_text('{"format": "gcm-report", "format_version": 2}')
    with pytest.raises(gcm.FormatError, match="format_version: expected 1, got 2"):
        gcm.open_report(tmp_path)

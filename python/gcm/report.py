"""report.json of gcm-analyze as pandas DataFrames (docs/report-format.md, format
"gcm-report" version 1).

Column names are the report's JSON paths joined by dots ("coordination.mean",
"pressure.punch", "forces.pp.mean"); arrays (histograms, pmf, sensitivity tables) are left
out of the tables and stay in Report.raw. JSON null (a number that does not exist) is NaN
in numeric columns.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .errors import FormatError, read_json_document

FORMAT = "gcm-report"
FORMAT_VERSION = 1

# The per-run keys that are objects or arrays of their own tables, not run columns.
_RUN_NESTED = ("materials", "jamming", "frames", "fits")
_FIT_COLUMNS = ("model", "method", "status", "message", "points", "dof", "r2", "reduced_chi2",
                "aic", "log_likelihood", "iterations", "seconds")


def open_report(path) -> "Report":
    """Opens report.json, or the directory gcm-analyze wrote it into. Raises FormatError
    for a file that is not gcm-report version 1."""
    return Report(path)


def _flatten(value: dict, prefix: str = "", skip: tuple = ()) -> dict:
    """Scalars of nested objects under dotted keys; arrays and `skip` keys left out."""
    flat = {}
    for key, item in value.items():
        if key in skip:
            continue
        name = prefix + key
        if isinstance(item, dict):
            flat.update(_flatten(item, name + "."))
        elif not isinstance(item, list):
            flat[name] = item
    return flat


def _fit_rows(fit: dict, identity: dict) -> list[dict]:
    """One row per parameter of a FIT; a single row without a parameter when the fit has
    none (a status other than converged or singular), so that every fit shows its status."""
    common = dict(identity)
    common.update({key: fit.get(key) for key in _FIT_COLUMNS})
    parameters = fit.get("parameters") or {}
    if not parameters:
        return [dict(common, parameter=None, value=None, stderr=None, ci95_low=None,
                     ci95_high=None, ci95_percent=None, held=None)]
    rows = []
    for name, parameter in parameters.items():
        interval = parameter.get("ci95") or [None, None]
        rows.append(dict(common, parameter=name, value=parameter.get("value"),
                         stderr=parameter.get("stderr"), ci95_low=interval[0],
                         ci95_high=interval[1], ci95_percent=parameter.get("ci95_percent"),
                         held=parameter.get("held")))
    return rows


def _table(rows: list[dict]) -> pd.DataFrame:
    table = pd.DataFrame(rows)
    # None in a column of numbers is a missing number: NaN, so that arithmetic works.
    for column in table.columns:
        values = [value for value in table[column] if value is not None]
        if table[column].dtype == object and values and all(
                isinstance(value, (int, float)) and not isinstance(value, bool)
                for value in values):
            table[column] = pd.to_numeric(table[column])
    return table


class Report:
    """A gcm-analyze report: runs, frames, law fits and distribution fits as tables."""

    def __init__(self, path):
        path = Path(path)
        self.path = path / "report.json" if path.is_dir() else path
        raw = read_json_document(self.path, FORMAT, FORMAT_VERSION)
        if not isinstance(raw.get("runs"), list):
            raise FormatError(f"{self.path}: runs: missing or not an array")
        self.raw = raw

    def __repr__(self) -> str:
        return f"gcm.Report({str(self.path)!r}, {len(self.raw['runs'])} runs)"

    @property
    def parameters(self) -> dict:
        """The analysis options (eps_tol, gap_radii, ...)."""
        return self.raw.get("parameters", {})

    def _runs(self):
        for index, run in enumerate(self.raw["runs"]):
            yield {"run": index, "path": run.get("path"), "label": run.get("label")}, run

    @property
    def runs(self) -> pd.DataFrame:
        """One row per run, in the report's order: path, label, role, law, poisson_ratio,
        young_modulus, status, message, frames_analysed, ..., jamming.threshold, ...."""
        rows = []
        for identity, run in self._runs():
            row = dict(identity)
            row.update(_flatten(run, skip=_RUN_NESTED))
            row.update(_flatten(run.get("jamming", {}), "jamming."))
            rows.append(row)
        return _table(rows)

    @property
    def frames(self) -> pd.DataFrame:
        """One row per frame of every run (run, path, label, then the FRAME's scalars:
        step, relative_density, converged, coordination.mean, pressure.punch,
        forces.pp.mean, structure.crystal_fraction, ...). Distribution fits are in
        distribution_fits."""
        rows = []
        for identity, run in self._runs():
            for frame in run.get("frames", []):
                row = dict(identity)
                row.update(_flatten(frame, skip=("distributions",)))
                rows.append(row)
        return _table(rows)

    @property
    def fits(self) -> pd.DataFrame:
        """The laws of every run (coordination, neighbours, pressure_punch, pressure_wall,
        alpha_pp): one row per parameter with value, stderr, ci95_low, ci95_high,
        ci95_percent, held, and the fit's status, message, r2, dof, ...; a fit without
        parameters (not converged) is one row with parameter None. Read parameters only
        where status is 'converged'."""
        rows = []
        for identity, run in self._runs():
            for name, fit in run.get("fits", {}).items():
                rows.extend(_fit_rows(fit, dict(identity, fit=name)))
        return _table(rows)

    @property
    def distribution_fits(self) -> pd.DataFrame:
        """The force and contact-radius distribution fits of every frame, like fits, with
        step, distribution (pp_force, ..., pw_radius) and estimator (likelihood or
        histogram)."""
        rows = []
        for identity, run in self._runs():
            for frame in run.get("frames", []):
                for name, distribution in frame.get("distributions", {}).items():
                    for estimator in ("likelihood", "histogram"):
                        if estimator in distribution:
                            where = dict(identity, step=frame.get("step"), distribution=name,
                                         estimator=estimator)
                            rows.extend(_fit_rows(distribution[estimator], where))
        return _table(rows)

    @property
    def ensembles(self) -> pd.DataFrame:
        """The realisations of each protocol over bed seeds (report.json "ensembles"): one
        row per ensemble and parameter with ensemble (its index), label, fit, parameter,
        realisations, held, mean, std_dev, min, max, mean_ci95_low/high,
        prediction_ci95_low/high (one more realisation) and fit_ci95_half_width. Empty
        when the report has none (also reports written before ensembles existed)."""
        rows = []
        for index, ensemble in enumerate(self.raw.get("ensembles", [])):
            for fit, parameters in ensemble.get("parameters", {}).items():
                for name, spread in parameters.items():
                    row = {"ensemble": index, "label": ensemble.get("label"), "fit": fit,
                           "parameter": name, "runs": len(ensemble.get("runs", []))}
                    for key, value in spread.items():
                        if isinstance(value, list):
                            row[key + "_low"], row[key + "_high"] = (value + [None, None])[:2]
                        else:
                            row[key] = value
                    rows.append(row)
        return _table(rows)

    def law(self, run: int | str, fit: str) -> pd.DataFrame:
        """The parameters of one law of one run (by index or label), indexed by name."""
        table = self.fits
        selected = table[(table["run"] == run) if isinstance(run, int) else (table["label"] == run)]
        selected = selected[selected["fit"] == fit]
        if selected.empty:
            raise KeyError(f"{self.path}: no fit '{fit}' for run {run!r}")
        return selected.set_index("parameter")

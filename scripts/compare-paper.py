#!/usr/bin/env python3
# Compares a gcm-analyze report with the paper's tables and findings (Gonzalez & Cuitino;
# the numbers in data/paper/tables.json, their sources in data/paper/README.md):
#
#   scripts/compare-paper.py REPORT_JSON TABLES_JSON [--title T] [--preamble FILE] [--out FILE]
#
# Writes Markdown (stdout, or FILE, replaced atomically):
#   * every row of the paper's coordination and pressure tables: the paper's value and 95 %
#     half-width beside gcm's (from the report's fits; where the run is one of an ensemble
#     over bed seeds, the ensemble mean and the 95 % prediction half-width of one
#     realisation), the difference, and the difference
#     in units of the combined half-widths, z = (gcm - paper) / sqrt(a^2 + b^2); |z| > 2 is
#     flagged. Runs are matched to the paper's rows by the report's law and poisson_ratio,
#     never by name; a missing run, fit or parameter is listed as missing.
#   * "Qualitative findings": each finding of the paper, checked with the report's numbers
#     that decide it, and a verdict: agrees / disagrees / cannot be checked from this report
#     (needs: ...). The criteria are printed with each finding.
#
# --title T        the first heading (default below)
# --preamble FILE  Markdown inserted under the title as it is (e.g. what the runs are)
#
# The report's layout is docs/report-format.md. Its structure (format, format_version,
# runs with path, law, poisson_ratio, frames, fits) is required; everything inside the fits
# and frames is optional and reported as missing when absent. The output depends only on
# the two files (no timestamps, no paths): the same input gives the same bytes.
#
# Python 3 standard library only. Exit status: 0 written, 1 the output could not be
# written, 2 bad usage or a missing / malformed input file or key (message on stderr).
import argparse
import json
import math
import os
import sys
import tempfile

PROG = "compare-paper"
DEFAULT_TITLE = "gcm against the paper (Gonzalez & Cuitino): fitted laws and findings"

# Criteria of the qualitative checks, chosen here (the paper gives no number for them);
# printed with each finding.
HIGH_DENSITY = 0.75          # "high density": relative density at or above this
SAME_DENSITY = 1e-6          # two frames are at the same density within this
EPS_TOL_SPREAD = 0.01        # "insensitive": max - min of Z-bar over eps_tol <= 1 % of Z-bar
RATIO_CONSTANT = 0.25        # "almost constant": (max - min) / mean of PW/PP <= 25 %
Z_LIMIT = 2.0                # |z| above this is flagged / significant
NORMAL_Q = 1.959964          # 95 % two-sided normal quantile (weighted means of frame fits)
UNITS = {"1": 1.0, "MPa": 1e-6}   # report value (SI) x factor = the paper's unit

AGREES = "agrees"
DISAGREES = "disagrees"
CANNOT = "cannot be checked from this report"


class InputError(Exception):
    pass


# ----------------------------------------------------------------------------- input

def load_json(path, what):
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except FileNotFoundError:
        raise InputError(f"{what} {path}: no such file")
    except IsADirectoryError:
        raise InputError(f"{what} {path}: is a directory, not a JSON file")
    except UnicodeDecodeError as error:
        raise InputError(f"{what} {path}: not UTF-8 text ({error})")
    except json.JSONDecodeError as error:
        raise InputError(f"{what} {path}: malformed JSON: {error.msg} at line {error.lineno} "
                         f"column {error.colno}")
    except OSError as error:
        raise InputError(f"{what} {path}: {error.strerror}")


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def need(obj, key, where, kind, source):
    """obj[key], which must exist and be of `kind` ("object", "array", "string", "number",
    "integer"); `where` is the JSON path of obj for the message."""
    path = f"{where}.{key}" if where else key
    if not isinstance(obj, dict):
        raise InputError(f"{source}: {where or 'top level'}: expected an object")
    if key not in obj:
        raise InputError(f"{source}: {path}: missing key")
    value = obj[key]
    ok = {"object": isinstance(value, dict), "array": isinstance(value, list),
          "string": isinstance(value, str), "number": is_number(value),
          "integer": isinstance(value, int) and not isinstance(value, bool)}[kind]
    if not ok:
        raise InputError(f"{source}: {path}: expected {kind}, got {json.dumps(value)[:60]}")
    return value


def validate_report(report, source):
    if not isinstance(report, dict):
        raise InputError(f"{source}: top level: expected an object")
    fmt_ = need(report, "format", "", "string", source)
    if fmt_ != "gcm-report":
        raise InputError(f"{source}: format: expected \"gcm-report\", got \"{fmt_}\"")
    version = need(report, "format_version", "", "integer", source)
    if version != 1:
        raise InputError(f"{source}: format_version: expected 1, got {version}")
    need(report, "parameters", "", "object", source)
    runs = need(report, "runs", "", "array", source)
    for i, run in enumerate(runs):
        where = f"runs[{i}]"
        need(run, "path", where, "string", source)
        law = need(run, "law", where, "string", source)
        if law not in ("hertz", "nonlocal"):
            raise InputError(f"{source}: {where}.law: expected \"hertz\" or \"nonlocal\", "
                             f"got \"{law}\"")
        need(run, "poisson_ratio", where, "number", source)
        need(run, "fits", where, "object", source)
        for j, frame in enumerate(need(run, "frames", where, "array", source)):
            need(frame, "relative_density", f"{where}.frames[{j}]", "number", source)
    # Reports before the ensembles were added have none; the key is optional.
    for i, ensemble in enumerate(report.get("ensembles", [])):
        where = f"ensembles[{i}]"
        need(ensemble, "runs", where, "array", source)
        need(ensemble, "parameters", where, "object", source)


def validate_tables(tables, source):
    if not isinstance(tables, dict):
        raise InputError(f"{source}: top level: expected an object")
    fmt_ = need(tables, "format", "", "string", source)
    if fmt_ != "gcm-paper-tables":
        raise InputError(f"{source}: format: expected \"gcm-paper-tables\", got \"{fmt_}\"")
    need(tables, "format_version", "", "integer", source)
    system = need(tables, "system", "", "object", source)
    need(system, "particles", "system", "integer", source)
    need(system, "eps_tol", "system", "number", source)
    need(system, "gap_radii", "system", "number", source)
    for i, table in enumerate(need(tables, "tables", "", "array", source)):
        where = f"tables[{i}]"
        for key in ("id", "title", "source"):
            need(table, key, where, "string", source)
        for j, row in enumerate(need(table, "rows", where, "array", source)):
            rwhere = f"{where}.rows[{j}]"
            need(row, "label", rwhere, "string", source)
            system = need(row, "system", rwhere, "object", source)
            need(system, "poisson_ratio", f"{rwhere}.system", "number", source)
            for k, par in enumerate(need(row, "parameters", rwhere, "array", source)):
                pwhere = f"{rwhere}.parameters[{k}]"
                need(par, "name", pwhere, "string", source)
                need(par, "value", pwhere, "number", source)
                unit = need(par, "unit", pwhere, "string", source)
                if unit not in UNITS:
                    raise InputError(f"{source}: {pwhere}.unit: expected one of "
                                     f"{sorted(UNITS)}, got \"{unit}\"")
                law = par.get("law", system.get("law"))
                if law not in ("hertz", "nonlocal"):
                    raise InputError(f"{source}: {pwhere}: no law (\"law\" here or in the "
                                     f"row's system)")
                if "fit" not in par and "run_key" not in par:
                    raise InputError(f"{source}: {pwhere}: needs \"fit\" or \"run_key\"")
                ci = need(par, "ci95", pwhere, "object", source)
                kind = need(ci, "kind", f"{pwhere}.ci95", "string", source)
                if kind == "relative_percent":
                    need(ci, "value", f"{pwhere}.ci95", "number", source)
                elif kind not in ("not_stated", "none"):
                    raise InputError(f"{source}: {pwhere}.ci95.kind: expected "
                                     f"relative_percent, not_stated or none, got \"{kind}\"")
    for i, finding in enumerate(need(tables, "findings", "", "array", source)):
        for key in ("id", "statement", "source"):
            need(finding, key, f"findings[{i}]", "string", source)
        need(finding, "numbers", f"findings[{i}]", "object", source)


# ----------------------------------------------------------------------------- formatting

def fmt(x, sig=4):
    """x with `sig` significant digits, fixed notation in the usual range."""
    if x is None:
        return "—"
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return str(x)
    magnitude = math.floor(math.log10(abs(x)))
    if magnitude >= 7 or magnitude < -4:
        return f"{x:.{sig - 1}e}"
    return f"{x:.{max(0, sig - 1 - magnitude)}f}"


def fmt_signed(x, sig=4):
    text = fmt(x, sig)
    return text if text.startswith("-") or text in ("0", "—") else "+" + text


def fmt_z(z):
    return "—" if z is None else f"{z:+.2f}"


def pct(x, digits):
    """A fraction as a percentage with a space: 0.0123 -> "1.23 %"."""
    return f"{100 * x:.{digits}f} %"


def fmt_percent(x):
    return "—" if x is None else f"{x:.1f} %"


def cell(text):
    return text.replace("|", "\\|").replace("\n", " ")


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return lines


# ----------------------------------------------------------------------------- report access

def runs_of(report, law, nu):
    return [run for run in report["runs"]
            if run["law"] == law and abs(run["poisson_ratio"] - nu) <= 5e-4]


def law_label(law, nu):
    return f"{'Hertz' if law == 'hertz' else 'nonlocal'}, nu = {nu:g}"


def run_name(run):
    return run["path"]


def ensemble_of(report, run):
    """The ensemble (realisations over bed seeds) that `run` belongs to, or None."""
    for ensemble in report.get("ensembles", []):
        if run["path"] in ensemble["runs"]:
            return ensemble
    return None


def ensemble_spread(ensemble, fit_name, name):
    """(mean, 95 % prediction half-width of one realisation, n, median fit half-width) of a
    parameter over the realisations, or None when fewer than two realisations gave it."""
    spread = ensemble["parameters"].get(fit_name, {}).get(name)
    if not isinstance(spread, dict) or spread.get("realisations", 0) < 2:
        return None
    interval = spread.get("prediction_ci95")
    if not (isinstance(interval, list) and len(interval) == 2 and is_number(interval[0])
            and is_number(interval[1]) and is_number(spread.get("mean"))):
        return None
    fit_hw = spread.get("fit_ci95_half_width")
    return (spread["mean"], (interval[1] - interval[0]) / 2, spread["realisations"],
            fit_hw if is_number(fit_hw) else None)


def half_width(par):
    """The 95 % half-width of a report parameter, 0 when held, None when unknown."""
    if par.get("held") is True:
        return 0.0
    ci = par.get("ci95")
    if (isinstance(ci, list) and len(ci) == 2 and is_number(ci[0]) and is_number(ci[1])):
        return (ci[1] - ci[0]) / 2
    return None


def fit_parameter(run, fit_name, name):
    """(parameter dict, None) or (None, why it is missing)."""
    fits = run["fits"]
    if fit_name not in fits or not isinstance(fits[fit_name], dict):
        return None, f"no fit '{fit_name}' in run {run_name(run)}"
    fit = fits[fit_name]
    status = fit.get("status")
    if status not in ("converged", "singular"):
        message = str(fit.get("message", ""))
        if len(message) > 90:
            message = message[:87] + "..."
        return None, f"fit '{fit_name}' of {run_name(run)}: status {status}: {message}"
    params = fit.get("parameters")
    if not isinstance(params, dict) or name not in params or not isinstance(params[name], dict):
        return None, f"no parameter '{name}' in fit '{fit_name}' of {run_name(run)}"
    par = params[name]
    if not is_number(par.get("value")):
        return None, f"parameter '{name}' of fit '{fit_name}' of {run_name(run)} has no value"
    return par, None


def frames_sorted(run):
    return sorted(run["frames"], key=lambda f: f["relative_density"])


def jammed_frames(run):
    """The report's jammed window (converged frames), in increasing density."""
    jamming = run.get("jamming")
    frames = [f for f in frames_sorted(run) if f.get("converged", True) is not False]
    if isinstance(jamming, dict) and isinstance(jamming.get("steps"), list):
        steps = set(jamming["steps"])
        return [f for f in frames if f.get("step") in steps]
    return [f for f in frames
            if is_number(get(f, "coordination", "mean")) and get(f, "coordination", "mean") > 0]


def get(obj, *keys):
    for key in keys:
        if isinstance(obj, dict) and key in obj:
            obj = obj[key]
        elif isinstance(obj, list) and isinstance(key, int) and 0 <= key < len(obj):
            obj = obj[key]
        else:
            return None
    return obj


def dist_parameter(frame, dist, name):
    """(value, half-width or None) of a distribution's likelihood fit, or None."""
    fit = get(frame, "distributions", dist, "likelihood")
    if not isinstance(fit, dict) or fit.get("status") != "converged":
        return None
    par = get(fit, "parameters", name)
    if not isinstance(par, dict) or not is_number(par.get("value")):
        return None
    return par["value"], half_width(par)


def weighted_mean(pairs):
    """Inverse-variance weighted mean of (value, half-width) pairs, and its 95 % half-width
    (frames taken as independent). Pairs without a positive half-width are skipped."""
    usable = [(v, h) for v, h in pairs if h is not None and h > 0]
    if not usable:
        return None, None
    weights = [1 / (h / NORMAL_Q) ** 2 for _, h in usable]
    total = sum(weights)
    mean = sum(w * v for w, (v, _) in zip(weights, usable)) / total
    return mean, NORMAL_Q / math.sqrt(total)


def spearman(xs, ys):
    n = len(xs)
    if n < 3:
        return None

    def ranks(values):
        order = sorted(range(n), key=lambda i: values[i])
        result = [0.0] * n
        i = 0
        while i < n:
            j = i
            while j + 1 < n and values[order[j + 1]] == values[order[i]]:
                j += 1
            for k in range(i, j + 1):
                result[order[k]] = (i + j) / 2
            i = j + 1
        return result

    rx, ry = ranks(xs), ranks(ys)
    mx, my = sum(rx) / n, sum(ry) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return None if sxx == 0 or syy == 0 else sxy / math.sqrt(sxx * syy)


# ----------------------------------------------------------------------------- tables

def paper_half_width(par):
    ci = par["ci95"]
    if ci["kind"] == "relative_percent":
        return ci["value"] / 100 * abs(par["value"])
    return None


def paper_cell(par):
    value, ci = par["value"], par["ci95"]
    if ci["kind"] == "relative_percent":
        return f"{fmt(value)} ± {fmt(paper_half_width(par), 2)} (±{ci['value']:g} %)"
    if ci["kind"] == "none":
        return f"{fmt(value)} (formula, no interval)"
    return f"{fmt(value)} (no interval stated)"


def compare_tables(report, tables):
    out = []
    flagged_all, with_z = [], 0
    for tab in tables["tables"]:
        out += [f"### {tab['title']}", "", f"Source: {tab['source']}", ""]
        rows, flagged, missing, compared, total = [], [], [], 0, 0
        notes = []
        ensembles_used = False
        for row in tab["rows"]:
            system = row["system"]
            nu = system["poisson_ratio"]
            for par in row["parameters"]:
                total += 1
                law = par.get("law", system.get("law"))
                name = par["name"]
                scale = UNITS[par["unit"]]
                matches = runs_of(report, law, nu)
                label = f"{row['label']}"
                if not matches:
                    why = f"missing: no {law} run with nu = {nu:g} in the report"
                    rows.append([label, name, "—", paper_cell(par), why, "—", "—", ""])
                    missing.append(f"{row['label']} {name}")
                    continue
                run = matches[0]
                run_cell = run_name(run)
                if len(matches) > 1:
                    run_cell += " (also matched: " + ", ".join(run_name(r) for r in matches[1:]) + ")"
                if "run_key" in par:
                    value = run.get(par["run_key"])
                    if not is_number(value):
                        why = f"missing: no '{par['run_key']}' in run {run_name(run)}"
                        rows.append([label, name, run_cell, paper_cell(par), why, "—", "—", ""])
                        missing.append(f"{row['label']} {name}")
                        continue
                    value *= scale
                    gcm_hw = 0.0
                    gcm_text = f"{fmt(value)} (formula)"
                elif ensemble_of(report, run) and ensemble_spread(ensemble_of(report, run),
                                                                  par["fit"], name):
                    # The paper's run is one realisation: gcm's side is the ensemble mean and
                    # the 95 % prediction interval of one realisation, which holds the path.
                    ensemble = ensemble_of(report, run)
                    mean, hw, n, fit_hw = ensemble_spread(ensemble, par["fit"], name)
                    value, gcm_hw = mean * scale, hw * scale
                    seeds = ensemble.get("seeds") or ensemble["runs"]
                    run_cell = f"ensemble of {n} (seeds {', '.join(str(x) for x in seeds)})"
                    fit_text = "" if fit_hw is None else f"; one fit ± {fmt(fit_hw * scale, 2)}"
                    gcm_text = (f"{fmt(value)} ± {fmt(gcm_hw, 2)} (one realisation of {n}"
                                f"{fit_text})")
                    ensembles_used = True
                else:
                    rpar, why = fit_parameter(run, par["fit"], name)
                    if rpar is None:
                        rows.append([label, name, run_cell, paper_cell(par), "missing: " + why,
                                     "—", "—", ""])
                        missing.append(f"{row['label']} {name}")
                        continue
                    value = rpar["value"] * scale
                    gcm_hw = half_width(rpar)
                    if gcm_hw is not None:
                        gcm_hw *= scale
                    if rpar.get("held") is True:
                        gcm_text = f"{fmt(value)} (held)"
                    elif gcm_hw is None:
                        gcm_text = f"{fmt(value)} (no interval)"
                    else:
                        pct = 100 * gcm_hw / abs(value) if value else None
                        gcm_text = f"{fmt(value)} ± {fmt(gcm_hw, 2)} (±{fmt_percent(pct)})"
                    if name in ("K_NL", "beta_NL"):
                        kh, _ = fit_parameter(run, par["fit"], "K_H")
                        if kh is not None and kh.get("held") is not True:
                            note = (f"{run_name(run)}: K_H, beta_H of '{par['fit']}' were fitted "
                                    f"free (no Hertz run of nu = {nu:g}), not taken from the "
                                    f"Hertz fit as in the paper: K_NL, beta_NL are not like "
                                    f"for like")
                            if note not in notes:
                                notes.append(note)
                compared += 1
                diff = value - par["value"]
                paper_hw = paper_half_width(par) or 0.0
                if gcm_hw is None or (paper_hw == 0 and gcm_hw == 0):
                    z = None
                else:
                    z = diff / math.hypot(paper_hw, gcm_hw)
                    with_z += 1
                flag = ""
                if z is not None and abs(z) > Z_LIMIT:
                    flag = "**|z| > 2**"
                    flagged.append(f"{row['label']} {name} (z = {fmt_z(z)})")
                rows.append([label, name, run_cell, paper_cell(par), gcm_text,
                             fmt_signed(diff), fmt_z(z), flag])
        out += table(["Paper row", "Parameter", "gcm run", "Paper (95 %)", "gcm (95 %)",
                      "gcm − paper", "z", "flag"], rows)
        out += ["", f"Compared {compared} of {total} parameters; |z| > 2: {len(flagged)}"
                + (f" ({'; '.join(flagged)})" if flagged else "") + "; missing: "
                + (", ".join(missing) if missing else "none") + "."]
        if any(p["ci95"]["kind"] == "not_stated" for r in tab["rows"] for p in r["parameters"]):
            out += ["", "The paper states no interval for rho_c: its z uses gcm's half-width "
                    "alone."]
        if any(p["ci95"]["kind"] == "none" for r in tab["rows"] for p in r["parameters"]):
            out += ["", "E/(2 pi (1-nu^2)) is a formula on both sides (the report's "
                    "hertz_stiffness_estimate); the paper prints 1269 for 1269.6 (truncated) "
                    "and 1397 for 1396.97: no z."]
        if ensembles_used:
            out += ["", "Where the report has realisations of a protocol over bed seeds "
                    "(report.json `ensembles`), gcm's value is their mean and its half-width the "
                    "95 % prediction interval of one realisation, t s sqrt(1 + 1/n): the paper's "
                    "run is one realisation, and the spread over seeds holds the path that one "
                    "fit's interval does not."]
        for note in notes:
            out += ["", "Note: " + note + "."]
        out.append("")
        flagged_all += flagged
    return out, flagged_all, with_z


# ----------------------------------------------------------------------------- findings

class Result:
    def __init__(self):
        self.parts = []      # (verdict, label, needs) per sub-check
        self.lines = []

    def part(self, verdict, label, needs=""):
        self.parts.append((verdict, label, needs))

    def verdict(self):
        verdicts = [v for v, _, _ in self.parts]
        needs = list(dict.fromkeys(n for v, _, n in self.parts if v == CANNOT and n))
        if not verdicts:
            return f"{CANNOT} (needs: the runs this finding is about)"
        if DISAGREES in verdicts:
            labels = [label for v, label, _ in self.parts if v == DISAGREES]
            return f"{DISAGREES} ({len(labels)} of {len(verdicts)} checks: {', '.join(labels)})"
        if all(v == AGREES for v in verdicts):
            return f"{AGREES} ({len(verdicts)} of {len(verdicts)} checks)"
        if AGREES in verdicts:
            return f"{AGREES} where checked; the rest {CANNOT} (needs: {'; '.join(needs)})"
        return f"{CANNOT} (needs: {'; '.join(needs)})"


def overlap_check(value, hw, target, tol):
    """agrees when the gcm interval reaches the paper's number within its precision."""
    if value is None:
        return CANNOT
    reach = (hw or 0.0) + tol
    return AGREES if abs(value - target) <= reach else DISAGREES


def all_runs(report):
    return sorted(report["runs"], key=lambda r: (r["law"], r["poisson_ratio"], r["path"]))


def needs_runs(result, report, laws):
    runs = [r for r in all_runs(report) if r["law"] in laws]
    if not runs:
        result.part(CANNOT, "runs", f"{' or '.join(laws)} runs")
    return runs


def finding_number(finding, key):
    """The finding's number `key` from tables.json, or InputError naming what is missing."""
    value = finding["numbers"].get(key)
    if not is_number(value):
        raise InputError(f"tables: findings[{finding['id']}].numbers.{key}: missing key")
    return value


def check_crossover(report, finding):
    res = Result()
    expected = finding["numbers"].get("nonlocal_vs_hertz")
    if not isinstance(expected, dict):
        raise InputError("tables: findings[coordination_crossover].numbers.nonlocal_vs_hertz: "
                         "missing key")
    res.lines.append(f"Criterion: at every density >= {HIGH_DENSITY} where both runs of the "
                     "same nu have a converged frame, d = Z̄(nonlocal) − Z̄(Hertz); the mean of "
                     "d over those densities must have the paper's sign and differ from 0 by "
                     f"more than {Z_LIMIT:g} standard errors (SE of each Z̄ = sqrt(Var/n) over "
                     "the bulk, frames taken as independent); within 2 SE the report cannot "
                     "decide.")
    rows = []
    for nu_text, direction in sorted(expected.items()):
        nu = float(nu_text)
        hertz, nonlocal_ = runs_of(report, "hertz", nu), runs_of(report, "nonlocal", nu)
        if not hertz or not nonlocal_:
            res.part(CANNOT, f"nu = {nu:g}", f"a Hertz and a nonlocal run with nu = {nu:g}")
            rows.append([f"{nu:g}", direction, "—", "—", "—", "—", "missing run(s)"])
            continue
        h_frames = {f["relative_density"]: f for f in jammed_frames(hertz[0])}
        diffs, variances, dens = [], [], []
        for frame in jammed_frames(nonlocal_[0]):
            rho = frame["relative_density"]
            if rho < HIGH_DENSITY:
                continue
            match = [hf for r, hf in h_frames.items() if abs(r - rho) <= SAME_DENSITY]
            if not match:
                continue
            stats = []
            for f in (match[0], frame):
                c = f.get("coordination") or {}
                if not (is_number(c.get("mean")) and is_number(c.get("variance"))
                        and is_number(c.get("bulk_particles")) and c["bulk_particles"] > 0):
                    break
                stats.append((c["mean"], c["variance"] / c["bulk_particles"]))
            if len(stats) != 2:
                continue
            diffs.append(stats[1][0] - stats[0][0])
            variances.append(stats[0][1] + stats[1][1])
            dens.append(rho)
        if not diffs:
            res.part(CANNOT, f"nu = {nu:g}", f"frames of both nu = {nu:g} runs at the same densities >= "
                             f"{HIGH_DENSITY}")
            rows.append([f"{nu:g}", direction, "0", "—", "—", "—", "no matched frames"])
            continue
        mean = sum(diffs) / len(diffs)
        se = math.sqrt(sum(variances)) / len(diffs)
        z = mean / se if se > 0 else None
        sign = "below" if mean < 0 else "above"
        if z is None or abs(z) <= Z_LIMIT:
            res.part(CANNOT, f"nu = {nu:g}", f"a smaller statistical error at nu = {nu:g} (more bulk particles: "
                             f"the mean difference is within {Z_LIMIT:g} SE)")
            verdict = CANNOT
        else:
            verdict = AGREES if sign == direction else DISAGREES
            res.part(verdict, f"nu = {nu:g}")
        per_frame = ", ".join(f"{r:.3f}: {fmt_signed(d, 3)}" for r, d in zip(dens, diffs))
        rows.append([f"{nu:g}", direction, str(len(diffs)), per_frame,
                     f"{fmt_signed(mean, 3)} ± {fmt(se, 2)}", fmt_z(z), verdict])
    res.lines += [""] + table(["nu", "paper: nonlocal vs Hertz", "densities", "d at each rho",
                               "mean d ± SE", "z", "verdict"], rows)
    return res


def check_eps_tol(report, finding):
    res = Result()
    res.lines.append(f"Criterion: at every jammed frame with rho >= {HIGH_DENSITY}, the spread "
                     "(max − min) of Z̄ over the report's eps_tol sensitivity values is at most "
                     f"{pct(EPS_TOL_SPREAD, 0)} of Z̄. The spread at the first jammed frame is shown "
                     "for the paper's \"barely sensitive at small densities\" (no number given, "
                     "no verdict).")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        spreads = []
        for frame in jammed_frames(run):
            entries = get(frame, "coordination", "sensitivity", "eps_tol")
            if not isinstance(entries, list):
                continue
            means = [e.get("mean") for e in entries if isinstance(e, dict)]
            means = [m for m in means if is_number(m)]
            if len(means) < 2 or not max(means) > 0:
                continue
            eps = sorted(e.get("eps_tol") for e in entries
                         if isinstance(e, dict) and is_number(e.get("eps_tol")))
            spreads.append((frame["relative_density"], (max(means) - min(means))
                            / (sum(means) / len(means)), eps))
        high = [s for s in spreads if s[0] >= HIGH_DENSITY]
        if not high:
            res.part(CANNOT, run_name(run), "Z̄ at several eps_tol (coordination.sensitivity.eps_tol) at "
                             f"densities >= {HIGH_DENSITY}")
            rows.append([run_name(run), "—", "—", "—", CANNOT])
            continue
        worst = max(high, key=lambda s: s[1])
        verdict = AGREES if worst[1] <= EPS_TOL_SPREAD else DISAGREES
        res.part(verdict, run_name(run))
        eps_text = ", ".join(f"{e:g}" for e in worst[2])
        rows.append([run_name(run), eps_text,
                     f"{pct(worst[1], 2)} at rho {worst[0]:.3f} ({len(high)} frames)",
                     f"{pct(spreads[0][1], 1)} at rho {spreads[0][0]:.3f}", verdict])
    res.lines += [""] + table(["run", "eps_tol values", "largest spread, rho >= "
                               f"{HIGH_DENSITY}", "spread at first jammed frame", "verdict"],
                              rows)
    return res


def check_wall_effect(report, finding):
    res = Result()
    gap_ref = report["parameters"].get("gap_radii")
    res.lines.append("Criterion: over the jammed frames, d(Gap) = Z̄(Gap) − Z̄(largest Gap) from "
                     "the report's Gap sensitivity; the bulk at the largest Gap is a subset of "
                     "the bulk at a smaller one, so SE(d) = sqrt(Var (1/n_large − 1/n_small)) "
                     "with Var the report's variance of Z (at its own Gap), frames taken as "
                     "independent. Decisive: every Gap above 2R and below the largest must "
                     f"give a mean d within {Z_LIMIT:g} SE of 0 (the boundary effect does not "
                     "reach centres more than two radii from a wall); Gap = R and 2R are "
                     "shown, not judged.")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        per_gap = {}
        largest = None
        for frame in jammed_frames(run):
            entries = get(frame, "coordination", "sensitivity", "gap_radii")
            var = get(frame, "coordination", "variance")
            if not isinstance(entries, list) or not is_number(var):
                continue
            entries = [e for e in entries if isinstance(e, dict) and is_number(e.get("gap_radii"))
                       and is_number(e.get("mean")) and is_number(e.get("bulk_particles"))
                       and e["bulk_particles"] > 0]
            if len(entries) < 2:
                continue
            ref = max(entries, key=lambda e: e["gap_radii"])
            largest = ref["gap_radii"]
            for e in entries:
                if e is ref:
                    continue
                inv = max(0.0, 1 / ref["bulk_particles"] - 1 / e["bulk_particles"])
                per_gap.setdefault(e["gap_radii"], []).append((e["mean"] - ref["mean"], var * inv))
        if not per_gap:
            res.part(CANNOT, run_name(run), "Z̄ at several Gap values (coordination.sensitivity.gap_radii)")
            rows.append([run_name(run), "—", "—", "—", "—", CANNOT])
            continue
        decisive = [g for g in per_gap if 2 < g < largest]
        if not decisive:
            res.part(CANNOT, run_name(run), "Z̄ at a Gap between 2R and the largest Gap")
        for gap in sorted(per_gap):
            values = per_gap[gap]
            mean = sum(d for d, _ in values) / len(values)
            se = math.sqrt(sum(v for _, v in values)) / len(values)
            z = mean / se if se > 0 else None
            if gap in decisive:
                verdict = AGREES if z is None or abs(z) <= Z_LIMIT else DISAGREES
                if z is None and mean != 0:
                    verdict = DISAGREES
                res.part(verdict, f"{run_name(run)} Gap {gap:g} R")
            else:
                verdict = "(shown)"
            rows.append([run_name(run), f"{gap:g} R vs {largest:g} R", str(len(values)),
                         f"{fmt_signed(mean, 3)} ± {fmt(se, 2)}", fmt_z(z), verdict])
    if is_number(gap_ref):
        res.lines.append(f"(The report's variance is at its Gap = {gap_ref:g} R.)")
    res.lines += [""] + table(["run", "Gap", "frames", "mean d ± SE", "z", "verdict"], rows)
    return res


def check_ratio(report, finding):
    res = Result()
    target = finding_number(finding, "ratio")
    res.lines.append(f"Criterion: the mean over the jammed frames of PW count / PP count within "
                     f"{pct(target, 0)} ± 0.5 % (the paper's one digit), and \"almost constant\": "
                     f"(max − min) / mean <= {pct(RATIO_CONSTANT, 0)}. The paper's \"ratio "
                     "between the number of each type of interaction\" has two readings, both "
                     "checked, and a run agrees when either does: PP the bulk network of the "
                     "distributions (forces.pw_pp_ratio) or "
                     "every mechanical pair contact of the bed (forces.pw_pp_ratio_bed); PW is "
                     "every mechanical wall contact in both. In a small bed most particles are "
                     "near a wall, so either ratio is much larger there.")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        # Alternative readings: the run agrees when either reading does.
        readings = []
        for key, reading in (("pw_pp_ratio", "bulk PP"), ("pw_pp_ratio_bed", "whole-bed PP")):
            values = [get(f, "forces", key) for f in jammed_frames(run)]
            values = [v for v in values if is_number(v)]
            if not values:
                readings.append(CANNOT)
                rows.append([run_name(run), reading, "—", "—", "—", CANNOT])
                continue
            mean = sum(values) / len(values)
            variation = (max(values) - min(values)) / mean if mean else None
            level = abs(mean - target) <= 0.005
            constant = variation is not None and variation <= RATIO_CONSTANT
            verdict = AGREES if level and constant else DISAGREES
            readings.append(verdict)
            rows.append([run_name(run), reading, f"{pct(mean, 2)}",
                         f"{pct(min(values), 2)} – {pct(max(values), 2)}",
                         "—" if variation is None else f"{pct(variation, 0)}", verdict])
        if AGREES in readings:
            res.part(AGREES, run_name(run))
        elif DISAGREES in readings:
            res.part(DISAGREES, run_name(run))
        else:
            res.part(CANNOT, run_name(run),
                     "forces.pw_pp_ratio or pw_pp_ratio_bed in jammed frames")
    res.lines += [""] + table(["run", "PP", "mean PW/PP", "range", "(max − min) / mean",
                               "verdict"], rows)
    return res


def alpha_series(run, dist):
    series = []
    for frame in jammed_frames(run):
        p = dist_parameter(frame, dist, "alpha")
        if p is not None:
            series.append((frame["relative_density"], p[0], p[1]))
    return series


def check_tails(report, finding):
    res = Result()
    res.lines.append("Criterion: for the PP (pp_force) and PW (pw_force) likelihood fits, alpha "
                     "at the first jammed frame with a converged fit is closer to 1 "
                     "(exponential) than to 2 (alpha < 1.5) and at the densest one closer to "
                     "2 (Gaussian) than to 1 (alpha >= 1.5). Spearman's rank correlation of "
                     "alpha with rho is shown.")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        for dist, name in (("pp_force", "PP"), ("pw_force", "PW")):
            series = alpha_series(run, dist)
            if len(series) < 2:
                res.part(CANNOT, f"{run_name(run)} {name}", f"converged {dist} fits in at least two jammed frames")
                rows.append([run_name(run), name, "—", "—", "—", CANNOT])
                continue
            first, last = series[0], series[-1]
            verdict = AGREES if first[1] < 1.5 and last[1] >= 1.5 else DISAGREES
            res.part(verdict, f"{run_name(run)} {name}")
            rho_s = spearman([s[0] for s in series], [s[1] for s in series])
            rows.append([run_name(run), name, f"{fmt(first[1], 3)} at rho {first[0]:.3f}",
                         f"{fmt(last[1], 3)} at rho {last[0]:.3f}",
                         "—" if rho_s is None else f"{rho_s:+.2f}", verdict])
    res.lines += [""] + table(["run", "network", "alpha, first jammed", "alpha, densest",
                               "Spearman", "verdict"], rows)
    return res


def high_mean(run, dist, name):
    pairs = []
    for frame in jammed_frames(run):
        if frame["relative_density"] >= HIGH_DENSITY:
            p = dist_parameter(frame, dist, name)
            if p is not None:
                pairs.append(p)
    mean, hw = weighted_mean(pairs)
    return mean, hw, len(pairs)


def check_alpha_saturation(report, finding):
    res = Result()
    target = finding_number(finding, "alpha_pp")
    tol = 0.05
    res.lines.append(f"Criterion: nonlocal runs, the inverse-variance weighted mean of alpha_PP "
                     f"(pp_force likelihood fits) over the frames with rho >= {HIGH_DENSITY}; "
                     f"its 95 % interval (frames taken as independent) must reach {target:g} "
                     f"± {tol:g} (the paper's one decimal). Hertz runs are shown for the "
                     "paper's \"departs from Hertz\".")
    rows = []
    for run in all_runs(report):
        mean, hw, n = high_mean(run, "pp_force", "alpha")
        if run["law"] == "nonlocal":
            if mean is None:
                res.part(CANNOT, run_name(run), f"converged pp_force fits at rho >= "
                                                f"{HIGH_DENSITY} (nonlocal runs)")
                verdict = CANNOT
            else:
                verdict = overlap_check(mean, hw, target, tol)
                res.part(verdict, run_name(run))
        else:
            verdict = "(shown)"
        rows.append([run_name(run), str(n), "—" if mean is None else f"{fmt(mean, 3)} ± "
                     f"{fmt(hw, 2)}", verdict])
    if not runs_of_law(report, "nonlocal"):
        res.part(CANNOT, "nonlocal runs", "nonlocal runs")
    res.lines += [""] + table(["run", "frames", f"alpha_PP, rho >= {HIGH_DENSITY}", "verdict"],
                              rows)
    return res


def runs_of_law(report, law):
    return [r for r in report["runs"] if r["law"] == law]


def fit_value_row(run, fit, name, target, tol, res, label):
    par, why = fit_parameter(run, fit, name)
    if par is None:
        res.part(CANNOT, f"{run_name(run)} {label}", f"a converged '{fit}' fit")
        return [run_name(run), label, "missing: " + why, CANNOT]
    hw = half_width(par)
    verdict = overlap_check(par["value"], hw, target, tol)
    res.part(verdict, f"{run_name(run)} {label}")
    text = fmt(par["value"]) + ("" if hw is None else f" ± {fmt(hw, 2)}")
    return [run_name(run), label, text, verdict]


def check_alpha_critical(report, finding):
    res = Result()
    target = finding_number(finding, "exponent")
    res.lines.append(f"Criterion: the report's alpha_pp law, alpha_PP − 1 = A (rho − rho_c)^kappa: "
                     f"the 95 % interval of kappa contains {target:g}.")
    rows = [fit_value_row(run, "alpha_pp", "kappa", target, 0.0, res, "kappa")
            for run in needs_runs(res, report, ("hertz", "nonlocal"))]
    res.lines += [""] + table(["run", "parameter", "gcm (95 %)", "verdict"], rows)
    return res


def check_gamma_pp(report, finding):
    res = Result()
    low = finding["numbers"].get("lower_bound")
    target = finding["numbers"].get("saturation")
    if not is_number(low) or not is_number(target):
        raise InputError("tables: findings[gamma_pp].numbers: needs lower_bound and saturation")
    tol = 0.005
    res.lines.append(f"Criterion: (a) no jammed frame has gamma_PP (pp_force likelihood fit) "
                     f"significantly below {low:g} (value + half-width < {low:g}); (b) the "
                     f"weighted mean of gamma_PP over rho >= {HIGH_DENSITY} reaches {target:.2f} "
                     f"± {tol:g} (the paper's two decimals) within its 95 % interval.")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        pairs = []
        for frame in jammed_frames(run):
            p = dist_parameter(frame, "pp_force", "gamma")
            if p is not None:
                pairs.append((frame["relative_density"], p[0], p[1]))
        if not pairs:
            res.part(CANNOT, run_name(run), "converged pp_force fits")
            rows.append([run_name(run), "—", "—", "—", CANNOT])
            continue
        below = [(r, v) for r, v, h in pairs if v + (h or 0.0) < low]
        verdict_a = DISAGREES if below else AGREES
        res.part(verdict_a, f"{run_name(run)} (a)")
        mean, hw, n = high_mean(run, "pp_force", "gamma")
        if mean is None:
            res.part(CANNOT, f"{run_name(run)} (b)",
                     f"converged pp_force fits at rho >= {HIGH_DENSITY}")
            verdict_b = CANNOT
        else:
            verdict_b = overlap_check(mean, hw, target, tol)
            res.part(verdict_b, f"{run_name(run)} (b)")
        below_text = ("none" if not below else
                      ", ".join(f"{v:.3f} at {r:.3f}" for r, v in below))
        minimum = min(pairs, key=lambda p: p[1])
        rows.append([run_name(run), f"{minimum[1]:.3f} at rho {minimum[0]:.3f}; below: "
                     f"{below_text}", "—" if mean is None else f"{fmt(mean, 3)} ± {fmt(hw, 2)} "
                     f"({n} frames)", f"(a) {verdict_a}", f"(b) {verdict_b}"])
    res.lines += [""] + table(["run", "smallest gamma_PP", f"gamma_PP, rho >= {HIGH_DENSITY}",
                               "(a)", "(b)"], rows)
    return res


def check_gamma_pw(report, finding):
    res = Result()
    target = finding_number(finding, "gamma_pw")
    res.lines.append(f"Criterion: the reduced PW form holds gamma = 1 by construction, so the "
                     "free four-parameter fit (pw_free_force) decides: the weighted mean of its "
                     f"gamma over the jammed frames must reach {target:g} within its 95 % "
                     "interval. The frames whose own interval misses 1 are counted.")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        pairs = []
        for frame in jammed_frames(run):
            p = dist_parameter(frame, "pw_free_force", "gamma")
            if p is not None:
                pairs.append(p)
        mean, hw = weighted_mean(pairs)
        if mean is None:
            res.part(CANNOT, run_name(run), "converged pw_free_force fits with intervals")
            rows.append([run_name(run), "0", "—", "—", CANNOT])
            continue
        off = sum(1 for v, h in pairs if h is not None and abs(v - target) > h)
        verdict = overlap_check(mean, hw, target, 0.0)
        res.part(verdict, run_name(run))
        rows.append([run_name(run), str(len(pairs)), f"{fmt(mean, 3)} ± {fmt(hw, 2)}",
                     f"{off} of {len(pairs)}", verdict])
    res.lines += [""] + table(["run", "frames", "gamma_PW (free fit)", "frames missing 1",
                               "verdict"], rows)
    return res


def pp_plateau_location(alpha, gamma):
    """Location of the local maximum of the reduced PP density
    f^(gamma-1) exp(-lambda^alpha |f - f0|^alpha), f0 = sqrt(alpha-1), lambda = sqrt(alpha)-1/2,
    in 0 < f < f0; without one (a plateau), where d ln P / df is largest (flattest)."""
    if not (alpha > 1 and gamma > 0):
        return None
    f0 = math.sqrt(alpha - 1)
    lam = math.sqrt(alpha) - 0.5
    if gamma >= 1 or lam <= 0:
        return f0
    steps = 4000

    def slope(f):
        return (gamma - 1) / f + alpha * lam ** alpha * (f0 - f) ** (alpha - 1)

    grid = [f0 * (i + 0.5) / steps for i in range(steps)]
    slopes = [slope(f) for f in grid]
    for i in range(steps - 1, 0, -1):   # the last + to - crossing: the local maximum
        if slopes[i - 1] > 0 >= slopes[i]:
            a, b = grid[i - 1], grid[i]
            for _ in range(60):
                m = (a + b) / 2
                if slope(m) > 0:
                    a = m
                else:
                    b = m
            return (a + b) / 2
    return grid[max(range(steps), key=lambda i: slopes[i])]


def check_plateau(report, finding):
    res = Result()
    target = finding_number(finding, "location")
    tol = 0.05
    res.lines.append(f"Criterion: the PP force density of the paper's reduced form at the "
                     f"weighted means of alpha_PP and gamma_PP over rho >= {HIGH_DENSITY}: "
                     "the location of its local maximum in 0 < f̄ < f0 (or, without one, of "
                     "its flattest point); the interval spans the locations at the corners "
                     f"alpha ± half-width, gamma ± half-width. It must reach {target:g} ± "
                     f"{tol:g} (half the report's histogram bin of 0.1).")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        a, ah, _ = high_mean(run, "pp_force", "alpha")
        g, gh, n = high_mean(run, "pp_force", "gamma")
        loc = None if a is None or g is None else pp_plateau_location(a, g)
        if loc is None:
            res.part(CANNOT, run_name(run), f"converged pp_force fits at rho >= {HIGH_DENSITY}")
            rows.append([run_name(run), "—", "—", CANNOT])
            continue
        corners = [pp_plateau_location(a + sa * ah, g + sg * gh)
                   for sa in (-1, 1) for sg in (-1, 1)]
        corners = [c for c in corners if c is not None]
        hw = max(abs(c - loc) for c in corners) if corners else None
        verdict = overlap_check(loc, hw, target, tol)
        res.part(verdict, run_name(run))
        rows.append([run_name(run), f"alpha {fmt(a, 3)}, gamma {fmt(g, 3)} ({n} frames)",
                     f"{fmt(loc, 3)} ± {fmt(hw, 2)}", verdict])
    res.lines += [""] + table(["run", "weighted means", "location (f̄)", "verdict"], rows)
    return res


def check_neighbours(report, finding):
    res = Result()
    nc, eps = finding["numbers"].get("N_c"), finding["numbers"].get("epsilon")
    if not is_number(nc) or not is_number(eps):
        raise InputError("tables: findings[neighbours_universal].numbers: needs N_c and epsilon")
    res.lines.append(f"Criterion: every run's neighbours fit; the 95 % interval reaches N_c = "
                     f"{nc:g} ± 0.5 (\"about 8\") and epsilon = {eps:g} ± 0.125 (\"about 7/4\").")
    rows = []
    for run in needs_runs(res, report, ("hertz", "nonlocal")):
        rows.append(fit_value_row(run, "neighbours", "N_c", nc, 0.5, res, "N_c"))
        rows.append(fit_value_row(run, "neighbours", "epsilon", eps, 0.125, res, "epsilon"))
    res.lines += [""] + table(["run", "parameter", "gcm (95 %)", "verdict"], rows)
    return res


def check_hertz_law(report, finding):
    res = Result()
    numbers = finding["numbers"]
    beta, ktol, btol = (numbers.get("beta_H"), numbers.get("K_H_relative_tolerance"),
                        numbers.get("beta_H_tolerance"))
    if not all(is_number(x) for x in (beta, ktol, btol)):
        raise InputError("tables: findings[hertz_pressure_law].numbers: needs beta_H, "
                         "K_H_relative_tolerance and beta_H_tolerance")
    res.lines.append(f"Criterion: Hertz runs, punch and wall fits; the 95 % interval of K_H "
                     f"reaches E/(2 pi (1-nu^2)) (the report's hertz_stiffness_estimate) ± "
                     f"{pct(ktol, 1)}, that of beta_H reaches {beta:g} ± {btol:g} (the tolerances: "
                     "the paper's own largest deviations from the formula).")
    rows = []
    for run in needs_runs(res, report, ("hertz",)):
        estimate = run.get("hertz_stiffness_estimate")
        for fit in ("pressure_punch", "pressure_wall"):
            if is_number(estimate):
                row = fit_value_row(run, fit, "K_H", estimate, ktol * estimate, res,
                                    f"{fit} K_H")
                row[2] = scale_text(row[2], run, fit) + f" (formula {fmt(estimate * 1e-6)})"
                rows.append(row)
            else:
                res.part(CANNOT, f"{run_name(run)} {fit} K_H", "hertz_stiffness_estimate")
            rows.append(fit_value_row(run, fit, "beta_H", beta, btol, res, f"{fit} beta_H"))
    res.lines += [""] + table(["run", "parameter", "gcm (95 %)", "verdict"], rows)
    return res


def scale_text(text, run, fit):
    """K_H in MPa for the table (the verdict was taken in Pa)."""
    par, _ = fit_parameter(run, fit, "K_H")
    if par is None:
        return text
    hw = half_width(par)
    return f"{fmt(par['value'] * 1e-6)}" + ("" if hw is None else f" ± {fmt(hw * 1e-6, 2)}") + " MPa"


def check_beta_nl(report, finding):
    res = Result()
    low = finding_number(finding, "beta_NL_min")
    res.lines.append(f"Criterion: nonlocal runs, punch and wall fits: beta_NL + half-width >= "
                     f"{low:g}.")
    rows = []
    for run in needs_runs(res, report, ("nonlocal",)):
        for fit in ("pressure_punch", "pressure_wall"):
            par, why = fit_parameter(run, fit, "beta_NL")
            if par is None:
                res.part(CANNOT, f"{run_name(run)} {fit}", f"a converged '{fit}' fit of the nonlocal runs")
                rows.append([run_name(run), fit, "missing: " + why, CANNOT])
                continue
            hw = half_width(par)
            verdict = AGREES if par["value"] + (hw or 0.0) >= low else DISAGREES
            res.part(verdict, f"{run_name(run)} {fit}")
            rows.append([run_name(run), fit, fmt(par["value"]) +
                         ("" if hw is None else f" ± {fmt(hw, 2)}"), verdict])
    res.lines += [""] + table(["run", "fit", "beta_NL (95 %)", "verdict"], rows)
    return res


CHECKS = [
    ("coordination_crossover", "Z̄ nonlocal below Hertz at nu = 0.35, above at 0.45", check_crossover),
    ("eps_tol_insensitivity", "Z̄ insensitive to eps_tol at high density", check_eps_tol),
    ("wall_effect", "wall effect on Z̄ within one or two radii", check_wall_effect),
    ("pw_pp_ratio", "PW/PP contact ratio about 3 %, almost constant", check_ratio),
    ("force_tails", "force tails from exponential to Gaussian", check_tails),
    ("alpha_pp_saturation", "alpha_PP saturates near 1.8 (nonlocal)", check_alpha_saturation),
    ("alpha_pp_critical", "alpha_PP − 1 ~ (rho − rho_c)^(1/5)", check_alpha_critical),
    ("gamma_pp", "gamma_PP above 0.6, saturating at 0.80", check_gamma_pp),
    ("gamma_pw", "gamma_PW = 1", check_gamma_pw),
    ("pp_plateau", "PP plateau / local maximum near f̄ = 3/4", check_plateau),
    ("neighbours_universal", "N_c about 8, epsilon about 7/4 (all runs)", check_neighbours),
    ("hertz_pressure_law", "K_H ≈ E/(2 pi (1-nu^2)), beta_H ≈ 3/2 (Hertz)", check_hertz_law),
    ("beta_nl", "beta_NL >= 2 (nonlocal)", check_beta_nl),
]


def findings_section(report, tables):
    by_id = {f["id"]: f for f in tables["findings"]}
    summary, body = [], []
    for number, (fid, title, check) in enumerate(CHECKS, 1):
        if fid not in by_id:
            raise InputError(f"tables: findings: no finding with id \"{fid}\"")
        finding = by_id[fid]
        result = check(report, finding)
        verdict = result.verdict()
        summary.append([str(number), title, verdict])
        body += [f"### {number}. {title}", "", f"Paper: {finding['statement']} "
                 f"(source: {finding['source']})", ""]
        body += result.lines
        body += ["", f"**Verdict: {verdict}.**", ""]
    known = {fid for fid, _, _ in CHECKS}
    for finding in tables["findings"]:
        if finding["id"] not in known:
            summary.append(["—", finding["id"], f"{CANNOT} (needs: a check in compare-paper.py)"])
    return table(["#", "finding", "verdict"], summary) + [""] + body, [r[2] for r in summary]


# ----------------------------------------------------------------------------- causes

WHY_DENSITIES = (0.70, 0.80, 0.90, 1.00)   # where the paper's laws and gcm's frames meet
JAMMING_OFFSET = 0.01   # a bed unloaded this far above the paper's rho_c "jams later"
ORDERED_FRACTION = 0.3  # a densest bulk this crystal-like is "ordered"


def paper_parameters(tables, fit, nu):
    """{name: value} of the paper's parameters of `fit` (coordination, pressure_punch, ...)
    in the rows for Poisson ratio nu (Hertz rows for the coordination table)."""
    values = {}
    for tab in tables["tables"]:
        for row in tab["rows"]:
            system = row.get("system", {})
            if system.get("poisson_ratio") != nu or system.get("law", "hertz") != "hertz":
                continue
            for par in row["parameters"]:
                if par.get("fit") == fit and is_number(par.get("value")):
                    values[par["name"]] = par["value"]
    return values


def nearest_frame(frames, rho):
    return min(frames, key=lambda f: abs(f["relative_density"] - rho)) if frames else None


def power_law(scale, base, exponent):
    return scale * base ** exponent if base > 0 else 0.0


def why_section(report, tables):
    """The causes the report's own numbers show for the disagreements above."""
    hertz = [r for r in all_runs(report) if r["law"] == "hertz"]
    out = ["## Why gcm differs from the paper, and what would settle it", ""]
    if not hertz:
        return out + ["No Hertz run in the report: nothing to diagnose.", ""]
    out += ["The report's own numbers show two properties of gcm's packings that bear on "
            "the disagreements above: where the bed jams, and how far it orders. Neither is "
            "a property of the contact law (the Hertz and nonlocal laws are checked against "
            "docs/physics.md §7's analytic cases in CI), and neither explains every disagreement.", "",
            "### A. Where the bed jams", ""]
    rows, offsets, onset_z = [], [], []
    for run in hertz:
        nu = run["poisson_ratio"]
        coordination = paper_parameters(tables, "coordination", nu)
        jammed = jammed_frames(run)
        last = get(run, "jamming", "last_unjammed_density")
        first = jammed[0] if jammed else None
        if is_number(last) and is_number(coordination.get("rho_c")):
            offsets.append(last - coordination["rho_c"])
        if first is not None and is_number(get(first, "coordination", "mean")):
            onset_z.append(get(first, "coordination", "mean"))
        rows.append([run_name(run), f"{nu:g}",
                     "—" if not is_number(last) else f"{last:.4f}",
                     "—" if first is None else f"{first['relative_density']:.4f}",
                     "—" if first is None else fmt(get(first, "coordination", "mean"), 3),
                     fmt(coordination.get("rho_c"), 4), fmt(coordination.get("Z_c"), 4)])
    out += table(["run", "nu", "gcm: last frame without load", "gcm: first jammed frame",
                  "gcm: Z̄ there", "paper: rho_c", "paper: Z_c"], rows)
    later = bool(offsets) and min(offsets) > JAMMING_OFFSET
    earlier = bool(offsets) and max(offsets) < -JAMMING_OFFSET
    if not onset_z:
        onset_text = ""
    elif min(onset_z) > 6:
        onset_text = ", with Z̄ above 6 at its first jammed frame"
    elif max(onset_z) < 6:
        onset_text = ", with Z̄ below 6 at its first jammed frame"
    else:
        onset_text = ", with Z̄ on either side of 6 at its first jammed frame"
    if later:
        offset_text = ""  # the long sentence below
    elif earlier:
        offset_text = ("Here gcm's bed jams more than " + f"{JAMMING_OFFSET:g}" + " below the "
                       "paper's rho_c:")
    elif offsets:
        offset_text = ("Here gcm's bed jams within " + f"{JAMMING_OFFSET:g}" + " of the "
                       "paper's rho_c, so the onset does not explain the pressure laws' "
                       "differences:")
    else:
        offset_text = "The report does not say where the bed jams:"
    out += ["", "Below the last unloaded density gcm's equilibria carry no load: no contact "
            "deforms by more than eps_tol and the punch pressure stays below the report's "
            "jamming threshold (the frictionless spheres rearrange instead); the bed jams "
            "between the two densities of the table" + onset_text + ". "
            + ("Here gcm's bed carries no load " + ", ".join(f"{o:+.3f}" for o in offsets)
               + " above the paper's rho_c, which jams with Z̄_c below 6; the paper attributes "
               "its early jamming to its deposition (a jammed backbone, the other particles "
               "\"locally imprisoned by their neighbours\") and cites the protocol dependence "
               "of rho_c. Every law that holds rho_c from the coordination fit inherits the "
               "offset: Z_c, Z_0 and theta, K_H and beta_H, kappa (the tables and findings 7 "
               "and 12). The pressure curves differ most near the onset:"
               if later else offset_text), ""]
    rows = []
    for run in hertz:
        nu = run["poisson_ratio"]
        rho_c = paper_parameters(tables, "coordination", nu).get("rho_c")
        punch = paper_parameters(tables, "pressure_punch", nu)
        gcm_rho_c = get(run, "fits", "coordination", "parameters", "rho_c", "value")
        if not (is_number(rho_c) and "K_H" in punch and "beta_H" in punch):
            continue
        jammed = jammed_frames(run)
        seen = set()
        for rho in WHY_DENSITIES:
            frame = nearest_frame(jammed, rho)
            if frame is None or frame["step"] in seen:
                continue
            seen.add(frame["step"])
            density = frame["relative_density"]
            sigma = get(frame, "pressure", "punch")
            at_rho = power_law(punch["K_H"], density - rho_c, punch["beta_H"])
            shifted = (power_law(punch["K_H"], density - gcm_rho_c, punch["beta_H"])
                       if is_number(gcm_rho_c) else None)
            rows.append([run_name(run), f"{density:.3f}",
                         "—" if not is_number(sigma) else fmt(sigma / 1e6, 4),
                         fmt(at_rho, 4),
                         "—" if shifted is None else fmt(shifted, 4)])
    out += table(["run", "rho", "gcm punch pressure (MPa)", "paper's law at rho (MPa)",
                  "paper's law at rho − rho_c(gcm) (MPa)"], rows)
    out += ["", "The last column evaluates the paper's Hertz punch law at gcm's own distance "
            "from jamming (gcm's rho_c from its coordination fit)."
            + (" What would settle it: the paper's initial bed, or its deposition protocol in "
               "enough detail to rebuild it. gcm compacts a bed read from a file (`bed.method: "
               "file`), so a bed that jams at the paper's rho_c can be compacted as it is and "
               "the fits compared again." if later else ""), "",
            "### B. Order: how far the bed crystallises", ""]
    params = get(report, "parameters", "bond_order") or {}
    degree = params.get("degree", 6)
    rows = []
    for run in hertz:
        nu = run["poisson_ratio"]
        coordination = paper_parameters(tables, "coordination", nu)
        jammed = jammed_frames(run)
        picks = [jammed[0]] if jammed else []
        for rho in WHY_DENSITIES[1:]:
            frame = nearest_frame(jammed, rho)
            if frame is not None and frame not in picks:
                picks.append(frame)
        for frame in picks:
            structure = frame.get("structure")
            if not isinstance(structure, dict):
                continue
            density = frame["relative_density"]
            paper_z = None
            if all(k in coordination for k in ("rho_c", "Z_c", "Z_0", "theta")):
                paper_z = coordination["Z_c"] + power_law(
                    coordination["Z_0"], density - coordination["rho_c"], coordination["theta"])
            rows.append([run_name(run), f"{density:.3f}",
                         pct(structure.get("crystal_fraction"), 1)
                         if is_number(structure.get("crystal_fraction")) else "—",
                         pct(structure.get("boundary_crystal_fraction"), 1)
                         if is_number(structure.get("boundary_crystal_fraction")) else "—",
                         fmt(structure.get("mean_bond_order"), 3),
                         fmt(get(frame, "coordination", "mean"), 3),
                         "—" if paper_z is None else fmt(paper_z, 3),
                         fmt(get(frame, "coordination", "binomial", "mean_neighbours"), 3)])
    if not rows:
        out += ["The report has no `structure` (a gcm-analyze older than the bond order).", ""]
        return out
    out += table(["run", "rho", "crystal-like, bulk", "crystal-like, within Gap of a wall",
                  f"mean q{degree}, bulk", "gcm Z̄", "paper's law Z̄", "gcm N̄"], rows)
    onset, densest, first_alpha, crystal, walls_first, onset_fails = [], [], [], [], [], []
    for run in hertz:
        coordination = paper_parameters(tables, "coordination", run["poisson_ratio"])
        jammed = jammed_frames(run)
        if not jammed:
            continue
        first, last = jammed[0], jammed[-1]
        if all(k in coordination for k in ("rho_c", "Z_c", "Z_0", "theta")):
            z = get(first, "coordination", "mean")
            law = coordination["Z_c"] + power_law(coordination["Z_0"],
                                                  first["relative_density"] - coordination["rho_c"],
                                                  coordination["theta"])
            if is_number(z):
                onset.append(f"{fmt_signed(z - law, 2)} ({run_name(run)})")
        for frame, into in ((first, first_alpha), (last, densest)):
            alpha = dist_parameter(frame, "pp_force", "alpha")
            if alpha is not None:
                into.append(f"{fmt(alpha[0], 3)} at rho {frame['relative_density']:.3f} "
                            f"({run_name(run)})")
        if is_number(get(last, "structure", "crystal_fraction")):
            crystal.append(get(last, "structure", "crystal_fraction"))
            wall = get(last, "structure", "boundary_crystal_fraction")
            walls_first.append(is_number(wall) and wall > crystal[-1])
        if alpha_first := dist_parameter(first, "pp_force", "alpha"):
            onset_fails.append(alpha_first[0] >= 1.5)
    out += ["", f"Crystal-like particles by Steinhardt's q{degree} and ten Wolde's bond "
            "criterion (docs/report-format.md, structure; perfect FCC has q6 = 0.575 and HCP "
            "0.485, every particle crystal-like; an ideal gas about 0.28)."]
    if not crystal:
        out[-1] += " The report's frames have no crystal-like fractions."
        return out + [""]
    if max(crystal) < ORDERED_FRACTION:
        out[-1] += (f" The bulk stays mostly amorphous (at most {pct(max(crystal), 0)} "
                    "crystal-like at the densest frame), so ordering does not explain the "
                    "differences here.")
        return out + [""]
    out[-1] += (f" The bulk orders under compaction (up to {pct(max(crystal), 0)} "
                "crystal-like at the densest frame)"
                + (", the layers within Gap of a wall first. " if all(walls_first) else ". ")
                + (f"At the first jammed frame gcm's Z̄ "
                   f"minus the paper's law is {', '.join(onset)}; the two part as the bed is "
                   "compacted. " if onset else "")
                + "A crystal's first shell has 12 spheres, so N̄ saturates at 12, and a "
                "neighbours law N̄ − N_c = N_0 (Z̄ − Z_c)^epsilon that is convex (epsilon "
                "above 1) cannot fit it (finding 11); the layers the walls order first may "
                "also be why the wall effect reaches beyond two radii (finding 3). The "
                "ordering is not why Z̄ exceeds the paper's law, nor why the pressure law is "
                "steeper (K_H, beta_H): in the order study (reports/order-study/README.md, "
                "its own report) a 4,000-sphere bed that cannot order (radii ±10 %) and a "
                "monodisperse one reach the same Z̄ and punch pressure at rho = 1; the cause "
                "is left open there. "
                + (f"At the densest frame alpha_PP is {', '.join(densest)} (2 is Gaussian; "
                   "above 2 the tails are lighter). " if densest else "")
                + "Findings 5, 8 and 10 are not diagnosed here"
                + ("; finding 5 fails on the onset side as well (alpha_PP "
                   f"{', '.join(first_alpha)} at the first jammed frame, 1.5 or more)"
                   if onset_fails and all(onset_fails) else "")
                + ". What would settle the rest: the bond order and Z̄ of the paper's own "
                "frames.")
    out.append("")
    return out


# ----------------------------------------------------------------------------- document

def runs_section(report, tables):
    paper_n = tables["system"]["particles"]
    rows, sizes = [], []
    for run in report["runs"]:
        frames = frames_sorted(run)
        particles = get(frames[0], "particles") if frames else None
        if is_number(particles):
            sizes.append(particles)
        jammed = jammed_frames(run)
        bulk = [get(f, "coordination", "bulk_particles") for f in (jammed[:1] + jammed[-1:])]
        rows.append([run_name(run), run["law"], f"{run['poisson_ratio']:g}",
                     str(run.get("role", "—")), str(run.get("status", "—")),
                     "—" if particles is None else str(particles),
                     f"{len(frames)} ({len(jammed)})",
                     "—" if not jammed else f"{jammed[0]['relative_density']:.4f} – "
                     f"{jammed[-1]['relative_density']:.4f}",
                     " → ".join("—" if b is None else str(b) for b in bulk) or "—"])
    lines = table(["run", "law", "nu", "role", "status", "particles", "frames (jammed)",
                   "jammed rho", "bulk particles (first → last jammed)"], rows)
    small = sorted({n for n in sizes if n != paper_n})
    if small:
        lines += ["", f"**These runs have {', '.join(f'{n:,}' for n in small)} particles; the "
                  f"paper's have {paper_n:,}.** Finite-size differences from the paper are "
                  "expected (fewer bulk particles, wider intervals, a larger share of wall "
                  "contacts), so a flagged row or a disagreement here is not by itself a "
                  "fault of gcm."]
    return lines


def parameters_line(report, tables):
    params = report["parameters"]
    eps, gap = params.get("eps_tol"), params.get("gap_radii")
    p_eps, p_gap = tables["system"]["eps_tol"], tables["system"]["gap_radii"]
    line = (f"Analysis parameters: eps_tol = {eps if not is_number(eps) else format(eps, 'g')}, "
            f"Gap = {gap if not is_number(gap) else format(gap, 'g')} R (the paper: eps_tol = "
            f"{p_eps:g}, Gap = {p_gap:g} R).")
    if eps != p_eps or gap != p_gap:
        line += (" **The report's analysis parameters differ from the paper's: its fits are "
                 "not comparable like for like.**")
    return line


def render(report, tables, title, preamble):
    out = [f"# {title}", ""]
    if preamble:
        out += [preamble.rstrip("\n"), ""]
    generator = report.get("generator", "an unnamed generator")
    out += [f"Generated by scripts/compare-paper.py from a gcm-analyze report ({generator}) "
            f"and data/paper/tables.json ({tables.get('paper', 'the paper')}).", "",
            parameters_line(report, tables), ""]
    summary_at = len(out)
    out += ["## Runs", ""]
    out += runs_section(report, tables)
    out += ["", "## The paper's tables", "",
            "z = (gcm − paper) / sqrt(a² + b²), a and b the two 95 % half-widths (the paper's "
            "from its ± %, gcm's from the fit's ci95; a held parameter has none). Runs are "
            "matched to rows by law and Poisson ratio. |z| > 2 is flagged.", ""]
    table_lines, flagged, with_z = compare_tables(report, tables)
    findings, verdicts = findings_section(report, tables)
    total = sum(len(r["parameters"]) for t in tables["tables"] for r in t["rows"])
    counts = {v: sum(1 for x in verdicts if x.startswith(v)) for v in (AGREES, DISAGREES, CANNOT)}
    out[summary_at:summary_at] = [
        "## Summary", "",
        f"- Tables: of the paper's {total} parameters, {with_z} have an interval on either side "
        f"and a gcm value; {len(flagged)} of them differ by more than {Z_LIMIT:g} combined "
        "half-widths" + (f": {'; '.join(flagged)}." if flagged else "."),
        f"- Findings: {counts[AGREES]} agree, {counts[DISAGREES]} disagree, {counts[CANNOT]} "
        f"cannot be checked from this report, of {len(verdicts)}.", ""]
    out += table_lines
    out += ["## Qualitative findings", "",
            f"Each check uses only the report's numbers. \"High density\" is rho >= "
            f"{HIGH_DENSITY}; weighted means are inverse-variance means of per-frame fits, "
            "their intervals treat frames as independent (they are not: consecutive frames "
            "share their particles), so they are optimistic.", ""]
    out += findings
    out += why_section(report, tables)
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n"


def write_atomically(path, text):
    directory = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(prefix=".compare-paper-", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise


def main(argv):
    parser = argparse.ArgumentParser(
        prog="compare-paper.py",
        description="Compare a gcm-analyze report.json with the paper's tables and findings "
                    "(data/paper/tables.json); writes Markdown.")
    parser.add_argument("report", metavar="REPORT_JSON")
    parser.add_argument("tables", metavar="TABLES_JSON")
    parser.add_argument("--title", default=DEFAULT_TITLE)
    parser.add_argument("--preamble", metavar="FILE",
                        help="Markdown inserted under the title as it is")
    parser.add_argument("--out", metavar="FILE", help="output file (default: stdout)")
    args = parser.parse_args(argv)   # exits 2 on bad usage
    try:
        report = load_json(args.report, "report")
        validate_report(report, args.report)
        tables = load_json(args.tables, "tables")
        validate_tables(tables, args.tables)
        preamble = ""
        if args.preamble:
            try:
                with open(args.preamble, encoding="utf-8") as handle:
                    preamble = handle.read()
            except (OSError, UnicodeDecodeError) as error:
                raise InputError(f"preamble {args.preamble}: {error}")
        text = render(report, tables, args.title, preamble)
    except InputError as error:
        print(f"{PROG}: {error}", file=sys.stderr)
        return 2
    if args.out:
        try:
            write_atomically(args.out, text)
        except OSError as error:
            print(f"{PROG}: cannot write {args.out}: {error.strerror or error}", file=sys.stderr)
            return 1
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
# The finite-size table of a gcm-analyze report whose runs are one protocol at several bed
# sizes (scripts/finite-size-study.sh): every fitted parameter of the paper's tables
# against the die's diameter in particle diameters, D / (2 R), with the paper's value (its
# 40,000 spheres in a 10 mm die: D / 2R = 40) beside it, and one plot per parameter.
#
#   scripts/finite-size-table.py REPORT_JSON TABLES_JSON --out FILE.md [--plots DIR]
#
# D comes from each run's run.json (config die.diameter), found at the run's `path` in the
# report; R is the run's mean radius (first frame). Runs are grouped by law and Poisson
# ratio and sorted by D / 2R. Each cell is the fit's value and 95 % half-width (half the
# width of its ci95; the plots draw the ci95 itself, which may be asymmetric); "held" or
# "---" where the fit holds the parameter or has none. The
# wall-to-punch ratio is sigma_wall / sigma_punch at the frame nearest rho = 0.8.
# --plots DIR writes NAME.dat and NAME.gp for every parameter (gnuplot: value with error
# bars against D / 2R, one series per law and nu, the paper's value as a line) and renders
# NAME.png when gnuplot is on PATH.
#
# Python 3 standard library only. Exit status: 0 written, 2 bad usage or a malformed input.
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

PROG = "finite-size-table"
PAPER_D_OVER_2R = 0.01 / (2 * 1.25e-4)  # the paper's die in particle diameters: 40
RATIO_DENSITY = 0.8
# (fit, parameter, scale to the table's unit, unit)
PARAMETERS = [
    ("coordination", "rho_c", 1.0, "1"),
    ("coordination", "Z_c", 1.0, "1"),
    ("coordination", "Z_0", 1.0, "1"),
    ("coordination", "theta", 1.0, "1"),
    ("neighbours", "N_c", 1.0, "1"),
    ("neighbours", "N_0", 1.0, "1"),
    ("neighbours", "epsilon", 1.0, "1"),
    ("pressure_punch", "K_H", 1e-6, "MPa"),
    ("pressure_punch", "beta_H", 1.0, "1"),
    ("pressure_punch", "K_NL", 1e-6, "MPa"),
    ("pressure_punch", "beta_NL", 1.0, "1"),
    ("pressure_wall", "K_H", 1e-6, "MPa"),
    ("pressure_wall", "beta_H", 1.0, "1"),
    ("pressure_wall", "K_NL", 1e-6, "MPa"),
    ("pressure_wall", "beta_NL", 1.0, "1"),
]
RATIO = ("frames", "PW/PP at rho 0.8", 1.0, "1")


def fail(message):
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"cannot read {path}: {e}")


def number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def fmt(x, sig=4):
    return f"{x:.{sig}g}" if number(x) else "—"


def die_in_diameters(run, report_dir):
    path = run["path"] if os.path.isabs(run["path"]) else os.path.join(report_dir, run["path"])
    config = load(os.path.join(path, "run.json")).get("config", {})
    diameter = config.get("die", {}).get("diameter")
    frames = run.get("frames") or []
    radius = frames[0].get("mean_radius") if frames else None
    if not (number(diameter) and number(radius) and radius > 0):
        fail(f"run {run['path']}: no die diameter in run.json or no mean radius in the report")
    return diameter / (2 * radius), frames[0].get("particles"), config.get("bed", {}).get("seed")


def estimate(run, fit, name, scale):
    """(value, half-width or None, 'held' / 'missing' / None, (low, high) or None) in the
    table's unit."""
    if fit == "frames":
        frames = [f for f in run.get("frames") or [] if f.get("converged")]
        if not frames:
            return None, None, "missing", None
        f = min(frames, key=lambda f: abs(f["relative_density"] - RATIO_DENSITY))
        p = f.get("pressure", {})
        if not (number(p.get("punch")) and number(p.get("die_wall")) and p["punch"] > 0):
            return None, None, "missing", None
        return p["die_wall"] / p["punch"], None, None, None
    result = (run.get("fits") or {}).get(fit)
    if not isinstance(result, dict) or result.get("status") != "converged":
        return None, None, "missing", None
    par = (result.get("parameters") or {}).get(name)
    if not isinstance(par, dict) or not number(par.get("value")):
        return None, None, "missing", None
    if par.get("held") is True:
        return par["value"] * scale, None, "held", None
    ci = par.get("ci95")
    if not (isinstance(ci, list) and len(ci) == 2 and all(map(number, ci))):
        return par["value"] * scale, None, None, None
    return par["value"] * scale, (ci[1] - ci[0]) / 2 * scale, None, (ci[0] * scale, ci[1] * scale)


def paper_value(tables, law, nu, fit, name):
    """(value, half-width) of the paper's parameter for this law and nu, or (None, None)."""
    for tab in tables.get("tables", []):
        for row in tab.get("rows", []):
            system = row.get("system", {})
            if system.get("poisson_ratio") != nu or system.get("law", law) != law:
                continue
            for par in row.get("parameters", []):
                if par.get("fit") != fit or par.get("name") != name:
                    continue
                if par.get("law", law) != law and name not in ("K_H", "beta_H"):
                    continue
                ci = par.get("ci95", {})
                hw = (abs(par["value"]) * ci["value"] / 100
                      if ci.get("kind") == "relative_percent" else None)
                return par["value"], hw
    return None, None


def cell(value, hw, why):
    if why == "missing":
        return "---"
    if why == "held":
        return f"{fmt(value)} (held)"
    return f"{fmt(value)} ± {fmt(hw, 2)}" if number(hw) else fmt(value)


def main():
    parser = argparse.ArgumentParser(prog=PROG, description="finite-size table of a report")
    parser.add_argument("report")
    parser.add_argument("tables")
    parser.add_argument("--out", required=True)
    parser.add_argument("--plots")
    args = parser.parse_args()
    report, tables = load(args.report), load(args.tables)
    if not isinstance(report.get("runs"), list):
        fail(f"{args.report}: no runs")
    report_dir = os.path.dirname(os.path.abspath(args.report))
    groups = {}
    for run in report["runs"]:
        if run.get("role", "analysed") != "analysed":
            continue
        d, particles, seed = die_in_diameters(run, report_dir)
        size = f"{particles:,} spheres" if isinstance(particles, int) else "? spheres"
        size += f", seed {seed}" if isinstance(seed, int) else ""
        groups.setdefault((run["law"], run["poisson_ratio"]), []).append((d, size, run))
    if not groups:
        fail(f"{args.report}: no analysed runs")
    lines = ["# Finite-size series", "",
             f"Generated by scripts/finite-size-table.py from a gcm-analyze report "
             f"({report.get('generator', '?')}). Each fitted parameter against the die's "
             f"diameter in particle diameters D / 2R; the paper's run has D / 2R = "
             f"{PAPER_D_OVER_2R:.0f} (40,000 spheres). Cells: value ± the 95 % half-width "
             f"of one fit; K in MPa; PW/PP is sigma_wall / sigma_punch at the frame nearest "
             f"rho = {RATIO_DENSITY}.", ""]
    series = {}
    for (law, nu), members in sorted(groups.items()):
        members.sort(key=lambda m: m[0])
        lines += [f"## {law}, nu = {nu:g}", ""]
        header = ["parameter"] + [f"D/2R = {d:.1f} ({size})" for d, size, _ in members] + ["paper"]
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for fit, name, scale, unit in PARAMETERS + [RATIO]:
            cells = [estimate(run, fit, name, scale) for _, _, run in members]
            if all(c[2] == "missing" for c in cells):
                continue
            paper, paper_hw = paper_value(tables, law, nu, fit, name)
            label = name if fit in ("coordination", "neighbours", "frames") else \
                f"{name} ({fit.replace('pressure_', '')})"
            lines.append("| " + " | ".join([label] + [cell(*c[:3]) for c in cells] +
                                           [cell(paper, paper_hw, None if number(paper)
                                                 else "missing")]) + " |")
            key = label.replace(" ", "_").replace("(", "").replace(")", "").replace("/", "_")
            s = series.setdefault(key, {"label": label, "unit": unit, "runs": {}, "paper": {}})
            s["runs"][f"{law} nu {nu:g}"] = [(d, v, ci) for (d, _, _), (v, _, why, ci)
                                             in zip(members, cells) if why is None]
            if number(paper):
                s["paper"][f"{law} nu {nu:g}"] = (paper, paper_hw)
        lines.append("")
    text = "\n".join(lines)
    tmp = args.out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, args.out)
    if args.plots:
        write_plots(series, args.plots)


def write_plots(series, directory):
    os.makedirs(directory, exist_ok=True)
    gnuplot = shutil.which("gnuplot")
    for key, s in series.items():
        blocks, plot = [], []
        for index, (name, points) in enumerate(s["runs"].items()):
            rows = [f"{d:.6g} {v:.9g} {ci[0] if ci else v:.9g} {ci[1] if ci else v:.9g}"
                    for d, v, ci in points]
            blocks.append(f"# {name}: D/2R value ci95_low ci95_high\n" + "\n".join(rows))
            plot.append(f"'{key}.dat' index {index} using 1:2:3:4 with yerrorlines "
                        f"title '{name}'")
            if name in s["paper"]:
                value, hw = s["paper"][name]
                plot.append(f"'+' using ({PAPER_D_OVER_2R:g}):({value:.9g}):({hw or 0:.6g}) "
                            f"every ::0::0 with yerrorbars pointtype 7 title 'paper, {name}'")
                plot.append(f"{value:.9g} with lines dashtype 2 notitle")
        if not blocks:
            continue
        with open(os.path.join(directory, key + ".dat"), "w", encoding="utf-8") as f:
            f.write("\n\n\n".join(blocks) + "\n")
        unit = "" if s["unit"] == "1" else f" ({s['unit']})"
        script = (f"set terminal pngcairo size 800,560\nset output '{key}.png'\n"
                  f"set xlabel 'D / 2R (die diameter in particle diameters)'\n"
                  f"set ylabel '{s['label']}{unit}'\nset key outside bottom center\n"
                  f"set xrange [0:{1.15 * PAPER_D_OVER_2R:g}]\nset offsets 0, 0, graph 0.05, graph 0.05\n"
                  f"plot " + ", \\\n     ".join(plot) + "\n")
        with open(os.path.join(directory, key + ".gp"), "w", encoding="utf-8") as f:
            f.write(script)
        if gnuplot:
            subprocess.run([gnuplot, key + ".gp"], cwd=directory, check=False,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


if __name__ == "__main__":
    main()

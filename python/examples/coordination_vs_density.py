# %% [markdown]
# # Mean coordination number against relative density
#
# Plots Z̄ (gcm-analyze's `coordination.mean`, bulk particles, mechanical contacts) against
# the relative density rho for every run of a report, with the run's fitted law
# Z - Z_c = Z_0 (rho - rho_c)^theta where it converged. Make the report of two runs with
#
#     gcm-analyze runs/hertz runs/nonlocal --out report
#     python3 python/examples/coordination_vs_density.py report --out coordination.png
#
# Without --out the figure opens in a window. The cells (`# %%`) run one by one in
# editors that know them (VS Code, Spyder, Jupyter with jupytext).

# %%
import argparse
import sys
from pathlib import Path

import matplotlib
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # gcm from the checkout
import gcm  # noqa: E402

parser = argparse.ArgumentParser(
    description="Plots the mean coordination number against relative density for every run "
    "of a gcm-analyze report.")
parser.add_argument("report", help="report.json of gcm-analyze, or its directory")
parser.add_argument("--out", help="write the figure to this file (png, pdf, svg)")
arguments = parser.parse_args()
if arguments.out:
    matplotlib.use("Agg")  # no display needed to write a file
import matplotlib.pyplot as plt  # noqa: E402

# %% The data: one row per frame; unconverged frames are flagged and left out.
report = gcm.open_report(arguments.report)
frames = report.frames
frames = frames[frames["converged"] & frames["coordination.mean"].notna()]
fits = report.fits

# %% The plot: one colour per run, the fitted law over its jammed range.
figure, axes = plt.subplots(figsize=(6, 4.5))
for (run, label), points in frames.groupby(["run", "label"], sort=True):
    line, = axes.plot(points["relative_density"], points["coordination.mean"], "o", label=label)
    law = fits[(fits["run"] == run) & (fits["fit"] == "coordination")].set_index("parameter")
    if (law["status"] == "converged").all() and {"rho_c", "Z_c", "Z_0", "theta"} <= set(law.index):
        rho_c, z_c, z_0, theta = (law.loc[name, "value"]
                                  for name in ("rho_c", "Z_c", "Z_0", "theta"))
        rho = np.linspace(rho_c, points["relative_density"].max(), 200)
        axes.plot(rho, z_c + z_0 * (rho - rho_c) ** theta, "-", color=line.get_color(),
                  label=f"{label}: fit, rho_c = {rho_c:.3f}, theta = {theta:.2f}")
axes.set_xlabel("relative density rho")
axes.set_ylabel(r"mean coordination number $\bar{Z}$ (bulk)")
axes.legend(fontsize="small")
figure.tight_layout()

# %%
if arguments.out:
    figure.savefig(arguments.out, dpi=150)
    print(f"wrote {arguments.out}")
else:
    plt.show()

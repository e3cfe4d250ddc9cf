# SPDX-License-Identifier: BSD-3-Clause
"""Design sweep: the paper's Figure 5 (max range error over (a, b)) and Figure 6a.

usage: design_sweep_plot.py OUTDIR [--magnification M]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import omniprof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--magnification", type=float, default=0.75)
    args = ap.parse_args()
    os.makedirs(args.outdir, exist_ok=True)

    sweep = omniprof.design_sweep(magnification=args.magnification, curvature_steps=181, baseline_steps=166)
    d = sweep["design"]
    err_mm = sweep["max_range_error"] * 1e3
    fig, ax = plt.subplots(figsize=(7, 5))
    mesh = ax.pcolormesh(sweep["curvature"], sweep["baseline"] * 1e3, err_mm, shading="auto",
                         vmax=np.nanpercentile(err_mm, 95))
    fig.colorbar(mesh, label="max range error at 3 m [mm]")
    ax.contour(sweep["curvature"], sweep["baseline"] * 1e3, err_mm, levels=[10.0], colors="white")
    ax.plot(d.curvature, d.baseline * 1e3, "r+", markersize=14, label=f"design a={d.curvature:.2f}, b={d.baseline*1e3:.1f} mm")
    ax.set_xlabel("mirror curvature a [1/m]")
    ax.set_ylabel("baseline b [mm]")
    ax.set_title(f"Figure 5: M = {args.magnification} (white: laser misses the mirror)")
    ax.legend(loc="upper right")
    fig.savefig(os.path.join(args.outdir, "design_sweep.png"), dpi=90)

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(sweep["theta_deg"], sweep["angle_error_deg"])
    ax.set_xlabel("theta [deg]")
    ax.set_ylabel("angular error at max range [deg]")
    ax.set_title("Figure 6a")
    fig.savefig(os.path.join(args.outdir, "angle_error.png"), dpi=90)
    print(f"a = {d.curvature:.3f} 1/m, b = {d.baseline * 1e3:.1f} mm; figures in {args.outdir}")


if __name__ == "__main__":
    main()

# SPDX-License-Identifier: BSD-3-Clause
"""Process a dataset and plot range against angle for one frame.

usage: plot_profile.py DATASET OUT.png [--frame K]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import omniprof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dataset")
    ap.add_argument("output")
    ap.add_argument("--frame", type=int, default=0)
    args = ap.parse_args()

    reader = omniprof.DatasetReader(args.dataset)
    sensor = reader.sensor
    model = omniprof.SensorModel(sensor)
    extractor = omniprof.Extractor(sensor)
    total = 0
    for frame in reader:
        profile = extractor.extract_frame(frame)
        total += len(profile)
        if frame.index == args.frame:
            peaks = profile.peaks
    phi = np.degrees(2 * np.pi * peaks["ray"] / sensor.extraction.rays)
    rho = model.range_from_pixel_radius(peaks["radius"])
    sigma = np.array([model.range_sigma(float(r), float(s)) for r, s in zip(peaks["radius"], peaks["sigma"])])
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(phi, rho, ".", markersize=2, label="range")
    ax.fill_between(phi, rho - 3 * sigma, rho + 3 * sigma, alpha=0.3, label="3 sigma (predicted)")
    ax.set_xlabel("ray angle phi [deg]")
    ax.set_ylabel("range rho [m]")
    ax.set_title(f"{args.dataset}: frame {args.frame}, {len(peaks)} peaks")
    ax.legend()
    fig.savefig(args.output, dpi=90)
    print(f"{len(reader)} frames, {total} peaks; frame {args.frame}: {len(peaks)} peaks, "
          f"range {np.nanmin(rho):.3f}..{np.nanmax(rho):.3f} m")


if __name__ == "__main__":
    main()

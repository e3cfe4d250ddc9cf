# SPDX-License-Identifier: BSD-3-Clause
"""Compare a point cloud to the ground truth of a simulated dataset.

usage: compare_to_truth.py CLOUD DATASET [--histogram OUT.png]
"""
import argparse
import os

import numpy as np

import omniprof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cloud")
    ap.add_argument("dataset")
    ap.add_argument("--histogram")
    args = ap.parse_args()

    points = omniprof.read_cloud(args.cloud)
    truth = omniprof.SceneTruth.load(os.path.join(args.dataset, "truth.json"))
    xyz = np.column_stack([points["x"], points["y"], points["z"]]).astype(float)
    dist = truth.distance(xyz)
    rms = np.sqrt(np.mean(dist**2))
    p99 = np.percentile(dist, 99)
    print(f"{len(points)} points: point-to-surface RMS {rms * 1e3:.3f} mm, p99 {p99 * 1e3:.3f} mm, "
          f"max {dist.max() * 1e3:.3f} mm")
    if args.histogram:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        ax.hist(dist * 1e3, bins=100)
        ax.set_xlabel("distance to the true surface [mm]")
        ax.set_ylabel("points")
        ax.set_yscale("log")
        fig.savefig(args.histogram, dpi=90)


if __name__ == "__main__":
    main()

# SPDX-License-Identifier: BSD-3-Clause
"""Calibrate a sensor: the mirror centre, then F and b from a board, then check the board's side.

usage: calibrate_sensor.py MIRROR_DATASET BOARD_DATASET OUT_SENSOR.json [--side M] [--plot PNG]

The datasets are folders as `omniprof capture` or `omniprof simulate mirror|board` write
them; the board dataset's sensor.json is the starting point (the design values).
"""
import argparse

import numpy as np

import omniprof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mirror")
    ap.add_argument("board")
    ap.add_argument("output")
    ap.add_argument("--side", type=float, default=0.31, help="the board's side, metres")
    ap.add_argument("--plot", help="the measured side against distance, per direction (PNG)")
    args = ap.parse_args()

    rim = omniprof.MirrorCalibrator()
    mirror = omniprof.DatasetReader(args.mirror)
    for k in range(len(mirror)):
        rim.add(mirror.read(k), k)
    centre = rim.result()
    print(f"mirror centre ({centre.ellipse.center[0]:.3f}, {centre.ellipse.center[1]:.3f}) px "
          f"from {centre.frames_used} frames, spread {np.max(centre.center_std):.4f} px")

    board = omniprof.DatasetReader(args.board)
    start = board.sensor
    start.center = centre.ellipse.center
    observations = omniprof.observe_target(board, omniprof.TargetEdgeFinder(start), args.side)
    estimate = omniprof.estimate_parameters(start, observations)
    estimate.sensor.save(args.output)
    print(f"F {estimate.focal_length * 1e3:.5f} mm +- {estimate.focal_length_sigma * 1e3:.5f}, "
          f"b {estimate.baseline * 1e3:.3f} mm +- {estimate.baseline_sigma * 1e3:.3f}, "
          f"residual {estimate.residual * 1e3:.3f} mm RMS, {estimate.frames_used} frames used")

    check = omniprof.measure_board(estimate.sensor, observations, nominal=args.side)
    for d in check.directions:
        print(f"  direction {d['direction_deg']:6.2f} deg: side error {d['mean_error'] * 1e3:+.3f} mm, "
              f"std {d['std'] * 1e3:.3f} mm over {d['count']} frames")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4))
        samples = check.samples
        for d in check.directions:
            s = samples[d["samples"]]
            ax.errorbar(s["distance"], s["side"] * 1e3, yerr=s["sigma"] * 1e3, marker="o", capsize=2,
                        label=f"{d['direction_deg']:.2f} deg")
        ax.axhline(args.side * 1e3, color="k", linestyle="--", label="nominal")
        ax.set_xlabel("distance [m]")
        ax.set_ylabel("measured side [mm]")
        ax.legend()
        fig.savefig(args.plot, dpi=90)


if __name__ == "__main__":
    main()

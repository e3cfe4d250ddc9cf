# SPDX-License-Identifier: BSD-3-Clause
"""Live capture from the virtual sensor with a running point count.

usage: live_sim_capture.py [--frames N] [--rate HZ] [--output cloud.ply]
"""
import argparse
import sys

import omniprof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--rate", type=float, default=50.0, help="frames per second, paced like a camera")
    ap.add_argument("--output", default=None, help="optional .ply/.obj/.pcd of the sensor-frame points")
    args = ap.parse_args()

    points = 0
    writer = omniprof.open_cloud_writer(args.output) if args.output else None
    with omniprof.open(f"sim:corridor?frames={args.frames}&rate={args.rate}") as source:
        extractor = omniprof.Extractor(source.sensor)
        recon = omniprof.Reconstructor(source.sensor)
        for frame in source:
            profile = extractor.extract_frame(frame)
            cloud = recon.to_sensor(profile)
            points += len(cloud)
            if writer:
                writer.write(cloud)
            print(f"\rframe {frame.index:5d}  points {points:9d}", end="", file=sys.stderr, flush=True)
        counters = source.counters()
    if writer:
        writer.commit()
    print(file=sys.stderr)
    print(f"{counters['completed']} frames, {points} points")


if __name__ == "__main__":
    main()

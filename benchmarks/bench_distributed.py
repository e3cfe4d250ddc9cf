# SPDX-License-Identifier: BSD-3-Clause
"""omniprof.distributed throughput on a LocalCluster of 1 and 2 single-threaded worker
processes, and the cost of one task (docs/performance.md, "Distributed processing").

    PYTHONPATH=build/python_bindings /usr/bin/python3 benchmarks/bench_distributed.py [--frames 640] [--frames-per-task 64] [--format raw]
"""
import argparse
import os
import resource
import tempfile
import time

import distributed

import omniprof
from omniprof import distributed as od


def write_corridor(path, frames, fmt):
    vs = omniprof.VirtualSensor("corridor", frames=frames, seed=1)
    with omniprof.DatasetWriter(path, vs.sensor, format=fmt) as w:
        for k in range(len(vs)):
            w.write_frame(vs.render(k), index=k, timestamp_ns=vs.timestamp_ns(k))
        w.write_odometry(vs.odometry())


def cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def timed(client, dataset, out, frames_per_task, repeats):
    """Best wall time of `repeats` runs and the workers' CPU seconds of that run."""
    best = None
    for _ in range(repeats):
        before = sum(client.run(cpu_seconds).values())
        start = time.perf_counter()
        od.process_many([dataset], outputs=[out], client=client, frames_per_task=frames_per_task, progress=False)
        wall = time.perf_counter() - start
        cpu = sum(client.run(cpu_seconds).values()) - before
        if best is None or wall < best[0]:
            best = (wall, cpu)
    return best


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--frames", type=int, default=640)
    p.add_argument("--format", default="raw")
    p.add_argument("--frames-per-task", type=int, default=64)
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        dataset, out = os.path.join(tmp, "corridor"), os.path.join(tmp, "cloud.ply")
        write_corridor(dataset, args.frames, args.format)
        print(f"{args.frames} corridor frames ({args.format}), {args.frames_per_task} frames a task, "
              f"load average {os.getloadavg()[0]:.1f}")
        for workers in (1, 2):
            with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None) as c, \
                    distributed.Client(c) as client:
                timed(client, dataset, out, args.frames_per_task, 1)  # warm: imports, page cache, readers
                wall, cpu = timed(client, dataset, out, args.frames_per_task, args.repeats)
                print(f"{workers} worker(s): {args.frames / wall:.1f} frames/s wall, "
                      f"{1e3 * cpu / args.frames:.1f} ms worker CPU a frame")
                if workers == 1:
                    one_task, _ = timed(client, dataset, out, args.frames, args.repeats)
                    per_frame, _ = timed(client, dataset, out, 1, args.repeats)
                    overhead = (per_frame - one_task) / (args.frames - 1)
                    print(f"per-task overhead: {1e3 * overhead:.1f} ms (1 frame a task: {per_frame:.2f} s, "
                          f"one task: {one_task:.2f} s)")
        print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()

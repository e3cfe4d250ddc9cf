# SPDX-License-Identifier: BSD-3-Clause
"""Processing datasets on a Dask distributed cluster (docs/distributed.md).

A dataset is split into frame ranges (whole frames.raw records or image files); each
range is one Dask task running the C++ `process` pipeline with the GIL released; it
returns its points and its frames (index, timestamp, pose, point count). The client
merges them in frame order, as they arrive, into each dataset's outputs through the C++
cloud writers opened with the options `process` gives them (the sensor's rays and mount),
beginning each frame before its points: the files equal `omniprof process` of the
dataset byte for byte in every format, and appear under their names only once complete.

With refinement (`refine=True`, `--refine`) a dataset is one task instead: the refiner
registers the whole drive at once, so it cannot be split into ranges. The worker runs
`process --refine` on it and returns its points, frames and refined trajectory; the
client writes them as above, plus the trajectory (odometry.csv layout).

    python3 -m omniprof.distributed DATASET... --output-dir DIR [--format ply] ...

is what `omniprof process-many` runs.
"""
import argparse
import dataclasses
import importlib.util
import json
import os
import sys
import tempfile
import threading
import time
import uuid
from collections import OrderedDict
from concurrent.futures import CancelledError
from pathlib import Path

import distributed
from distributed.scheduler import KilledWorker

from . import _omniprof

DEFAULT_FRAMES_PER_TASK = 64

__all__ = ["process_dataset", "process_many", "outputs_in", "trajectory_beside", "CloudOptions", "Refinement",
           "RangeError",
           "DatasetFailed", "ProcessManyError", "DEFAULT_FRAMES_PER_TASK"]


class RangeError(Exception):
    """A frame range that could not be processed: names the dataset, the frames, the
    worker and (in the C++ message) the file and frame."""

    def __init__(self, message, dataset, begin, end, worker):
        super().__init__(message)
        self.dataset, self.begin, self.end, self.worker = dataset, begin, end, worker

    def __reduce__(self):  # travels from the worker to the client by pickle
        return type(self), (str(self), self.dataset, self.begin, self.end, self.worker)


class DatasetFailed(Exception):
    """A dataset with at least one failed range; `errors` holds every RangeError. Its
    outputs were discarded: nothing is left under their names."""

    def __init__(self, dataset, errors):
        lines = "\n  ".join(str(e) for e in errors)
        super().__init__(f"{dataset}: {len(errors)} of its frame ranges failed:\n  {lines}")
        self.dataset, self.errors = dataset, errors


class ProcessManyError(Exception):
    """Some datasets failed; the others were written. `results` lists one entry per
    dataset: a summary dict or a DatasetFailed."""

    def __init__(self, results):
        failed = [r for r in results if isinstance(r, DatasetFailed)]
        super().__init__("\n".join(str(f) for f in failed))
        self.results = results


@dataclasses.dataclass(frozen=True)
class CloudOptions:
    """The writers' options of `omniprof process`: --organized (PCD), --color (PLY), --crs (LAS)."""
    organized: bool = False
    color: str = "none"
    crs: str = ""

    def open(self, path, sensor=None):
        return _omniprof.open_cloud_writer(path, sensor=sensor, organized=self.organized, color=self.color,
                                           crs=self.crs)


@dataclasses.dataclass(frozen=True)
class Refinement:
    """The settings of `omniprof process --refine` that a refined dataset's task takes:
    --straight-walls (docs/reconstruction.md). refine=True is Refinement()."""
    straight_walls: bool = False

    def options(self):
        return _omniprof.RefinerOptions(straight_walls=self.straight_walls)


@dataclasses.dataclass(frozen=True)
class _Shipment:
    """What every task of a dataset needs besides its range: scattered once."""
    token: str
    dataset: str
    sensor_text: str
    sensor_source: str
    odometry: object  # odometry_dtype records, exact
    max_range_sigma: object
    refinement: object = None  # a Refinement: the dataset is refined, as one task


def _sensor_file(dataset, sensor):
    if sensor is not None:
        return Path(sensor)
    for name in ("sensor.json", "sensor.yaml"):
        if (Path(dataset) / name).exists():
            return Path(dataset) / name
    raise _omniprof.IoError(f"{dataset} has no sensor.json (give the sensor file with sensor=)")


def _shipment(dataset, sensor, max_range_sigma, refinement=None):
    """Opens the dataset on the client (every error the CLI gives, before any work) and
    returns its shipment and frame count."""
    dataset = os.path.abspath(os.fspath(dataset))
    reader = _omniprof.DatasetReader(dataset, sensor=sensor)
    source = _sensor_file(dataset, sensor)
    try:
        text = source.read_text()
    except OSError as e:
        raise _omniprof.IoError(f"cannot read {source}: {e.strerror}") from None
    return _Shipment(uuid.uuid4().hex, dataset, text, str(source), reader.odometry_records,
                     max_range_sigma, refinement), len(reader)


# One reader a dataset per worker process: indexing frames.raw or frames.csv once, not per task.
_readers = OrderedDict()
_readers_lock = threading.Lock()
_READERS_KEPT = 4


def _reader(shipment):
    with _readers_lock:
        reader = _readers.get(shipment.token)
        if reader is None:
            sensor = _omniprof.parse_sensor(shipment.sensor_text, shipment.sensor_source)
            reader = _omniprof.DatasetReader(shipment.dataset, sensor=sensor, odometry=shipment.odometry)
            _readers[shipment.token] = reader
            while len(_readers) > _READERS_KEPT:
                _readers.popitem(last=False)
        _readers.move_to_end(shipment.token)
        return reader


def _worker_name():
    try:
        return distributed.get_worker().address
    except ValueError:  # not on a worker (a direct call)
        return "this process"


def _process_range(shipment, begin, end):
    """The task: frames [begin, end) -> (points, frames, summary)."""
    try:
        return _omniprof.process_frames(_reader(shipment), begin, end, shipment.max_range_sigma, threads=1)
    except _omniprof.Error as e:
        raise RangeError(f"{shipment.dataset}: frames {begin}..{end - 1} on worker {_worker_name()}: {e}",
                         shipment.dataset, begin, end, _worker_name()) from None


def _process_refined(shipment, frames):
    """The task of a refined dataset: all of it -> (points, frames, summary, trajectory)."""
    try:
        return _omniprof.process_frames_refined(_reader(shipment), shipment.max_range_sigma, threads=1,
                                                refiner=shipment.refinement.options())
    except _omniprof.Error as e:
        raise RangeError(f"{shipment.dataset}: frames 0..{frames - 1} (refined together) on worker "
                         f"{_worker_name()}: {e}", shipment.dataset, 0, frames, _worker_name()) from None


def trajectory_beside(output):
    """Where a refined dataset's trajectory goes by default: DIR/NAME.trajectory.csv beside
    DIR/NAME.EXT, its first output (distinct for every dataset of an output directory)."""
    path = Path(os.fspath(output))
    return str(path.with_name(path.stem + ".trajectory.csv"))


def _add(total, part):
    """Sums range summaries into the dataset's (`process --json` keys)."""
    if total is None:
        return dict(part)
    had_frames = total["processed_frames"]
    for key, value in part.items():
        if key not in ("min_frame_coverage", "ignored_tail", "threads", "fps"):
            total[key] += value
    if part["processed_frames"]:
        coverage = part["min_frame_coverage"]
        total["min_frame_coverage"] = min(total["min_frame_coverage"], coverage) if had_frames else coverage
    return total


# Times a task whose result was lost while being gathered is submitted again.
_RESUBMITS = 2


class _Job:
    """One dataset: its ranges as futures, merged into its outputs in order."""

    def __init__(self, dataset, outputs, sensor, max_range_sigma, cloud, trajectory=None, refinement=None):
        self.dataset = os.fspath(dataset)
        self.outputs = [os.fspath(o) for o in outputs]
        self.shipment, self.frames = _shipment(dataset, sensor, max_range_sigma, refinement)
        self.cloud = cloud
        self.trajectory = trajectory  # refined: where the trajectory goes; None: not refined
        self.futures, self.scattered, self.tasks = [], None, []

    def submit(self, client, frames_per_task, first_priority):
        shipment = self.shipment
        scattered = _scatter_to_all(client, shipment)
        if shipment.refinement is not None:
            self.tasks = [(_process_refined, (scattered, self.frames), f"omniprof-refined-{shipment.token}",
                           first_priority)]
        else:
            ranges = _omniprof.split_frames(self.frames, frames_per_task)
            # Earlier frames first, so that results arrive about in the order they are merged.
            self.tasks = [(_process_range, (scattered, b, e), f"omniprof-range-{shipment.token}-{b}",
                           first_priority - i) for i, (b, e) in enumerate(ranges)]
        self.client, self.scattered = client, scattered
        self.futures = [self._submit(i) for i in range(len(self.tasks))]

    def _submit(self, i, attempt=0):
        fn, args, key, priority = self.tasks[i]
        return self.client.submit(fn, *args, key=key if attempt == 0 else f"{key}-again{attempt}",
                                  priority=priority, pure=False)

    def _result(self, i):
        """Task i's result. A result lost with its worker while it was being gathered comes
        back cancelled (a known race in distributed): such a task is submitted again."""
        for attempt in range(1, _RESUBMITS + 2):
            try:
                return self.futures[i].result()
            except CancelledError:
                if attempt > _RESUBMITS:
                    raise
                self.futures[i].release()
                self.futures[i] = self._submit(i, attempt)

    def merge(self):
        """Writes the outputs; returns the summary or a DatasetFailed (outputs discarded)."""
        # The sensor the workers parse: its rays and mount go into the files as with `process`.
        sensor = _omniprof.parse_sensor(self.shipment.sensor_text, self.shipment.sensor_source)
        writers = [self.cloud.open(o, sensor) for o in self.outputs]
        summary, errors, trajectory = None, [], None
        try:
            for i in range(len(self.futures)):
                try:
                    points, frames, part, *refined = self._result(i)
                except (RangeError, KilledWorker) as e:  # KilledWorker: the range killed every worker it met
                    errors.append(e)
                    continue
                finally:
                    self.futures[i].release()
                if not errors:
                    for writer in writers:
                        writer.write_frames(points, frames)
                    summary = _add(summary, part)
                    trajectory = refined[0] if refined else None
                del points, frames
            if errors:
                return DatasetFailed(self.dataset, errors)
            for writer in writers:
                writer.commit()
            if trajectory is not None:  # after the clouds, as `process --refine` writes it
                _omniprof.write_odometry(self.trajectory, trajectory)
                summary["refinement"]["trajectory"] = self.trajectory
        finally:
            for writer in writers:
                writer.discard()  # after commit() a no-op; otherwise the temporary file goes
            self.scattered.release()
        summary["outputs"] = self.outputs
        summary["dataset"] = self.dataset
        return summary


def _scatter_to_all(client, shipment, attempts=5):
    """Every worker gets a copy: a worker lost mid-run must not take the only one with it.

    A worker that dies while the copies go out closes its stream (OSError), or leaves the
    scheduler's replication one worker short ("Sample larger than population", a
    ValueError from distributed's replicate); the scheduler drops it within moments, so the
    broadcast is tried again to the workers that are left.
    """
    for attempt in range(attempts):
        try:
            return client.scatter(shipment, broadcast=True, hash=False)
        except (OSError, ValueError):  # OSError: distributed's CommClosedError, StreamClosedError
            if attempt == attempts - 1:
                raise
            time.sleep(0.5 * (attempt + 1))


def _check_outputs(outputs, cloud):
    # A bad extension, option or an unwritable folder fails before any work (the writers' own checks).
    for output in outputs:
        cloud.open(output).discard()


def _progress(jobs):
    """Dask's text progress bar, one dataset after the other, while the client merges."""
    def show():
        for job in jobs:
            distributed.progress(job.futures, multi=False)
    thread = threading.Thread(target=show, name="omniprof-progress", daemon=True)
    thread.start()
    return thread


class _LocalClient:
    """A LocalCluster of `workers` single-threaded worker processes and its client; prints
    the dashboard link. The workers' scratch space is a temporary directory of its own,
    removed by close(): Dask's default, dask-worker-space in the system's temporary
    directory, outlives the call."""

    def __init__(self, workers):
        self._scratch = tempfile.TemporaryDirectory(prefix="omniprof-dask-")
        self._cluster = None
        self.client = None
        try:
            dashboard = importlib.util.find_spec("bokeh") is not None
            self._cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                                     dashboard_address=":8787" if dashboard else None,
                                                     local_directory=self._scratch.name)
            self.client = distributed.Client(self._cluster)
            _print_dashboard(self.client, dashboard)
        except BaseException:
            self.close()
            raise

    def close(self):
        try:
            if self.client is not None:
                self.client.close()
            if self._cluster is not None:
                self._cluster.close()
        finally:
            self._scratch.cleanup()


def _print_dashboard(client, available=True):
    services = client.scheduler_info().get("services", {})
    if available and "dashboard" in services:
        print(f"omniprof: dashboard at {client.dashboard_link}", file=sys.stderr)
    else:
        print("omniprof: no dashboard (the scheduler has none; it needs python3-bokeh)", file=sys.stderr)


def _trajectories(refine, trajectories, outputs):
    """Each dataset's trajectory path when refined, else None each."""
    if trajectories is not None and not refine:
        raise ValueError("trajectories: needs refine=True")
    if not refine:
        return [None] * len(outputs)
    if trajectories is None:
        return [trajectory_beside(per[0]) for per in outputs]
    if len(trajectories) != len(outputs):
        raise ValueError("trajectories: give one path for each dataset")
    return [os.fspath(t) for t in trajectories]


def process_many(datasets, sensor=None, outputs=None, client=None, frames_per_task=DEFAULT_FRAMES_PER_TASK,
                 refine=False, max_range_sigma=None, progress=None, cloud=CloudOptions(), trajectories=None):
    """Processes datasets on a Dask cluster; returns one summary dict per dataset (the
    keys of `omniprof process --json`, plus dataset and outputs).

    outputs: one entry per dataset, a cloud path or a list of them (.obj, .ply, .pcd, .las,
    .mcap: every format `omniprof process` writes). cloud: CloudOptions, the writers' options
    of `process` (organised PCD, PLY colour, LAS CRS). sensor: a sensor file for every dataset
    instead of each one's sensor.json. client: a distributed.Client; None starts a
    LocalCluster (one worker per core) for the call. progress: Dask's progress bar
    (default: when stdout is a terminal).

    Every dataset's ranges are submitted at once, so the cluster works on them all; a
    range whose frames are corrupt fails alone (RangeError names dataset, frames, worker
    and file), the other ranges and datasets finish, and ProcessManyError is raised at
    the end with every result. A failed dataset leaves nothing under its outputs' names.

    refine=True (or a Refinement, e.g. Refinement(straight_walls=True)): `process --refine`
    of each dataset, one task each (the drive is refined as a whole; frames_per_task does
    not apply), its summary with the `refinement` report; the refined trajectory is written
    to `trajectories` (one path a dataset) or, by default, trajectory_beside() the dataset's
    first output, after its clouds.
    """
    refinement = Refinement() if refine is True else (refine or None)
    datasets = list(datasets)
    if outputs is None or len(outputs) != len(datasets):
        raise ValueError("outputs: give one output (a path or a list of paths) for each dataset")
    outputs = [[o] if isinstance(o, (str, os.PathLike)) else list(o) for o in outputs]
    trajectories = _trajectories(refinement is not None, trajectories, outputs)
    _check_outputs([o for per in outputs for o in per], cloud)
    own = _LocalClient(None) if client is None else None
    try:
        return _run(own.client if own else client, datasets, outputs, sensor, frames_per_task,
                    max_range_sigma, progress, cloud, trajectories, refinement)
    finally:
        if own:
            own.close()


def _run(client, datasets, outputs, sensor, frames_per_task, max_range_sigma, progress, cloud, trajectories,
         refinement):
    start = time.monotonic()
    # Every dataset is opened before any work: a missing one fails the call at once.
    jobs = [_Job(dataset, outs, sensor, max_range_sigma, cloud, trajectory, refinement)
            for dataset, outs, trajectory in zip(datasets, outputs, trajectories)]
    priority = 0
    for job in jobs:
        job.submit(client, frames_per_task, priority)
        priority -= len(job.futures)
    if progress is None:
        progress = sys.stdout.isatty()
    bar = _progress(jobs) if progress else None
    results = []
    for job in jobs:
        result = job.merge()
        if isinstance(result, dict):  # seconds: from the start of the call to this dataset's commit
            result["seconds"] = time.monotonic() - start
            result["fps"] = result["frames"] / result["seconds"] if result["seconds"] > 0 else 0.0
        results.append(result)
    if bar is not None:
        bar.join()
    if any(isinstance(r, DatasetFailed) for r in results):
        raise ProcessManyError(results)
    return results


def process_dataset(dataset, output, sensor=None, client=None, frames_per_task=DEFAULT_FRAMES_PER_TASK,
                    refine=False, max_range_sigma=None, progress=None, cloud=CloudOptions(), trajectory=None):
    """One dataset on the cluster: process_many([dataset], ...)[0]; a failure raises its
    DatasetFailed."""
    try:
        return process_many([dataset], sensor, [output], client, frames_per_task, refine, max_range_sigma,
                            progress, cloud, None if trajectory is None else [trajectory])[0]
    except ProcessManyError as e:
        raise e.results[0] from None


def outputs_in(output_dir, datasets, fmt="ply"):
    """DIR/NAME.FMT for each dataset (NAME: its folder's name); two datasets of the same
    name are a ValueError."""
    names = {}
    for dataset in datasets:
        name = Path(os.path.abspath(os.fspath(dataset))).name
        if name in names:
            raise ValueError(f"datasets {names[name]} and {dataset} have the same name {name!r}: "
                             "their outputs would collide in the output directory")
        names[name] = dataset
    return [os.path.join(output_dir, f"{name}.{fmt.lstrip('.')}") for name in names]


def _parser():
    p = argparse.ArgumentParser(
        prog="omniprof process-many",
        description="Datasets to point clouds on a Dask cluster: DIR/NAME.EXT for each, identical to "
                    "`omniprof process` of each (docs/distributed.md).")
    p.add_argument("datasets", nargs="+", metavar="DATASET")
    p.add_argument("--output-dir", required=True, metavar="DIR")
    p.add_argument("--format", default="ply", metavar="EXT",
                   help="cloud format by extension: obj, ply, pcd, las, mcap (default ply)")
    p.add_argument("--color", default="none", choices=["none", "height", "intensity", "range_sigma"],
                   help="PLY colour, as omniprof process --color")
    p.add_argument("--organized", action="store_true", help="PCD: organised, as omniprof process --organized")
    p.add_argument("--crs", default="", metavar="CRS", help="LAS: the world frame's CRS, as omniprof process --crs")
    p.add_argument("--scheduler", metavar="ADDR", help="Dask scheduler (tcp://HOST:PORT or a scheduler file)")
    p.add_argument("--workers", type=int, metavar="N", help="local cluster size without --scheduler (default: cores)")
    p.add_argument("--sensor", metavar="FILE", help="sensor file for every dataset instead of its sensor.json")
    p.add_argument("--frames-per-task", type=int, default=DEFAULT_FRAMES_PER_TASK, metavar="N")
    p.add_argument("--max-range-sigma", type=float, metavar="M")
    p.add_argument("--refine", action="store_true",
                   help="correct the odometry first, as omniprof process --refine: a task per dataset; "
                        "DIR/NAME.trajectory.csv beside each cloud")
    p.add_argument("--straight-walls", action="store_true",
                   help="with --refine: remove the odometry's heading drift first, as omniprof process "
                        "--refine --straight-walls")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    return p


def _usage_error(parser, message):
    print(f"omniprof: error: {message}\n{parser.format_usage().rstrip()}", file=sys.stderr)
    sys.exit(2)


class _RemoteClient:
    """A client of a running scheduler (its address or scheduler file); close() leaves the
    cluster running."""

    def __init__(self, scheduler):
        if os.path.isfile(scheduler):
            self.client = distributed.Client(scheduler_file=scheduler)
        else:
            self.client = distributed.Client(scheduler, timeout="30s")
        _print_dashboard(self.client)

    def close(self):
        self.client.close()


def _connect(args):
    return _LocalClient(args.workers) if args.scheduler is None else _RemoteClient(args.scheduler)


def main(argv=None):
    parser = _parser()
    parser.error = lambda message: _usage_error(parser, message)
    args = parser.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        _usage_error(parser, "--workers must be at least 1")
    if args.straight_walls and not args.refine:
        _usage_error(parser, "--straight-walls needs --refine")
    if args.workers is not None and args.scheduler is not None:
        _usage_error(parser, "--workers sizes a local cluster: it cannot go with --scheduler")
    if args.frames_per_task < 1:
        _usage_error(parser, "--frames-per-task must be at least 1")
    try:
        os.makedirs(args.output_dir, exist_ok=True)
        outputs = outputs_in(args.output_dir, args.datasets, args.format)
        cloud = CloudOptions(args.organized, args.color, args.crs)
        _check_outputs(outputs, cloud)
        connection = _connect(args)
    except (ValueError, OSError, _omniprof.Error) as e:
        print(f"omniprof: error: {e}", file=sys.stderr)
        return 1
    try:
        refinement = Refinement(args.straight_walls) if args.refine else None
        trajectories = _trajectories(args.refine, None, [[o] for o in outputs])
        results = _run(connection.client, args.datasets, [[o] for o in outputs], args.sensor, args.frames_per_task,
                       args.max_range_sigma, None if not args.json else False, cloud, trajectories, refinement)
        failed = []
    except ProcessManyError as e:
        results = e.results
        failed = [r for r in results if isinstance(r, DatasetFailed)]
    except (ValueError, OSError, _omniprof.Error) as e:
        print(f"omniprof: error: {e}", file=sys.stderr)
        return 1
    finally:
        connection.close()
    _report(results, args.json)
    for f in failed:
        print(f"omniprof: error: {f}", file=sys.stderr)
    return 1 if failed else 0


def _report(results, as_json):
    done = [r for r in results if isinstance(r, dict)]
    if as_json:
        doc = {"datasets": [r if isinstance(r, dict) else {"dataset": r.dataset, "error": str(r)} for r in results],
               "frames": sum(r["frames"] for r in done), "points": sum(r["points"] for r in done),
               "failed": len(results) - len(done)}
        print(json.dumps(doc, indent=2))
        return
    for r in done:
        written = list(r["outputs"])
        if "refinement" in r:
            refinement = r["refinement"]
            written.append(f"{refinement['trajectory']} (refined: RMS {refinement['rms_before'] * 1e3:.2f} -> "
                           f"{refinement['rms_after'] * 1e3:.2f} mm)")
        print(f"{r['dataset']}: {r['frames']} frames ({r['processed_frames']} processed, "
              f"{r['skipped_frames']} outside the odometry span) -> {r['points']} points, wrote "
              f"{', '.join(written)}")


if __name__ == "__main__":
    # Run as `python -m omniprof.distributed`, this file is __main__: take the tasks from the
    # importable module, so that Dask ships them by reference rather than pickling this
    # module's globals (its reader cache and lock) by value.
    from omniprof import distributed as _module

    sys.exit(_module.main())

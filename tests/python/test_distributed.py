# SPDX-License-Identifier: BSD-3-Clause
"""omniprof.distributed on an in-process LocalCluster, and the frame-range bindings under it.
The real scheduler and worker processes: tests/integration/test_dask_cluster.py."""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import omniprof

distributed = pytest.importorskip("distributed")
from omniprof import distributed as od  # noqa: E402


# Wheel odometry as a robot has it (docs/simulation.md): something for the refiner to correct.
JITTER = {"odometry_error": {"jitter_position": 0.005, "jitter_rotation_deg": 0.3, "scale": 0.01}}


def write_corridor(path, frames, seed, fmt, rays=None, config=None):
    vs = omniprof.VirtualSensor("corridor", frames=frames, seed=seed, config=config)
    sensor = vs.sensor
    if rays is not None:  # the LAS scan angle and the organised PCD width follow the sensor's rays
        sensor.extraction.rays = rays
    with omniprof.DatasetWriter(path, sensor, format=fmt) as w:
        for k in range(len(vs)):
            w.write_frame(vs.render(k), index=k, timestamp_ns=vs.timestamp_ns(k))
        # The odometry (at its own rate) ends short of the first and the last frame: both skipped.
        odometry = vs.odometry()
        first, last = vs.timestamp_ns(0), vs.timestamp_ns(len(vs) - 1)
        w.write_odometry(odometry[(odometry[:, 0] > first) & (odometry[:, 0] < last)])
    return path


@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    root = tmp_path_factory.mktemp("datasets")
    return [write_corridor(root / "raw_a", 7, 1, "raw"), write_corridor(root / "png_b", 5, 2, "png"),
            write_corridor(root / "raw_c", 5, 3, "raw", rays=1000)]


@pytest.fixture(scope="module")
def jittered(tmp_path_factory):
    root = tmp_path_factory.mktemp("jittered")
    return [write_corridor(root / "jit_a", 40, 4, "raw", config=JITTER),
            write_corridor(root / "jit_b", 30, 5, "png", config=JITTER)]


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as c:
        yield c


def reference(dataset, out, cloud=od.CloudOptions()):
    omniprof.process(dataset, [out], threads=2, organized=cloud.organized, color=cloud.color, crs=cloud.crs)
    return out.read_bytes()


def test_package_keeps_the_module_surface():
    assert omniprof.__version__ == omniprof._omniprof.__version__
    assert omniprof.DatasetReader.__module__ == "omniprof"
    assert issubclass(omniprof.FormatError, omniprof.Error)


def test_split_frames_covers_every_frame_in_order():
    assert omniprof.split_frames(10, 4) == [(0, 4), (4, 8), (8, 10)]
    with pytest.raises(omniprof.ConfigError):
        omniprof.split_frames(10, 0)


def test_frame_ranges_concatenate_to_the_whole_run(tmp_path, datasets):
    ds = datasets[0]
    whole = reference(ds, tmp_path / "whole.ply")
    reader = omniprof.DatasetReader(ds, sensor=omniprof.load_sensor(ds / "sensor.json"),
                                    odometry=omniprof.DatasetReader(ds).odometry_records)
    results = [omniprof.process_frames(reader, b, e) for b, e in omniprof.split_frames(len(reader), 3)]
    assert sum(summary["skipped_frames"] for _, _, summary in results) == 2
    omniprof.write_cloud(tmp_path / "parts.ply", np.concatenate([points for points, _, _ in results]))
    assert (tmp_path / "parts.ply").read_bytes() == whole
    # The frames begun: all but the two outside the odometry span, each with its points and pose.
    frames = np.concatenate([f for _, f, _ in results])
    assert frames.dtype == omniprof.frame_dtype and frames["index"].tolist() == list(range(1, len(reader) - 1))
    assert frames["points"].tolist() == [np.count_nonzero(np.concatenate([p for p, _, _ in results])["frame"] == k)
                                         for k in frames["index"]]
    assert frames["timestamp_ns"].tolist() == [reader.timestamp_ns(k) for k in frames["index"]]
    assert not np.allclose(frames["world_base"][0], frames["world_base"][-1])
    with pytest.raises(omniprof.ConfigError, match="outside the dataset"):
        omniprof.process_frames(reader, 5, 9)


def test_odometry_records_keep_nanoseconds(tmp_path):
    ds = tmp_path / "ds"
    with omniprof.DatasetWriter(ds, omniprof.default_sensor(320, 240)) as w:
        w.write_frame(np.zeros((240, 320), np.uint8), index=0, timestamp_ns=0)
    t = 1_700_000_000_123_456_789  # epoch nanoseconds: more than a double holds
    (ds / "odometry.csv").write_text(f"timestamp_ns,x,y,z,qw,qx,qy,qz\n{t},0,0,0,1,0,0,0\n{t + 1},1,0,0,1,0,0,0\n")
    records = omniprof.DatasetReader(ds).odometry_records
    assert records.dtype == omniprof.odometry_dtype and records["timestamp_ns"].tolist() == [t, t + 1]
    again = omniprof.DatasetReader(ds, odometry=records[:1]).odometry_records
    assert again["timestamp_ns"].tolist() == [t]


@pytest.mark.parametrize("ext", ["ply", "obj", "pcd", "las", "mcap"])
def test_process_many_equals_process(tmp_path, datasets, client, ext):
    outputs = od.outputs_in(tmp_path, datasets, ext)
    results = od.process_many(datasets, outputs=outputs, client=client, frames_per_task=2, progress=False)
    for ds, out, result in zip(datasets, outputs, results):
        assert open(out, "rb").read() == reference(ds, tmp_path / f"ref.{ext}")
        assert result["frames"] == len(omniprof.DatasetReader(ds)) and result["skipped_frames"] == 2
    assert sorted(os.listdir(tmp_path)) == sorted([os.path.basename(o) for o in outputs] + [f"ref.{ext}"])


def test_process_dataset_writes_several_formats(tmp_path, datasets, client):
    ds = datasets[1]
    result = od.process_dataset(ds, [tmp_path / "c.ply", tmp_path / "c.obj"], client=client, frames_per_task=1)
    assert (tmp_path / "c.ply").read_bytes() == reference(ds, tmp_path / "r.ply")
    assert (tmp_path / "c.obj").read_bytes() == reference(ds, tmp_path / "r.obj")
    assert result["points"] == len(omniprof.read_cloud(tmp_path / "c.ply"))


@pytest.mark.parametrize("ext, cloud", [("pcd", od.CloudOptions(organized=True)),
                                        ("ply", od.CloudOptions(color="intensity")),
                                        ("las", od.CloudOptions(crs="EPSG:25832"))])
def test_process_many_takes_the_writer_options_of_process(tmp_path, datasets, client, ext, cloud):
    ds = datasets[2]  # 1000 rays: the organised PCD's width
    od.process_dataset(ds, tmp_path / f"c.{ext}", client=client, frames_per_task=2, cloud=cloud)
    assert (tmp_path / f"c.{ext}").read_bytes() == reference(ds, tmp_path / f"r.{ext}", cloud)


def test_a_range_that_comes_back_cancelled_is_submitted_again(tmp_path, datasets, client):
    # What distributed reports when the worker holding a result dies while it is gathered.
    out = tmp_path / "a.ply"
    job = od._Job(datasets[0], [out], None, None, od.CloudOptions())
    job.submit(client, 2, 0)
    client.cancel(job.futures[1])
    result = job.merge()
    assert result["frames"] == len(omniprof.DatasetReader(datasets[0]))
    assert out.read_bytes() == reference(datasets[0], tmp_path / "ref.ply")


def test_write_frames_checks_the_point_count(tmp_path, datasets):
    reader = omniprof.DatasetReader(datasets[0])
    points, frames, _ = omniprof.process_frames(reader, 1, 3)
    with omniprof.open_cloud_writer(tmp_path / "x.mcap", sensor=reader.sensor) as w:
        with pytest.raises(ValueError, match="points"):
            w.write_frames(points[:-1], frames)
        with pytest.raises(ValueError, match="frame_dtype"):
            w.write_frames(points, np.zeros(2))
        w.discard()
    assert os.listdir(tmp_path) == []


def test_a_corrupt_frame_fails_its_dataset_alone(tmp_path, datasets, client):
    bad = shutil.copytree(datasets[1], tmp_path / "bad")
    victim = sorted((bad / "frames").iterdir())[2]
    victim.write_bytes(b"not a png")
    out = tmp_path / "out"
    out.mkdir()
    outputs = od.outputs_in(out, [datasets[0], bad])
    with pytest.raises(od.ProcessManyError) as caught:
        od.process_many([datasets[0], bad], outputs=outputs, client=client, frames_per_task=2)
    good, failed = caught.value.results
    assert good["points"] > 0 and isinstance(failed, od.DatasetFailed)
    assert len(failed.errors) == 1 and (failed.errors[0].begin, failed.errors[0].end) == (2, 4)
    message = str(failed)
    assert str(bad) in message and victim.name in message and "frames 2..3" in message
    assert os.listdir(out) == ["raw_a.ply"]  # nothing of the failed dataset, no temporary file


def test_bad_arguments_fail_before_any_work(tmp_path, datasets, client):
    with pytest.raises(omniprof.ConfigError):
        od.process_many(datasets[:1], outputs=[tmp_path / "x.xyz"], client=client)
    with pytest.raises(ValueError, match="one output"):
        od.process_many(datasets, outputs=[tmp_path / "x.ply"], client=client)
    with pytest.raises(omniprof.IoError, match="does not exist"):
        od.process_many([tmp_path / "missing"], outputs=[tmp_path / "m.ply"], client=client)
    with pytest.raises(ValueError, match="same name"):
        od.outputs_in(tmp_path, [datasets[0], tmp_path / "raw_a"])
    with pytest.raises(ValueError, match="needs refine=True"):
        od.process_many(datasets, outputs=od.outputs_in(tmp_path, datasets), client=client,
                        trajectories=[tmp_path / "t.csv"] * 3)
    with pytest.raises(ValueError, match="one path for each dataset"):
        od.process_many(datasets, outputs=od.outputs_in(tmp_path, datasets), client=client, refine=True,
                        trajectories=[tmp_path / "t.csv"])
    assert os.listdir(tmp_path) == []


# A refined dataset is one task; its cloud and trajectory equal process --refine's, byte for byte.
def test_a_refined_dataset_takes_the_refinement_settings(tmp_path, jittered, client):
    result = od.process_dataset(jittered[1], tmp_path / "w.ply", client=client, progress=False,
                                refine=od.Refinement(straight_walls=True))
    assert "heading_bias" in result["refinement"]
    plain = od.process_dataset(jittered[1], tmp_path / "p.ply", client=client, progress=False, refine=True)
    assert "heading_bias" not in plain["refinement"]


def test_process_many_refine_equals_process_refine(tmp_path, jittered, client):
    (tmp_path / "many").mkdir()
    outputs = od.outputs_in(tmp_path / "many", jittered, "ply")
    results = od.process_many(jittered, outputs=outputs, client=client, refine=True, progress=False)
    for ds, out, result in zip(jittered, outputs, results):
        ref = omniprof.process(ds, [tmp_path / "ref.ply"], threads=1, refine=True, trajectory=tmp_path / "ref.csv")
        assert open(out, "rb").read() == (tmp_path / "ref.ply").read_bytes()
        trajectory = od.trajectory_beside(out)
        assert open(trajectory, "rb").read() == (tmp_path / "ref.csv").read_bytes()
        refinement = result["refinement"]
        assert refinement["trajectory"] == trajectory
        assert refinement["window_count"] == ref["refinement"]["window_count"]
        assert refinement["rms_after"] < refinement["rms_before"]
        assert result["points"] == ref["points"] and result["skipped_frames"] == 2
    assert sorted(os.listdir(tmp_path / "many")) == [
        "jit_a.ply", "jit_a.trajectory.csv", "jit_b.ply", "jit_b.trajectory.csv"]


def test_a_refined_dataset_that_fails_leaves_nothing(tmp_path, jittered, client):
    bad = shutil.copytree(jittered[1], tmp_path / "bad")
    sorted((bad / "frames").iterdir())[3].write_bytes(b"not a png")
    (tmp_path / "out").mkdir()
    with pytest.raises(od.DatasetFailed, match="refined together") as caught:
        od.process_dataset(bad, tmp_path / "out" / "bad.ply", client=client, refine=True, progress=False)
    assert "00000003.png" in str(caught.value)
    assert os.listdir(tmp_path / "out") == []


def cli(*args, env=None):
    binary = os.environ.get("OMNIPROF_BIN")
    if not binary:
        pytest.skip("OMNIPROF_BIN not set (run through CTest)")
    return subprocess.run([binary, "process-many", *map(str, args)], capture_output=True, text=True, timeout=120,
                          env=env)


@pytest.mark.parametrize("args", [[], ["ds"], ["ds", "--output-dir", "o", "--workers", "0"],
                                  ["ds", "--output-dir", "o", "--workers", "2", "--scheduler", "tcp://x:1"],
                                  ["ds", "--output-dir", "o", "--frames-per-task", "0"],
                                  ["ds", "--output-dir", "o", "--straight-walls"]])
def test_cli_usage_errors_exit_2(args):
    out = cli(*args)
    assert out.returncode == 2 and out.stderr.startswith("omniprof: error: "), out.stderr


def test_cli_runtime_errors_exit_1(tmp_path, datasets):
    out = cli(tmp_path / "missing", "--output-dir", tmp_path / "o", "--workers", "1")
    assert out.returncode == 1 and "omniprof: error: " in out.stderr and "missing" in out.stderr
    out = cli(datasets[0], "--output-dir", tmp_path / "o", "--format", "xyz")
    assert out.returncode == 1 and "xyz" in out.stderr
    out = cli(tmp_path / "missing", "--output-dir", tmp_path / "o", "--refine")
    assert out.returncode == 1 and "missing" in out.stderr


def test_cli_refine_writes_cloud_and_trajectory(tmp_path, jittered):
    # The local cluster's scratch space goes with it: nothing is left in the temporary directory.
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    out_dir = tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k != "DASK_TEMPORARY_DIRECTORY"}
    env["TMPDIR"] = str(scratch)
    out = cli(jittered[1], "--output-dir", out_dir, "--refine", "--straight-walls", "--workers", "1",
              "--json", env=env)
    assert out.returncode == 0, out.stderr
    assert os.listdir(scratch) == []
    doc = json.loads(out.stdout)
    refinement = doc["datasets"][0]["refinement"]
    assert refinement["heading_bias"]["walls"] == 0  # 30 frames: no straight stretch of 2 m
    assert refinement["trajectory"] == str(out_dir / "jit_b.trajectory.csv")
    assert len(omniprof.read_odometry(out_dir / "jit_b.trajectory.csv")) == doc["frames"] - 2
    assert sorted(os.listdir(out_dir)) == ["jit_b.ply", "jit_b.trajectory.csv"]

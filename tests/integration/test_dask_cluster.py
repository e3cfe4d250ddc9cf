# SPDX-License-Identifier: BSD-3-Clause
"""`omniprof process-many` against a real Dask cluster on loopback: dask-scheduler and two
dask-worker processes, started here (run in a network namespace of its own by CTest), on
three simulated corridors (one with a sensor of 1000 rays, not the default 2048). Outputs
must equal `omniprof process` byte for byte, as MCAP (per-frame poses) and LAS (the scan
angle from the rays), also when a worker is SIGKILLed halfway."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

OMNIPROF = os.environ["OMNIPROF_BIN"]
HERE = Path(__file__).parent


def run(*args, **kw):
    return subprocess.run([OMNIPROF, *map(str, args)], check=True, capture_output=True, text=True, **kw)


def wait_for(condition, what, timeout=120):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.02)  # polling the condition, not a guess at how long it takes


@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    root = tmp_path_factory.mktemp("data")
    out = []
    for name, seed, fmt in [("alpha", 1, "raw"), ("beta", 2, "png"), ("gamma", 3, "raw")]:
        run("simulate", "corridor", "--frames", 12, "--seed", seed, "--format", fmt, "--output", root / name)
        if name == "gamma":
            sensor = json.loads((root / name / "sensor.json").read_text())
            sensor["extraction"]["rays"] = 1000
            (root / name / "sensor.json").write_text(json.dumps(sensor))
        run("process", root / name, "--output", root / f"{name}.mcap", "--output", root / f"{name}.las",
            "--threads", 2)
        out.append(root / name)
    return out


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    work = tmp_path_factory.mktemp("cluster")
    env = dict(os.environ, PYTHONPATH=os.environ["OMNIPROF_PYTHONPATH"],
               OMNIPROF_TEST_ARM=str(work / "arm"), OMNIPROF_TEST_HELD=str(work / "held"))
    scheduler_file = work / "scheduler.json"
    common = ["--no-dashboard"]
    procs = [subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", "0", "--scheduler-file",
                               str(scheduler_file), *common], env=env, stderr=subprocess.DEVNULL)]
    try:
        wait_for(scheduler_file.exists, "the scheduler file")
        worker = ["dask-worker", "--scheduler-file", str(scheduler_file), "--nthreads", "1", "--no-nanny",
                  "--host", "127.0.0.1", *common]
        held = subprocess.Popen(worker + ["--name", "held", "--preload", str(HERE / "dask_hold_preload.py")],
                                env=env, stderr=subprocess.DEVNULL)
        procs.append(held)
        procs.append(subprocess.Popen(worker + ["--name", "other"], env=env, stderr=subprocess.DEVNULL))
        from distributed import Client
        with Client(scheduler_file=str(scheduler_file), timeout="60s") as c:
            c.wait_for_workers(2, timeout=120)
            address = c.scheduler.address
        yield {"address": address, "work": work, "held": held, "env": env}
    finally:
        for p in procs:
            p.kill()
            p.wait()


def same_as_process(datasets, out_dir, ext):
    for ds in datasets:
        assert (out_dir / f"{ds.name}.{ext}").read_bytes() == (ds.parent / f"{ds.name}.{ext}").read_bytes(), ds.name


def test_three_datasets_equal_process(tmp_path, datasets, cluster):
    out = run("process-many", *datasets, "--output-dir", tmp_path / "out", "--scheduler", cluster["address"],
              "--frames-per-task", 5, "--format", "mcap", "--json", timeout=300)
    assert '"failed": 0' in out.stdout
    same_as_process(datasets, tmp_path / "out", "mcap")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["alpha.mcap", "beta.mcap", "gamma.mcap"]


def test_a_worker_killed_halfway_changes_nothing(tmp_path, datasets, cluster):
    (cluster["work"] / "arm").touch()
    held = cluster["work"] / "held"
    job = subprocess.Popen([OMNIPROF, "process-many", *map(str, datasets), "--output-dir", str(tmp_path / "out"),
                            "--scheduler", cluster["address"], "--frames-per-task", "2", "--format", "las"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: held.exists() or job.poll() is not None, "the held worker's third range")
        assert held.exists(), job.communicate()
        os.kill(cluster["held"].pid, signal.SIGKILL)
        stdout, stderr = job.communicate(timeout=300)
    finally:
        job.kill()
    assert job.returncode == 0, stderr
    same_as_process(datasets, tmp_path / "out", "las")

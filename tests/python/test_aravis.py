# SPDX-License-Identifier: BSD-3-Clause
"""aravis: sources against Aravis's GigE Vision fake camera (omniprof_fake_camera) on 127.0.0.1.

Run by the `python_aravis` CTest test inside a network namespace of its own
(tests/support/netns_run.sh), which also says where the fake camera program is.
"""
import json
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import omniprof

FAKE = os.environ.get("OMNIPROF_FAKE_CAMERA")
XML = os.environ.get("OMNIPROF_FAKE_CAMERA_XML")
pytestmark = pytest.mark.skipif(not FAKE, reason="needs the fake camera in a network namespace (ctest -R python_aravis)")

FRAMES = 3


def small_config():
    """The corridor seen by a 320 x 240 camera with pixels scaled to keep the full field of view."""
    sensor = omniprof.default_sensor(320, 240)
    sensor.camera.pixel_size = 7e-6 * 2320 / 320
    return {"sensor": json.loads(sensor.to_json())}


class FakeCamera:
    """One omniprof_fake_camera process; it binds 127.0.0.1:3956, so one at a time."""

    def __init__(self, workdir, xml=XML, lost_ratio=0.0):
        self.workdir = workdir
        self.xml = xml
        self.lost_ratio = lost_ratio
        self.proc = None

    def start(self):
        config = self.workdir / "sim.json"
        config.write_text(json.dumps(small_config()))
        args = [FAKE, "corridor", "--frames", str(FRAMES), "--config", str(config)]
        if self.xml:
            args += ["--xml", self.xml]
        if self.lost_ratio:
            args += ["--lost-ratio", str(self.lost_ratio)]
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline().split()
        assert line[:1] == ["ready"], self.proc.stderr.read()
        return int(line[1]), int(line[2])

    def kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait()
        self.proc = None


@pytest.fixture
def camera(tmp_path):
    cam = FakeCamera(tmp_path)
    cam.start()
    yield cam
    cam.kill()


@pytest.fixture(scope="module")
def truth_frames():
    vs = omniprof.VirtualSensor("corridor", frames=FRAMES, config=small_config())
    return vs, [vs.render(k) for k in range(FRAMES)]


def uri(tmp_path, sensor=None, **options):
    query = {"packet_socket": "false", "width": 320, "height": 240, "frame_rate": 30, "buffer_count": 8}
    if sensor is not None:
        sensor.save(tmp_path / "sensor.json")
        query["sensor"] = tmp_path / "sensor.json"
    query.update(options)
    return "aravis:127.0.0.1?" + "&".join(f"{k}={v}" for k, v in query.items())


def first_frame(source, tries=20):
    for _ in range(tries):
        f = source.next(timeout=0.5)
        if f is not None:
            return f
    pytest.fail("no frame from the fake camera")


def test_frames_are_numpy_images_of_the_virtual_sensor(camera, truth_frames, tmp_path):
    vs, expected = truth_frames
    with omniprof.open(uri(tmp_path, vs.sensor)) as src:
        assert repr(src) == "<Source aravis:127.0.0.1>"
        assert src.sensor.camera.width == 320
        whole, indices = [], []
        # A loaded host can lose UDP packets on loopback too: such frames come marked incomplete.
        while len(whole) < 4 and len(indices) < 20:
            f = first_frame(src)
            indices.append(f.index)
            assert f.image.shape == (240, 320) and f.image.dtype == np.uint8
            assert not f.image.flags.writeable and f.bit_depth == 8
            if f.info["status"] == "ok":
                whole.append(f)
        c = src.counters()
    assert c["completed"] + c["incomplete"] == len(indices)
    assert indices == sorted(set(indices))
    assert len(whole) == 4
    for f in whole:
        # The fake shows the rendered frames in turn, by its frame id (the index).
        assert np.array_equal(f.image, expected[f.index % FRAMES])
    # The frames extract like the rendered images.
    profile = omniprof.Extractor(vs.sensor).extract_frame(whole[0])
    assert len(profile) > 1000 and profile.index == whole[0].index


def test_iteration_in_a_with_block_stops_acquisition_on_exit(camera, tmp_path):
    with omniprof.open(uri(tmp_path)) as src:
        seen = []
        for f in src:
            seen.append(f.index)
            if len(seen) == 5:
                break
    assert len(seen) == 5
    # Frames already in flight at the stop drain; then nothing more arrives.
    for _ in range(10):
        if src.next(timeout=0.3) is None:
            break
    assert src.next(timeout=0.5) is None
    # Iterating again starts acquisition again.
    assert next(iter(src)).index > seen[-1]
    src.stop()


def test_blocking_next_releases_the_gil(camera, tmp_path):
    src = omniprof.open(uri(tmp_path))  # not started: next() waits its whole timeout
    with Ticker() as t:
        assert src.next(timeout=1.0) is None
    assert t.during > 20


class Ticker:
    """Counts while another thread is in C++: a call holding the GIL lets it count not at all."""

    def __enter__(self):
        self.ticks = 0
        self.done = threading.Event()
        self.counting = threading.Event()
        self.thread = threading.Thread(target=self.run)
        self.thread.start()
        assert self.counting.wait(10), "the counting thread never started"
        self.start = self.ticks
        return self

    def run(self):
        while not self.done.is_set():
            self.ticks += 1
            self.counting.set()
            time.sleep(0.005)

    def __exit__(self, *exc):
        self.during = self.ticks - self.start
        self.done.set()
        self.thread.join()


def test_closing_a_source_whose_camera_vanished_releases_the_gil(camera, tmp_path):
    src = omniprof.open(uri(tmp_path))
    src.start()
    first_frame(src)
    camera.kill()
    with Ticker() as t:
        del src  # closing waits out the control channel's timeouts (seconds)
    assert t.during > 20


def test_counters(camera, tmp_path):
    with omniprof.open_source(uri(tmp_path)) as src:  # the C++ name works too
        for _ in range(3):
            first_frame(src)
        c = src.counters()
    assert set(c) == {"completed", "incomplete", "missing_packets", "underruns", "dropped", "reconnects"}
    assert c["completed"] + c["incomplete"] >= 3 and c["reconnects"] == 0


def test_lost_packets_give_incomplete_frames_counted(tmp_path):
    cam = FakeCamera(tmp_path, lost_ratio=0.05)
    cam.start()
    try:
        # ~60 packets a frame without resends: nearly every frame misses some.
        with omniprof.open(uri(tmp_path, packet_size=1400, packet_resend="false")) as src:
            statuses = [first_frame(src).info["status"] for _ in range(8)]
            c = src.counters()
        del src  # closed while the camera is there: closing after it went waits for control timeouts
    finally:
        cam.kill()
    assert "incomplete" in statuses
    assert c["incomplete"] == statuses.count("incomplete") and c["completed"] == statuses.count("ok")
    assert c["missing_packets"] > 0


def test_vanished_camera_is_device_lost_then_resumes(camera, tmp_path):
    src = omniprof.open(uri(tmp_path, reconnect_min_ms=100, reconnect_max_ms=300))
    src.start()
    last = first_frame(src).index
    camera.kill()
    with pytest.raises(omniprof.DeviceLostError, match="aravis:127.0.0.1"):
        for _ in range(100):
            f = src.next(timeout=0.2)
            if f is not None:
                last = f.index  # still in flight when the camera went
    # The iterator raises it too while the camera stays away; DeviceLostError is a DeviceError.
    with pytest.raises(omniprof.DeviceError):
        next(iter(src))
    camera.start()
    for _ in range(100):
        try:
            f = src.next(timeout=0.2)
        except omniprof.DeviceLostError:
            continue
        if f is not None:
            break
    assert f is not None, "capture did not resume"
    assert f.index == last + 1 and f.image.shape == (240, 320)
    assert src.counters()["reconnects"] == 1
    src.stop()


def test_refused_and_unknown_settings_are_config_errors(tmp_path):
    cam = FakeCamera(tmp_path, xml=None)  # the fake camera's own, smaller feature set
    cam.start()
    try:
        with pytest.raises(omniprof.ConfigError) as info:
            omniprof.open(uri(tmp_path, strobe_line="Line2"))
        assert info.value.key == "LineSelector" and "LineSelector" in str(info.value)
        with pytest.raises(omniprof.ConfigError) as info:
            omniprof.open(uri(tmp_path, width=5000))
        assert info.value.key == "Width"
        with pytest.raises(omniprof.ConfigError) as info:
            omniprof.open(uri(tmp_path, exposure=3))
        assert info.value.key == "exposure"
        with pytest.raises(omniprof.ConfigError) as info:
            omniprof.open("aravis:127.0.0.1", {"packet_socket": "false", "gain": "loud"})
        assert info.value.key == "gain"
    finally:
        cam.kill()


def test_unknown_device_is_a_device_error():
    with pytest.raises(omniprof.DeviceError, match="127.0.0.2"):
        omniprof.open("aravis:127.0.0.2?packet_socket=false")


def test_instrument_captures_the_fake_camera_into_a_complete_dataset(camera, truth_frames, tmp_path):
    vs, _ = truth_frames
    # The sensor file of the instrument, with acquisition options, as for `capture --config`.
    config = json.loads(vs.sensor.to_json())
    config["acquisition"] = {"packet_socket": "false", "width": 320, "height": 240, "frame_rate": 30}
    (tmp_path / "instrument.json").write_text(json.dumps(config))
    inst = omniprof.Instrument("aravis:127.0.0.1", sensor=tmp_path / "instrument.json")
    assert inst.sensor.camera.width == 320
    report = inst.capture(tmp_path / "d", frames=6, cloud=tmp_path / "d" / "cloud.ply")
    del inst  # the camera closes while it is still there
    assert report["frames"] == 6 and report["profiles"] == 6 and report["source"] == "aravis:127.0.0.1"
    assert report["completed"] + report["incomplete"] >= 6 and "error" not in report
    d = omniprof.DatasetReader(tmp_path / "d")
    assert len(d) == 6 and d.sensor.camera.width == 320
    assert (tmp_path / "d" / "cloud.ply").stat().st_size > 0
    # A camera has no odometry of its own: none is made up.
    assert len(d.odometry) == 0

# SPDX-License-Identifier: BSD-3-Clause
"""OmniProf's PLY, PCD and OBJ through Debian's Open3D (0.16): counts and values equal OmniProf's."""
import json

import numpy as np
import omniprof
import open3d as o3d
import pytest

FIELDS = ("intensity", "ray", "frame", "range_sigma")


def ours(path):
    return omniprof.read_cloud(path)


def test_tensor_ply_keeps_every_property(clouds):
    pc = o3d.t.io.read_point_cloud(str(clouds / "c.ply"))
    mine = ours(clouds / "c.ply")
    assert len(mine) == json.loads((clouds / "process.json").read_text())["points"] > 1000
    xyz = pc.point["positions"].numpy()
    assert xyz.shape == (len(mine), 3)
    for c, name in enumerate("xyz"):
        np.testing.assert_array_equal(xyz[:, c], mine[name])
    for name in FIELDS:
        assert name in pc.point, f"Open3D dropped '{name}'"
        np.testing.assert_array_equal(pc.point[name].numpy().ravel(), mine[name])
    np.testing.assert_array_equal(np.round(pc.point["time"].numpy().ravel() * 1e9).astype(np.int64), mine["time_ns"])


def test_tensor_pcd_keeps_every_field(clouds):
    pc = o3d.t.io.read_point_cloud(str(clouds / "c.pcd"))
    mine = ours(clouds / "c.pcd")
    np.testing.assert_array_equal(pc.point["positions"].numpy(), np.stack([mine["x"], mine["y"], mine["z"]], 1))
    np.testing.assert_array_equal(pc.point["intensity"].numpy().ravel(), mine["intensity"])


def test_legacy_readers_open_ply_and_pcd(clouds):
    mine = ours(clouds / "c.ply")
    for name in ("c.ply", "c.pcd"):
        pts = np.asarray(o3d.io.read_point_cloud(str(clouds / name)).points)
        np.testing.assert_allclose(pts, np.stack([mine["x"], mine["y"], mine["z"]], 1), rtol=0, atol=1e-6)


def test_obj_opens_as_vertices(clouds):
    # The tensor reader: the legacy o3d.io.read_triangle_mesh skips an OBJ without faces.
    mesh = o3d.t.io.read_triangle_mesh(str(clouds / "c.obj"))
    mine = ours(clouds / "c.ply")
    v = mesh.vertex["positions"].numpy()
    assert v.shape == (len(mine), 3)
    np.testing.assert_allclose(v, np.stack([mine["x"], mine["y"], mine["z"]], 1), rtol=0, atol=1e-6)


def test_colored_ply_shows_height(clouds):
    pc = o3d.t.io.read_point_cloud(str(clouds / "color.ply"))
    colors = pc.point["colors"].numpy().astype(float)
    if pc.point["colors"].dtype != o3d.core.uint8:
        colors *= 255  # Open3D may hand colours over as 0..1 floats
    z = pc.point["positions"].numpy()[:, 2]
    np.testing.assert_allclose(colors[np.argmin(z)], [68, 1, 84], atol=1)  # viridis at 0
    np.testing.assert_allclose(colors[np.argmax(z)], [253, 231, 37], atol=1)  # viridis at 1


def test_organized_pcd_is_the_range_image(clouds):
    text = (clouds / "organized.pcd").read_bytes().split(b"DATA binary\n")[0].decode()
    header = dict(line.split(" ", 1) for line in text.splitlines() if not line.startswith("#"))
    frames = json.loads((clouds / "process.json").read_text())["processed_frames"]
    assert (int(header["WIDTH"]), int(header["HEIGHT"])) == (2048, frames)
    pc = o3d.t.io.read_point_cloud(str(clouds / "organized.pcd"))
    finite = np.isfinite(pc.point["positions"].numpy()).all(axis=1)
    mine = ours(clouds / "organized.pcd")
    assert finite.sum() == len(mine) == len(ours(clouds / "c.ply"))
    np.testing.assert_array_equal(np.sort(mine["time_ns"]), np.sort(ours(clouds / "c.ply")["time_ns"]))


@pytest.mark.parametrize("name", ["c.ply", "c.pcd", "organized.pcd"])
def test_omniprof_reads_what_open3d_writes(clouds, tmp_path, name):
    pc = o3d.t.io.read_point_cloud(str(clouds / name))
    for ext in ("ply", "pcd"):
        out = tmp_path / f"o3d.{ext}"
        assert o3d.t.io.write_point_cloud(str(out), pc, write_ascii=(ext == "pcd"))
        back = ours(out)
        mine = ours(clouds / name)
        assert len(back) == len(mine)
        for field in ("x", "y", "z", "intensity"):
            np.testing.assert_array_equal(back[field], mine[field])

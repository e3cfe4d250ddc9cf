# SPDX-License-Identifier: BSD-3-Clause
"""PCL's converters (Debian pcl-tools) on OmniProf's clouds; OmniProf reads the results back identically."""
import subprocess

import numpy as np
import omniprof
import pytest

ALL = ("x", "y", "z", "intensity", "ray", "frame", "range_sigma", "time_ns")


def pcl(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def assert_same(a, b, fields=ALL, rtol=0.0):
    assert len(a) == len(b) > 1000
    for f in fields:
        if rtol and a[f].dtype.kind in "fi" and f not in ("ray", "frame"):
            np.testing.assert_allclose(a[f], b[f], rtol=rtol, atol=0, err_msg=f)
        else:
            np.testing.assert_array_equal(a[f], b[f], err_msg=f)


def test_ply_to_pcd(clouds, tmp_path):
    pcl("pcl_ply2pcd", str(clouds / "c.ply"), str(tmp_path / "p.pcd"))
    assert_same(omniprof.read_cloud(tmp_path / "p.pcd"), omniprof.read_cloud(clouds / "c.ply"))


def test_pcd_to_ply(clouds, tmp_path):
    pcl("pcl_pcd2ply", str(clouds / "c.pcd"), str(tmp_path / "p.ply"))
    assert_same(omniprof.read_cloud(tmp_path / "p.ply"), omniprof.read_cloud(clouds / "c.pcd"))


@pytest.mark.parametrize("mode", [0, 1])  # 0 ascii, 1 binary
def test_pcd_ascii_and_binary(clouds, tmp_path, mode):
    pcl("pcl_convert_pcd_ascii_binary", str(clouds / "c.pcd"), str(tmp_path / "m.pcd"), str(mode))
    # PCL's ASCII writer prints 7 significant digits; float32 needs 9 to be exact.
    assert_same(omniprof.read_cloud(tmp_path / "m.pcd"), omniprof.read_cloud(clouds / "c.pcd"),
                rtol=1e-6 if mode == 0 else 0.0)


def test_compressed_pcd_is_a_clear_error(clouds, tmp_path):
    pcl("pcl_convert_pcd_ascii_binary", str(clouds / "c.pcd"), str(tmp_path / "z.pcd"), "2")
    with pytest.raises(Exception, match="binary_compressed PCD is not supported"):
        omniprof.read_cloud(tmp_path / "z.pcd")

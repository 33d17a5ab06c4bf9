"""examples/python runs as its docstring says, and writes what it says."""
import os
import subprocess
import sys

import matplotlib.image
import numpy as np

import mscale
from conftest import SOURCE, data


def run_example(name, *args):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / name), *map(str, args)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_bunny(tmp_path):
    mesh = data("meshes/bun_zipper.ply")
    out = run_example("bunny.py", mesh, tmp_path)
    assert "pertinent scales" in out
    edited = mscale.read(str(tmp_path / "bunny_edited.ply"))
    source = mscale.read(str(mesh))
    assert np.array_equal(edited.faces, source.faces)  # the mesh keeps its triangles
    offset = edited.attributes["edit_offset"]
    assert offset.max() > 0 and offset.min() == 0  # edited near the head, untouched elsewhere
    png = matplotlib.image.imread(tmp_path / "bunny_head_scales.png")
    assert png.shape[:2] == (480, 840)


def test_open3d_arrays():
    out = run_example("open3d_arrays.py", data("scans/bunny-range/bun000.ply"))
    median = float(out.split("median ")[1].split(",")[0])
    assert median > 0.9999  # the same PCA as Open3D's, up to orientation

"""mscale.salient and mscale.export against the CLI, and the type stubs against the package."""
import ast
import json
import pathlib

import numpy as np
import pytest

import mscale
from conftest import cli, data
from test_api import same_bits


def test_salient_equals_the_cli(tmp_path):
    mesh_file = data("meshes/gargoyle_10k.off")
    out = tmp_path / "sal"
    cli("salient", mesh_file, "-o", out, "--radii", "0.05", "--viewpoints", 16, "--quiet")
    m = mscale.read(str(mesh_file))
    s = mscale.salient(m.points, m.faces, radii=[0.05], viewpoints=16)
    assert len(s.scales) == 1
    summary = json.loads((out / "salient.json").read_text())
    assert s.up == summary["up"] and s.up_rule == summary["up_rule"]
    scale = s.scales[0]
    ply = mscale.read(str(out / "classes_s0.ply"))
    assert same_bits(scale.vertex_class, ply.attributes["class"].astype(np.int32))
    assert same_bits(scale.saliency.astype(np.float32), ply.attributes["saliency"].astype(np.float32))
    views = json.loads((out / "viewpoints_s0.json").read_text())
    assert list(scale.view_order) == [v["view"] for v in views["ranking"]]
    features = json.loads((out / "features_s0.json").read_text())
    assert [f["grade"] for f in scale.features] == [f["grade"] for f in features["features"]]
    assert scale.classes == features["classes"]
    assert (scale.vertex_class >= 0).any()  # some salient feature, else the test shows little


def test_salient_refuses_what_the_cli_refuses():
    with pytest.raises(ValueError, match="needs faces"):
        mscale.salient(np.zeros((4, 3)), None)
    tetra = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    with pytest.raises(ValueError, match="curvature must be"):
        mscale.salient(tetra, faces, curvature="mean")
    with pytest.raises(ValueError, match="radii must be > 0"):
        mscale.salient(tetra, faces, radii=[0.0])


def test_export_writes_what_the_cli_writes(cli_analysis, tmp_path):
    cli("export", cli_analysis, "-o", tmp_path / "cli.ply", "--field", "beta,normal", "--scale", 3)
    mscale.export(str(cli_analysis), str(tmp_path / "py.ply"), fields=["beta", "normal"], scale=3)
    a, b = mscale.read(str(tmp_path / "cli.ply")), mscale.read(str(tmp_path / "py.ply"))
    assert same_bits(a.points, b.points) and same_bits(a.normals, b.normals)
    assert list(a.attributes) == list(b.attributes) and len(a.attributes) == 1
    for name in a.attributes:
        assert same_bits(a.attributes[name], b.attributes[name]), name
    # The PLYs differ only in the command of their header comments.
    strip = lambda p: [l for l in p.read_bytes().split(b"\n") if not l.startswith(b"comment command:")]
    assert strip(tmp_path / "cli.ply") == strip(tmp_path / "py.ply")
    # The call's own command names its fields and scale, as the CLI's does.
    assert b"fields=['beta', 'normal'], scale=3)" in (tmp_path / "py.ply").read_bytes().split(b"end_header")[0]


def test_export_level_and_errors(cli_analysis, tmp_path):
    mscale.export(str(cli_analysis), str(tmp_path / "l0.ply"), fields="level", scale=0)
    with pytest.raises(ValueError, match="no field 'nonsense'"):
        mscale.export(str(cli_analysis), str(tmp_path / "x.ply"), fields="nonsense")
    with pytest.raises(ValueError, match="--scale must be in"):
        mscale.export(str(cli_analysis), str(tmp_path / "x.ply"), fields="beta", scale=99)
    with pytest.raises(ValueError, match="this writes PLY; give a name ending in .ply"):
        mscale.export(str(cli_analysis), str(tmp_path / "x.txt"), fields="beta", scale=0)
    with pytest.raises(TypeError):
        mscale.export(str(cli_analysis), str(tmp_path / "x.ply"), fields="beta", scale=1.5)
    mscale.export(str(cli_analysis), str(tmp_path / "upper.PLY"), fields=["", "beta"], scale=0)  # as the CLI: any case, empty names skipped
    assert not (tmp_path / "x.ply").exists()


def test_the_stubs_parse_and_declare_every_public_name():
    stubs = pathlib.Path(mscale.__file__).with_name("__init__.pyi")
    tree = ast.parse(stubs.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {t.id for n in tree.body if isinstance(n, (ast.Assign, ast.AnnAssign))
                 for t in (n.targets if isinstance(n, ast.Assign) else [n.target]) if isinstance(t, ast.Name)}
    assert set(mscale.__all__) <= declared, sorted(set(mscale.__all__) - declared)

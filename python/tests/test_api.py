"""The Python API against the command line (bitwise), analytic answers and its own rules."""
import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import h5py
import numpy as np
import pytest

import mscale
from conftest import BINARY, SOURCE, cli, data

ANALYSIS_DATASETS = {
    "/points/position": "points", "/points/normal": "normals", "/points/normal_status": "normal_status",
    "/scales/t": "t", "/multiscale/base": "base", "/multiscale/displacement": "displacement",
    "/gls/tau": "tau", "/gls/kappa": "kappa", "/gls/eta": "eta", "/gls/variation": "variation",
    "/gls/status": "status", "/pertinence/beta": "beta",
}


def same_bits(a, b) -> bool:
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def test_read_matches_info(bun000):
    c = mscale.read(str(bun000))
    info = cli("info", bun000).stdout
    assert f"{len(c)}" in info.replace(",", "")
    assert c.points.dtype == np.float64 and c.points.shape == (40256, 3)
    assert c.normals is None and c.faces is None


def test_read_mesh_keeps_faces():
    mesh = mscale.read(str(data("meshes/bun_zipper.ply")))
    assert mesh.faces.dtype == np.int64 and mesh.faces.shape == (69451, 3)  # the Stanford bunny's triangles
    assert mesh.faces.min() == 0 and mesh.faces.max() == len(mesh) - 1
    assert set(mesh.attributes) == {"confidence", "intensity"}


def test_bad_file_raises_value_error_naming_it(tmp_path):
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n")
    with pytest.raises(ValueError, match="bad.ply"):
        mscale.read(str(bad))
    with pytest.raises(ValueError, match="missing.ply"):
        mscale.read(str(tmp_path / "missing.ply"))


def test_normals_of_a_plane_are_its_normal():
    g = np.stack(np.meshgrid(np.arange(40.0), np.arange(40.0)), -1).reshape(-1, 2) * 0.01
    pts = np.column_stack([g, 0.3 * g[:, 0] - 0.2 * g[:, 1] + 5e5])  # a tilted plane at UTM-like height
    n, status = mscale.normals(pts, k=16, viewpoint=(0, 0, 1e6))
    expected = np.array([-0.3, 0.2, 1.0]) / math.sqrt(1.13)
    assert n.dtype == np.float32 and status.dtype == np.uint8
    assert np.all(status == 0)
    assert np.abs(n - expected).max() < 1e-5


def test_normals_equal_the_cli(bun000, tmp_path):
    cli("normals", bun000, "-o", tmp_path / "n.h5", "--quiet")
    with h5py.File(tmp_path / "n.h5") as f:
        ref, ref_status = f["/points/normal"][()], f["/points/normal_status"][()]
    n, status = mscale.normals(mscale.read(str(bun000)).points)
    assert same_bits(n, ref) and same_bits(status, ref_status)


def test_analyze_equals_the_cli_bitwise(bun000, cli_analysis):
    c = mscale.read(str(bun000))
    a = mscale.analyze(np.asfortranarray(c.points), None, scales=8, threads=1)  # any memory order
    with h5py.File(cli_analysis) as f:
        for dataset, field in ANALYSIS_DATASETS.items():
            assert same_bits(getattr(a, field), f[dataset][()]), dataset
    assert a.spacing == pytest.approx(float(h5py.File(cli_analysis)["/scales/t"].attrs["spacing"]), abs=0)


def test_float32_points_are_their_float64_values(bun000):
    p32 = mscale.read(str(bun000)).points[::4].astype(np.float32)
    a = mscale.analyze(p32[:, ::-1][:, ::-1], None, scales=4)  # a strided view
    b = mscale.analyze(p32.astype(np.float64), None, scales=4)
    assert same_bits(a.displacement, b.displacement) and same_bits(a.beta, b.beta)


def test_analysis_arrays_are_views_not_copies(bun000):
    a = mscale.analyze(mscale.read(str(bun000)).points[:3000], None, scales=4)
    first, second = a.displacement, a.displacement
    assert first.ctypes.data == second.ctypes.data  # one buffer, owned by the Analysis
    assert not first.flags.writeable
    assert first.shape == (3000, 4, 3) and a.tau.shape == (3000, 4) and a.t.shape == (4,)
    del a
    assert np.isfinite(first).all()  # the view keeps the arrays alive


def test_save_is_the_cli_store(bun000, cli_analysis, tmp_path):
    a = mscale.load(str(cli_analysis))
    a.save(str(tmp_path / "saved.h5"))
    with h5py.File(cli_analysis) as f, h5py.File(tmp_path / "saved.h5") as g:
        for dataset in ANALYSIS_DATASETS:
            assert same_bits(f[dataset][()], g[dataset][()]), dataset
        assert g.attrs["format"] == "mscale" and g.attrs["complete"] == 1
    # The CLI reads what Python wrote.
    cli("scales", tmp_path / "saved.h5", "--json", tmp_path / "s.json", "--quiet")


def test_keep_bits_is_the_cli_store_and_says_so(tmp_path):
    scan = tmp_path / "waves.ply"
    cli("synth", "plane-waves", "-n", 3000, "--sampling", "jittered", "--noise", 0.001, "-o", scan, "--quiet")
    cli("analyze", scan, "-o", tmp_path / "cli.h5", "--scales", 6, "--keep-bits", 10, "--quiet")
    c = mscale.read(str(scan))
    a = mscale.analyze(c.points, c.normals, scales=6, keep_bits=10)
    a.save(str(tmp_path / "py.h5"))
    mscale.analyze_file(str(scan), str(tmp_path / "file.h5"), scales=6, keep_bits=10)
    with h5py.File(tmp_path / "cli.h5") as f, h5py.File(tmp_path / "py.h5") as g, h5py.File(tmp_path / "file.h5") as h:
        for dataset in ANALYSIS_DATASETS:
            if dataset in f:
                assert same_bits(f[dataset][()], g[dataset][()]), dataset
                assert same_bits(f[dataset][()], h[dataset][()]), dataset
        for x in (f, g, h):  # netCDF's name for BitRound, as xarray reports it
            assert x["/gls/eta"].attrs["_QuantizeBitRoundNumberOfSignificantBits"] == 10
            assert "_QuantizeBitRoundNumberOfSignificantBits" not in x["/multiscale/base"].attrs
        # 10 mantissa bits kept: the low 13 of every finite float32 are zero.
        kappa = f["/gls/kappa"][()]
        assert (kappa[np.isfinite(kappa)].view(np.uint32) & 0x1FFF == 0).all()
    with pytest.raises(ValueError, match="keep-bits"):
        mscale.analyze(c.points, c.normals, scales=6, keep_bits=30)


def test_pertinent_scales_equal_the_cli(cli_analysis, tmp_path):
    a = mscale.load(str(cli_analysis))
    for roi, spec in [(None, None), (("sphere", -0.02, 0.11, 0.03, 0.04), "sphere:-0.02,0.11,0.03,0.04")]:
        args = ["scales", cli_analysis, "--json", tmp_path / "s.json", "--quiet"] + (["--roi", spec] if spec else [])
        cli(*args)
        ref = json.load(open(tmp_path / "s.json"))
        s = mscale.pertinent_scales(a, roi=roi)
        assert s.k == ref["k"]
        assert s.scales.tolist() == ref["scales"]
        assert [list(b) if b else None for b in s.bands] == ref["bands"]
        assert s.alpha.tolist() == pytest.approx(ref["alpha"], rel=0, abs=0)
    mask = np.zeros(len(a), bool)
    mask[s.members] = True
    assert mscale.pertinent_scales(a, roi=mask).scales.tolist() == s.scales.tolist()


def test_equalizer_identity_and_the_cli_edit(cli_analysis, tmp_path):
    a = mscale.load(str(cli_analysis))
    s = mscale.pertinent_scales(a)
    e = mscale.Equalizer(a, s.bands)
    assert same_bits(e.apply([1.0] * (s.k + 1)), a.points)  # gains of 1: the input, bit for bit
    gains = [1.0] + [2.5] * s.k
    cli("scales", cli_analysis, "--json", tmp_path / "s.json", "--quiet")
    cli("edit", cli_analysis, "--bands", tmp_path / "s.json", "--gains", ",".join(map(str, gains)),
        "-o", tmp_path / "e.ply", "--no-normals", "--quiet")
    assert same_bits(e.apply(gains), mscale.read(str(tmp_path / "e.ply")).points)
    local = e.apply(gains, roi=("sphere", *a.points[0], 0.01), falloff=0.005)
    far = np.linalg.norm(a.points - a.points[0], axis=1) > 0.015 + 1e-9
    assert same_bits(local[far], a.points[far]) and not same_bits(local, a.points)


def test_curvature_of_a_sphere_is_one_over_r(tmp_path):
    cli("synth", "sphere", "-n", 20000, "-o", tmp_path / "s.ply", "--radius", 2.0)
    c = mscale.read(str(tmp_path / "s.ply"))
    k = mscale.curvature(c.points, normals=c.normals, radii=[0.4], absolute=True, voxels_per_radius=16)
    assert k.k1.shape == (20000, 1) and k.dir1.shape == (20000, 1, 3)
    # At r = R/5 the solid of 20,000 oriented samples gives (measured once, 2026-12-15) an rms
    # error of 1.9% (k1), 3.8% (k2) and 1.0% (the mean curvature, from the volume) of 1/R.
    rms = lambda x: float(np.sqrt(np.mean((x - 0.5) ** 2))) / 0.5
    assert rms(k.k1) < 0.03 and rms(k.k2) < 0.05 and rms(k.mean) < 0.02
    assert np.all(np.einsum("vri,vi->vr", k.normal, c.points) > 0)  # outward


def test_curvature_equals_the_cli(tmp_path):
    mesh_file = data("meshes/gargoyle_10k.off")
    cli("curvature", mesh_file, "-o", tmp_path / "k.h5", "--radii", "0.05", "--voxels-per-radius", 16, "--quiet")
    m = mscale.read(str(mesh_file))
    k = mscale.curvature(m.points, m.faces, radii=[0.05], voxels_per_radius=16)
    with h5py.File(tmp_path / "k.h5") as f:
        for name in ["k1", "k2", "mean", "gaussian", "status"]:
            assert same_bits(getattr(k, name).astype(f[f"/curvature/{name}"].dtype), f[f"/curvature/{name}"][()]), name


def test_igss_equals_the_cli(tmp_path):
    mesh_file = data("meshes/gargoyle_10k.off")
    cli("igss", mesh_file, "-o", tmp_path / "g.h5", "--steps", 20, "--save-every", 5, "--quiet")
    m = mscale.read(str(mesh_file))
    g = mscale.igss(m.points, m.faces, steps=20, save_every=5)
    with h5py.File(tmp_path / "g.h5") as f:
        assert same_bits(g.saliency, f["/igss/saliency"][()])
        assert same_bits(g.curvature, f["/igss/curvature"][()])
        assert same_bits(g.t, f["/igss/t"][()])
        assert len(g.keypoints["vertex"]) == f["/igss/keypoints/vertex"].shape[0]
        controlled = f["/igss/curvature"].attrs["flow_steps"]
    # step_tolerance=0 is --step-tolerance 0: every step of dt, no more (the default's step
    # control took 61 steps for these 20, measured 2026-12-22).
    cli("igss", mesh_file, "-o", tmp_path / "g0.h5", "--steps", 20, "--save-every", 5, "--step-tolerance", 0, "--quiet")
    g0 = mscale.igss(m.points, m.faces, steps=20, save_every=5, step_tolerance=0)
    with h5py.File(tmp_path / "g0.h5") as f:
        assert same_bits(g0.curvature, f["/igss/curvature"][()])
        assert f["/igss/curvature"].attrs["flow_steps"] == 20
    assert controlled > 20 and not same_bits(g0.curvature, g.curvature)


def test_analyze_file_is_the_cli(bun000, cli_analysis, tmp_path):
    report = mscale.analyze_file(str(bun000), str(tmp_path / "py.h5"), scales=8)
    assert report["points"] == 40256 and report["normals_estimated"] and not report["spacing_from_bounds"]
    with h5py.File(cli_analysis) as f, h5py.File(tmp_path / "py.h5") as g:
        for dataset in ANALYSIS_DATASETS:
            assert same_bits(f[dataset][()], g[dataset][()]), dataset


@pytest.mark.parametrize("points, message", [
    (np.zeros((10, 2)), r"expected shape \(N, 3\)"),
    (np.array([[0.0, 0, 0], [np.nan, 0, 0]] * 20), "point 1: NaN coordinate"),
    (np.array([[0.0, 0, 0], [1, np.inf, 0]] * 20), "point 1: infinite coordinate"),
    (np.array([["a", "b", "c"]] * 20), "expected float32 or float64"),
])
def test_bad_points_raise_value_error(points, message):
    with pytest.raises(ValueError, match=message):
        mscale.analyze(points, None, scales=4)


def test_bad_options_raise_the_cli_message():
    pts = np.random.default_rng(1).random((500, 3))
    with pytest.raises(ValueError, match="scale_min '0x' must be a positive length"):
        mscale.analyze(pts, scale_min="0x")
    with pytest.raises(ValueError, match="scales must be an integer in"):
        mscale.analyze(pts, scales=1)
    with pytest.raises(ValueError, match="memory must be at least 64M"):
        mscale.analyze(pts, memory="1M")
    with pytest.raises(ValueError, match="k must be an integer between 3 and 1000"):
        mscale.normals(pts, k=2)
    # Negative counts: ValueError naming the parameter (pybind11's TypeError printed the arrays).
    for call, name in ((lambda: mscale.normals(pts, k=-1), "k"), (lambda: mscale.analyze(pts, threads=-1), "threads"),
                       (lambda: mscale.synth("sphere", -1), "n"), (lambda: mscale.analyze(pts, scales=-3), "scales")):
        with pytest.raises(ValueError, match=f"^{name} must be an integer between 0 and"):
            call()


def test_bad_faces_gains_and_store_names_raise_value_error(tmp_path):
    v, f = mscale.synth("sphere", 2000)[0], None
    tri = np.array([[0, 1, 2], [1, 2, 3]], dtype=np.int64)
    for bad in (tri.astype(float) + 0.7, tri.astype(np.float32)):
        with pytest.raises(ValueError, match="faces: expected integer vertex indices, got dtype float"):
            mscale.write(str(tmp_path / "f.ply"), v, faces=bad)
    mscale.write(str(tmp_path / "f.ply"), v, faces=tri.astype(np.uint32))  # any integer type is fine
    mscale.write(str(tmp_path / "f.ply"), v, faces=np.zeros((0, 3)))  # no faces, whatever the dtype
    assert len(mscale.synth("sphere", 100, seed=2**64 - 1)[0]) == 100  # seeds are 64-bit unsigned
    with pytest.raises(ValueError, match="seed must be an integer between 0 and 2"):
        mscale.synth("sphere", 100, seed=2**64)
    pts = np.random.default_rng(3).random((3000, 3)) * [1, 1, 0.01]
    a = mscale.analyze(pts, scales=6)
    eq = mscale.Equalizer(a, [(0, 2), (3, 5)])
    for gains, message in (([float("nan"), 1], "gain 0 .* is not a finite number"), ([1, float("inf")], "gain 1"),
                           ([1], "1 gain for 2 bands")):
        with pytest.raises(ValueError, match=message):
            eq.apply(gains)
    with pytest.raises(ValueError, match="falloff must be a finite number"):
        eq.apply([1, 1], roi=("sphere", 0.5, 0.5, 0, 0.2), falloff=float("inf"))
    with pytest.raises(ValueError, match=r"\.h5"):
        a.save(str(tmp_path / "a.ply"))
    assert not (tmp_path / "a.ply").exists()
    # Normals that are all (0, 0, 0) are none: analyze refuses them as the CLI does.
    with pytest.raises(ValueError, match="normals are \\(0, 0, 0\\)"):
        mscale.analyze(pts, np.zeros((len(pts), 3), np.float32), scales=6)


def test_the_gil_is_released_during_compute(bun000):
    pts = mscale.read(str(bun000)).points
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    t = threading.Thread(target=ticker)
    t.start()
    t0 = time.monotonic()
    mscale.analyze(pts, None, scales=6, threads=1)
    t1 = time.monotonic()
    stop.set()
    t.join()
    during = [x for x in ticks if t0 < x < t1]
    assert len(during) >= 0.5 * (t1 - t0) / 0.01  # the other thread kept running


def test_progress_callback_sees_the_passes(bun000):
    seen = []
    mscale.analyze(mscale.read(str(bun000)).points[:5000], None, scales=4, progress=lambda *p: seen.append(p))
    labels = {label for label, _, _ in seen}
    # 5000 points are one tile: it is read from the scan's copy, with no tiling pass.
    assert "analyze" in labels and any(label.startswith("scan") for label in labels)
    assert "tile" not in labels
    assert all(done <= total for _, done, total in seen if total)


def test_ctrl_c_raises_keyboard_interrupt(tmp_path):
    # The latency itself (under a second) is a figure of bench/python_analyze.py, not asserted
    # here: the bound below only proves the run stopped rather than finished (it takes > 40 s).
    script = textwrap.dedent(f"""
        import sys, time, mscale
        c = mscale.read({str(data('scans/bunny-range/bun000.ply'))!r})
        print("ready", flush=True)
        t = None
        try:
            mscale.analyze(c.points, None, scales=120, threads=1,
                           progress=lambda *p: None)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
        sys.exit(0)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                         env={**os.environ})
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    elapsed = time.monotonic() - sent
    assert p.returncode == 3 and "interrupted" in out
    assert elapsed < 10, f"KeyboardInterrupt after {elapsed:.2f} s"


def test_synth_equals_the_cli(tmp_path):
    cli("synth", "golfball", "-n", 5000, "--sampling", "jittered", "--noise", 0.001, "--seed", 3,
        "-o", tmp_path / "g.ply", "--quiet")
    ref = mscale.read(str(tmp_path / "g.ply"))
    p, n = mscale.synth("golfball", n=5000, sampling="jittered", noise=0.001, seed=3)
    assert same_bits(p, ref.points) and same_bits(n, ref.normals)
    with pytest.raises(ValueError, match="shape"):
        mscale.synth("cube", n=10)


def test_simplify_equals_the_cli(tmp_path):
    mesh_file = data("meshes/gargoyle_10k.off")
    cli("simplify", mesh_file, "--faces", 2000, "--plain", "-o", tmp_path / "s.ply", "--quiet")
    ref = mscale.read(str(tmp_path / "s.ply"))
    m = mscale.read(str(mesh_file))
    v, f = mscale.simplify(m.points, m.faces, target_faces=2000)
    assert len(f) <= 2000 and same_bits(v, ref.points) and same_bits(f, ref.faces)
    g = mscale.igss(m.points, m.faces, steps=20, save_every=5)
    vs, fs = mscale.simplify(m.points, m.faces, target_faces=2000, saliency=g.saliency)
    assert len(fs) <= 2000 and not same_bits(vs[: len(v)], v[: len(vs)])  # the weights change the collapses


def test_an_exception_in_the_progress_callback_stops_the_run(bun000):
    calls = []

    def fail(label, done, total):
        calls.append(label)
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        mscale.analyze(mscale.read(str(bun000)).points, None, scales=30, threads=1, progress=fail)
    assert len(calls) == 1  # the first report stopped it
    assert len(mscale.analyze(np.random.default_rng(2).random((400, 3)), None, scales=3)) == 400  # the next call runs


def test_a_pcd_viewpoint_orients_as_the_cli(tmp_path):
    scan = data("scans/office1_kinect.pcd")
    c = mscale.read(str(scan))
    assert c.viewpoint is not None  # an organized Kinect cloud: its sensor origin
    cli("analyze", scan, "-o", tmp_path / "k.h5", "--scales", 3, "--quiet")
    a = mscale.analyze(c.points, None, scales=3, viewpoint=c.viewpoint)
    with h5py.File(tmp_path / "k.h5") as f:
        assert same_bits(a.normals, f["/points/normal"][()]) and same_bits(a.beta, f["/pertinence/beta"][()])
    a.save(str(tmp_path / "py.h5"))
    with h5py.File(tmp_path / "py.h5") as g, h5py.File(tmp_path / "k.h5") as f:
        assert g.attrs["config"] == f.attrs["config"]  # the effective [analyze] table


def test_misuse_raises_instead_of_crashing():
    with pytest.raises(TypeError):
        mscale.Equalizer(None, [(0, 1)])
    with pytest.raises(ValueError, match="n must be between 1 and 2"):
        mscale.synth("sphere", n=6148914691236517206)


def test_calls_from_threads_give_the_same_bits_and_callbacks_cannot_reenter():
    from concurrent.futures import ThreadPoolExecutor
    clouds = [mscale.synth("sphere", n=3000, seed=s)[0] for s in (1, 2, 3)]
    with ThreadPoolExecutor(3) as pool:
        results = list(pool.map(lambda p: mscale.normals(p)[0], clouds))
    for p, n in zip(clouds, results):
        assert same_bits(n, mscale.normals(p)[0])
    with pytest.raises(ValueError, match="called from a progress callback"):
        mscale.normals(clouds[0], progress=lambda *a: mscale.normals(clouds[1]))


def test_band_layouts_name_the_bands_at_fault():
    pts = np.random.default_rng(4).random((2000, 3)) * [1, 1, 0.01]
    a = mscale.analyze(pts, scales=6)
    with pytest.raises(ValueError, match="bands 0 and 1 both hold level 3"):
        mscale.Equalizer(a, [(0, 3), (3, 5)])
    with pytest.raises(ValueError, match=r"bands: \(4, 9\) is not a level range within the 6 levels"):
        mscale.Equalizer(a, [(0, 3), (4, 9)])
    # A level in no band keeps its displacement: gains of 1 give the input back.
    p = mscale.Equalizer(a, [(0, 1), (4, 5)]).apply([1.0, 1.0])
    assert np.array_equal(p, a.points)

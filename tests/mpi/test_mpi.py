"""Distributed runs over MPI (issue 17): the output of `mpirun -np N mscale normals|analyze` is
bitwise the one-process output for N = 1..4; a rank killed with SIGKILL ends the job and
--resume finishes it with the same bits; a bad input stops every rank with one message.

Run by ctest (mpi.pytest) with MSCALE_BINARY and MSCALE_DATA_DIR; as root too, through
OMPI_ALLOW_RUN_AS_ROOT. On 2 cores the ranks oversubscribe, with one thread each.
"""
import os
import pathlib
import signal
import subprocess
import time

import h5py
import pytest

MSCALE = os.environ["MSCALE_BINARY"]
DATA = pathlib.Path(os.environ.get("MSCALE_DATA_DIR", ""))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def mpirun(n, *args, check=True, timeout=600):
    cmd = ["mpirun", "--oversubscribe", "-np", str(n), MSCALE, *map(str, args)]
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=timeout)
    if check:
        assert r.returncode == 0, r.stderr
    return r


def plain(*args):
    r = subprocess.run([MSCALE, *map(str, args)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return r


def datasets(path):
    """Every dataset of an HDF5 file, as bytes, with its dtype and shape."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, (o.dtype.str, o.shape, o[()].tobytes()))
                     if isinstance(o, h5py.Dataset) else None)
    return out


def assert_same_bits(a, b):
    da, db = datasets(a), datasets(b)
    assert sorted(da) == sorted(db)
    differ = [n for n in da if da[n] != db[n]]
    assert not differ, f"{b} differs from {a} in {differ}"
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        for key in ("point_count", "complete", "config", "input"):
            assert fa.attrs[key] == fb.attrs[key], key


@pytest.fixture(scope="module")
def waves(tmp_path_factory):
    d = tmp_path_factory.mktemp("mpi")
    plain("synth", "plane-waves", "-n", 40000, "-o", d / "waves.ply", "--sampling", "jittered", "--noise", "0.002",
          "--quiet")
    return d / "waves.ply"


ANALYZE = ["--threads", 1, "--scales", 8, "--scale-max", "8x", "--tile-points", 2500, "--quiet"]


def test_analyze_is_bitwise_the_one_process_run_for_1_to_4_ranks(waves, tmp_path):
    plain("analyze", waves, "-o", tmp_path / "plain.h5", *ANALYZE)
    for n in (1, 2, 3, 4):
        mpirun(n, "analyze", waves, "-o", tmp_path / f"np{n}.h5", *ANALYZE)
        assert_same_bits(tmp_path / "plain.h5", tmp_path / f"np{n}.h5")
        assert not (tmp_path / f"np{n}.h5.work").exists(), "the work folder is removed"


@pytest.mark.skipif(not (DATA / "scans/csite1_airborne_utm.pcd").exists(), reason="needs ../shared/data")
def test_normals_of_an_airborne_utm_scan_are_bitwise_the_one_process_run(tmp_path):
    scan = DATA / "scans/csite1_airborne_utm.pcd"
    args = ["--threads", 1, "--tile-points", 40000, "--quiet"]
    plain("normals", scan, "-o", tmp_path / "plain.h5", *args)
    for n in (1, 2, 3, 4):
        mpirun(n, "normals", scan, "-o", tmp_path / f"np{n}.h5", *args)
        assert_same_bits(tmp_path / "plain.h5", tmp_path / f"np{n}.h5")


@pytest.mark.skipif(not (DATA / "scans/office1_kinect.pcd").exists(), reason="needs ../shared/data")
def test_analyze_of_a_scan_without_normals_distributes_its_normals_pass_too(tmp_path):
    scan = DATA / "scans/office1_kinect.pcd"
    args = ["--threads", 1, "--scales", 4, "--scale-max", "4x", "--tile-points", 30000, "--quiet"]
    plain("analyze", scan, "-o", tmp_path / "plain.h5", *args)
    mpirun(3, "analyze", scan, "-o", tmp_path / "np3.h5", *args)
    assert_same_bits(tmp_path / "plain.h5", tmp_path / "np3.h5")
    assert not (tmp_path / "np3.h5.normals.ply").exists()


@pytest.mark.skipif(not (DATA / "scans/lone-star.las").exists(), reason="needs ../shared/data")
def test_each_rank_reads_its_slice_of_a_las_survey_and_the_bits_stay(tmp_path):
    scan = DATA / "scans/lone-star.las"
    args = ["--threads", 1, "--tile-points", 60000, "--quiet"]
    plain("normals", scan, "-o", tmp_path / "plain.h5", *args)
    for n in (2, 3, 4):
        mpirun(n, "normals", scan, "-o", tmp_path / f"np{n}.h5", *args)
        assert_same_bits(tmp_path / "plain.h5", tmp_path / f"np{n}.h5")


def binary_ply(path, xyz, normals, tail=b""):
    import numpy as np
    rows = np.zeros(len(xyz), dtype=[("x", "<f8"), ("y", "<f8"), ("z", "<f8"), ("nx", "<f4"), ("ny", "<f4"),
                                     ("nz", "<f4")])
    for i, k in enumerate("xyz"):
        rows[k] = xyz[:, i]
        rows["n" + k] = normals[:, i]
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
              "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n" % len(xyz))
    path.write_bytes(header.encode() + rows.tobytes() + tail)


def test_slices_with_nan_points_keep_the_rows_of_one_process(tmp_path):
    # NaN points are dropped where they are read: a rank's rows start after the points the
    # ranks before it kept, not at its first record.
    import numpy as np
    rng = np.random.default_rng(4)
    n = 30000
    xyz = np.c_[rng.uniform(0, 10, n), rng.uniform(0, 10, n), np.zeros(n)]
    xyz[:, 2] = 0.3 * np.sin(xyz[:, 0]) + 0.01 * rng.standard_normal(n)
    nan_rows = rng.choice(n, 500, replace=False)
    xyz[nan_rows, int(rng.integers(3))] = np.nan
    normals = np.tile(np.array([0, 0, 1], "f4"), (n, 1))
    scan = tmp_path / "nans.ply"
    binary_ply(scan, xyz, normals)
    args = ["--threads", 1, "--tile-points", 3000, "--recompute", "--quiet"]
    plain("normals", scan, "-o", tmp_path / "plain.h5", *args)
    for k in (2, 3):
        mpirun(k, "normals", scan, "-o", tmp_path / f"np{k}.h5", *args)
        assert_same_bits(tmp_path / "plain.h5", tmp_path / f"np{k}.h5")
    with h5py.File(tmp_path / "np3.h5") as f:
        assert f.attrs["point_count"] == n - 500
    # Data after the last record is refused by the rank that reads the last slice, once.
    bad = tmp_path / "tail.ply"
    binary_ply(bad, np.nan_to_num(xyz), normals, tail=b"appended junk" * 10)
    r = mpirun(3, "normals", bad, "-o", tmp_path / "tail.h5", *args, check=False)
    assert r.returncode == 2, r.stderr
    ours = [line for line in r.stderr.splitlines() if line.startswith("mscale ")]
    assert len(ours) == 1 and "tail.ply" in ours[0] and "rank 2" in ours[0], r.stderr
    assert not (tmp_path / "tail.h5").exists()


def rank_pids(launcher_pid):
    """The pids of the ranks mpirun started (its children), by rank."""
    pids = {}
    for p in pathlib.Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            ppid = int((p / "stat").read_text().rsplit(")", 1)[1].split()[1])
            env = (p / "environ").read_bytes().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue
        rank = [e for e in env if e.startswith(b"OMPI_COMM_WORLD_RANK=")]
        if ppid == launcher_pid and rank:
            pids[int(rank[0].split(b"=")[1])] = int(p.name)
    return pids


def finished_tiles(work):
    return sum(f.read_text().count("tile ") for f in work.glob("journal*")) if work.exists() else 0


def test_a_rank_killed_with_sigkill_ends_the_job_and_resume_gives_the_same_bits(waves, tmp_path):
    out = tmp_path / "killed.h5"
    args = ["--threads", 1, "--scales", 12, "--scale-max", "8x", "--tile-points", 1500, "--quiet"]
    plain("analyze", waves, "-o", tmp_path / "plain.h5", *args)
    job = subprocess.Popen(["mpirun", "--oversubscribe", "-np", "2", MSCALE, "analyze", str(waves), "-o", str(out),
                            *map(str, args)], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    work = pathlib.Path(str(out) + ".work")
    deadline = time.monotonic() + 120
    while finished_tiles(work) < 3 and job.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    pids = rank_pids(job.pid)
    assert 1 in pids and job.poll() is None, "the job ended before a rank could be killed"
    os.kill(pids[1], signal.SIGKILL)
    _, err = job.communicate(timeout=120)
    assert job.returncode != 0, "mpirun ends the job when a rank dies"
    assert not out.exists(), "no output that looks complete"
    done = finished_tiles(work)
    assert done >= 3
    # The journals of both ranks survive; the rerun continues from them, on another rank count too.
    r = mpirun(3, "analyze", waves, "-o", out, *args[:-1], "--resume")
    assert f"resuming: {done} tiles already finished" in r.stderr, r.stderr
    assert_same_bits(tmp_path / "plain.h5", out)


def test_a_bad_input_stops_every_rank_with_one_message_and_exit_2(waves, tmp_path):
    data = waves.read_bytes()
    header_end = data.index(b"end_header\n") + len(b"end_header\n")
    bad = tmp_path / "truncated.ply"
    bad.write_bytes(data[:header_end + (len(data) - header_end) // 2])
    r = mpirun(3, "analyze", bad, "-o", tmp_path / "bad.h5", *ANALYZE, check=False)
    assert r.returncode == 2, r.stderr
    ours = [line for line in r.stderr.splitlines() if line.startswith("mscale ")]
    assert len(ours) == 1 and "truncated.ply" in ours[0], r.stderr
    assert not (tmp_path / "bad.h5").exists()


def test_an_output_rank_0_cannot_write_stops_every_rank_once(waves, tmp_path):
    # Rank 0 refuses the output's format only when it opens it, while the other ranks are
    # already waiting in the engine: they stop too, and the job ends with one message.
    r = mpirun(2, "normals", waves, "-o", tmp_path / "normals.las", "--threads", 1, "--recompute", "--quiet",
               check=False, timeout=120)
    assert r.returncode == 2, r.stderr
    ours = [line for line in r.stderr.splitlines() if line.startswith("mscale ")]
    assert len(ours) == 1 and "normals.las" in ours[0], r.stderr


def test_srun_without_pmix_is_refused(waves, tmp_path):
    # Each task would run the whole job alone on one output.
    env = dict(os.environ, SLURM_PROCID="0", SLURM_NTASKS="4")
    r = subprocess.run([MSCALE, "normals", str(waves), "-o", str(tmp_path / "n.h5")], env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and "srun --mpi=pmix" in r.stderr, r.stderr
    assert not (tmp_path / "n.h5").exists()


def test_whole_mesh_subcommands_refuse_to_run_over_ranks(tmp_path):
    r = mpirun(2, "igss", "mesh.off", "-o", tmp_path / "g.h5", check=False)
    assert r.returncode == 2
    ours = [line for line in r.stderr.splitlines() if line.startswith("mscale ")]
    assert len(ours) == 1 and "does not run over MPI ranks" in ours[0], r.stderr


def test_help_is_printed_once(tmp_path):
    r = mpirun(3, "analyze", "--help")
    assert r.stdout.count("usage: mscale analyze") == 1, r.stdout


def test_plan_only_reports_balance_and_halo_without_running(waves, tmp_path):
    r = plain("analyze", waves, "-o", tmp_path / "plan.h5", *ANALYZE, "--plan-only", 3)
    import json
    plan = json.loads(r.stdout)
    assert plan["ranks"] == 3 and plan["points"] == 40000
    assert 1.0 <= plan["load_balance"] < 1.5
    assert plan["halo_overhead"] > 0
    assert not (tmp_path / "plan.h5").exists() and not (tmp_path / "plan.h5.work").exists()
    # The plan of one rank is the whole work on it.
    one = json.loads(plain("analyze", waves, "-o", tmp_path / "plan.h5", *ANALYZE, "--plan-only", 1).stdout)
    assert one["load_balance"] == 1.0 and one["owned_min"] == one["owned_max"] == 40000

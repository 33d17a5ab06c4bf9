"""`pip install --no-build-isolation .` installs a package that imports on its own, offline."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE


def test_pip_install_offline(tmp_path):
    build = os.environ.get("MSCALE_BUILD_DIR")
    if not build:
        pytest.skip("MSCALE_BUILD_DIR is not set (ctest sets it): a build from scratch takes 10 minutes")
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index",
                        "--target", str(target), str(SOURCE)], capture_output=True, text=True,
                       env={**os.environ, "MSCALE_BUILD_DIR": build})
    assert r.returncode == 0, r.stdout + r.stderr
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(target)
    probe = "import mscale, numpy; print(mscale.__file__); print(mscale.normals(numpy.eye(3).repeat(4, 0) + numpy.arange(12)[:, None] * 1e-3)[1].shape)"
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[0].startswith(str(target)) and r.stdout.splitlines()[1] == "(12,)"
    assert (target / "mscale" / "__init__.pyi").exists() and (target / "mscale" / "py.typed").exists()

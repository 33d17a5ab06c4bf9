"""Shared fixtures: the CLI binary and ../shared/data (tests that need it skip without it)."""
import os
import pathlib
import subprocess

import pytest

BINARY = os.environ.get("MSCALE_BINARY", "mscale")
DATA = pathlib.Path(os.environ.get("MSCALE_DATA_DIR", pathlib.Path(__file__).parents[2] / ".." / "shared" / "data"))
SOURCE = pathlib.Path(os.environ.get("MSCALE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


def data(relative: str) -> pathlib.Path:
    p = DATA / relative
    if not p.exists():
        pytest.skip(f"{p} is missing (../shared/data)")
    return p


def cli(*args, cwd=None) -> subprocess.CompletedProcess:
    """Runs `mscale ARGS` and requires exit code 0."""
    r = subprocess.run([BINARY, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert r.returncode == 0, f"mscale {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
    return r


@pytest.fixture(scope="session")
def bun000():
    return data("scans/bunny-range/bun000.ply")


@pytest.fixture(scope="session")
def cli_analysis(bun000, tmp_path_factory):
    """`mscale analyze bun000.ply --scales 8`: the reference the Python analysis must equal."""
    out = tmp_path_factory.mktemp("cli") / "bun000.h5"
    cli("analyze", bun000, "-o", out, "--scales", 8, "--quiet")
    return out

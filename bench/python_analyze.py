"""The Python package against the CLI on one input: compute time and peak memory.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_analyze.py SCAN [OUT_DIR]

Runs `mscale analyze SCAN` (its compute time from the report on stderr, its peak RSS from
/usr/bin/time) and then mscale.analyze on the same points in this process, and prints both
with the bytes of the result arrays: an analysis held without a copy peaks at about the arrays
plus the input plus the engine's --memory budget, not twice the arrays.
"""
import os
import pathlib
import re
import resource
import signal
import subprocess
import sys
import time

import numpy as np

import mscale

scan = pathlib.Path(sys.argv[1])
out = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "out/bench")
out.mkdir(parents=True, exist_ok=True)
binary = pathlib.Path(__file__).resolve().parents[1] / "build" / "mscale"

t0 = time.monotonic()
r = subprocess.run(["/usr/bin/time", "-f", "maxrss_kb %M", str(binary), "analyze", str(scan), "-o",
                    str(out / "cli.h5"), "--threads", "2"], capture_output=True, text=True, check=True)
cli_wall = time.monotonic() - t0
cli_compute = float(re.search(r"compute ([0-9.]+) s", r.stderr).group(1))
cli_rss = int(re.search(r"maxrss_kb (\d+)", r.stderr).group(1)) * 1024

c = mscale.read(str(scan))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
t0 = time.monotonic()
a = mscale.analyze(c.points, c.normals, threads=2)
py_wall = time.monotonic() - t0
py_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
fields = ["points", "normals", "base", "displacement", "eta", "tau", "kappa", "variation", "beta", "status"]
result = sum(getattr(a, f).nbytes for f in fields)
py_compute = a.report["compute_seconds"]

# import time: the best of five fresh interpreters, numpy included.
probe = "import time; t = time.perf_counter(); import mscale; print(time.perf_counter() - t)"
imports = [float(subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout)
           for _ in range(5)]

# Ctrl-C latency: SIGINT 3 s into an analysis of the same points, to KeyboardInterrupt.
child = ("import sys, time, numpy, mscale\n"
         f"c = mscale.read({str(scan)!r})\n"
         "print('ready', flush=True)\n"
         "try:\n    mscale.analyze(c.points, c.normals, threads=2)\n"
         "except KeyboardInterrupt:\n    print(time.monotonic(), flush=True)\n")
p = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, text=True)
assert p.stdout.readline().strip() == "ready"
time.sleep(3)
sent = time.monotonic()
p.send_signal(signal.SIGINT)
latency = float(p.communicate(timeout=60)[0].split()[-1]) - sent

gib = 1 << 30
print(f"{scan.name}: {len(a)} points x {len(a.t)} scales; result arrays {result / gib:.2f} GiB")
print(f"CLI     compute {cli_compute:7.2f} s, wall {cli_wall:7.2f} s (with the HDF5 write), peak RSS {cli_rss / gib:.2f} GiB")
print(f"Python  compute {py_compute:7.2f} s, wall {py_wall:7.2f} s (arrays in memory),  peak RSS {py_rss / gib:.2f} GiB "
      f"({before / gib:.2f} GiB before the call)")
print(f"Python / CLI compute: {py_compute / cli_compute:.3f}")
print(f"import mscale: best {min(imports):.3f} s of five ({max(imports):.3f} s the slowest)")
print(f"Ctrl-C during analyze: KeyboardInterrupt after {latency:.3f} s")

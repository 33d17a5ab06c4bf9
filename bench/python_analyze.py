"""The Python package against the CLI on one input: compute time and peak memory.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_analyze.py SCAN [OUT_DIR] [ROUNDS]

Each of ROUNDS rounds (3 unless given) runs `mscale analyze SCAN` (its compute time from the
report on stderr, its peak RSS from /usr/bin/time) and mscale.analyze on the same points, each
in a fresh process, in alternating order (CLI first, then Python first, ...), and prints both
with the bytes of the result arrays: an analysis held without a copy peaks at about the arrays
plus the input plus the engine's --memory budget, not twice the arrays.

The compute figure is a wall time, and on a small machine it measures the machine as much as
the run: both sides compute the same records with the same CPU time (issue 15: pass 3 took
26.5 CPU-s on both for the 300k golf ball, with the same page faults and the same split over
the two threads), but a build on the other core stretches one run and not the next (13.6 s
quiet, 26.4 s beside a build). So each run also shows the CPU the rest of the machine used
meanwhile (/proc/stat's busy time minus the run's own), and the ratio is taken over the rounds
where both runs had the machine to themselves (others under 5% of the run's own CPU).
"""
import json
import os
import pathlib
import re
import resource
import signal
import statistics
import subprocess
import sys
import time

scan = pathlib.Path(sys.argv[1])
out = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "out/bench")
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
out.mkdir(parents=True, exist_ok=True)
binary = pathlib.Path(__file__).resolve().parents[1] / "build" / "mscale"
hz = os.sysconf("SC_CLK_TCK")


def machine_busy():
    """CPU-seconds all the machine's cores spent busy since boot (user, nice, system, irq, softirq)."""
    f = [int(x) for x in open("/proc/stat").readline().split()[1:]]
    return (f[0] + f[1] + f[2] + f[5] + f[6]) / hz


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def measured(run):
    """run() in a child process; adds its own CPU and the CPU others used meanwhile."""
    b0, c0, t0 = machine_busy(), children_cpu(), time.monotonic()
    d = run()
    d["wall"] = time.monotonic() - t0
    d["cpu"] = children_cpu() - c0
    d["others"] = max(0.0, machine_busy() - b0 - d["cpu"])
    return d


def cli():
    r = subprocess.run(["/usr/bin/time", "-f", "maxrss_kb %M", str(binary), "analyze", str(scan), "-o",
                        str(out / "cli.h5"), "--threads", "2"], capture_output=True, text=True, check=True)
    return {"compute": float(re.search(r"compute ([0-9.]+) s", r.stderr).group(1)),
            "rss": int(re.search(r"maxrss_kb (\d+)", r.stderr).group(1)) * 1024}


# The Python side, in a fresh interpreter as the CLI is a fresh process: the same start each round.
python_child = f"""
import json, resource, time
import mscale
c = mscale.read({str(scan)!r})
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
t0 = time.monotonic()
a = mscale.analyze(c.points, c.normals, threads=2)
wall = time.monotonic() - t0
fields = ["points", "normals", "base", "displacement", "eta", "tau", "kappa", "variation", "beta", "status"]
print(json.dumps({{"compute": a.report["compute_seconds"], "call_wall": wall, "before": before,
                  "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                  "result": sum(getattr(a, f).nbytes for f in fields), "n": len(a), "L": len(a.t)}}))
"""


def python():
    r = subprocess.run([sys.executable, "-c", python_child], capture_output=True, text=True, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


runs = {"CLI": [], "Python": []}
for i in range(rounds):
    for side in (("CLI", "Python") if i % 2 == 0 else ("Python", "CLI")):
        runs[side].append(measured(cli if side == "CLI" else python))
    c, p = runs["CLI"][-1], runs["Python"][-1]
    print(f"round {i + 1}: CLI compute {c['compute']:7.2f} s ({c['others']:5.1f} CPU-s by others), "
          f"Python compute {p['compute']:7.2f} s ({p['others']:5.1f} CPU-s by others)", flush=True)


def quiet(d):
    return d["others"] < 0.05 * d["cpu"]


quiet_rounds = [i for i in range(rounds) if quiet(runs["CLI"][i]) and quiet(runs["Python"][i])]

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
proc = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, text=True)
assert proc.stdout.readline().strip() == "ready"
time.sleep(3)
sent = time.monotonic()
proc.send_signal(signal.SIGINT)
latency = float(proc.communicate(timeout=60)[0].split()[-1]) - sent

gib = 1 << 30
p0 = runs["Python"][0]
med = lambda side, key, among=range(rounds): statistics.median(runs[side][i][key] for i in among)
print(f"{scan.name}: {p0['n']} points x {p0['L']} scales; result arrays {p0['result'] / gib:.2f} GiB; "
      f"{len(quiet_rounds)} of {rounds} rounds quiet")
among = quiet_rounds or range(rounds)
what = "quiet rounds" if quiet_rounds else "all rounds, none quiet"
print(f"CLI     compute {med('CLI', 'compute', among):7.2f} s, wall {med('CLI', 'wall', among):7.2f} s "
      f"(with the HDF5 write), peak RSS {max(d['rss'] for d in runs['CLI']) / gib:.2f} GiB; medians of {what}")
print(f"Python  compute {med('Python', 'compute', among):7.2f} s, wall {med('Python', 'call_wall', among):7.2f} s "
      f"(arrays in memory),  peak RSS {max(d['rss'] for d in runs['Python']) / gib:.2f} GiB "
      f"({p0['before'] / gib:.2f} GiB before the call)")
ratios = [runs["Python"][i]["compute"] / runs["CLI"][i]["compute"] for i in range(rounds)]
print("Python / CLI compute per round: " + ", ".join(f"{r:.3f}" + ("" if i in quiet_rounds else " (not quiet)")
                                                   for i, r in enumerate(ratios)))
print(f"Python / CLI compute: {statistics.median(ratios[i] for i in among):.3f} (median of {what})")
print(f"import mscale: best {min(imports):.3f} s of five ({max(imports):.3f} s the slowest)")
print(f"Ctrl-C during analyze: KeyboardInterrupt after {latency:.3f} s")

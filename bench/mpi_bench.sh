#!/usr/bin/env bash
# Distributed runs (issue 17): 1 rank against 2 ranks of one thread each on this machine (the
# parallel efficiency), bitwise checked, and the plan of a 1-billion-point survey at 64 ranks
# projected from the per-point costs measured here. Appends to CSV; called by harness.sh.
# Usage: mpi_bench.sh BUILD_DIR OUTDIR CSV [POINTS]
set -euo pipefail
BUILD=$1
OUT=$2
CSV=$3
N=${4:-300000}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
DIR="$OUT/mpi"
mkdir -p "$DIR"
SCAN="$DIR/waves_$N.ply"
[ -f "$SCAN" ] || "$BUILD/mscale" synth plane-waves -n "$N" --sampling jittered --noise 0.0005 -o "$SCAN" --quiet
ARGS=(--threads 1 --memory 256M)

timed() {  # label, command...: wall seconds into $DIR/time_LABEL.txt, the report into log_LABEL.txt
  local label=$1; shift
  /usr/bin/time -f "%e" -o "$DIR/time_$label.txt" "$@" 2> "$DIR/log_$label.txt" || { cat "$DIR/log_$label.txt"; exit 1; }
}
report() {  # label, field: a number of the analyze report ("scan", "tiling", "compute")
  sed -n "s/.*$2 \([0-9.]*\) s.*/\1/p" "$DIR/log_$1.txt" | head -1
}

echo "== analyze of $N points (plane waves), one process and 1 or 2 MPI ranks, 1 thread each"
timed plain "$BUILD/mscale" analyze "$SCAN" -o "$DIR/plain.h5" "${ARGS[@]}"
timed np1 mpirun --oversubscribe -np 1 "$BUILD/mscale" analyze "$SCAN" -o "$DIR/np1.h5" "${ARGS[@]}"
timed np2 mpirun --oversubscribe -np 2 "$BUILD/mscale" analyze "$SCAN" -o "$DIR/np2.h5" "${ARGS[@]}"
/usr/bin/python3 - "$DIR" <<'PY'
import sys, h5py
d = sys.argv[1]
def bits(p):
    out = {}
    with h5py.File(p, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()].tobytes()) if isinstance(o, h5py.Dataset) else None)
    return out
a = bits(f"{d}/plain.h5")
for n in ("np1", "np2"):
    b = bits(f"{d}/{n}.h5")
    assert a == b, f"{n}.h5 differs from the one-process run"
print("np1.h5 and np2.h5: every dataset bitwise equal to the one-process run")
PY
read -r plain < "$DIR/time_plain.txt"
read -r t1 < "$DIR/time_np1.txt"
read -r t2 < "$DIR/time_np2.txt"
c1=$(report np1 compute)
c2=$(report np2 compute)
w1=$(report np1 write)
w2=$(report np2 write)
scan=$(report plain scan)
tiling=$(report plain tiling)
compute=$(report plain compute)
python3 - "$N" "$plain" "$t1" "$t2" "$c1" "$c2" "$scan" "$tiling" "$compute" "$w1" "$w2" "$CSV" "$BUILD" "$DIR" <<'PY'
import json, subprocess, sys
n, plain, t1, t2, c1, c2, scan, tiling, compute, w1, w2 = (float(v) for v in sys.argv[1:12])
csv, build, d = sys.argv[12:15]
eff, eff_compute = t1 / (2 * t2), c1 / (2 * c2)
# Rank 0's write at 2 ranks: its half of the store (as one process writes it, halved), then the
# other rank's compressed chunks copied in: what is left over is the copy, per point copied.
write, assemble = w1, max(0.0, w2 - w1 / 2)
print(f"one process {plain:.2f} s; 1 rank {t1:.2f} s; 2 ranks {t2:.2f} s wall")
print(f"parallel efficiency, 1 -> 2 ranks: {eff:.3f} wall, {eff_compute:.3f} pass 3; write {w1:.2f} s at 1 rank, "
      f"{w2:.2f} s at 2 (rank 0's)")
us = lambda s: s / n * 1e6
costs = dict(scan=us(scan), spill=us(tiling), compute=us(compute), write=us(write), assemble=2 * us(assemble))  # one thread
print("per-point costs here (us): " + ", ".join(f"{k} {v:.2f}" for k, v in costs.items()))
plan = json.loads(subprocess.run([f"{build}/bench/mpi_plan", "--ranks", "64", "--threads", "32", "--memory", "32",
                                  "--scan-us", str(costs["scan"]), "--spill-us", str(costs["spill"]),
                                  "--compute-us", str(costs["compute"]), "--write-us", str(costs["write"]),
                                  "--assemble-us", str(costs["assemble"]),
                                  "--json", f"{d}/plan_1e9_64.json"], capture_output=True, text=True, check=True).stdout)
p = plan["projected_seconds"]
print(f"plan of 1e9 points over 64 ranks x 32 threads: load balance {plan['load_balance']:.3f}, points of other ranks "
      f"read {100 * plan['halo_overhead']:.1f}% of owned (tile halos {100 * plan['tile_halo_overhead']:.1f}%), "
      f"projected {p['total'] / 60:.1f} min: scan {p['scan']:.0f} s, spill {p['spill']:.0f} s, compute "
      f"{p['compute']:.0f} s, write {p['write_rank0']:.0f} s")
cmd = "mpirun -np 1|2 mscale analyze waves.ply --threads 1 --memory 256M"
rows = [("mpi_analyze_1rank_wall", t1, "s"), ("mpi_analyze_2ranks_wall", t2, "s"),
        ("mpi_parallel_efficiency_wall", eff, "ratio"), ("mpi_parallel_efficiency_pass3", eff_compute, "ratio"),
        ("mpi_plan_1e9_64_load_balance", plan["load_balance"], "ratio"),
        ("mpi_plan_1e9_64_other_ranks_points_read", plan["halo_overhead"], "ratio"),
        ("mpi_plan_1e9_64_tile_halo_points_read", plan["tile_halo_overhead"], "ratio"),
        ("mpi_plan_1e9_64x32_projected_wall", p["total"], "s")]
with open(csv, "a") as f:
    for name, v, unit in rows:
        f.write(f"{name},{v:.6g},{unit},{cmd if 'plan' not in name else 'bench/mpi_plan --ranks 64 --threads 32 --memory 32'}\n")
PY
rm -f "$DIR"/*.h5

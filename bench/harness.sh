#!/usr/bin/env bash
# ./run bench: runs the benchmarks side by side with the peer (PCL) and writes a table and a
# CSV of figures under OUTDIR. Usage: harness.sh BUILD_DIR OUTDIR [--quick]
# The 20M-point streaming run needs about 2 GB of disk in OUTDIR and a few minutes.
set -euo pipefail
BUILD=$1
OUT=$2
QUICK=${3:-}
mkdir -p "$OUT"
# Every process of the bench, mscale's and the peers' (the Google Benchmark binaries with PCL,
# the Python process with Open3D), runs with the allocator setting that `mscale` gives itself
# (tools/large_allocations.h): glibc's malloc asks for transparent huge pages.
export GLIBC_TUNABLES=glibc.malloc.hugetlb=1
export MSCALE_BENCH_DIR="$OUT/inputs"
mkdir -p "$MSCALE_BENCH_DIR"
CSV="$OUT/figures.csv"
echo "figure,value,unit,command" > "$CSV"

echo "== Google Benchmark: readers"
"$BUILD/bench/bench_io" --benchmark_out="$OUT/bench_io.json" --benchmark_out_format=json | tee "$OUT/bench_io.txt"
echo "== Google Benchmark: normals, mscale against PCL NormalEstimationOMP (1M points, k = 16)"
"$BUILD/bench/bench_normals" --benchmark_out="$OUT/bench_normals.json" --benchmark_out_format=json | tee "$OUT/bench_normals.txt"
echo "== Google Benchmark: GLS sweep against separate fits; APSS projection against PCL MovingLeastSquares"
"$BUILD/bench/bench_gls" --benchmark_out="$OUT/bench_gls.json" --benchmark_out_format=json | tee "$OUT/bench_gls.txt"
"$BUILD/bench/bench_equalizer" --benchmark_out="$OUT/bench_equalizer.json" --benchmark_out_format=json | tee "$OUT/bench_equalizer.txt"
echo "== Google Benchmark: integral-invariant curvature on igea against PCL PrincipalCurvaturesEstimation"
"$BUILD/bench/bench_curvature" --benchmark_out="$OUT/bench_curvature.json" --benchmark_out_format=json | tee "$OUT/bench_curvature.txt"
echo "== Google Benchmark: mscale's k-d tree against FLANN and nanoflann (1M points: build, 16-NN, radius)"
"$BUILD/bench/bench_kdtree" --benchmark_out="$OUT/bench_kdtree.json" --benchmark_out_format=json | tee "$OUT/bench_kdtree.txt"
python3 - "$OUT" "$CSV" <<'PY'
import json, sys
out, csv = sys.argv[1], sys.argv[2]
rows = []
for name in ("bench_io", "bench_normals", "bench_gls", "bench_equalizer", "bench_curvature", "bench_kdtree"):
    for b in json.load(open(f"{out}/{name}.json"))["benchmarks"]:
        if name in ("bench_kdtree", "bench_normals", "bench_curvature"):
            rows.append((b["name"], b["real_time"], "ms", name))
        if "bytes_per_second" in b:
            rows.append((b["name"], b["bytes_per_second"] / 1e6, "MB/s", name))
        if "points_per_s" in b:
            rows.append((b["name"], b["points_per_s"], "points/s", name))
        if "vertices_per_s" in b:
            rows.append((b["name"], b["real_time"] / 1e3, "s", name))
        if "updates_per_s" in b:
            rows.append((b["name"], 1e3 / b["updates_per_s"], "ms/update", name))
with open(csv, "a") as f:
    for n, v, u, src in rows:
        f.write(f"{n},{v:.6g},{u},{src}\n")
PY

echo "== normals of 1M points: mscale's whole process against Open3D's estimate_normals (compute only)"
SPHERE="$MSCALE_BENCH_DIR/bumpy_sphere_1M.ply"
[ -f "$SPHERE" ] || "$BUILD/mscale" synth bumpy-sphere -n 1000000 --sampling jittered --noise 0.0005 -o "$SPHERE" --quiet
/usr/bin/python3 "$(dirname "$0")/open3d_normals.py" "$BUILD/mscale" "$SPHERE" "$OUT" "$CSV" 3 2

# Curvature growth (issue 6's figures): the compute time `mscale curvature` prints per radius.
DATA=${MSCALE_DATA:-$(cd "$(dirname "$0")/../../shared/data" && pwd)}
echo "== integral-invariant curvature: growth with the radius (igea) and with the mesh size (r = 0.05)"
curvature() {  # label, mesh, radii
  "$BUILD/mscale" curvature "$DATA/meshes/$2" -o "$OUT/curvature.h5" --radii "$3" --threads 2 2>&1 |
    sed -n 's/^ *r = [0-9.e-]* (\([0-9.]*\) in the unit box): \([0-9.]*\) s, \([0-9]*\) crossings/\1 \2 \3/p' |
    while read -r r secs crossings; do
      echo "$1 r = $r: $secs s, $crossings crossings"
      echo "curvature_${1}_r${r}_seconds,$secs,s,\"mscale curvature $2 --radii $3 --threads 2\"" >> "$CSV"
    done
}
curvature igea_alone igea_tristrips.ply 0.03  # the goal: at most 2 s per radius
curvature igea_alone igea_tristrips.ply 0.1
curvature igea igea_tristrips.ply 0.02,0.03,0.05,0.1,0.2
for m in gargoyle_10k.off horse.ply armadillo_50k.obj; do curvature "${m%%.*}" "$m" 0.05; done
for m in armadillo_50k.obj igea_tristrips.ply; do
  /usr/bin/time -f "%e %M" -o "$OUT/time_salient.txt" "$BUILD/mscale" salient "$DATA/meshes/$m" -o "$OUT/salient_${m%%.*}" \
    --threads 2 --quiet
  read -r secs kb < "$OUT/time_salient.txt"
  echo "salient ${m%%.*}: ${secs} s wall, peak RSS $((kb / 1024)) MB"
  echo "salient_${m%%.*}_wall,$secs,s,mscale salient $m --threads 2" >> "$CSV"
  echo "salient_${m%%.*}_peak_rss,$((kb / 1024)),MB,mscale salient $m --threads 2" >> "$CSV"
done
rm -rf "$OUT/curvature.h5" "$OUT"/salient_*
echo "== circle-packing radii under bounds: mscale's projected Gauss-Seidel against Ceres"
"$BUILD/bench/radius_init_ceres" "$DATA/faces/neutral.ply" "$DATA/meshes/armadillo_50k.obj" |
  tee "$OUT/radius_init_ceres.txt" | while IFS=, read -r name value unit; do
    echo "$name,$value,$unit,bench/radius_init_ceres neutral.ply armadillo_50k.obj" >> "$CSV"
    echo "$name: $value $unit"
  done
echo "== Ricci flow of the armadillo with 7.5% noise: where its time goes"
"$BUILD/bench/ricci_noisy_flow" "$DATA/meshes/armadillo_50k.obj" "$([ "$QUICK" = "--quick" ] && echo 20 || echo 60)" |
  tee "$OUT/ricci_noisy_flow.txt" | while IFS=, read -r name value unit; do
    echo "$name,$value,$unit,bench/ricci_noisy_flow armadillo_50k.obj" >> "$CSV"
    echo "$name: $value $unit"
  done || echo "ricci_noisy_flow failed: its figures are missing"
echo "== the noisy flow's implicit systems: mscale's Jacobi CG against Eigen's IC-CG and sparse LDL^T"
"$BUILD/bench/ricci_solvers" "$DATA/meshes/armadillo_50k.obj" 0.075 0,0.25,1,2 |
  tee "$OUT/ricci_solvers.txt" | while IFS=, read -r name value unit; do
    echo "$name,$value,$unit,bench/ricci_solvers armadillo_50k.obj 0.075 0,0.25,1,2" >> "$CSV"
    echo "$name: $value $unit"
  done || echo "ricci_solvers failed: its figures are missing"
echo "== the same flows against the converged flow (2 K(dt/16) - K(dt/8)): curvature, response and keypoints"
CONVERGENCE="gargoyle_10k.off:tol=3e-5:0,halve:0,extend:0"
[ "$QUICK" = "--quick" ] || CONVERGENCE="$CONVERGENCE armadillo_50k.obj:tol=3e-5:0,extend:0"
for c in $CONVERGENCE; do
  m="${c%%:*}" policies="${c#*:}"
  # A failed run (a reference past its 900 s) is reported; the other figures go on.
  "$BUILD/bench/ricci_step_convergence" "$DATA/meshes/$m" 0.075 2 4 "$policies" 900 | tee "$OUT/ricci_convergence_${m%%.*}.csv" |
    awk -F, -v mesh="${m%%.*}" -v src="bench/ricci_step_convergence $m 0.075 2 4" '
      NR == 1 || $3 != 1 { next }
      { run = $1 "_dt" $2; sub(/=/, "", run)
        printf "ricci_convergence_%s_%s_seconds,%s,s,%s\n", mesh, run, $4, src
        printf "ricci_convergence_%s_%s_k_error,%s,ratio,%s\n", mesh, run, $7, src
        printf "ricci_convergence_%s_%s_keypoints_same,%s,ratio,%s\n", mesh, run, $10, src
        printf "ricci_convergence_%s_%s_keypoints_near,%s,ratio,%s\n", mesh, run, $11, src }' |
    tee -a "$CSV" | cut -d, -f1-3 || echo "ricci_step_convergence $m failed: no convergence figures for it"
done

N=20000000
[ "$QUICK" = "--quick" ] && N=2000000
echo "== streaming $N points through normals with --memory 1G (peak RSS) against one in-core tile"
SCAN="$MSCALE_BENCH_DIR/plane_${N}.ply"
if [ ! -f "$SCAN" ]; then
  /usr/bin/time -f "%e %M" -o "$OUT/time_synth.txt" "$BUILD/mscale" synth plane-waves -n "$N" --sampling jittered \
    --noise 0.0001 -o "$SCAN" --quiet
  read -r secs kb < "$OUT/time_synth.txt"
  echo "synth $N points: ${secs} s, peak RSS $((kb / 1024)) MB"
  echo "synth_${N}_wall,$secs,s,mscale synth plane-waves -n $N" >> "$CSV"
  echo "synth_${N}_peak_rss,$((kb / 1024)),MB,mscale synth plane-waves -n $N" >> "$CSV"
fi
run() {  # label, extra args
  local label=$1; shift
  /usr/bin/time -f "%e %M" -o "$OUT/time_$label.txt" "$BUILD/mscale" normals "$SCAN" -o "$OUT/normals_$label.h5" \
    --recompute --threads 2 "$@" 2> "$OUT/log_$label.txt" || { cat "$OUT/log_$label.txt"; exit 1; }
  read -r secs kb < "$OUT/time_$label.txt"
  echo "$label: ${secs} s wall, peak RSS $((kb / 1024)) MB, $(python3 -c "print(f'{$N/$secs/1e3:.0f}')")k points/s"
  echo "normals_${N}_${label}_wall,$secs,s,mscale normals --threads 2 $*" >> "$CSV"
  echo "normals_${N}_${label}_peak_rss,$((kb / 1024)),MB,mscale normals --threads 2 $*" >> "$CSV"
}
run streamed_1G --memory 1G
run incore --memory 16G --tile-points "$N"  # one tile of every point (a budget above physical memory is refused)
rm -f "$OUT"/normals_*.h5
GOLF_N=1000000
[ "$QUICK" = "--quick" ] && GOLF_N=200000
echo "== analyze of the demo scan ($GOLF_N points, 30 scales, 2 threads): wall, and the store of --keep-bits 12"
GOLF="$MSCALE_BENCH_DIR/golfball_${GOLF_N}.ply"
[ -f "$GOLF" ] || "$BUILD/mscale" synth golfball -n "$GOLF_N" --sampling jittered --noise 0.0005 --seed 7 -o "$GOLF" --quiet
/usr/bin/python3 "$(dirname "$0")/store_bits.py" "$BUILD/mscale" "$GOLF" "$OUT/store_bits" "$CSV" 12
echo "== distributed runs over MPI ranks"
bash "$(dirname "$0")/mpi_bench.sh" "$BUILD" "$OUT" "$CSV" "$([ "$QUICK" = "--quick" ] && echo 60000 || echo 300000)"
echo "== figures: $CSV"
column -s, -t "$CSV"
echo "== the README's table of these figures (bench/figures_table.py; copy $CSV to docs/figures.csv and run"
echo "   bench/figures_table.py docs/figures.csv --update README.md to publish it)"
python3 "$(dirname "$0")/figures_table.py" "$CSV" | tee "$OUT/figures.md"

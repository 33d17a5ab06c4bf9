#!/usr/bin/env bash
# ./run demo: the main job on an embedded default scan. Synthesizes a 1M-point golf ball
# (jittered, with noise), estimates normals through the streaming engine into HDF5 and PLY,
# analyzes a 100k-point golf ball at 30 scales (seed 002), and prints what was produced.
# Usage: demo.sh MSCALE_BINARY OUTDIR
set -euo pipefail
MSCALE=$1
OUT=$2
mkdir -p "$OUT"
echo "== mscale demo: outputs in $OUT"
"$MSCALE" synth golfball -n 1000000 --sampling jittered --noise 0.0005 --seed 7 -o "$OUT/golfball.ply"
"$MSCALE" info "$OUT/golfball.ply"
echo "== normals through the engine (tiles of 200k points, 2 threads) -> HDF5"
"$MSCALE" normals "$OUT/golfball.ply" -o "$OUT/normals.h5" --recompute --tile-points 200000 --threads 2
echo "== the same as PLY with a normal_status scalar field (opens in CloudCompare and MeshLab)"
"$MSCALE" normals "$OUT/golfball.ply" -o "$OUT/normals.ply" --recompute --quiet
echo "== multi-scale analysis (seed 002) of a 100k-point golf ball: 30 scales from 2x to 30x the spacing"
# The analysis runs on a smaller scan than the normals: on 2 cores it costs about 0.5 ms per
# point today (see the issue notes), so 1M points would take minutes.
"$MSCALE" synth golfball -n 100000 --sampling jittered --noise 0.0005 --seed 7 -o "$OUT/golfball_100k.ply" --quiet
"$MSCALE" analyze "$OUT/golfball_100k.ply" -o "$OUT/analysis.h5" --threads 2
"$MSCALE" export "$OUT/analysis.h5" -o "$OUT/variation_l15.ply" --field variation,kappa,beta --scale 15
"$MSCALE" export "$OUT/analysis.h5" -o "$OUT/level_10.ply" --field level --scale 10
echo "== produced:"
ls -l "$OUT"
echo "HDF5 layout of $OUT/normals.h5: /points/position (N x 3 float64), /points/normal (N x 3 float32),"
echo "/points/normal_status (N uint8: 0 stable, 1 unstable, 2 undefined); root attributes format, command, config, complete."
echo "$OUT/analysis.h5 adds /scales/t, /multiscale/{base,displacement}, /gls/{tau,eta,kappa,variation,status}, /pertinence/beta;"
echo "variation_l15.ply holds nu, kappa and beta at scale 15 as scalar fields; level_10.ply the points of level P^10."

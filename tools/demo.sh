#!/usr/bin/env bash
# ./run demo: the main job on an embedded default scan. Synthesizes a 1M-point golf ball
# (jittered, with noise), estimates normals through the streaming engine into HDF5 and PLY,
# and prints what was produced. Usage: demo.sh MSCALE_BINARY OUTDIR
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
echo "== produced:"
ls -l "$OUT"
echo "HDF5 layout of $OUT/normals.h5: /points/position (N x 3 float64), /points/normal (N x 3 float32),"
echo "/points/normal_status (N uint8: 0 stable, 1 unstable, 2 undefined); root attributes format, command, config, complete."

#!/usr/bin/env bash
# ./run demo: the main job on an embedded default scan. Synthesizes a 1M-point golf ball
# (jittered, with noise), estimates normals through the streaming engine into HDF5 and PLY,
# analyzes it at 30 scales (seed 002 §3-§4.2), finds the pertinent scales of a region (§4.3),
# edits the ball with an equalizer (§5); then, when ../shared/data is there, the curvature and
# salient features of armadillo_50k (seed 001), the Ricci-flow scale space of a face and its
# saliency-guided simplification (seed 000); and prints what was produced.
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
echo "== multi-scale analysis (seed 002) of the 1M-point golf ball: 30 scales from 2x to 30x the spacing"
"$MSCALE" analyze "$OUT/golfball.ply" -o "$OUT/analysis.h5" --threads 2
"$MSCALE" export "$OUT/analysis.h5" -o "$OUT/variation_l15.ply" --field variation,kappa,beta --scale 15
"$MSCALE" export "$OUT/analysis.h5" -o "$OUT/level_10.ply" --field level --scale 10
echo "== pertinent scales (seed 002 §4.3) of a region: a cap of radius 0.35 around the north pole"
ROI="sphere:0,0,1,0.35"
"$MSCALE" scales "$OUT/analysis.h5" --roi "$ROI" --json "$OUT/scales.json" --plot "$OUT/scales.svg"
"$MSCALE" scales "$OUT/analysis.h5" --roi "$ROI" --plot "$OUT/scales.png" --quiet
echo "== equalizer edit (seed 002 §5) of the whole ball with those bands: the finest band removed,"
echo "   the next coarser one boosted 2x"
K=$(sed -n 's/^{"k": \([0-9]*\).*/\1/p' "$OUT/scales.json")
GAINS=""
for ((b = 0; b <= K; b++)); do
  g=1
  if ((b == K)); then g=0; elif ((b == K - 1)); then g=2; fi
  GAINS="$GAINS${GAINS:+,}$g"
done
"$MSCALE" export "$OUT/analysis.h5" -o "$OUT/before.ply" --field normal
"$MSCALE" edit "$OUT/analysis.h5" --bands "$OUT/scales.json" --gains "$GAINS" -o "$OUT/after.ply"
echo "== a local edit: the same gains inside the cap only, fading out over 0.1"
"$MSCALE" edit "$OUT/analysis.h5" --bands "$OUT/scales.json" --gains "$GAINS" --roi "$ROI" --falloff 0.1 -o "$OUT/after_local.ply"
# Seeds 001 and 000 on real meshes, when the shared data sits beside the project.
DATA=$(cd "${MSCALE_DATA_DIR:-$(dirname "$0")/../../shared/data}" 2>/dev/null && pwd || true)
if [ -n "$DATA" ] && [ -f "$DATA/meshes/armadillo_50k.obj" ]; then
  echo "== integral-invariant curvature (seed 001 §3.1) of armadillo_50k at radii 0.03 and 0.1 of the unit box"
  "$MSCALE" curvature "$DATA/meshes/armadillo_50k.obj" -o "$OUT/curvature.h5"
  "$MSCALE" export "$OUT/curvature.h5" -o "$OUT/curvature_r0.03.ply" --field k1,k2,mean,gaussian --scale 0
  echo "== salient features, their classes and the best viewpoints (seed 001 §3.2-§4.2)"
  "$MSCALE" salient "$DATA/meshes/armadillo_50k.obj" -o "$OUT/salient"
  echo "== intrinsic geometric scale space by Ricci flow (seed 000) of a face scan, and its saliency"
  "$MSCALE" igss "$DATA/faces/neutral.ply" -o "$OUT/igss.h5"
  "$MSCALE" export "$OUT/igss.h5" -o "$OUT/igss_saliency.ply" --field saliency
  "$MSCALE" export "$OUT/igss.h5" -o "$OUT/igss_keypoints.ply" --field keypoints
  echo "== saliency-guided simplification (seed 000 §4.1) of the face to 3,000 triangles, and plain QSlim"
  "$MSCALE" simplify "$DATA/faces/neutral.ply" --faces 3000 --saliency "$OUT/igss.h5" -o "$OUT/simplified_salient.ply"
  "$MSCALE" simplify "$DATA/faces/neutral.ply" --faces 3000 --plain -o "$OUT/simplified_plain.ply"
else
  echo "== (../shared/data or \$MSCALE_DATA_DIR not found: the curvature, salient, igss and simplify steps are skipped)"
fi
echo "== produced:"
ls -l "$OUT"
echo "HDF5 layout of $OUT/normals.h5: /points/position (N x 3 float64), /points/normal (N x 3 float32),"
echo "/points/normal_status (N uint8: 0 stable, 1 unstable, 2 undefined); root attributes format, command, config, complete."
echo "$OUT/analysis.h5 adds /scales/t, /multiscale/{base,displacement}, /gls/{tau,eta,kappa,variation,status}, /pertinence/beta;"
echo "variation_l15.ply holds nu, kappa and beta at scale 15 as scalar fields; level_10.ply the points of level P^10."
echo "scales.json/.svg/.png: the pertinent scales of the cap; before.ply / after.ply / after_local.ply: the equalizer edit"
echo "(scalar fields edit_weight and edit_offset)."
if [ -n "$DATA" ] && [ -f "$OUT/curvature.h5" ]; then
  echo "curvature.h5: /curvature/{radii,k1,k2,mean,gaussian,dir1,dir2,normal,status}; curvature_r0.03.ply the mesh with k1, k2,"
  echo "mean and gaussian at r = 0.03; salient/: features_s0.json, embedding_s0.svg, classes_s0.ply, viewpoints_s0.{json,ply},"
  echo "view_s0.png (s1 for the second radius) and salient.json; igss.h5 the flow's curvature, keypoints and saliency (see README);"
  echo "simplified_salient.ply and simplified_plain.ply the face at 3,000 triangles with and without the saliency weights."
fi
echo "== the equalizer in a browser (seed 002 §5): serve the analysis as a local web page, then open the URL it prints"
echo "   $MSCALE view $OUT/analysis.h5        (Ctrl-C stops it; Save writes $OUT/analysis.edited.ply)"

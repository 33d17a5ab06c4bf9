"""Multi-scale analysis of the Stanford bunny from Python (seed 002), end to end:

    PYTHONPATH=build/python python3 examples/python/bunny.py ../shared/data/meshes/bun_zipper.ply out/

analyses the mesh's vertices, plots the geometric variation nu and the pertinence beta of a
region (the head) against the scale, finds the region's pertinent scales, boosts its finest band
with the equalizer, and writes the edited mesh as a PLY (with the edit's offset as a scalar
field, for CloudCompare or MeshLab) and the figure as a PNG.
"""
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt
import numpy as np

import mscale

data = pathlib.Path(os.environ.get("MSCALE_DATA_DIR", "../shared/data"))
source = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else data / "meshes/bun_zipper.ply"
out = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else ".")
out.mkdir(parents=True, exist_ok=True)

bunny = mscale.read(str(source))
print(f"{source.name}: {len(bunny)} vertices, {len(bunny.faces)} triangles")
a = mscale.analyze(bunny.points, bunny.normals, scales=30, scale_min="2x", scale_max="30x")
print(a)

# The head: a sphere around the topmost vertex, 3 cm (the bunny is 15 cm tall, in metres).
top = a.points[np.argmax(a.points[:, 1])]
roi = ("sphere", *top, 0.03)
s = mscale.pertinent_scales(a, roi=roi)
print(f"head: {len(s.members)} points, k = {s.k}, pertinent scales {np.round(s.scales, 5)} m, bands {s.bands}")

# nu and beta of the region against t: medians over its points (NaN where a fit is undefined).
nu = np.nanmedian(a.variation[s.members], axis=0)
beta = np.nanmean(a.beta[s.members], axis=0)
fig, left = plt.subplots(figsize=(7, 4), dpi=120)
left.bar(a.t, beta, width=a.t * 0.08, color="#4c72b0", label="mean β (pertinence)")
left.set_xscale("log")
left.set_xlabel("scale t (m)")
left.set_ylabel("mean β")
right = left.twinx()
right.plot(a.t, nu, "k.-", label="median ν (geometric variation)")
right.set_ylabel("median ν")
for c in s.scales:
    left.axvline(c, color="#c44e52", ls="--", lw=1)
left.set_title(f"Bunny head: k = {s.k} pertinent scale{'s' if s.k != 1 else ''} (dashed)")
fig.tight_layout(rect=(0, 0.08, 1, 1))
fig.legend(loc="lower center", ncol=2, frameon=False)
fig.savefig(out / "bunny_head_scales.png")

# Equalize: double the finest band (the head's fine details), fading out over 1 cm.
gains = [1.0] * s.k + [2.0]
edited = mscale.Equalizer(a, s.bands).apply(gains, roi=roi, falloff=0.01)
offset = np.linalg.norm(edited - a.points, axis=1).astype(np.float32)
mscale.write(str(out / "bunny_edited.ply"), edited, faces=bunny.faces, attributes={"edit_offset": offset})
print(f"edited: largest offset {offset.max():.3g} m -> {out / 'bunny_edited.ply'}, {out / 'bunny_head_scales.png'}")

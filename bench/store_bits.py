#!/usr/bin/env python3
"""What `mscale analyze --keep-bits B` saves and what it changes (issue 18, store size).

Runs `mscale analyze SCAN --threads 2` twice, with every bit and with --keep-bits B, then
reports from the two stores:
- the file sizes, and each float32 dataset's stored bytes (h5py get_storage_size);
- each rounded field's largest relative error against the full store (BitRound's bound is
  2^-(B+1)), and whether NaN (undefined fits) and /gls/status are the same;
- what the users' tools make of them: `mscale scales` of the demo's cap (k, bands), and
  `mscale edit` with the demo's gains, as the largest change of an edited point over the spacing.
Appends the figures to CSV.

Usage: store_bits.py MSCALE SCAN OUTDIR CSV [B]
"""
import json
import os
import subprocess
import sys
import time

import h5py
import numpy as np

ROUNDED = ["/multiscale/displacement", "/gls/eta", "/gls/variation", "/gls/tau", "/gls/kappa", "/pertinence/beta"]
ROI = "sphere:0,0,1,0.35"  # the demo's region (tools/demo.sh)


def run(*args):
    subprocess.run([str(a) for a in args], check=True)


def main():
    mscale, scan, out, csv = sys.argv[1:5]
    bits = int(sys.argv[5]) if len(sys.argv) > 5 else 12
    os.makedirs(out, exist_ok=True)
    kept_label = f"bits{bits}"
    stores, seconds = {}, {}
    for label, extra in (("full", []), (kept_label, ["--keep-bits", bits])):
        stores[label] = os.path.join(out, f"store_{label}.h5")
        t = time.perf_counter()
        run(mscale, "analyze", scan, "-o", stores[label], "--threads", 2, "--quiet", *extra)
        seconds[label] = time.perf_counter() - t
    full, kept = stores["full"], stores[kept_label]
    size_full, size_kept = os.path.getsize(full), os.path.getsize(kept)
    print(f"store: {size_full / 1e6:.1f} MB with every bit, {size_kept / 1e6:.1f} MB with --keep-bits {bits} "
          f"({100 * (1 - size_kept / size_full):.1f}% smaller); analyze {seconds['full']:.1f} s and "
          f"{seconds[kept_label]:.1f} s")
    rows = []
    with h5py.File(full) as f, h5py.File(kept) as g:
        points = len(f["/points/position"])
        size = f"{points // 1000000}M" if points % 1000000 == 0 else f"{points // 1000}k"
        rows += [(f"analyze_golfball_{size}_wall", seconds["full"], "s"),
                 (f"analyze_keep_bits{bits}_wall", seconds[kept_label], "s"),
                 ("store_full_MB", size_full / 1e6, "MB"), (f"store_keep_bits{bits}_MB", size_kept / 1e6, "MB"),
                 (f"store_keep_bits{bits}_saving", 100 * (1 - size_kept / size_full), "%")]
        spacing = float(f["/scales/t"].attrs["spacing"])
        for name in ROUNDED:
            a, b = f[name][()].astype(np.float64), g[name][()].astype(np.float64)
            finite = np.isfinite(a)
            assert (np.isfinite(b) == finite).all(), f"{name}: NaN moved"
            rel = np.abs(b[finite] - a[finite]) / np.maximum(np.abs(a[finite]), np.finfo(np.float64).tiny)
            sf, sk = f[name].id.get_storage_size(), g[name].id.get_storage_size()
            print(f"  {name}: {sf / 1e6:.1f} -> {sk / 1e6:.1f} MB, largest relative error {rel.max():.3g} "
                  f"(bound {2.0 ** -(bits + 1):.3g})")
            rows += [(f"keep_bits{bits}{name.replace('/', '_')}_MB", sk / 1e6, "MB"),
                     (f"keep_bits{bits}{name.replace('/', '_')}_max_rel_error", rel.max(), "")]
        assert (f["/gls/status"][()] == g["/gls/status"][()]).all(), "status changed"
    scales = {}
    for label, path in stores.items():
        run(mscale, "scales", path, "--roi", ROI, "--json", os.path.join(out, f"scales_{label}.json"), "--quiet")
        scales[label] = json.load(open(os.path.join(out, f"scales_{label}.json")))
    a, b = scales["full"], scales[kept_label]
    same = a["k"] == b["k"] and a["bands"] == b["bands"]
    print(f"  scales of the cap: k = {a['k']} and {b['k']}, bands "
          f"{'the same' if same else 'differ: ' + str(a['bands']) + ' / ' + str(b['bands'])}")
    rows.append((f"keep_bits{bits}_scales_same", int(same), "bool"))
    k = scales["full"]["k"]
    gains = ",".join("0" if b == k else "2" if b == k - 1 else "1" for b in range(k + 1))
    edited = {}
    for label, path in stores.items():
        ply, h5 = os.path.join(out, f"edit_{label}.ply"), os.path.join(out, f"edit_{label}.h5")
        run(mscale, "edit", path, "--bands", os.path.join(out, "scales_full.json"), "--gains", gains, "-o", ply,
            "--h5", h5, "--no-normals", "--quiet")
        with h5py.File(h5) as f:
            edited[label] = f["/points/position"][()]
        os.remove(ply), os.remove(h5)
    moved = np.linalg.norm(edited["full"] - edited[kept_label], axis=1)
    print(f"  edit --gains {gains}: an edited point moves by at most {moved.max() / spacing:.3g} spacings "
          f"(median {np.median(moved) / spacing:.3g})")
    rows += [(f"keep_bits{bits}_edit_max_change", moved.max() / spacing, "spacings")]
    with open(csv, "a") as f:
        for name, value, unit in rows:
            f.write(f"{name},{value:.6g},{unit},bench/store_bits.py {os.path.basename(scan)} {bits}\n")
    for label in stores:
        os.remove(stores[label])


if __name__ == "__main__":
    main()

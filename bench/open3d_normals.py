#!/usr/bin/env python3
"""Normals of 1M points: mscale's whole process against Open3D's compute, side by side (issue 18).

mscale: `mscale normals SCAN -o OUT.h5 --recompute -k 16 --threads T`, timed from the start of
the process to its end (reading, the spacing estimate, tiles, writing the HDF5 store), once
without orientation (`--orient-cell 0`, as Open3D's estimate_normals leaves them) and once with
mscale's default MST orientation, and that once more on one thread (the speed-up from 1 to 2
threads). Open3D: `estimate_normals(KDTreeSearchParamKNN(16))` on the
same points read once beforehand, compute only, on as many OpenMP threads, with the allocator
setting mscale gives itself (the harness exports GLIBC_TUNABLES=glibc.malloc.hugetlb=1; mscale
is started without it and restarts itself with it, in its time). The sides alternate
for ROUNDS rounds; medians are reported and appended to CSV.

Usage: open3d_normals.py MSCALE SCAN OUTDIR CSV [ROUNDS [THREADS]]
"""
import os
import statistics
import subprocess
import sys
import time


def main():
    mscale, scan, outdir, csv = sys.argv[1:5]
    rounds = int(sys.argv[5]) if len(sys.argv) > 5 else 3
    threads = int(sys.argv[6]) if len(sys.argv) > 6 else 2
    os.environ["OMP_NUM_THREADS"] = str(threads)  # before Open3D starts its OpenMP runtime
    import numpy as np
    import open3d as o3d

    points = o3d.io.read_point_cloud(scan)
    n = len(points.points)
    out = os.path.join(outdir, "open3d_normals.h5")
    times = {"mscale_unoriented": [], "mscale_mst": [], "mscale_mst_1thread": [], "open3d": []}
    # mscale as a user starts it: without the harness's GLIBC_TUNABLES, so that its own restart
    # with the huge-page tunable (tools/large_allocations.h) is part of the time.
    user_env = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
    for _ in range(rounds):
        for label, extra, t_ in (("mscale_unoriented", ["--orient-cell", "0"], threads), ("mscale_mst", [], threads),
                                 ("mscale_mst_1thread", [], 1)):
            t = time.perf_counter()
            subprocess.run([mscale, "normals", scan, "-o", out, "--recompute", "-k", "16", "--threads", str(t_),
                            "--quiet", *extra], check=True, env=user_env)
            times[label].append(time.perf_counter() - t)
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(points.points)))
        t = time.perf_counter()
        cloud.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn=16))
        times["open3d"].append(time.perf_counter() - t)
        assert len(cloud.normals) == n
    os.remove(out)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{n} points, {threads} threads, medians of {rounds}: mscale whole process {med['mscale_unoriented']:.2f} s "
          f"unoriented, {med['mscale_mst']:.2f} s with MST orientation; Open3D {o3d.__version__} compute only "
          f"{med['open3d']:.2f} s; Open3D / mscale {med['open3d'] / med['mscale_unoriented']:.2f} unoriented, "
          f"{med['open3d'] / med['mscale_mst']:.2f} oriented; mscale with MST orientation on 1 thread "
          f"{med['mscale_mst_1thread']:.2f} s ({med['mscale_mst_1thread'] / med['mscale_mst']:.2f}x)")
    cmd = f"bench/open3d_normals.py ({n} points, {threads} threads, k 16)"
    with open(csv, "a") as f:
        f.write(f"normals_mscale_whole_process_unoriented,{med['mscale_unoriented']:.4g},s,{cmd}\n")
        f.write(f"normals_mscale_whole_process_mst,{med['mscale_mst']:.4g},s,{cmd}\n")
        f.write(f"normals_mscale_whole_process_mst_1thread,{med['mscale_mst_1thread']:.4g},s,{cmd}\n")
        f.write(f"normals_open3d_compute,{med['open3d']:.4g},s,{cmd}\n")
        f.write(f"normals_open3d_over_mscale_unoriented,{med['open3d'] / med['mscale_unoriented']:.4g},ratio,{cmd}\n")


if __name__ == "__main__":
    main()

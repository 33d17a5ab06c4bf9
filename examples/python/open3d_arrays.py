"""Arrays to and from Open3D: mscale normals on an Open3D point cloud, and back.

    PYTHONPATH=build/python python3 examples/python/open3d_arrays.py ../shared/data/scans/bunny-range/bun000.ply
"""
import os
import sys

import numpy as np
import open3d as o3d

import mscale

data = os.environ.get("MSCALE_DATA_DIR", "../shared/data")
path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(data, "scans/bunny-range/bun000.ply")
if not os.path.isfile(path):  # Open3D would only warn, and hand back an empty cloud
    sys.exit(f"{path}: no such file (give a scan, or set MSCALE_DATA_DIR to the sample data's folder)")
pcd = o3d.io.read_point_cloud(path)
points = np.asarray(pcd.points)  # (N, 3) float64, a view of Open3D's memory: mscale copies it once

normals, status = mscale.normals(points, k=16)
pcd.normals = o3d.utility.Vector3dVector(normals.astype(np.float64))

# Open3D's own estimate, for comparison: the same PCA of the 16 nearest, up to orientation.
ref = o3d.geometry.PointCloud(pcd.points)
ref.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=16))
agree = np.abs(np.sum(np.asarray(ref.normals) * normals, axis=1))
print(f"{len(points)} points; |cos| between mscale and Open3D normals: median {np.median(agree):.6f}, "
      f"5th percentile {np.percentile(agree, 5):.6f}; {np.count_nonzero(status)} not stable")

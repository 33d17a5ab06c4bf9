"""mscale: multi-scale analysis of point clouds and meshes.

The functions take numpy arrays: points as (N, 3) float32 or float64 in any memory order
(copied once into the library's float64 layout), and return numpy arrays that own their memory
(no copy of a result). Lengths are in the input's units unless said otherwise. Errors the
command line reports with exit code 2 (bad input or options) raise ValueError with its message;
Ctrl-C raises KeyboardInterrupt within a second. Results are bitwise those of the command line
for the same input and parameters.

    import mscale
    c = mscale.read("scan.ply")
    a = mscale.analyze(c.points, c.normals)
    s = mscale.pertinent_scales(a)
    p = mscale.Equalizer(a, s.bands).apply([1.0] * (s.k + 1))
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _mscale
from ._mscale import Analysis, Equalizer, export, load, normals, simplify, synth, write

__version__ = _mscale.__version__
__all__ = ["Cloud", "read", "write", "normals", "analyze", "Analysis", "load", "Scales", "pertinent_scales",
           "Equalizer", "Curvature", "curvature", "Igss", "igss", "simplify", "synth", "analyze_file",
           "Salient", "SalientScale", "salient", "export"]

Progress = Optional[Callable[[str, int, int], Any]]


@dataclass
class Cloud:
    """A scan as `mscale.read` gives it. points: (N, 3) float64; normals: (N, 3) float32 or
    None; faces: (F, 3) int64 or None (polygons fanned into triangles); attributes: name ->
    (N,) float64 values (attribute_types: the type each had in the file); viewpoint: the sensor
    origin (PCD VIEWPOINT) or None. NaN points of a point cloud are dropped (nan_dropped)."""
    points: np.ndarray
    normals: Optional[np.ndarray] = None
    faces: Optional[np.ndarray] = None
    attributes: Dict[str, np.ndarray] = field(default_factory=dict)
    attribute_types: Dict[str, str] = field(default_factory=dict)
    viewpoint: Optional[Tuple[float, float, float]] = None
    format: str = ""
    nan_dropped: int = 0
    path: str = ""

    def __len__(self) -> int:
        return len(self.points)


def read(path: str) -> Cloud:
    """Reads a PLY, PCD, LAS, XYZ/PTS, OBJ, OFF or scanalyze .conf file whole (ValueError naming
    the file and the record for a malformed one)."""
    return Cloud(**_mscale._read(str(path)))


def analyze(points, normals=None, scales: int = 30, scale_min: Union[str, float] = "2x",
            scale_max: Union[str, float] = "30x", exact: bool = False,
            projection_min_neighbours: float = 0, viewpoint=None, threads: int = 0,
            memory: str = "1G", progress: Progress = None, keep_bits: int = 0) -> Analysis:
    """The multi-scale analysis of seed 002 (`mscale analyze`): GLS fits at `scales` scales spread
    logarithmically from scale_min to scale_max (a length, or a multiple of the spacing: "2x"),
    the geometric variation nu, the pertinence beta and the displacement levels. Points without
    normals get them as `mscale normals` gives them, oriented toward `viewpoint` when given (pass
    Cloud.viewpoint for a PCD with a sensor origin, as the CLI does), else by MST. The points stream through the tiled engine
    within `memory`; its scratch goes to $TMPDIR. projection_min_neighbours > 0 opts into the
    subsampled projection (README); exact=True forces the exact one (the default). keep_bits > 0
    rounds the float32 fields to that many mantissa bits (BitRound, relative error at most
    2^-(keep_bits + 1)) for a smaller store, as `mscale analyze --keep-bits`."""
    return _mscale._analyze(points, normals, scales, scale_min, scale_max, exact,
                            projection_min_neighbours, viewpoint, threads, memory, progress, keep_bits)


def analyze_file(input: str, output: str, scales: int = 30, scale_min: Union[str, float] = "2x",
                 scale_max: Union[str, float] = "30x", exact: bool = False,
                 projection_min_neighbours: float = 0, threads: int = 0, memory: str = "1G",
                 resume: bool = False, progress: Progress = None, keep_bits: int = 0) -> Dict[str, Any]:
    """`mscale analyze INPUT -o OUTPUT.h5`: the out-of-core run, file to file, resumable with
    resume=True after an interruption. Returns the run's report (counts, spacing, scales).
    keep_bits: as in analyze()."""
    return _mscale._analyze_file(str(input), str(output), scales, scale_min, scale_max, exact,
                                 projection_min_neighbours, threads, memory, resume, progress, keep_bits)


@dataclass
class Scales:
    """The pertinent scales of a region (seed 002 §4.3, `mscale scales`). k: their number;
    scales: (k,) c_1 > ... > c_k in input units; bands: k + 1 level ranges (first, last) or None,
    b_0 first (Eq. 8), for Equalizer; beta: (L,) the region's summed pertinence (Eq. 6); alpha,
    s, pham: (k_max,) the clustering criterion per k; cluster: (L,) each level's cluster;
    members: the region's point indices."""
    k: int
    scales: np.ndarray
    bands: List[Optional[Tuple[int, int]]]
    beta: np.ndarray
    alpha: np.ndarray
    s: np.ndarray
    pham: np.ndarray
    cluster: np.ndarray
    members: np.ndarray
    region: str


Roi = Union[None, np.ndarray, str, Sequence[Any]]


def pertinent_scales(analysis: Analysis, roi: Roi = None, k_max: int = 7, seed: int = 1) -> Scales:
    """roi: None (the whole cloud), a bool mask of N points, ("sphere", x, y, z, r),
    ("box", x0, y0, z0, x1, y1, z1), or the CLI's text ("ids:FILE", "ply:FILE")."""
    return Scales(**_mscale._pertinent_scales(analysis, roi, k_max, seed))


@dataclass
class Curvature:
    """Integral-invariant curvature (seed 001 §3.1, `mscale curvature`) at R radii: k1 >= k2,
    mean, gaussian (V, R) in 1 / input units; dir1, dir2, normal (V, R, 3), the normal outward;
    status (V, R): 0 ok, 1 empty ball, 2 full ball, 3 unreliable; radii (R,) in input units;
    unit_scale: input length per unit-box length."""
    radii: np.ndarray
    unit_scale: float
    k1: np.ndarray
    k2: np.ndarray
    mean: np.ndarray
    gaussian: np.ndarray
    dir1: np.ndarray
    dir2: np.ndarray
    normal: np.ndarray
    status: np.ndarray


def curvature(vertices, faces=None, normals=None, radii: Sequence[float] = (0.03, 0.1),
              absolute: bool = False, voxels_per_radius: float = 32, threads: int = 0,
              progress: Progress = None) -> Curvature:
    """A closed or open triangle mesh (faces (F, 3)), or a point cloud with outward normals.
    radii are in the unit box (the largest side of the bounding box spans 2) unless absolute."""
    return Curvature(**_mscale._curvature(vertices, faces, normals, [float(r) for r in radii],
                                          absolute, voxels_per_radius, threads, progress))


@dataclass
class Igss:
    """The intrinsic geometric scale space (seed 000, `mscale igss`). t: (S,) flow time of each
    saved step; curvature: (S, V) K_i; response: (S, V) t * Laplacian(K); keypoints: arrays
    vertex, scale_index, t, response, radius (geodesic, input units); saliency: (V,)."""
    t: np.ndarray
    curvature: np.ndarray
    response: np.ndarray
    keypoints: Dict[str, np.ndarray]
    saliency: np.ndarray
    scheme: str


def igss(vertices, faces, steps: int = 200, dt: float = 0.01, save_every: int = 5,
         partitions: int = 1, scheme: str = "implicit", min_t: float = 0.005,
         min_response: float = 1e-9, threads: int = 0, progress: Progress = None,
         step_tolerance: float = 3e-5) -> Igss:
    """Ricci flow of the mesh's circle-packing metric, keypoints and saliency (seed 000).
    step_tolerance: the flow's local error per step in u = ln radius (`mscale igss
    --step-tolerance`); 0 takes every step of dt. Last, so that positional calls of the
    earlier parameters keep their meaning."""
    return Igss(**_mscale._igss(vertices, faces, steps, dt, save_every, partitions, scheme,
                                step_tolerance, min_t, min_response, threads, progress))


@dataclass
class SalientScale:
    """The salient features of one radius (seed 001 §4, `mscale salient`): saliency (V,) and
    vertex_class (V,) int32 (-1 outside salient features) as in classes_s.ply; features (by
    decreasing grade: grade, vertices, mean_curvature, concave, salient, class); classes (K of
    Pham's f(K)); embedding (S, 2), the MDS of the salient features; view_directions (n, 3),
    view_score (n,), view_order (n,) as in viewpoints_s.json. radius in input units."""
    radius: float
    saliency: np.ndarray
    vertex_class: np.ndarray
    features: List[Dict[str, Any]]
    classes: int
    embedding: np.ndarray
    view_directions: np.ndarray
    view_score: np.ndarray
    view_order: np.ndarray


@dataclass
class Salient:
    """Per radius, a SalientScale; up: the views' up axis ("+y") and up_rule, how it was chosen."""
    scales: List[SalientScale]
    up: str
    up_rule: str


def salient(vertices, faces, radii: Sequence[float] = (0.03, 0.1), absolute: bool = False,
            curvature: str = "gaussian", viewpoints: int = 128, up: str = "auto", threads: int = 0,
            progress: Progress = None) -> Salient:
    """Multi-scale salient features of a closed triangle mesh (seed 001 §3-§4): curvature at each
    radius (the unit box unless absolute), descriptors, features, their classes, and viewpoints
    ranked by visible saliency. The bits of `mscale salient` for the same mesh and options."""
    d = _mscale._salient(vertices, faces, [float(r) for r in radii], absolute, curvature, viewpoints, up,
                         threads, progress)
    return Salient([SalientScale(**s) for s in d["scales"]], d["up"], d["up_rule"])


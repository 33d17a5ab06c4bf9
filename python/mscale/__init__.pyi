# Type stubs of the package mscale (python/mscale/__init__.py and the extension _mscale).
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Optional[Callable[[str, int, int], Any]]
Roi = Union[None, npt.NDArray[np.bool_], str, Sequence[Any]]
Band = Optional[Tuple[int, int]]

@dataclass
class Cloud:
    points: npt.NDArray[np.float64]              # (N, 3)
    normals: Optional[npt.NDArray[np.float32]]   # (N, 3)
    faces: Optional[npt.NDArray[np.int64]]       # (F, 3)
    attributes: Dict[str, npt.NDArray[np.float64]]
    attribute_types: Dict[str, str]
    viewpoint: Optional[Tuple[float, float, float]]
    format: str
    nan_dropped: int
    path: str
    def __len__(self) -> int: ...

def read(path: str) -> Cloud: ...

def write(path: str, points: npt.ArrayLike, normals: Optional[npt.ArrayLike] = None,
          faces: Optional[npt.ArrayLike] = None, attributes: Dict[str, npt.ArrayLike] = ...) -> None: ...

def normals(points: npt.ArrayLike, k: int = 16, radius: Optional[float] = None,
            max_radius: Optional[float] = None, viewpoint: Optional[Sequence[float]] = None,
            orient_cell: float = 4.0, threads: int = 0, memory: str = "1G",
            progress: Progress = None) -> Tuple[npt.NDArray[np.float32], npt.NDArray[np.uint8]]: ...

class Analysis:
    @property
    def t(self) -> npt.NDArray[np.float64]: ...             # (L,), coarsest first
    @property
    def spacing(self) -> float: ...
    @property
    def points(self) -> npt.NDArray[np.float64]: ...        # (N, 3)
    @property
    def normals(self) -> npt.NDArray[np.float32]: ...       # (N, 3)
    @property
    def base(self) -> npt.NDArray[np.float64]: ...          # (N, 3)
    @property
    def displacement(self) -> npt.NDArray[np.float32]: ...  # (N, L, 3)
    @property
    def eta(self) -> npt.NDArray[np.float32]: ...           # (N, L, 3)
    @property
    def tau(self) -> npt.NDArray[np.float32]: ...           # (N, L)
    @property
    def kappa(self) -> npt.NDArray[np.float32]: ...         # (N, L)
    @property
    def variation(self) -> npt.NDArray[np.float32]: ...     # (N, L)
    @property
    def beta(self) -> npt.NDArray[np.float32]: ...          # (N, L)
    @property
    def status(self) -> npt.NDArray[np.uint8]: ...          # (N, L)
    @property
    def normal_status(self) -> Optional[npt.NDArray[np.uint8]]: ...
    @property
    def report(self) -> Dict[str, Any]: ...
    def save(self, path: str) -> None: ...
    def __len__(self) -> int: ...

def analyze(points: npt.ArrayLike, normals: Optional[npt.ArrayLike] = None, scales: int = 30,
            scale_min: Union[str, float] = "2x", scale_max: Union[str, float] = "30x",
            exact: bool = False, projection_min_neighbours: float = 0,
            viewpoint: Optional[Sequence[float]] = None, threads: int = 0,
            memory: str = "1G", progress: Progress = None, keep_bits: int = 0) -> Analysis: ...

def analyze_file(input: str, output: str, scales: int = 30, scale_min: Union[str, float] = "2x",
                 scale_max: Union[str, float] = "30x", exact: bool = False,
                 projection_min_neighbours: float = 0, threads: int = 0, memory: str = "1G",
                 resume: bool = False, progress: Progress = None, keep_bits: int = 0) -> Dict[str, Any]: ...

def load(path: str) -> Analysis: ...

@dataclass
class Scales:
    k: int
    scales: npt.NDArray[np.float64]
    bands: List[Band]
    beta: npt.NDArray[np.float64]
    alpha: npt.NDArray[np.float64]
    s: npt.NDArray[np.float64]
    pham: npt.NDArray[np.float64]
    cluster: npt.NDArray[np.int32]
    members: npt.NDArray[np.uint32]
    region: str

def pertinent_scales(analysis: Analysis, roi: Roi = None, k_max: int = 7, seed: int = 1) -> Scales: ...

class Equalizer:
    def __init__(self, analysis: Analysis, bands: Sequence[Band]) -> None: ...
    @property
    def bands(self) -> List[Band]: ...
    def apply(self, gains: Sequence[float], roi: Roi = None,
              falloff: Optional[float] = None) -> npt.NDArray[np.float64]: ...

@dataclass
class Curvature:
    radii: npt.NDArray[np.float64]
    unit_scale: float
    k1: npt.NDArray[np.float64]
    k2: npt.NDArray[np.float64]
    mean: npt.NDArray[np.float64]
    gaussian: npt.NDArray[np.float64]
    dir1: npt.NDArray[np.float64]
    dir2: npt.NDArray[np.float64]
    normal: npt.NDArray[np.float64]
    status: npt.NDArray[np.uint8]

def curvature(vertices: npt.ArrayLike, faces: Optional[npt.ArrayLike] = None,
              normals: Optional[npt.ArrayLike] = None, radii: Sequence[float] = (0.03, 0.1),
              absolute: bool = False, voxels_per_radius: float = 32, threads: int = 0,
              progress: Progress = None) -> Curvature: ...

@dataclass
class Igss:
    t: npt.NDArray[np.float64]
    curvature: npt.NDArray[np.float64]
    response: npt.NDArray[np.float64]
    keypoints: Dict[str, npt.NDArray[Any]]
    saliency: npt.NDArray[np.float64]
    scheme: str

def igss(vertices: npt.ArrayLike, faces: npt.ArrayLike, steps: int = 200, dt: float = 0.01,
         save_every: int = 5, partitions: int = 1, scheme: str = "implicit", min_t: float = 0.005,
         min_response: float = 1e-9, threads: int = 0, progress: Progress = None) -> Igss: ...

def simplify(vertices: npt.ArrayLike, faces: npt.ArrayLike, target_faces: int,
             saliency: Optional[npt.ArrayLike] = None,
             lambda_: float = 100.0) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]: ...

def synth(shape: str, n: int = 100000, noise: float = 0.0, seed: int = 1, sampling: str = "uniform",
          offset: Sequence[float] = (0, 0, 0), radius: float = 1.0, minor_radius: float = 0.3,
          size: float = 1.0, wavelengths: Sequence[float] = (0.05, 0.25),
          amplitudes: Sequence[float] = (0.004, 0.02), dimples: int = 300, dimple_radius: float = 0.08,
          dimple_depth: float = 0.01, bump_amplitude: float = 0.05,
          bump_frequency: float = 6.0) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float32]]: ...

@dataclass
class SalientScale:
    radius: float                                  # absolute, input units
    saliency: npt.NDArray[np.float64]              # (V,) S(F) / Size(F) of the feature holding the vertex
    vertex_class: npt.NDArray[np.int32]            # (V,), -1 outside salient features
    features: List[Dict[str, Any]]                 # by decreasing grade: grade, vertices, mean_curvature, concave, salient, class
    classes: int
    embedding: npt.NDArray[np.float64]             # (S, 2) classical MDS of the salient features
    view_directions: npt.NDArray[np.float64]       # (n, 3) unit, from the model towards the eye
    view_score: npt.NDArray[np.float64]            # (n,) visible saliency
    view_order: npt.NDArray[np.uint32]             # (n,) views by decreasing score

@dataclass
class Salient:
    scales: List[SalientScale]
    up: str
    up_rule: str

def salient(vertices: npt.ArrayLike, faces: npt.ArrayLike, radii: Sequence[float] = (0.03, 0.1),
            absolute: bool = False, curvature: str = "gaussian", viewpoints: int = 128, up: str = "auto",
            threads: int = 0, progress: Progress = None) -> Salient: ...

def export(file: str, output: str, fields: Union[None, str, Sequence[str]] = None,
           scale: Optional[int] = None) -> None: ...


# Type stub of the multimorph module (python/src/*.cpp): what editors complete and type checkers read.
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Path = Union[str, os.PathLike[str]]
Vertices = npt.NDArray[np.float64]  # (n, 3)
Faces = npt.NDArray[np.int32]  # (m, 3); int64 accepted as input
FacesIn = Union[npt.NDArray[np.int32], npt.NDArray[np.int64], Sequence[Sequence[int]]]
VerticesIn = Union[npt.NDArray[np.float64], Sequence[Sequence[float]]]
Mesh = Tuple[Vertices, Faces]
Color = Union[str, Tuple[int, int, int]]
Weights = Union[Sequence[float], npt.NDArray[np.float64], Mapping[str, float], str, None]
Progress = Optional[Callable[[str, float], Any]]

class Error(Exception):
    """Base of every multimorph error."""

class InvalidInput(Error, ValueError):
    """A bad argument or option."""

class IoError(Error, OSError):
    """A file that cannot be read or written."""

class TopologyError(Error, ValueError):
    """A mesh whose topology or geometry does not suit the operation."""

class SolverError(Error, RuntimeError):
    """A numerical method that failed on valid input."""

# mesh
def analyze(V: VerticesIn, F: FacesIn) -> dict[str, Any]:
    """What `multimorph info` reports about a mesh: counts, genus, closed, manifold, morphable, blockers, ..."""
def shape_names() -> list[str]:
    """Names of the built-in shapes (torus last)."""
def make_shape(name: str, resolution: int = 32) -> Mesh:
    """The built-in shape `name` as (V, F)."""

# io
def read_mesh(path: Path, *, weld: float = -1) -> Mesh:
    """Reads a mesh file as (V float64 (n, 3), F int32 (m, 3))."""
def write_mesh(
    path: Path, V: VerticesIn, F: FacesIn, *, format: str = "", ascii: bool = False,
    crease_angle: Optional[float] = None, name: str = "",
) -> None:
    """Writes a mesh atomically (OBJ, PLY, OFF, STL, glTF, VRML; by format or extension)."""
def encode_mesh(
    V: VerticesIn, F: FacesIn, *, format: str, ascii: bool = False, crease_angle: Optional[float] = None,
    name: str = "",
) -> bytes:
    """The bytes write_mesh would write in `format`."""
def readable_formats() -> list[str]: ...
def writable_formats() -> list[str]: ...

# param
def sphere_map(
    V: VerticesIn, F: FacesIn, *, method: str = "auto", area_balance: bool = True, energy: str = "area_and_angle",
    angle_weight: Optional[float] = None, max_iterations: int = 40, tolerance: float = 3e-3,
    progress: Progress = None,
) -> Tuple[Vertices, dict[str, Any]]:
    """The bijective spherical map of a closed genus-0 mesh: (unit directions (n, 3), report)."""
def check_sphere_map(F: FacesIn, U: VerticesIn) -> dict[str, Any]:
    """Exact bijectivity test: flipped, degenerate, total_area, bijective."""

# sets
class CompatibleSet:
    """N meshes with one connectivity and vertex-to-vertex correspondence."""
    def __init__(self, names: Sequence[str], faces: FacesIn, positions: npt.ArrayLike) -> None: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def faces(self) -> Faces:
        """(m, 3) int32, a copy."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """(N, V, 3) float64, a copy."""
    @property
    def report(self) -> Optional[dict[str, Any]]:
        """make_compatible's report, or None."""
    @property
    def num_objects(self) -> int: ...
    @property
    def num_vertices(self) -> int: ...
    def __len__(self) -> int: ...
    def mesh(self, object: Union[int, str]) -> Mesh: ...
    def index_of(self, name: str) -> int: ...

def read_set(paths: Union[Path, Sequence[Path]], *, weld: float = -1) -> CompatibleSet:
    """A set from a set file (.glb) or mesh files of one connectivity."""
def write_set(path: Path, set: CompatibleSet, *, sparse_targets: bool = True) -> None:
    """Writes the set as set.glb (float32 positions)."""
def encode_set(set: CompatibleSet, *, sparse_targets: bool = True) -> bytes: ...

# compat
def make_compatible(
    meshes: Sequence[Tuple[VerticesIn, FacesIn]], names: Optional[Sequence[str]] = None, *, method: str = "remesh",
    grid: Optional[str] = None, crease_angle: Optional[float] = None, repair_folds: Optional[bool] = None,
    schedule: Optional[str] = None, simplify: Optional[int] = None, max_supermesh: Optional[float] = None,
    align: str = "auto", frame: str = "own",
    landmarks: Union[Path, Sequence[Sequence[Union[int, Sequence[float]]]], None] = None,
    normalize: bool = False, measure: bool = True, angle_weight: Optional[float] = None, progress: Progress = None,
) -> CompatibleSet:
    """Makes closed genus-0 meshes compatible, as `multimorph compat` (grid "ico:4", "adaptive:0.003", ...)."""

# weights
def polygon_weights(
    n: int, point: Sequence[float], *, coordinates: str = "wachspress", clamp: bool = False
) -> npt.NDArray[np.float64]:
    """Weights of n objects at a point of the regular n-gon morphing space."""
def tetra_weights(point: Sequence[float], *, clamp: bool = False) -> npt.NDArray[np.float64]:
    """Weights of 4 objects at a point of the tetrahedron morphing space."""
def polyhedron_weights(
    n: int, point: Sequence[float], *, coordinates: str = "wachspress", clamp: bool = False
) -> npt.NDArray[np.float64]:
    """Weights of n = 4, 6, 8, 12, 20 objects at a point of the regular solid."""
def csv_weights(path: Path, record: int, columns: Sequence[str], *, normalize: bool = True) -> npt.NDArray[np.float64]:
    """One weight per column from one record of a CSV table."""

# blend
def blend(
    set: CompatibleSet, weights: Weights = None, *, mode: str = "relative", base: Union[int, str] = 0,
    base_weight_counts: bool = False, method: str = "linear",
    masks: Optional[Mapping[str, npt.ArrayLike]] = None, inbetweens: Optional[Sequence[str]] = None,
    inbetween_path: str = "linear",
) -> Vertices:
    """The blend's positions (V, 3) float64, exact in double; faces: set.faces. inbetweens: ["NAME=TARGET@W"];
    inbetween_path: linear or smooth."""

class Blender:
    """Precomputed float32 blending of one set; `positions` is a live zero-copy view."""
    def __init__(
        self, set: CompatibleSet, *, mode: str = "relative", base: Union[int, str] = 0,
        base_weight_counts: bool = False, method: str = "linear",
        masks: Optional[Mapping[str, npt.ArrayLike]] = None, inbetweens: Optional[Sequence[str]] = None,
        inbetween_path: str = "linear", sparse_fraction: float = 0.25,
    ) -> None: ...
    def set_weights(self, weights: Union[Sequence[float], npt.NDArray[np.float64]]) -> None: ...
    def set_coefficients(self, coefficients: Union[Sequence[float], npt.NDArray[np.float64]]) -> None: ...
    @property
    def positions(self) -> npt.NDArray[np.float32]:
        """(V, 3) float32, read-only, updated in place by set_weights."""
    def mesh(self) -> Mesh: ...
    @property
    def num_objects(self) -> int: ...
    @property
    def num_vertices(self) -> int: ...
    def is_sparse(self, object: int) -> bool: ...
    def moved_vertices(self, object: int) -> int: ...
    @property
    def storage_bytes(self) -> int: ...

# anim
class Animation:
    """Keyframe animation settings for N objects."""
    def __init__(
        self, objects: int, *, interpolation: str = "linear", mode: str = "relative", base: int = 0,
        coordinates: str = "wachspress", names: Sequence[str] = (), method: str = "linear",
    ) -> None: ...
    def add_key(self, time: float, weights: Sequence[float]) -> None: ...
    def add_point_key(self, time: float, point: Sequence[float]) -> None: ...
    def evaluate(self, time: float) -> npt.NDArray[np.float64]: ...
    def coefficients(self, time: float) -> npt.NDArray[np.float64]: ...
    @property
    def keys(self) -> list[Tuple[float, npt.NDArray[np.float64], Optional[Tuple[float, float]]]]: ...
    @property
    def objects(self) -> int: ...
    @property
    def start_time(self) -> float: ...
    @property
    def end_time(self) -> float: ...
    interpolation: str
    mode: str
    method: str
    base: int
    names: list[str]
    inbetweens: list[Tuple[int, int, float]]  # (object, target, weight)
    inbetween_path: str
    @property
    def coordinates(self) -> str: ...

def read_settings(path: Path) -> Animation: ...
def write_settings(path: Path, animation: Animation) -> None: ...
def format_settings(animation: Animation, format: str = "json") -> str: ...
def parse_settings(text: str, source: str = "<string>") -> Animation: ...
def write_animation(
    path: Path, set: CompatibleSet, animation: Animation, *, fps: float = 30.0, bake: Optional[int] = None,
    sparse_targets: bool = True, normals: bool = True, name: str = "morph",
) -> dict[str, Any]:
    """Writes the animated set as anim.glb, as `multimorph animate -o` (a rigid animation or a smooth
    in-between path baked); returns {samples, morph_targets, baked[, adaptive, capped, distance, ...]}."""

# render
def render(
    source: Union[VerticesIn, CompatibleSet], F: Optional[FacesIn] = None, *, weights: Weights = None,
    mode: str = "relative", base: Union[int, str] = 0, method: str = "linear",
    masks: Optional[Mapping[str, npt.ArrayLike]] = None, width: int = 800, height: int = 600,
    azimuth: float = 30.0, elevation: float = 20.0, fov: float = 30.0, margin: float = 0.05,
    color: Color = (205, 170, 125), background: Color = (255, 255, 255), wireframe: bool = False,
    wire_color: Color = (25, 25, 25), wire_width: float = 1.0, crease_angle: float = 30.0, supersample: int = 0,
    overlay: Optional[Tuple[VerticesIn, FacesIn]] = None, overlay_color: Color = (70, 130, 220), threads: int = 0,
) -> npt.NDArray[np.uint8]:
    """A picture (H, W, 3) uint8 of a mesh, or of a blend of a set."""
def write_image(path: Path, image: npt.NDArray[np.uint8]) -> None:
    """Writes PNG or JPEG by the extension."""
def encode_png(image: npt.NDArray[np.uint8]) -> bytes: ...

# glyphs
def glyphs(
    set: CompatibleSet, csv: Path, columns: Union[Mapping[str, str], str], *, format: str = "png", label: str = "",
    layout: str = "grid", sort: str = "", grid_columns: int = 0, page: Optional[Tuple[int, int]] = None,
    normalize: str = "minmax", mode: str = "relative", base: Union[int, str] = 0, method: str = "linear",
    title: str = "", legend: bool = True, width: int = 128, height: int = 128, azimuth: float = 30.0,
    elevation: float = 20.0,
) -> bytes:
    """A CSV table drawn as glyphs (png, svg or html bytes), as `multimorph glyphs`."""

"""Type stubs of the gnathos extension module (``gnathos._gnathos``)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathType = Union[str, "PathLike[str]"]
#: (n, 3) array-like of real numbers (float64 read in place; other real dtypes converted).
Vertices = npt.ArrayLike
#: (m, 3) array-like of integers, 0-based vertex indices.
Faces = npt.ArrayLike
#: A vertex index, a surface point ``(face, (b0, b1, b2))``, or a 3D point ``(x, y, z)``
#: that is snapped to the closest surface point.
Point = Union[int, np.integer, Tuple[int, Sequence[float]], Sequence[float], npt.NDArray[np.float64]]
#: Several points: an integer array (k,) of vertices, a real array (k, 3) of 3D points, or
#: a sequence of :data:`Point`.
Points = Union[Sequence[Point], npt.NDArray[Any]]
#: A landmark file path, a dict ``{id: (x, y, z)}`` (all-NaN = missing), or ``(ids, X)``.
Landmarks = Union[PathType, Mapping[str, npt.ArrayLike], Tuple[Sequence[str], npt.ArrayLike]]
#: ``progress(message, done, total)``; total is 0 while unknown.
ProgressCallback = Callable[[str, int, int], Any]

class GnathosError(Exception):
    """Base of every gnathos error."""

    kind: str
    message: str
    file: Optional[str]
    place: Optional[str]

class GnathosWarning(Warning): ...
class IoError(GnathosError, OSError): ...
class MeshFormatError(GnathosError, ValueError): ...
class LandmarkFormatError(GnathosError, ValueError): ...
class TransformFormatError(GnathosError, ValueError): ...
class ManifestError(GnathosError, ValueError): ...
class JsonFormatError(GnathosError, ValueError): ...
class SchemeError(GnathosError, ValueError): ...
class FrameOrUnitsError(GnathosError, ValueError): ...
class InputError(GnathosError, ValueError): ...
class GeometryError(GnathosError, ValueError): ...
class RenderError(GnathosError, RuntimeError): ...

class ExactGeodesic:
    """Exact polyhedral geodesics (window propagation) on one mesh.

    >>> g = ExactGeodesic(V, F)
    >>> d = g.distances(0)                 # (n,) from vertex 0
    >>> g.distance(0, (12, (0.2, 0.3, 0.5)))
    >>> g.path(0, [10.0, 2.0, 3.5])        # (k, 3) polyline
    """

    def __init__(self, V: Vertices, F: Faces) -> None: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    def snap(self, point: Point) -> Tuple[int, npt.NDArray[np.float64], float]:
        """``(face, bary, offset)`` of a point on the surface."""
    def distances(self, source: Point) -> npt.NDArray[np.float64]:
        """Distance from ``source`` to every vertex, (n,); inf on other components."""
    def distances_multisource(self, sources: Points) -> npt.NDArray[np.float64]:
        """Distance from the nearest of ``sources`` to every vertex, (n,)."""
    def distance(self, a: Point, b: Point) -> float:
        """Distance between two points."""
    def path(self, a: Point, b: Point) -> npt.NDArray[np.float64]:
        """Shortest path from ``a`` to ``b``, (k, 3)."""
    def matrix(self, points: Points) -> npt.NDArray[np.float64]:
        """Symmetric (k, k) distances between every pair of ``points``."""

class HeatGeodesic:
    """Heat-method geodesics (Crane et al. 2013) on one prefactored mesh.

    >>> h = HeatGeodesic(V, F)
    >>> d = h.distances(0)
    """

    def __init__(self, V: Vertices, F: Faces, time_factor: float = 1.0) -> None: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    @property
    def time_step(self) -> float: ...
    def snap(self, point: Point) -> Tuple[int, npt.NDArray[np.float64], float]: ...
    def distances(self, source: Point) -> npt.NDArray[np.float64]: ...
    def distances_multisource(self, sources: Points) -> npt.NDArray[np.float64]: ...
    def distance(self, a: Point, b: Point) -> float: ...
    def matrix(self, points: Points) -> npt.NDArray[np.float64]: ...

def read_mesh(path: PathType, attributes: bool = False) -> Any:
    """``(V, F)``, or ``(V, F, attributes)`` with colors, scalars, frame, units.

    >>> V, F = read_mesh("jaw.ply")
    """

def write_mesh(
    path: PathType,
    V: Vertices,
    F: Faces,
    colors: Optional[npt.ArrayLike] = None,
    scalars: Optional[Mapping[str, npt.ArrayLike]] = None,
    ascii: bool = False,
) -> None:
    """Writes a mesh atomically; format from the extension.

    >>> write_mesh("field.ply", V, F, scalars={"distance": d})
    """

def read_landmarks(path: PathType, scheme: Optional[str] = None, *, specimen: Optional[str] = None, allow_missing: bool = False, ids_in_scheme_order: bool = False) -> Dict[str, npt.NDArray[np.float64]]:
    """``{id: array([x, y, z])}``; NaN for missing landmarks.

    ``specimen`` picks a set of a multi-specimen file (name or 1-based index);
    ``ids_in_scheme_order`` names a positional file's points (TPS, Morphologika) with the
    scheme's ids; ``allow_missing`` accepts scheme ids the file lacks.

    >>> lm = read_landmarks("jaw.mrk.json", scheme="paper31")
    """

def read_landmarks_array(path: PathType, scheme: Optional[str] = None, *, specimen: Optional[str] = None, allow_missing: bool = False, ids_in_scheme_order: bool = False) -> Tuple[List[str], npt.NDArray[np.float64]]:
    """``(ids, X)`` with X (k, 3); in scheme order when a scheme is given."""

def write_landmarks(
    path: PathType,
    landmarks: Union[Mapping[str, npt.ArrayLike], Tuple[Sequence[str], npt.ArrayLike]],
    format: Optional[str] = None,
    frame: Optional[str] = None,
    units: Optional[str] = None,
    name: Optional[str] = None,
) -> None:
    """Writes landmarks atomically (json, csv, csv-wide, mrk-json, fcsv, pts, morphologika, tps)."""

def measure(
    V: Vertices,
    F: Faces,
    landmarks: Landmarks,
    scheme: str = "paper31",
    method: str = "exact",
    warn_offset: float = 1.0,
    max_offset: float = 5.0,
) -> List[Dict[str, Any]]:
    """Pair lengths and local ratios, one dict per pair and side (``gnathos measure --json`` pairs).

    >>> rows = measure(V, F, "jaw.mrk.json")
    >>> rows[0]["length"], rows[0]["local_ratio"]
    """

def compare(
    VA: Vertices,
    FA: Faces,
    VB: Vertices,
    FB: Faces,
    tolerance: float = 3.0,
    signed: bool = True,
) -> Dict[str, Any]:
    """Both-way signed surface distances; ``a_to_b["values"]`` (nA,), ``b_to_a["values"]`` (nB,).

    >>> c = compare(VA, FA, VB, FB)
    >>> c["hausdorff"], c["a_to_b"]["rms"]
    """

def scale(
    V: Vertices,
    F: Faces,
    source_landmarks: Landmarks,
    *,
    method: str,
    target_landmarks: Optional[Landmarks] = None,
    target_V: Optional[Vertices] = None,
    target_F: Optional[Faces] = None,
    reference_length: Optional[float] = None,
    reference_pair: Tuple[str, str] = ("1", "7"),
    growth_third: str = "geometric-mean",
    tps_lambda: float = 0.0,
    allow_missing: bool = False,
) -> Dict[str, Any]:
    """Scales a mandible to a target; ``gnathos scale --json`` keys plus ``V``, ``F``, ``landmarks``.

    >>> s = scale(V, F, "a.json", method="uniform", reference_length=52.0)
    """

def register(
    V: Vertices,
    F: Faces,
    source_landmarks: Landmarks,
    target_landmarks: Landmarks,
    *,
    method: str = "chin-axis",
    target_V: Optional[Vertices] = None,
    target_F: Optional[Faces] = None,
    landmarks: Optional[Sequence[str]] = None,
    icp_trim: float = 0.9,
    icp_iterations: int = 50,
) -> Dict[str, Any]:
    """Rigid registration; ``gnathos register --json`` keys plus ``V``, ``F``, ``landmarks``.

    >>> r = register(V, F, "a.json", "b.json", method="kabsch")
    >>> r["fre"]["rms"]
    """

def transfer_landmarks(
    template_V: Vertices,
    template_F: Faces,
    template_landmarks: Landmarks,
    V: Vertices,
    F: Faces,
    *,
    no_affine: bool = False,
    samples: int = 1500,
    progress: Optional[ProgressCallback] = None,
) -> Dict[str, Any]:
    """Places a template's landmarks on a new mesh (the ``gnathos landmark`` engine with one
    template: features + RANSAC, scaled ICP, deformation, refinement; ``no_affine``: the
    similarity only; ``samples`` registration samples per surface, as the CLI's
    ``--samples``); ``positions`` {id: (3,)}."""

def study(
    manifest: PathType,
    *,
    method: str = "exact",
    geodesic_edma: bool = True,
    allow_missing: bool = False,
    out: Optional[PathType] = None,
    progress: Optional[ProgressCallback] = None,
) -> Dict[str, Any]:
    """The structure of ``results.json``. ``allow_missing``: the files may lack scheme ids;
    the pairs needing one are skipped and listed in ``skipped_pairs``.

    >>> r = study("class/study.toml")
    """

def validate(
    manifest: PathType,
    *,
    methods: Optional[Sequence[str]] = None,
    tolerance: float = 3.0,
    icp: bool = False,
    landmarks: str = "consensus",
    registration: str = "paper",
    allow_missing: bool = False,
    out: Optional[PathType] = None,
    progress: Optional[ProgressCallback] = None,
) -> Dict[str, Any]:
    """What ``gnathos validate --json`` prints: schema, rows, summary, best, warnings.

    ``registration``: ``paper`` (chin-axis protocol), ``fit`` (each method's own pose) or
    ``icp``. ``allow_missing`` (``--allow-missing``): the study's files may lack scheme ids;
    each pair x method uses what both specimens have and lists the rest in its row's
    ``left_out`` (``what``, ``reason``); without it an absent id raises, naming the file.

    >>> v = validate("class/study.toml", methods=["uniform", "tps"])
    """

def synth(
    out: PathType,
    *,
    seed: Optional[int] = None,
    specimens: Optional[int] = None,
    observers: Optional[int] = None,
    sessions: Optional[int] = None,
    vertices: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> Dict[str, Any]:
    """Writes a synthetic class (meshes, landmarks, study.toml); ``gnathos synth --json`` keys.

    >>> c = synth("class", seed=1, specimens=3, vertices=6000)
    >>> study(c["manifest"])["reference_pair"]
    """

def scheme_ids(scheme: str = "paper31") -> List[str]:
    """The landmark ids of a scheme, in order."""

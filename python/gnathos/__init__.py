"""gnathos: landmark-based 3D morphometrics of mandibles, from numpy.

The Rust toolkit behind the ``gnathos`` command, as Python functions and solver classes.
Conventions (those of potpourri3d and pygeodesic): ``V`` is an (n, 3) float64 array of
vertex positions, ``F`` an (m, 3) integer array of 0-based triangle indices. Distances are in
the mesh's units (millimetres for mandibles).

>>> import numpy as np, gnathos
>>> V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
>>> F = np.array([[0, 1, 2], [0, 2, 3]])
>>> g = gnathos.ExactGeodesic(V, F)
>>> float(g.distances(0)[2])          # corner to corner of the unit square
1.4142135623730951

Solvers that keep state are classes (:class:`ExactGeodesic`, :class:`HeatGeodesic`); the
commands are functions returning the structures their ``--json`` output has
(:func:`measure`, :func:`compare`, :func:`scale`, :func:`register`,
:func:`transfer_landmarks`, :func:`study`, :func:`validate`). Errors are
:class:`GnathosError` subclasses carrying the Rust message (``.kind``, ``.file``,
``.place``); lines for the user arrive as :class:`GnathosWarning`. Long work releases the
GIL.
"""

from ._gnathos import (
    __version__,
    # errors
    GnathosError,
    GnathosWarning,
    IoError,
    MeshFormatError,
    LandmarkFormatError,
    TransformFormatError,
    ManifestError,
    JsonFormatError,
    SchemeError,
    FrameOrUnitsError,
    InputError,
    GeometryError,
    RenderError,
    # solvers
    ExactGeodesic,
    HeatGeodesic,
    # files
    read_mesh,
    write_mesh,
    read_landmarks,
    read_landmarks_array,
    write_landmarks,
    # commands
    measure,
    compare,
    scale,
    register,
    transfer_landmarks,
    study,
    validate,
    synth,
    scheme_ids,
)

__all__ = [
    "__version__",
    "GnathosError",
    "GnathosWarning",
    "IoError",
    "MeshFormatError",
    "LandmarkFormatError",
    "TransformFormatError",
    "ManifestError",
    "JsonFormatError",
    "SchemeError",
    "FrameOrUnitsError",
    "InputError",
    "GeometryError",
    "RenderError",
    "ExactGeodesic",
    "HeatGeodesic",
    "read_mesh",
    "write_mesh",
    "read_landmarks",
    "read_landmarks_array",
    "write_landmarks",
    "measure",
    "compare",
    "scale",
    "register",
    "transfer_landmarks",
    "study",
    "validate",
    "synth",
    "scheme_ids",
]

"""Triangle meshes read from PLY / OBJ files as NumPy arrays."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Optional, Union

import numpy as np

from . import _babinet as _native

__all__ = ["Mesh", "load_mesh"]


@dataclass(frozen=True)
class Mesh:
    """Arrays of a triangle mesh: ``positions`` float32 [n, 3], ``indices`` uint32 [m, 3]
    (counter-clockwise), optional ``normals`` float32 [n, 3] and ``uvs`` float32 [n, 2]."""

    positions: np.ndarray
    indices: np.ndarray
    normals: Optional[np.ndarray] = None
    uvs: Optional[np.ndarray] = None


def load_mesh(path: Union[str, "os.PathLike[str]"]) -> Mesh:
    """Reads a ``.ply`` (ASCII or binary) or ``.obj`` file as stored (in the file's frame).
    Raises FileNotFoundError, or :class:`babinet.SceneError` with the file and line."""
    return Mesh(**_native.load_mesh(os.fspath(path)))

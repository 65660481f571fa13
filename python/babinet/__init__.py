"""babinet — a spectral, wave-optical path tracer (Python API).

Load a Mitsuba 3 XML scene or build one from NumPy arrays, render it to NumPy images, split
renders into sample ranges and merge them (locally or over Dask: :mod:`babinet.distributed`),
and plot the results (:mod:`babinet.plot`), and inspect free-space-diffraction lobes (:mod:`babinet.fsd`). Wavelengths are in nanometres, lengths in metres.
"""

from importlib.metadata import PackageNotFoundError, version

from . import fsd
from ._babinet import SceneError
from ._bsdf import Bsdf
from ._film import Film
from ._mesh import Mesh, load_mesh
from ._render import (
    RenderInterrupted,
    RenderResult,
    RenderStats,
    merge,
    plan_chunks,
    render_chunked,
    render_partial,
)
from ._scene import Scene, load_scene
from ._spectra import Spectrum, SpectrumLike, as_spectrum

try:
    __version__ = version("babinet")
except PackageNotFoundError:  # imported from a source tree without installing
    __version__ = "0.0.0"

__all__ = [
    "__version__",
    "Bsdf",
    "Film",
    "Mesh",
    "RenderInterrupted",
    "RenderResult",
    "RenderStats",
    "Scene",
    "SceneError",
    "Spectrum",
    "SpectrumLike",
    "as_spectrum",
    "fsd",
    "load_mesh",
    "load_scene",
    "merge",
    "plan_chunks",
    "render_chunked",
    "render_partial",
]

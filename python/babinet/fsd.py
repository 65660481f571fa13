"""The free-space-diffraction BSDF at one hit of a mesh, as ``babinet fsd-lobe`` builds it.

Both functions call the same engine routine as the CLI, so ``lobe(...)["lobe"]`` equals the CLI's
``PREFIX.lobe.npy`` and ``sample(...)`` its ``PREFIX.samples.npy`` for the same arguments.

Screen frame: ẑ = ``direction``, ŷ = the part of ``up`` orthogonal to ẑ (normalised), x̂ = ŷ × ẑ.
The lobe is ŵ(ξ)/P_Ā per unit area of the ξ-plane (ξ = direction sines, ``direction_map``
"sine"), row index = y, at ξ = −T + (i + ½)·2T/N. See docs/fsd.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from typing import Dict, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _babinet

Vec3 = Union[Sequence[float], npt.NDArray[np.floating]]
Wavelength = Union[str, float]


@dataclass(frozen=True)
class FsdLobe:
    """What the FSD construction found at one hit.

    ``lobe``: float64 [N, N]; ``edge_count``; powers ``p_obstacle`` (P_Ā), ``p_diffracted``
    (∫ŵ d²ξ), ``p_central``; ``surface_fraction`` (share left to the surface material);
    ``frame`` axes; ``extent`` T; ``fsd`` False when no diffracting edge is within reach.
    """

    lobe: npt.NDArray[np.float64]
    fsd: bool
    edge_count: int
    p_obstacle: float
    p_diffracted: float
    p_central: float
    surface_fraction: float
    frame: Dict[str, Tuple[float, float, float]]
    direction_map: str
    wavelength_m: float
    beam_sigma_m: float
    search_radius_m: float
    extent: float

    @property
    def xi(self) -> npt.NDArray[np.float64]:
        """The cell centres along ξ_x (and ξ_y) of the grid."""
        n = self.lobe.shape[0]
        return -self.extent + (np.arange(n) + 0.5) * (2.0 * self.extent / n)


def _vec3(name: str, v: Vec3) -> list[float]:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be three finite numbers, got {v!r}")
    return [float(x) for x in a]


def _probe(mesh, origin, direction, up, wavelength, beam_sigma, search_radius, extent, resolution, samples, seed):
    if isinstance(wavelength, bool) or not isinstance(wavelength, (str, float, int)):
        raise ValueError(f"wavelength must be a string with a unit ('500nm', '3.5GHz') or metres, got {wavelength!r}")
    if int(resolution) < 1 or int(samples) < 0:
        raise ValueError("resolution must be ≥ 1 and samples ≥ 0")
    return _babinet.fsd_probe_mesh(
        str(mesh),
        _vec3("origin", origin),
        _vec3("direction", direction),
        _vec3("up", up),
        float(wavelength) if not isinstance(wavelength, str) else wavelength,
        float(beam_sigma),
        float(search_radius),
        float(extent),
        int(resolution),
        int(samples),
        int(seed),
    )


def lobe(
    mesh: Union[str, PathLike[str]],
    origin: Vec3,
    direction: Vec3,
    up: Vec3,
    wavelength: Wavelength,
    *,
    beam_sigma: float = 25.0,
    search_radius: float = 3.0,
    extent: float = 1.0,
    resolution: int = 512,
) -> FsdLobe:
    """Builds the FSD BSDF of ``mesh`` (PLY/OBJ, metres) at ``origin`` for light travelling along
    ``direction`` and evaluates ŵ(ξ)/P_Ā on an N×N grid over [−T, T]² (N = ``resolution``,
    T = ``extent``). ``beam_sigma`` is in wavelengths, ``search_radius`` in beam σ."""
    d = _probe(mesh, origin, direction, up, wavelength, beam_sigma, search_radius, extent, resolution, 0, 0)
    return FsdLobe(
        lobe=d["lobe"],
        fsd=bool(d["fsd"]),
        edge_count=int(d["edge_count"]),
        p_obstacle=float(d["P_obstacle"]),
        p_diffracted=float(d["P_diffracted"]),
        p_central=float(d["P_central"]),
        surface_fraction=float(d["surface_fraction"]),
        frame={k: tuple(v) for k, v in d["frame"].items()},
        direction_map=str(d["direction_map"]),
        wavelength_m=float(d["wavelength_m"]),
        beam_sigma_m=float(d["beam_sigma_m"]),
        search_radius_m=float(d["search_radius_m"]),
        extent=float(extent),
    )


def sample(
    mesh: Union[str, PathLike[str]],
    origin: Vec3,
    direction: Vec3,
    up: Vec3,
    wavelength: Wavelength,
    samples: int,
    *,
    seed: int = 0,
    beam_sigma: float = 25.0,
    search_radius: float = 3.0,
) -> npt.NDArray[np.float64]:
    """Importance samples of the FSD BSDF: float64 [M, 5] rows of world direction (x, y, z), pdf
    with respect to solid angle, and weight f·cosθ/pdf (mean = diffracted albedo). A failed draw
    is a zero row. Deterministic in ``seed``."""
    d = _probe(mesh, origin, direction, up, wavelength, beam_sigma, search_radius, 1.0, 1, samples, seed)
    return d["samples"]


__all__ = ["FsdLobe", "lobe", "sample"]

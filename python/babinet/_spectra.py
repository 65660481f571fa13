"""Spectra: constants, linear-sRGB colours, tabulated curves, black bodies and Dirac lines.

Wavelengths are in nanometres; emission spectra are densities per nanometre (Mitsuba 3's units).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence, Tuple, Union

import numpy as np

from . import _babinet as _native

__all__ = ["Spectrum", "SpectrumLike", "as_spectrum"]


@dataclass(frozen=True)
class Spectrum:
    """A spectral distribution; build it with the static constructors.

    An RGB colour is uplifted to a smooth spectrum: as a reflectance (clamped to [0, 1]) where a
    BSDF needs one, as an illuminant (× D65, unbounded) where an emitter needs one.
    """

    kind: str
    params: Tuple[Any, ...]

    @staticmethod
    def uniform(value: float) -> "Spectrum":
        """The same value at every wavelength."""
        return Spectrum("uniform", (float(value),))

    @staticmethod
    def rgb(r: float, g: float, b: float) -> "Spectrum":
        """A linear-sRGB colour."""
        return Spectrum("rgb", (float(r), float(g), float(b)))

    @staticmethod
    def tabulated(wavelengths_nm: Any, values: Any) -> "Spectrum":
        """Piecewise linear over strictly increasing wavelengths (nm); zero outside them."""
        w = np.ascontiguousarray(wavelengths_nm, dtype=np.float64).ravel()
        v = np.ascontiguousarray(values, dtype=np.float64).ravel()
        return Spectrum("tabulated", (w, v))

    @staticmethod
    def blackbody(temperature: float, scale: float = 1.0) -> "Spectrum":
        """Planck's law at ``temperature`` kelvin (W·m⁻²·sr⁻¹·nm⁻¹) times ``scale``."""
        return Spectrum("blackbody", (float(temperature), float(scale)))

    @staticmethod
    def lines(wavelengths_nm: Any, weights: Any) -> "Spectrum":
        """Dirac lines at ``wavelengths_nm`` with integrated ``weights`` (not per nm)."""
        w = np.ascontiguousarray(wavelengths_nm, dtype=np.float64).ravel()
        v = np.ascontiguousarray(weights, dtype=np.float64).ravel()
        return Spectrum("lines", (w, v))

    def _native(self, emission: bool) -> _native.Spectrum:
        """The engine spectrum (``emission`` picks the RGB uplift)."""
        p = self.params
        if self.kind == "uniform":
            return _native.spectrum_uniform(p[0])
        if self.kind == "rgb":
            return _native.spectrum_rgb(p, emission)
        if self.kind == "tabulated":
            return _native.spectrum_piecewise(p[0], p[1])
        if self.kind == "blackbody":
            return _native.spectrum_blackbody(p[0], p[1])
        if self.kind == "lines":
            return _native.spectrum_lines(p[0], p[1])
        raise ValueError(f"unknown spectrum kind {self.kind!r}")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Spectrum) or other.kind != self.kind:
            return False
        return all(np.array_equal(a, b) for a, b in zip(self.params, other.params))

    __hash__ = None  # type: ignore[assignment]


SpectrumLike = Union[float, Sequence[float], Tuple[Any, Any], Spectrum]
"""A float (uniform), an RGB triple, a (wavelengths_nm, values) pair or a :class:`Spectrum`."""


def as_spectrum(value: SpectrumLike) -> Spectrum:
    """Interprets ``value`` as a spectrum (see :data:`SpectrumLike`); raises ValueError otherwise."""
    if isinstance(value, Spectrum):
        return value
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"cannot use {value!r} as a spectrum")
    if isinstance(value, (int, float, np.integer, np.floating)):
        return Spectrum.uniform(float(value))
    if isinstance(value, (tuple, list, np.ndarray)):
        if len(value) == 3 and all(np.ndim(c) == 0 for c in value):
            r, g, b = (float(c) for c in value)
            return Spectrum.rgb(r, g, b)
        if len(value) == 2 and all(np.ndim(c) == 1 for c in value):
            return Spectrum.tabulated(value[0], value[1])
    raise ValueError(
        f"cannot use {value!r} as a spectrum: give a float, an RGB triple, "
        "a (wavelengths_nm, values) pair or a babinet.Spectrum"
    )

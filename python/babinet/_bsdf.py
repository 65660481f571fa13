"""Surface BSDFs (Mitsuba 3's ``diffuse``, ``conductor``, ``dielectric``, ``twosided``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional, Union

from . import _babinet as _native
from ._spectra import SpectrumLike, as_spectrum

__all__ = ["Bsdf"]

Ior = Union[float, str]
"""An index of refraction: a number or a material name ("bk7", "air", "water", …)."""


@dataclass(frozen=True)
class Bsdf:
    """A BSDF description; build it with the static constructors."""

    kind: str
    params: Dict[str, Any]

    @staticmethod
    def diffuse(reflectance: SpectrumLike = 0.5) -> "Bsdf":
        """Lambertian reflector, one-sided (the side of the winding normal)."""
        return Bsdf("diffuse", {"reflectance": as_spectrum(reflectance)})

    @staticmethod
    def conductor(
        material: Optional[str] = None,
        *,
        eta: Optional[SpectrumLike] = None,
        k: Optional[SpectrumLike] = None,
        specular_reflectance: SpectrumLike = 1.0,
    ) -> "Bsdf":
        """Smooth conductor: a named ``material`` ("Cu", "Au", "Ag", "Al", …) or ``eta``/``k``;
        neither gives a perfect mirror."""
        return Bsdf(
            "conductor",
            {
                "material": material,
                "eta": None if eta is None else as_spectrum(eta),
                "k": None if k is None else as_spectrum(k),
                "specular_reflectance": as_spectrum(specular_reflectance),
            },
        )

    @staticmethod
    def dielectric(
        int_ior: Ior = "bk7",
        ext_ior: Ior = "air",
        *,
        specular_reflectance: SpectrumLike = 1.0,
        specular_transmittance: SpectrumLike = 1.0,
    ) -> "Bsdf":
        """Smooth dielectric interface (interior on the side opposite the winding normal)."""
        return Bsdf(
            "dielectric",
            {
                "int_ior": int_ior,
                "ext_ior": ext_ior,
                "specular_reflectance": as_spectrum(specular_reflectance),
                "specular_transmittance": as_spectrum(specular_transmittance),
            },
        )

    @staticmethod
    def twosided(front: "Bsdf", back: Optional["Bsdf"] = None) -> "Bsdf":
        """``front`` on the winding side, ``back`` (default ``front``) on the other."""
        if not isinstance(front, Bsdf) or not (back is None or isinstance(back, Bsdf)):
            raise ValueError("twosided: front and back must be babinet.Bsdf")
        return Bsdf("twosided", {"front": front, "back": back})

    def _native(self) -> _native.Bsdf:
        """The engine BSDF."""
        p = self.params
        if self.kind == "diffuse":
            return _native.bsdf_diffuse(p["reflectance"]._native(False))
        if self.kind == "conductor":
            eta, k = p["eta"], p["k"]
            if any(s is not None and s.kind == "rgb" for s in (eta, k)):
                raise ValueError(
                    "conductor: eta and k cannot be RGB colours; give floats, "
                    "(wavelengths_nm, values) pairs or a material name"
                )
            return _native.bsdf_conductor(
                p["material"],
                None if eta is None else eta._native(False),
                None if k is None else k._native(False),
                p["specular_reflectance"]._native(False),
            )
        if self.kind == "dielectric":
            return _native.bsdf_dielectric(
                p["int_ior"],
                p["ext_ior"],
                p["specular_reflectance"]._native(False),
                p["specular_transmittance"]._native(False),
            )
        if self.kind == "twosided":
            back = p["back"]
            return _native.bsdf_twosided(
                p["front"]._native(), None if back is None else back._native()
            )
        raise ValueError(f"unknown BSDF kind {self.kind!r}")

"""Type stubs of the native module (the Rust bindings); use the package ``babinet`` instead."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

class SceneError(ValueError):
    file: str
    line: int
    column: int
    element: str

class Spectrum: ...
class Bsdf: ...

class Scene:
    @staticmethod
    def load(path: Union[str, PathLike[str]], defines: List[Tuple[str, str]]) -> Scene: ...
    @staticmethod
    def load_string(
        xml: str, virtual_path: Union[str, PathLike[str]], defines: List[Tuple[str, str]]
    ) -> Scene: ...
    @property
    def shape_count(self) -> int: ...
    @property
    def triangle_count(self) -> int: ...
    @property
    def emitter_count(self) -> int: ...
    @property
    def light_reuse(self) -> int: ...
    @property
    def caveats(self) -> List[str]: ...
    def sensors(self) -> List[Dict[str, Any]]: ...

class SceneBuilder:
    def __init__(self) -> None: ...
    def add_mesh(
        self,
        id: str,
        positions: npt.NDArray[np.float32],
        indices: npt.NDArray[np.uint32],
        bsdf: Bsdf,
        radiance: Optional[Spectrum] = None,
        normals: Optional[npt.NDArray[np.float32]] = None,
        uvs: Optional[npt.NDArray[np.float32]] = None,
    ) -> int: ...
    def add_point(self, position: Sequence[float], intensity: Spectrum) -> None: ...
    def add_spot(
        self,
        origin: Sequence[float],
        target: Sequence[float],
        intensity: Spectrum,
        cutoff_deg: float,
        beam_width_deg: float,
    ) -> None: ...
    def add_directional(self, direction: Sequence[float], irradiance: Spectrum) -> None: ...
    def add_perspective(
        self,
        origin: Sequence[float],
        target: Sequence[float],
        up: Sequence[float],
        fov_deg: float,
        width: int,
        height: int,
        wavelength_nm: Optional[float],
        irradiance: bool,
        spp: int,
        seed: int,
        rfilter: str = ...,
        rfilter_width: Optional[float] = ...,
    ) -> None: ...
    def add_irradiance_plane(
        self,
        center: Sequence[float],
        normal: Sequence[float],
        up: Sequence[float],
        size: Tuple[float, float],
        width: int,
        height: int,
        wavelength_nm: Optional[float],
        spp: int,
        seed: int,
    ) -> None: ...
    def add_irradiance_meter(
        self,
        shape: int,
        width: int,
        height: int,
        wavelength_nm: Optional[float],
        spp: int,
        seed: int,
    ) -> None: ...
    def set_integrator(
        self,
        max_depth: int,
        rr_depth: int,
        hide_emitters: bool,
        kind: str,
        fsd: bool,
        fsd_probability: float,
        fsd_beam_sigma: float,
        fsd_search_radius: float,
        light_reuse: int = 1,
    ) -> None: ...
    def build(self) -> Scene: ...

def spectrum_uniform(value: float) -> Spectrum: ...
def spectrum_rgb(rgb: Sequence[float], illuminant: bool) -> Spectrum: ...
def spectrum_piecewise(
    wavelengths_nm: npt.NDArray[np.float64], values: npt.NDArray[np.float64]
) -> Spectrum: ...
def spectrum_blackbody(temperature: float, scale: float) -> Spectrum: ...
def spectrum_lines(
    wavelengths_nm: npt.NDArray[np.float64], weights: npt.NDArray[np.float64]
) -> Spectrum: ...
def bsdf_diffuse(reflectance: Spectrum) -> Bsdf: ...
def bsdf_conductor(
    material: Optional[str],
    eta: Optional[Spectrum],
    k: Optional[Spectrum],
    specular_reflectance: Spectrum,
) -> Bsdf: ...
def bsdf_dielectric(
    int_ior: Union[float, str],
    ext_ior: Union[float, str],
    specular_reflectance: Spectrum,
    specular_transmittance: Spectrum,
) -> Bsdf: ...
def bsdf_twosided(front: Bsdf, back: Optional[Bsdf] = None) -> Bsdf: ...
def render(
    scene: Scene,
    sensor: int = 0,
    spp: Optional[int] = None,
    seed: Optional[int] = None,
    threads: int = 0,
    first_sample: int = 0,
    progress: Optional[Callable[[int, int], None]] = None,
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.uint32], Dict[str, Any], bool]: ...
def resolve_rgb(
    sums: npt.NDArray[np.float64], counts: npt.NDArray[np.uint32]
) -> npt.NDArray[np.float64]: ...
def resolve_mono(
    sums: npt.NDArray[np.float64], counts: npt.NDArray[np.uint32]
) -> npt.NDArray[np.float64]: ...
def load_mesh(path: Union[str, PathLike[str]]) -> Dict[str, Optional[npt.NDArray[Any]]]: ...
def fsd_probe_mesh(
    mesh_path: str,
    origin: List[float],
    direction: List[float],
    up: List[float],
    wavelength_value: Union[str, float],
    beam_sigma: float,
    search_radius: float,
    extent: float,
    resolution: int,
    samples: int,
    seed: int,
) -> Dict[str, Any]: ...

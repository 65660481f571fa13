"""Scenes: loaded from Mitsuba 3 XML or built from NumPy meshes, emitters and sensors."""

from __future__ import annotations

import os
import threading
import warnings
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _babinet as _native
from ._bsdf import Bsdf
from ._progress import ProgressLike
from ._render import RenderInterrupted, RenderResult, render_partial
from ._spectra import SpectrumLike, as_spectrum

__all__ = ["Scene", "load_scene"]

Vec3 = Sequence[float]
PathLike = Union[str, "os.PathLike[str]"]


def _defines(defines: Dict[str, Any]) -> List[Tuple[str, str]]:
    out = []
    for k, v in defines.items():
        if isinstance(v, bool):
            v = "true" if v else "false"
        out.append((str(k), str(v)))
    return out


def _vec3(name: str, v: Vec3) -> List[float]:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"{name} must be 3 numbers, got {v!r}")
    return [float(x) for x in a]


def _check_counts(**counts: Any) -> None:
    for name, v in counts.items():
        if int(v) != v or v < 0:
            raise ValueError(f"{name} must be a non-negative integer, got {v!r}")


def _float_rows(name: str, a: Any, n: int) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float32)
    if arr.ndim != 2 or arr.shape[1] != n:
        raise ValueError(f"{name} must have shape [count, {n}], got {arr.shape}")
    return arr


def _indices(a: Any) -> np.ndarray:
    arr = np.asarray(a)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"indices must have shape [triangles, 3], got {arr.shape}")
    if arr.dtype == np.uint32:
        return np.ascontiguousarray(arr)
    if not np.issubdtype(arr.dtype, np.integer):
        raise ValueError(f"indices must be integers, got dtype {arr.dtype}")
    if arr.size and (arr.min() < 0 or arr.max() > np.iinfo(np.uint32).max):
        raise ValueError("indices must lie in [0, 2³²)")
    return np.ascontiguousarray(arr, dtype=np.uint32)


class Scene:
    """A scene to render.

    Build one with the ``add_*`` methods (meshes from NumPy arrays, lights, cameras) or load one
    with :func:`load_scene`. Scenes pickle (built ones by their recorded calls, loaded ones by
    file path or XML text), which is how :mod:`babinet.distributed` ships them to workers.
    """

    def __init__(self) -> None:
        self._builder: Optional[_native.SceneBuilder] = _native.SceneBuilder()
        self._calls: List[Tuple[str, Dict[str, Any]]] = []
        self._source: Optional[Tuple[Any, ...]] = None
        self._native: Optional[_native.Scene] = None
        self._lock = threading.Lock()
        self._shapes = 0

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def _loaded(cls, source: Tuple[Any, ...]) -> "Scene":
        s = cls()
        s._builder = None
        s._source = source
        s._native = s._load()
        return s

    def _load(self) -> _native.Scene:
        assert self._source is not None
        kind, *args = self._source
        if kind == "file":
            path, defines = args
            return _native.Scene.load(path, defines)
        xml, path, defines = args
        return _native.Scene.load_string(xml, path, defines)

    @classmethod
    def from_xml(cls, xml: str, path: PathLike = "scene.xml", **defines: Any) -> "Scene":
        """Loads Mitsuba 3 XML text as if it were the file ``path`` (relative mesh files resolve
        against its directory; errors name it)."""
        return cls._loaded(("xml", str(xml), os.fspath(path), _defines(defines)))

    def _record(self, method: str, **kwargs: Any) -> None:
        if self._builder is None:
            raise TypeError("a scene loaded from XML cannot be extended; build a new Scene")
        self._calls.append((method, kwargs))
        self._native = None

    def add_mesh(
        self,
        positions: Any,
        indices: Any,
        bsdf: Optional[Bsdf] = None,
        *,
        emission: Optional[SpectrumLike] = None,
        normals: Any = None,
        uvs: Any = None,
        id: Optional[str] = None,
    ) -> int:
        """Adds a triangle mesh: ``positions`` [n, 3] (metres, world space), ``indices`` [m, 3]
        counter-clockwise, optional per-vertex ``normals`` [n, 3] and ``uvs`` [n, 2]. ``bsdf``
        defaults to ``Bsdf.diffuse(0.5)``; with ``emission`` (radiance, W·m⁻²·sr⁻¹·nm⁻¹) the
        mesh is also an area light, emitting on the side of its winding normal. Returns the
        shape index. float32 C-contiguous positions and uint32 indices are read without copies
        on the Python side. ``babinet.load_mesh`` reads PLY/OBJ files into such arrays."""
        self._check_open()
        bsdf = Bsdf.diffuse() if bsdf is None else bsdf
        if not isinstance(bsdf, Bsdf):
            raise ValueError(f"bsdf must be a babinet.Bsdf, got {bsdf!r}")
        pos = _float_rows("positions", positions, 3)
        idx = _indices(indices)
        nrm = None if normals is None else _float_rows("normals", normals, 3)
        uv = None if uvs is None else _float_rows("uvs", uvs, 2)
        em = None if emission is None else as_spectrum(emission)
        name = f"shape_{self._shapes}" if id is None else str(id)
        self._check_open()
        index = self._builder.add_mesh(  # type: ignore[union-attr]
            name, pos, idx, bsdf._native(), None if em is None else em._native(True), nrm, uv
        )
        self._record(
            "add_mesh", positions=pos, indices=idx, bsdf=bsdf, emission=em, normals=nrm,
            uvs=uv, id=name,
        )
        self._shapes += 1
        return index

    def add_point_light(self, position: Vec3, intensity: SpectrumLike = 1.0) -> None:
        """Isotropic point light; ``intensity`` in W·sr⁻¹·nm⁻¹."""
        self._check_open()
        i = as_spectrum(intensity)
        self._builder.add_point(_vec3("position", position), i._native(True))  # type: ignore
        self._record("add_point_light", position=position, intensity=i)

    def add_spot_light(
        self,
        origin: Vec3,
        target: Vec3,
        intensity: SpectrumLike = 1.0,
        cutoff_deg: float = 20.0,
        beam_width_deg: Optional[float] = None,
    ) -> None:
        """Spot light at ``origin`` aimed at ``target``: full ``intensity`` inside
        ``beam_width_deg`` (default ¾ of the cutoff), falling linearly to 0 at ``cutoff_deg``."""
        self._check_open()
        i = as_spectrum(intensity)
        beam = 0.75 * cutoff_deg if beam_width_deg is None else beam_width_deg
        self._builder.add_spot(  # type: ignore[union-attr]
            _vec3("origin", origin), _vec3("target", target), i._native(True),
            float(cutoff_deg), float(beam),
        )
        self._record(
            "add_spot_light", origin=origin, target=target, intensity=i,
            cutoff_deg=cutoff_deg, beam_width_deg=beam,
        )

    def add_directional_light(self, direction: Vec3, irradiance: SpectrumLike = 1.0) -> None:
        """Distant light travelling along ``direction``; ``irradiance`` in W·m⁻²·nm⁻¹."""
        self._check_open()
        i = as_spectrum(irradiance)
        self._builder.add_directional(_vec3("direction", direction), i._native(True))  # type: ignore
        self._record("add_directional_light", direction=direction, irradiance=i)

    def add_area_light(
        self,
        positions: Any,
        indices: Any,
        radiance: SpectrumLike,
        bsdf: Optional[Bsdf] = None,
        *,
        id: Optional[str] = None,
    ) -> int:
        """A mesh that emits ``radiance`` (shorthand for ``add_mesh(..., emission=radiance)``)."""
        return self.add_mesh(positions, indices, bsdf, emission=radiance, id=id)

    def add_camera(
        self,
        origin: Vec3,
        target: Vec3,
        up: Vec3 = (0.0, 1.0, 0.0),
        fov_deg: float = 45.0,
        width: int = 64,
        height: int = 64,
        *,
        wavelength_nm: Optional[float] = None,
        measure: str = "radiance",
        spp: int = 16,
        seed: int = 0,
        rfilter: str = "box",
        rfilter_width: Optional[float] = None,
    ) -> None:
        """Perspective camera (Mitsuba's conventions; ``fov_deg`` horizontal). RGB film, or a
        monochrome one at ``wavelength_nm``. ``measure``: "radiance" (an image) or
        "irradiance" (W/m² at the first surface each pixel sees). ``spp``/``seed`` are the
        defaults of :meth:`render`. ``rfilter``: the reconstruction filter, Mitsuba 3's "box"
        (default), "tent" (``rfilter_width`` = radius, default 1) or "gaussian"
        (``rfilter_width`` = stddev, default 0.5), in pixels; tent and gaussian need the path
        integrator (docs/scene-format.md)."""
        self._check_open()
        if measure not in ("radiance", "irradiance"):
            raise ValueError(f"measure must be 'radiance' or 'irradiance', got {measure!r}")
        _check_counts(width=width, height=height, spp=spp, seed=seed)
        self._builder.add_perspective(  # type: ignore[union-attr]
            _vec3("origin", origin), _vec3("target", target), _vec3("up", up), float(fov_deg),
            int(width), int(height), None if wavelength_nm is None else float(wavelength_nm),
            measure == "irradiance", int(spp), int(seed), str(rfilter),
            None if rfilter_width is None else float(rfilter_width),
        )
        self._record(
            "add_camera", origin=origin, target=target, up=up, fov_deg=fov_deg, width=width,
            height=height, wavelength_nm=wavelength_nm, measure=measure, spp=spp, seed=seed,
            rfilter=rfilter, rfilter_width=rfilter_width,
        )

    def add_irradiance_plane(
        self,
        center: Vec3,
        normal: Vec3,
        up: Vec3 = (0.0, 1.0, 0.0),
        size: Tuple[float, float] = (1.0, 1.0),
        width: int = 64,
        height: int = 64,
        *,
        wavelength_nm: Optional[float] = None,
        spp: int = 16,
        seed: int = 0,
    ) -> None:
        """Virtual irradiance plane (XML ``irradianceplane``): not geometry, records W/m² of the
        light arriving from the side ``normal`` points to, over a ``size`` = (columns extent,
        rows extent) rectangle in metres centred at ``center``. Rows run along ``up`` (top row
        at +up), columns along up × normal. RGB film, or monochrome at ``wavelength_nm``."""
        self._check_open()
        _check_counts(width=width, height=height, spp=spp, seed=seed)
        self._builder.add_irradiance_plane(  # type: ignore[union-attr]
            _vec3("center", center), _vec3("normal", normal), _vec3("up", up),
            (float(size[0]), float(size[1])), int(width), int(height),
            None if wavelength_nm is None else float(wavelength_nm), int(spp), int(seed),
        )
        self._record(
            "add_irradiance_plane", center=center, normal=normal, up=up, size=size, width=width,
            height=height, wavelength_nm=wavelength_nm, spp=spp, seed=seed,
        )

    def add_irradiance_meter(
        self,
        shape: int,
        width: int = 64,
        height: int = 64,
        *,
        wavelength_nm: Optional[float] = None,
        spp: int = 16,
        seed: int = 0,
    ) -> None:
        """Irradiance on a planar rectangular mesh (XML ``irradiancemeter``): ``shape`` is the
        index :meth:`add_mesh` returned; it measures on the side of the triangles' normal."""
        self._check_open()
        _check_counts(width=width, height=height, spp=spp, seed=seed)
        self._builder.add_irradiance_meter(  # type: ignore[union-attr]
            int(shape), int(width), int(height),
            None if wavelength_nm is None else float(wavelength_nm), int(spp), int(seed),
        )
        self._record(
            "add_irradiance_meter", shape=shape, width=width, height=height,
            wavelength_nm=wavelength_nm, spp=spp, seed=seed,
        )

    def set_integrator(
        self,
        max_depth: int = -1,
        rr_depth: int = 5,
        hide_emitters: bool = False,
        *,
        kind: str = "path",
        fsd: Optional[bool] = None,
        fsd_probability: float = 0.9,
        fsd_beam_sigma: float = 25.0,
        fsd_search_radius: float = 3.0,
        light_reuse: int = 1,
    ) -> None:
        """Integrator settings: ``kind`` "path" (ray optics, the default), "ptracer" (light
        tracer) or "bdpt" (bidirectional, the FSD paper's choice); ``max_depth`` segments (−1
        unbounded; 1 = emitters seen directly), Russian roulette from ``rr_depth``,
        ``hide_emitters``. Free-space diffraction (``fsd``, default on for ptracer and bdpt, as
        in XML): FSD probability, beam σ in wavelengths, search radius in σ (FSD §6).
        ``light_reuse`` (bdpt only): consecutive samples of a pixel that share one light
        subpath (docs/transport.md §3)."""
        self._check_open()
        if rr_depth < 0:
            raise ValueError(f"rr_depth must be ≥ 0, got {rr_depth}")
        if light_reuse < 1:
            raise ValueError(f"light_reuse must be ≥ 1, got {light_reuse}")
        on = (kind != "path") if fsd is None else bool(fsd)
        self._builder.set_integrator(  # type: ignore[union-attr]
            int(max_depth), int(rr_depth), bool(hide_emitters), str(kind), on,
            float(fsd_probability), float(fsd_beam_sigma), float(fsd_search_radius),
            int(light_reuse),
        )
        self._record(
            "set_integrator", max_depth=max_depth, rr_depth=rr_depth, hide_emitters=hide_emitters,
            kind=kind, fsd=fsd, fsd_probability=fsd_probability, fsd_beam_sigma=fsd_beam_sigma,
            fsd_search_radius=fsd_search_radius, light_reuse=light_reuse,
        )

    def _check_open(self) -> None:
        if self._builder is None:
            raise TypeError("a scene loaded from XML cannot be extended; build a new Scene")

    # -- the render-ready scene ---------------------------------------------------------------

    def _native_scene(self) -> _native.Scene:
        """The engine scene, built (BVH) on first use and after every change."""
        with self._lock:
            if self._native is None:
                assert self._builder is not None
                self._native = self._builder.build()
            return self._native

    @property
    def sensors(self) -> List[Dict[str, Any]]:
        """Per sensor: id, kind, width, height, wavelength_nm (None = RGB), measure, spp, seed."""
        return self._native_scene().sensors()

    @property
    def light_reuse(self) -> int:
        """Consecutive samples of a pixel that share one light subpath (BDPT's ``light_reuse``;
        1 for the other integrators). Chunked renders keep chunks on its multiples."""
        return self._native_scene().light_reuse

    @property
    def caveats(self) -> List[str]:
        """What the scene's integrator cannot render here, one sentence each (e.g. the path
        tracer with point lights and mirrors: caustics are missing); empty when nothing is."""
        return self._native_scene().caveats

    def __repr__(self) -> str:
        return repr(self._native_scene())

    def render(
        self,
        spp: Optional[int] = None,
        seed: Optional[int] = None,
        threads: int = 0,
        progress: ProgressLike = False,
        *,
        sensor: int = 0,
    ) -> RenderResult:
        """Renders ``sensor`` with ``spp`` samples per pixel (default: the sensor's). The GIL
        is released meanwhile. Ctrl-C stops the render and returns every sample taken
        (``result.interrupted``, with a :class:`RenderInterrupted` warning). The image does not
        depend on ``threads`` (0 = all cores)."""
        return render_partial(self, sensor, spp, seed, 0, threads=threads, progress=progress)

    def render_all(
        self,
        spp: Optional[int] = None,
        seed: Optional[int] = None,
        threads: int = 0,
        progress: ProgressLike = False,
    ) -> List[RenderResult]:
        """Renders every sensor in order (stopping after one that Ctrl-C interrupted)."""
        out = []
        for i in range(len(self.sensors)):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RenderInterrupted)
                r = self.render(spp, seed, threads, progress, sensor=i)
            out.append(r)
            if r.interrupted:
                warnings.warn(f"render of sensor {i} interrupted", RenderInterrupted, 2)
                break
        return out

    # -- pickling -----------------------------------------------------------------------------

    def __getstate__(self) -> Dict[str, Any]:
        return {"calls": self._calls, "source": self._source}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__init__()  # type: ignore[misc]
        if state["source"] is not None:
            self._builder = None
            self._source = state["source"]
            self._native = self._load()
            return
        for method, kwargs in state["calls"]:
            getattr(self, method)(**kwargs)


def load_scene(path: PathLike, **defines: Any) -> Scene:
    """Loads a Mitsuba 3 XML scene; keyword arguments override its ``<default>``s (the CLI's
    ``-D name=value``). Raises FileNotFoundError, or :class:`babinet.SceneError` naming the file,
    line and element of a malformed scene."""
    return Scene._loaded(("file", os.fspath(path), _defines(defines)))

"""Scenes built from NumPy: closed-form renders, spectra and BSDF variants, pickling."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import babinet
from conftest import CORNELL, cube, quad


def furnace(albedo: float, le: float, wavelength_nm=500.0, spp=64) -> babinet.Scene:
    s = babinet.Scene()
    s.add_mesh(*cube(inward=True), babinet.Bsdf.diffuse(albedo), emission=le)
    s.add_camera((0.1, -0.2, 0.05), (0.5, 0.3, -0.2), (0, 0, 1), 90, 16, 16,
                 wavelength_nm=wavelength_nm, spp=spp)
    return s


@pytest.mark.parametrize("albedo", [0.0, 0.5])
def test_furnace_matches_closed_form(albedo):
    le = 0.7
    r = furnace(albedo, le).render(seed=1)
    img = r.image
    assert img.shape == (16, 16) and img.dtype == np.float64
    expected = le / (1.0 - albedo)
    sem = img.std(ddof=1) / np.sqrt(img.size)
    assert abs(img.mean() - expected) < max(4 * sem, 1e-12) + 0.01 * expected
    if albedo == 0.0:
        np.testing.assert_allclose(img, le, rtol=1e-12)  # only the emitter is seen: no noise
    assert r.stats.samples == 16 * 16 * 64
    assert not r.interrupted


def test_rgb_furnace_luminance():
    r = furnace(0.5, 0.7, wavelength_nm=None, spp=32).render(seed=2)
    assert r.image.shape == (16, 16, 3)
    y = r.image @ np.array([0.2126729, 0.7151522, 0.0721750])
    assert abs(y.mean() / 1.4 - 1) < 0.03


def point_light_scene(intensity=2.0, h=0.5, spp=16, n=16, fov=20.0) -> babinet.Scene:
    s = babinet.Scene()
    s.add_mesh(*quad(10.0), babinet.Bsdf.diffuse(0.5))
    s.add_point_light((0, 0, h), intensity)
    s.add_camera((0, 0, 1), (0, 0, 0), (0, 1, 0), fov, n, n, wavelength_nm=550,
                 measure="irradiance", spp=spp)
    return s


def test_point_light_irradiance_closed_form():
    intensity, h, n, fov = 2.0, 0.5, 16, 20.0
    img = point_light_scene(intensity, h, 64, n, fov).render(seed=0).image
    t = np.tan(np.radians(fov / 2))
    c = (1 - 2 * (np.arange(n) + 0.5) / n) * t  # pixel-centre offsets on the plane (height 1)
    rho2 = c[:, None] ** 2 + c[None, :] ** 2
    expected = intensity * h / (h * h + rho2) ** 1.5  # I cos θ / r²
    np.testing.assert_allclose(img, expected, rtol=0.01)


def test_render_does_not_depend_on_threads():
    s = point_light_scene(spp=4)
    a = s.render(seed=5, threads=1)
    b = s.render(seed=5, threads=2)
    assert np.array_equal(a.film.sums, b.film.sums)
    assert np.array_equal(a.image, b.image)
    assert a.stats.threads == 1 and b.stats.threads == 2


def test_seed_changes_noise_only():
    s = furnace(0.5, 0.7, spp=8)
    a, b = s.render(seed=1).image, s.render(seed=2).image
    assert not np.array_equal(a, b)
    assert abs(a.mean() - b.mean()) < 0.1


@pytest.mark.parametrize(
    "emission",
    [
        1.0,
        (1.0, 0.5, 0.25),
        (np.array([400.0, 700.0]), np.array([1.0, 2.0])),
        babinet.Spectrum.blackbody(3000.0, 1e-6),
        babinet.Spectrum.lines([450.0, 600.0], [1.0, 2.0]),
    ],
)
def test_emission_spectra_render(emission):
    s = babinet.Scene()
    s.add_mesh(*quad(1.0), babinet.Bsdf.diffuse(0.5))
    s.add_area_light(*quad(0.2, 1.0), radiance=1.0, bsdf=babinet.Bsdf.diffuse(0.0))
    s.add_point_light((0, 0, 0.5), emission)
    s.add_camera((0, -2, 2), (0, 0, 0), (0, 0, 1), 40, 8, 8, spp=4)
    img = s.render().image
    assert img.shape == (8, 8, 3) and np.isfinite(img).all() and img.mean() > 0


def test_bsdf_variants_and_lights_render():
    s = babinet.Scene()
    s.add_mesh(*quad(2.0), babinet.Bsdf.twosided(babinet.Bsdf.diffuse((0.8, 0.2, 0.2))))
    p, i = cube()
    s.add_mesh(p * 0.2 + np.float32([-0.5, 0, 0.2]), i, babinet.Bsdf.conductor("Cu"))
    s.add_mesh(p * 0.2 + np.float32([0.5, 0, 0.2]), i, babinet.Bsdf.dielectric(1.5, 1.0))
    s.add_mesh(p * 0.1 + np.float32([0, 0.6, 0.1]), i,
               babinet.Bsdf.conductor(eta=0.2, k=3.0, specular_reflectance=0.9))
    s.add_spot_light((0, -1, 2), (0, 0, 0), 5.0, cutoff_deg=30, beam_width_deg=20)
    s.add_directional_light((0.2, 0.1, -1), 0.5)
    s.add_camera((0, -3, 2), (0, 0, 0), (0, 0, 1), 45, 12, 8, spp=4)
    s.set_integrator(max_depth=6)
    img = s.render().image
    assert img.shape == (8, 12, 3) and np.isfinite(img).all() and img.mean() > 0
    assert s.sensors[0]["width"] == 12 and s.sensors[0]["height"] == 8
    # Spot and directional light with mirrors and glass: the path tracer says what it misses
    # (their caustics); BDPT has nothing to add.
    [caveat] = s.caveats
    assert "bdpt or ptracer" in caveat and "shape_1" in caveat, caveat
    s.set_integrator(kind="bdpt", max_depth=6)
    assert s.caveats == []


def test_max_depth_one_sees_only_emitters():
    s = furnace(0.9, 0.7, spp=4)
    s.set_integrator(max_depth=1)
    np.testing.assert_allclose(s.render().image, 0.7, rtol=1e-12)


def test_monochrome_and_rgb_sensors_in_one_scene():
    s = furnace(0.5, 0.7, spp=4)
    s.add_camera((0, 0, 0), (1, 0, 0), (0, 0, 1), 60, 6, 4, spp=2)
    rs = s.render_all(seed=3)
    assert [r.image.shape for r in rs] == [(16, 16), (4, 6, 3)]
    assert [r.sensor for r in rs] == [0, 1]
    assert rs[1].stats.samples == 6 * 4 * 2


def test_pickled_scene_renders_identically():
    s = point_light_scene(spp=4)
    s2 = pickle.loads(pickle.dumps(s))
    assert np.array_equal(s.render(seed=9).image, s2.render(seed=9).image)


def test_indices_accept_any_integer_dtype_without_changing_the_image():
    p, i = cube(inward=True)
    a = babinet.Scene()
    b = babinet.Scene()
    for s, idx in ((a, i), (b, i.astype(np.int64))):
        s.add_mesh(p.astype(np.float64), idx, babinet.Bsdf.diffuse(0.5), emission=1.0)
        s.add_camera((0, 0, 0), (1, 0.2, 0.1), (0, 0, 1), 60, 4, 4, wavelength_nm=600, spp=2)
    assert np.array_equal(a.render().image, b.render().image)


def test_progress_callable_reaches_the_total(capsys):
    calls = []
    s = furnace(0.5, 0.7, spp=8)
    s.render(progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (16 * 16 * 8, 16 * 16 * 8)
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))
    s.render(progress=True)  # a tqdm bar on stderr
    assert "100%" in capsys.readouterr().err


def test_progress_errors_stop_the_render_and_propagate():
    def boom(done, total):
        raise RuntimeError("stop here")

    s = babinet.load_scene(CORNELL, spp=4096, resx=64, resy=64)
    with pytest.raises(RuntimeError, match="stop here"):
        s.render(progress=boom, threads=1)


def plane_pixel_means(intensity, h, size, n, sub=32):
    """Mean of I·h/r³ over each pixel of an n×n plane of side `size` at distance h (quadrature)."""
    u = (np.arange(n * sub) + 0.5) / (n * sub) * size - size / 2
    e = intensity * h / (h * h + u[:, None] ** 2 + u[None, :] ** 2) ** 1.5
    return e.reshape(n, sub, n, sub).mean(axis=(1, 3))


@pytest.mark.parametrize("kind,light_reuse",
                         [("path", 1), ("ptracer", 1), ("bdpt", 1), ("bdpt", 4)])
def test_irradiance_plane_and_meter_match_the_inverse_square_law(kind, light_reuse):
    intensity, h, size, n = 2.5, 1.0, 0.6, 5
    s = babinet.Scene()
    # A black floor far below.
    s.add_mesh(*quad(10.0, z=-2.0), babinet.Bsdf.diffuse(0.0))
    meter = s.add_mesh(
        np.float32([[-size / 2, -size / 2, -0.5], [size / 2, -size / 2, -0.5],
                    [size / 2, size / 2, -0.5], [-size / 2, size / 2, -0.5]]),
        np.uint32([[0, 1, 2], [0, 2, 3]]), babinet.Bsdf.diffuse(0.0))
    s.add_point_light((0, 0, h), intensity)
    # The virtual plane at z = 0 (light from +z); the meter on the quad at z = −0.5 — the plane
    # is not geometry, so the quad behind it is lit too.
    spp = 1024
    s.add_irradiance_plane((0, 0, 0), (0, 0, 1), (0, 1, 0), (size, size), n, n,
                           wavelength_nm=500, spp=spp)
    s.add_irradiance_meter(meter, n, n, wavelength_nm=500, spp=spp)
    s.set_integrator(kind=kind, light_reuse=light_reuse)
    plane, on_quad = s.render_all(seed=4)
    # path and bdpt connect each pixel's own sensor point to the light (exact up to the pixel
    # integral); the light tracer splats one random sensor point per light path: ≈ 3 % noise
    # per pixel at this spp, so its pixels get 4σ and its mean 2 %.
    rtol = 0.12 if kind == "ptracer" else 0.02
    for r, dist in ((plane, h), (on_quad, h + 0.5)):
        expected = plane_pixel_means(intensity, dist, size, n)
        np.testing.assert_allclose(r.image, expected, rtol=rtol)
        assert abs(r.image.mean() / expected.mean() - 1) < 0.02
    assert len(s.sensors) == 2


def test_set_integrator_and_sensors_reject_bad_values():
    s = babinet.Scene()
    s.add_mesh(*quad(1.0), babinet.Bsdf.diffuse(0.5))
    with pytest.raises(ValueError, match="kind"):
        s.set_integrator(kind="whitted")
    with pytest.raises(ValueError, match="ray optics"):
        s.set_integrator(kind="path", fsd=True)
    with pytest.raises(ValueError, match="fsd_probability"):
        s.set_integrator(kind="bdpt", fsd_probability=1.5)
    with pytest.raises(ValueError, match="light_reuse"):
        s.set_integrator(kind="bdpt", light_reuse=0)
    with pytest.raises(ValueError, match="light_reuse"):
        s.set_integrator(kind="ptracer", light_reuse=4)
    with pytest.raises(ValueError, match="size"):
        s.add_irradiance_plane((0, 0, 0), (0, 0, 1), size=(0.0, 1.0))
    with pytest.raises(ValueError, match="parallel"):
        s.add_irradiance_plane((0, 0, 0), (0, 1, 0), up=(0, 1, 0))
    with pytest.raises(ValueError, match="does not exist"):
        s.add_irradiance_meter(3)


def test_bdpt_with_fsd_diffracts_through_a_slit():
    # A 4λ slit (λ = 500 nm) in a two-sided screen at z = 0, a narrow spot 2 mm above it, and a
    # virtual plane 1 mm below: with FSD, light reaches the plane beside the slit's geometric
    # image; with ray optics it cannot.
    lam = 500e-9
    w, big = 2 * lam, 2e-3
    screen_p = np.float32([[-big, -big, 0], [-w, -big, 0], [-w, big, 0], [-big, big, 0],
                           [w, -big, 0], [big, -big, 0], [big, big, 0], [w, big, 0]])
    screen_i = np.uint32([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])

    def off_axis(fsd):
        s = babinet.Scene()
        s.add_mesh(screen_p, screen_i, babinet.Bsdf.twosided(babinet.Bsdf.diffuse(0.0)))
        s.add_spot_light((0, 0, 2e-3), (0, 0, 0), 1.0, cutoff_deg=0.2, beam_width_deg=0.2)
        s.add_irradiance_plane((0, 0, -1e-3), (0, 0, 1), (0, 1, 0), (4e-4, 4e-4), 16, 4,
                               wavelength_nm=500, spp=4)
        s.set_integrator(max_depth=3, kind="bdpt", fsd=fsd)
        r = s.render(seed=1)
        img = r.image
        # Columns beyond the slit's ray-optics image (|x| > 2w ≈ the footprint's spread there).
        x = (np.arange(16) + 0.5) / 16 * 4e-4 - 2e-4
        return img[:, np.abs(x) > 5e-5].sum(), r.stats

    on, stats = off_axis(True)
    off, _ = off_axis(False)
    assert on > 0 and off == 0
    assert stats.fsd_lobes > 0


def _edge_scene(**camera):
    """A camera at the origin looking along +z at an emitter covering world x ≥ 0 (the image's
    left half), the edge through the image centre."""
    s = babinet.Scene()
    p = np.array([[0, -10, 1], [10, -10, 1], [10, 10, 1], [0, 10, 1]], dtype=np.float32)
    s.add_area_light(p, np.array([[0, 2, 1], [0, 3, 2]], dtype=np.uint32), 2.0)  # facing −z
    s.add_camera((0, 0, 0), (0, 0, 1), fov_deg=40, width=16, height=4, wavelength_nm=550,
                 spp=2048, **camera)
    s.set_integrator(max_depth=1)
    return s


def test_camera_reconstruction_filters():
    cols = {}
    for name, kw in [("box", {}), ("gaussian", {"rfilter": "gaussian"}),
                     ("tent", {"rfilter": "tent", "rfilter_width": 1.5})]:
        img = _edge_scene(**kw).render(seed=1).image
        cols[name] = img.mean(axis=0)
    lit = cols["box"][0]
    assert lit > 1.0
    # Box: a one-pixel step at the centre; Gaussian (σ = ½ px): pixel 7's centre is ½ px inside
    # the lit side, where the normalised Gaussian's cumulative is ≈ 0.84; the tent of radius 1.5
    # gives 1 − (1 − 0.5/1.5)²/2 = 0.78 there.
    np.testing.assert_allclose(cols["box"][[6, 7, 8, 9]] / lit, [1, 1, 0, 0], atol=1e-12)
    assert abs(cols["gaussian"][7] / lit - 0.84) < 0.03
    assert abs(cols["tent"][7] / lit - 0.778) < 0.03
    assert abs(cols["gaussian"][8] / lit - 0.16) < 0.03


def test_camera_reconstruction_filter_errors():
    s = babinet.Scene()
    with pytest.raises(ValueError, match="rfilter must be 'box', 'tent' or 'gaussian'"):
        s.add_camera((0, 0, 0), (0, 0, 1), rfilter="lanczos")
    with pytest.raises(ValueError, match="the box filter takes no rfilter_width"):
        s.add_camera((0, 0, 0), (0, 0, 1), rfilter_width=1.0)
    with pytest.raises(ValueError, match="rfilter_width 0 must be in"):
        s.add_camera((0, 0, 0), (0, 0, 1), rfilter="gaussian", rfilter_width=0.0)
    s = _edge_scene(rfilter="gaussian")
    s.set_integrator(max_depth=1, kind="bdpt")
    with pytest.raises(ValueError, match="is implemented for the path integrator"):
        s.render(spp=1)

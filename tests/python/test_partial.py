"""Sample ranges: partial renders merge into the full render; chunk plans are deterministic."""

from __future__ import annotations

import numpy as np
import pytest

import babinet
from test_builder import furnace


@pytest.fixture(scope="module")
def scene() -> babinet.Scene:
    return furnace(0.6, 0.5, wavelength_nm=None, spp=12)


def test_partials_merge_to_the_full_render(scene):
    full = scene.render(spp=12, seed=4)
    parts = [babinet.render_partial(scene, 0, n, 4, first) for first, n in [(0, 5), (5, 4), (9, 3)]]
    merged = babinet.merge(parts)
    assert np.array_equal(merged.film.counts, full.film.counts)
    assert np.all(merged.film.counts == 12)
    # Per-pixel sums are added in another association: equal to rounding, not bitwise.
    np.testing.assert_allclose(merged.film.sums, full.film.sums, rtol=1e-12, atol=0)
    np.testing.assert_allclose(merged.image, full.image, rtol=1e-11, atol=1e-14)
    assert merged.stats.samples == full.stats.samples
    assert merged.stats.rays == full.stats.rays


def test_partial_is_a_pure_function_of_its_range(scene):
    a = babinet.render_partial(scene, 0, 3, 7, first_sample=5)
    b = babinet.render_partial(scene, 0, 3, 7, first_sample=5, threads=1)
    c = babinet.render_partial(scene, 0, 3, 7, first_sample=6)
    assert np.array_equal(a.film.sums, b.film.sums)
    assert not np.array_equal(a.film.sums, c.film.sums)


def test_one_sample_chunks_equal_single_samples(scene):
    # A chunk of one sample holds exactly that sample: adding chunks of one in order
    # reproduces the single render's running sum bit for bit.
    full = scene.render(spp=4, seed=2)
    chunked = babinet.render_chunked(scene, spp=4, chunk_spp=1, seed=2)
    assert np.array_equal(chunked.film.sums, full.film.sums)
    assert np.array_equal(chunked.image, full.image)


def test_plan_chunks():
    assert babinet.plan_chunks(10, 4) == [(0, 4), (4, 4), (8, 2)]
    assert babinet.plan_chunks(3, 8) == [(0, 3)]
    with pytest.raises(ValueError):
        babinet.plan_chunks(0, 4)


def test_merge_rejects_mismatched_films(scene):
    a = babinet.render_partial(scene, 0, 1, 0)
    other = furnace(0.5, 1.0, spp=1)  # monochrome: other shape
    b = babinet.render_partial(other, 0, 1, 0)
    with pytest.raises(ValueError, match="cannot merge films"):
        babinet.merge([a, b])
    with pytest.raises(ValueError, match="at least one"):
        babinet.merge([])


def test_film_resolves_empty_pixels_to_zero(scene):
    r = babinet.render_partial(scene, 0, 2, 0)
    film = babinet.Film(r.film.sums.copy(), r.film.counts.copy())
    film.counts[0, 0] = 0
    img = film.image()
    assert np.all(img[0, 0] == 0) and np.array_equal(img[1:], r.image[1:])


def test_chunks_of_shared_light_subpaths_merge_to_the_full_render():
    from babinet._render import default_chunk_spp

    s = furnace(0.6, 0.5, wavelength_nm=None, spp=12)
    s.set_integrator(kind="bdpt", max_depth=4, light_reuse=4)
    assert s.light_reuse == 4
    # Default chunks keep whole groups of four samples; a chunk of 5 cuts them, which only
    # retraces the same light subpaths.
    assert default_chunk_spp(100) == 7 and default_chunk_spp(100, 4) == 8
    full = s.render(spp=12, seed=4)
    chunked = babinet.render_chunked(s, spp=12, chunk_spp=5, seed=4)
    np.testing.assert_allclose(chunked.film.sums, full.film.sums, rtol=1e-12, atol=0)
    assert full.image.mean() > 0
    s.set_integrator(kind="ptracer")
    assert s.light_reuse == 1


def test_shared_light_subpaths_keep_the_furnace():
    # BDPT inside a closed emitting box (albedo 0.5, Le 0.7): Le/(1 − albedo) = 1.4 everywhere,
    # with four samples per light subpath as with one.
    s = furnace(0.5, 0.7, spp=32)
    s.set_integrator(kind="bdpt", max_depth=-1, light_reuse=4)
    img = s.render(seed=5).image
    sem = img.std(ddof=1) / np.sqrt(img.size)
    assert abs(img.mean() - 1.4) < 4 * sem + 0.01 * 1.4, (img.mean(), sem)

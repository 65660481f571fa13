"""Distributed rendering over Dask equals the local chunked render bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import babinet

distributed = pytest.importorskip("distributed")
from babinet import distributed as bdist  # noqa: E402
from test_builder import furnace  # noqa: E402


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=":0"
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def test_builder_scene_equals_local_chunked(client):
    scene = furnace(0.5, 0.7, wavelength_nm=None, spp=10)
    got = bdist.render(scene, 10, client, seed=3, chunk_spp=3, progress=False)
    local = babinet.render_chunked(scene, 10, 3, seed=3)
    assert np.array_equal(got.film.sums, local.film.sums)
    assert np.array_equal(got.film.counts, local.film.counts)
    assert np.array_equal(got.image, local.image)
    # A single render adds the same samples in another association.
    single = scene.render(spp=10, seed=3)
    assert np.array_equal(got.film.counts, single.film.counts)
    np.testing.assert_allclose(got.image, single.image, rtol=1e-11, atol=1e-14)
    assert got.stats.samples == single.stats.samples and not got.interrupted


def test_scene_file_with_defines_and_sent_contents(client, cornell_path):
    defines = dict(resx=12, resy=8, max_depth=4)
    by_path = bdist.render(cornell_path, 8, client, seed=1, chunk_spp=3, progress=True,
                           **defines)
    by_text = bdist.render(cornell_path, 8, client, seed=1, chunk_spp=3, send_file=True,
                           progress=False, **defines)
    local = babinet.render_chunked(
        babinet.load_scene(cornell_path, **defines), 8, 3, seed=1
    )
    assert by_path.image.shape == (8, 12, 3)
    assert np.array_equal(by_path.image, local.image)
    assert np.array_equal(by_text.image, local.image)


def test_worker_processes_receive_pickled_scenes():
    scene = furnace(0.5, 0.7, spp=4)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster, distributed.Client(cluster) as c:
        got = bdist.render(scene, 4, c, seed=2, chunk_spp=1, progress=False)
    # Chunks of one sample reproduce the single render exactly.
    assert np.array_equal(got.image, scene.render(seed=2).image)


def test_default_chunks_do_not_depend_on_the_cluster(client):
    scene = furnace(0.5, 0.7, spp=20)
    got = bdist.render(scene, None, client, seed=0, progress=False)
    assert np.array_equal(got.image, babinet.render_chunked(scene, seed=0).image)


def test_defines_with_a_scene_object_are_rejected(client):
    with pytest.raises(ValueError, match="defines"):
        bdist.render(furnace(0.5, 0.7), 4, client, resx=3)

"""Mesh files to NumPy arrays, and into built scenes."""

from __future__ import annotations

import numpy as np
import pytest

import babinet
from conftest import ROOT

MESHES = ROOT / "tests" / "parity" / "meshes"


@pytest.mark.parametrize("name", ["pyramid.ply", "prism.obj"])
def test_load_mesh_arrays(name):
    m = babinet.load_mesh(MESHES / name)
    assert m.positions.dtype == np.float32 and m.positions.shape[1] == 3
    assert m.indices.dtype == np.uint32 and m.indices.shape[1] == 3
    assert m.indices.max() < len(m.positions) and len(m.indices) >= 4
    assert np.isfinite(m.positions).all()
    s = babinet.Scene()
    s.add_mesh(m.positions, m.indices, babinet.Bsdf.diffuse(0.5), normals=m.normals, uvs=m.uvs)
    assert s._native_scene().triangle_count == len(m.indices)


def test_obj_text_matches_its_arrays(tmp_path):
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 2 0\nf 1 2 3\n")
    m = babinet.load_mesh(path)
    np.testing.assert_array_equal(m.positions, [[0, 0, 0], [1, 0, 0], [0, 2, 0]])
    np.testing.assert_array_equal(m.indices, [[0, 1, 2]])
    assert m.normals is None


def test_mesh_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        babinet.load_mesh(tmp_path / "missing.ply")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(babinet.SceneError) as e:
        babinet.load_mesh(bad)
    assert "bad.obj:3" in str(e.value) and e.value.line == 3

"""The Python API renders exactly what the CLI writes (same scene, seed and spp → same NPY)."""

from __future__ import annotations

import subprocess

import numpy as np

import babinet


def test_python_render_equals_cli_npy(cli, cornell_path, tmp_path):
    defines = {"spp": 6, "resx": 24, "resy": 16, "max_depth": 5}
    args = [str(cli), "render", str(cornell_path), "-o", str(tmp_path), "--seed", "3",
            "--formats", "npy", "--quiet", "--threads", "2"]
    for k, v in defines.items():
        args += ["-D", f"{k}={v}"]
    subprocess.run(args, check=True)
    expected = np.load(tmp_path / "cornell-box.npy")
    result = babinet.load_scene(cornell_path, **defines).render(seed=3, threads=1)
    assert result.image.shape == expected.shape == (16, 24, 3)
    assert result.image.dtype == expected.dtype == np.float64
    assert np.array_equal(result.image, expected)
    assert expected.mean() > 0


def test_xml_text_loads_like_the_file(cornell_path):
    a = babinet.load_scene(cornell_path, spp=2, resx=8, resy=8).render(seed=1)
    b = babinet.Scene.from_xml(cornell_path.read_text(), cornell_path, spp=2, resx=8, resy=8)
    assert np.array_equal(a.image, b.render(seed=1).image)

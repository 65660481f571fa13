"""Bad input raises clear Python exceptions (never a crash)."""

from __future__ import annotations

import numpy as np
import pytest

import babinet
from conftest import cube, quad


def test_missing_scene_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no-such.xml"):
        babinet.load_scene(tmp_path / "no-such.xml")


def test_malformed_xml_names_file_and_line(tmp_path):
    path = tmp_path / "broken.xml"
    path.write_text('<scene version="3.0.0">\n  <shape type="cube">\n    <bogus/>\n</scene>\n')
    with pytest.raises(babinet.SceneError) as e:
        babinet.load_scene(path)
    assert f"{path}:" in str(e.value)
    assert e.value.file == str(path)
    assert e.value.line >= 2
    assert isinstance(e.value, ValueError)


def test_unknown_parameter_located(tmp_path):
    path = tmp_path / "param.xml"
    path.write_text(
        '<scene version="3.0.0">\n'
        '  <bsdf type="diffuse">\n'
        '    <float name="roughness" value="0.1"/>\n'
        "  </bsdf>\n"
        "</scene>\n"
    )
    with pytest.raises(babinet.SceneError) as e:
        babinet.load_scene(path)
    assert e.value.line == 3, str(e.value)
    assert f"{path}:3" in str(e.value)


def test_xml_text_errors_name_the_virtual_path():
    with pytest.raises(babinet.SceneError, match="virtual.xml:1"):
        babinet.Scene.from_xml("<scene version='3.0.0'><nope/></scene>", "virtual.xml")


def test_unknown_define_is_a_scene_error_listing_the_parameters(cornell_path):
    with pytest.raises(babinet.SceneError, match=r"no parameter 'rez'.*spp, resx, resy"):
        babinet.load_scene(cornell_path, rez=8)


def test_bad_define_value_is_a_located_scene_error(cornell_path):
    with pytest.raises(babinet.SceneError, match=r"cornell-box.xml:\d+:\d+ .*'many' is not an integer"):
        babinet.load_scene(cornell_path, spp="many")


@pytest.mark.parametrize(
    "value",
    [(1.0, 2.0), "red", True, (np.array([500.0, 400.0]), np.array([1.0, 1.0]))],
)
def test_bad_spectra(value):
    s = babinet.Scene()
    with pytest.raises(ValueError):
        s.add_mesh(*quad(1.0), babinet.Bsdf.diffuse(0.5), emission=value)


def test_bad_meshes():
    s = babinet.Scene()
    p, i = cube()
    with pytest.raises(ValueError, match=r"shape \[count, 3\]"):
        s.add_mesh(p[:, :2], i)
    with pytest.raises(ValueError, match="triangles, 3"):
        s.add_mesh(p, i.ravel())
    with pytest.raises(ValueError, match="references vertex 100 but there are 8"):
        s.add_mesh(p, i + 100)
    with pytest.raises(ValueError, match=r"\[0, 2"):
        s.add_mesh(p, i.astype(np.int64) - 5)
    bad = p.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        s.add_mesh(bad, i)
    with pytest.raises(ValueError, match="integers"):
        s.add_mesh(p, i.astype(np.float64))
    with pytest.raises(ValueError, match="babinet.Bsdf"):
        s.add_mesh(p, i, "diffuse")


def test_bad_bsdfs():
    with pytest.raises(ValueError, match="unknown material 'Unobtainium'"):
        babinet.Scene().add_mesh(*quad(1.0), babinet.Bsdf.conductor("Unobtainium"))
    with pytest.raises(ValueError, match="not both"):
        babinet.Scene().add_mesh(*quad(1.0), babinet.Bsdf.conductor("Cu", eta=1.0))
    with pytest.raises(ValueError, match="unknown int_ior 'jelly'"):
        babinet.Scene().add_mesh(*quad(1.0), babinet.Bsdf.dielectric("jelly"))
    with pytest.raises(ValueError, match="RGB"):
        babinet.Scene().add_mesh(*quad(1.0), babinet.Bsdf.conductor(eta=(1, 2, 3)))


def test_bad_cameras_and_lights():
    s = babinet.Scene()
    with pytest.raises(ValueError, match="parallel"):
        s.add_camera((0, 0, 1), (0, 0, 0), up=(0, 0, 1))
    with pytest.raises(ValueError, match="fov"):
        s.add_camera((0, 0, 1), (0, 0, 0), fov_deg=180)
    with pytest.raises(ValueError, match="1×1"):
        s.add_camera((0, 0, 1), (0, 0, 0), width=0)
    with pytest.raises(ValueError, match="wavelength"):
        s.add_camera((0, 0, 1), (0, 0, 0), wavelength_nm=-5)
    with pytest.raises(ValueError, match="measure"):
        s.add_camera((0, 0, 1), (0, 0, 0), measure="power")
    with pytest.raises(ValueError, match="beam_width"):
        s.add_spot_light((0, 0, 1), (0, 0, 0), cutoff_deg=10, beam_width_deg=20)
    with pytest.raises(ValueError, match="non-zero"):
        s.add_directional_light((0, 0, 0))
    with pytest.raises(ValueError, match="3 numbers"):
        s.add_point_light((0, 0))
    with pytest.raises(ValueError, match="blackbody"):
        s.add_point_light((0, 0, 0), babinet.Spectrum.blackbody(-10))


def test_bad_render_arguments():
    s = babinet.Scene()
    s.add_mesh(*quad(1.0), babinet.Bsdf.diffuse(0.5))
    s.add_point_light((0, 0, 1), 1.0)
    s.add_camera((0, 0, 2), (0, 0, 0), spp=1, width=4, height=4)
    with pytest.raises(ValueError, match="sensor 1 does not exist"):
        s.render(sensor=1)
    with pytest.raises(ValueError, match="spp"):
        s.render(spp=0)
    with pytest.raises(ValueError, match="threads"):
        s.render(threads=-1)
    with pytest.raises(ValueError, match="seed"):
        s.render(seed=-1)
    with pytest.raises(ValueError, match="threads: 100000 is more than 4096"):
        s.render(threads=100_000)


def test_film_too_large_for_memory_is_an_error_not_an_abort():
    # 2²⁶ × 2²⁶ RGB pixels: 10¹⁷ bytes of sums, beyond any address space.
    s = babinet.Scene()
    s.add_mesh(*quad(1.0), babinet.Bsdf.diffuse(0.5))
    s.add_point_light((0, 0, 1), 1.0)
    side = 1 << 26
    s.add_camera((0, 0, 2), (0, 0, 0), spp=1, width=side, height=side)
    with pytest.raises(ValueError, match=f"film: {side}×{side} pixels × 3 channel\\(s\\) would need"):
        s.render()


def test_loaded_scenes_are_closed(cornell_path):
    s = babinet.load_scene(cornell_path, spp=1, resx=4, resy=4)
    with pytest.raises(TypeError, match="cannot be extended"):
        s.add_point_light((0, 0, 0))


def test_scene_without_sensor_cannot_render():
    s = babinet.Scene()
    s.add_mesh(*quad(1.0))
    with pytest.raises(ValueError, match="sensor 0 does not exist"):
        s.render()


def test_emitters_that_would_render_black_are_errors():
    # Checked by the engine whatever built the scene: negative emission, an area light without area.
    s = babinet.Scene()
    s.add_mesh(*quad(1.0), babinet.Bsdf.diffuse(0.5))
    s.add_point_light((0, 0, 1), -1.0)
    s.add_camera((0, 0, 2), (0, 0, 0), spp=1, width=4, height=4)
    with pytest.raises(ValueError, match="emission -1 is negative"):
        s.render()
    s = babinet.Scene()
    line = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], dtype=np.float32)
    s.add_area_light(line, np.array([[0, 1, 2]], dtype=np.uint32), 1.0)
    s.add_camera((0, 0, 2), (0, 0, 0), spp=1, width=4, height=4)
    with pytest.raises(ValueError, match="zero area"):
        s.render()

"""Plotting helpers: dB conversion, sRGB encoding, images with colour bars, 1-D cuts."""

from __future__ import annotations

import numpy as np
import pytest

from babinet import plot

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def test_db_and_floor():
    np.testing.assert_allclose(plot.db(np.array([1.0, 10.0, 0.01])), [0.0, 10.0, -20.0])
    assert plot.db(np.array([0.0]), floor_db=-50)[0] == -50


def test_to_srgb8_matches_the_standard():
    px = plot.to_srgb8(np.array([[0.0, 1.0, 2.0], [0.18, np.nan, -1.0]]))
    assert px.tolist() == [[0, 255, 255], [118, 0, 0]]  # as the engine's tonemap tests


@pytest.mark.parametrize("scale", ["linear", "db"])
@pytest.mark.parametrize("shape", [(6, 8), (6, 8, 3)])
def test_show_image(scale, shape):
    fig, ax = plt.subplots()
    img = np.random.default_rng(0).random(shape) + 1e-3
    plot.show_image(img, scale, ax=ax, title="t")
    has_bar = len(fig.axes) == 2
    assert has_bar == (scale == "db" or len(shape) == 2)
    plt.close(fig)


def test_show_image_rejects_bad_input():
    with pytest.raises(ValueError, match="scale"):
        plot.show_image(np.zeros((2, 2)), "log")
    with pytest.raises(ValueError, match="shape"):
        plot.show_image(np.zeros((2, 2, 4)))


def test_plot_cut_log_axis_and_lines():
    fig, ax = plt.subplots()
    x = np.linspace(0, 1, 5)
    plot.plot_cut(np.exp(-x), np.exp(-x) * 1.01, x, ax=ax, xlabel="x")
    assert ax.get_yscale() == "log" and len(ax.lines) == 2
    with pytest.raises(ValueError, match="reference has"):
        plot.plot_cut(np.ones(3), np.ones(4), ax=ax)
    plt.close(fig)

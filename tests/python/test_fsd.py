"""babinet.fsd mirrors `babinet fsd-lobe`: the same lobe, powers and samples for the same
arguments; the mean sample weight is the diffracted albedo; bad arguments raise."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import babinet

ROOT = Path(__file__).resolve().parents[2]
LAMBDA = 500e-9


def _cli() -> str:
    for profile in ("ci", "release", "debug"):
        p = ROOT / "target" / profile / "babinet"
        if p.exists():
            return str(p)
    pytest.skip("babinet CLI not built")


@pytest.fixture(scope="module")
def double_slit(tmp_path_factory) -> Path:
    """Screen in z = 0 (normals +z) with 8λ slits centred at x = ±12λ."""
    path = tmp_path_factory.mktemp("fsd") / "double_slit.obj"
    lines, n = [], 0
    for x0, x1 in [(-200, -16), (-8, 8), (16, 200)]:
        for x, y in [(x0, -200), (x1, -200), (x1, 200), (x0, 200)]:
            lines.append(f"v {x * LAMBDA:e} {y * LAMBDA:e} 0")
        lines += [f"f {n + 1} {n + 2} {n + 3}", f"f {n + 1} {n + 3} {n + 4}"]
        n += 4
    path.write_text("\n".join(lines) + "\n")
    return path


HIT = dict(origin=(0.0, 0.0, 0.0), direction=(0.0, 0.0, -1.0), up=(0.0, 1.0, 0.0))


def test_lobe_and_samples_equal_the_cli(double_slit, tmp_path):
    prefix = tmp_path / "ds"
    subprocess.run(
        [_cli(), "fsd-lobe", str(double_slit), "--origin", "0,0,0", "--direction", "0,0,-1", "--up", "0,1,0",
         "--wavelength", "500nm", "--resolution", "48", "--samples", "300", "--seed", "4", "--out", str(prefix)],
        check=True,
    )
    ours = babinet.fsd.lobe(double_slit, wavelength="500nm", resolution=48, **HIT)
    assert np.array_equal(ours.lobe, np.load(f"{prefix}.lobe.npy"))
    meta = json.loads(Path(f"{prefix}.json").read_text())
    assert ours.edge_count == meta["edge_count"]
    assert ours.p_obstacle == pytest.approx(meta["P_obstacle"], rel=1e-12)
    assert ours.p_diffracted == pytest.approx(meta["P_diffracted"], rel=1e-12)
    assert ours.direction_map == meta["direction_map"] == "sine"
    s = babinet.fsd.sample(double_slit, wavelength=500e-9, samples=300, seed=4, **HIT)
    assert np.array_equal(s, np.load(f"{prefix}.samples.npy"))


def test_mean_weight_is_the_diffracted_albedo(double_slit):
    info = babinet.fsd.lobe(double_slit, wavelength="500nm", resolution=8, **HIT)
    s = babinet.fsd.sample(double_slit, wavelength="500nm", samples=4000, seed=1, **HIT)
    assert np.allclose(np.linalg.norm(s[:, :3], axis=1), 1.0) and np.all(s[:, 3] > 0)
    albedo = info.p_diffracted / info.p_obstacle
    sem = s[:, 4].std() / np.sqrt(len(s))
    assert abs(s[:, 4].mean() - albedo) < 4 * sem + 0.01 * albedo


def test_bad_arguments_raise(double_slit):
    with pytest.raises(ValueError, match="wavelength"):
        babinet.fsd.lobe(double_slit, wavelength="-3nm", **HIT)
    with pytest.raises(ValueError, match="origin"):
        babinet.fsd.lobe(double_slit, origin=(0, 0), direction=(0, 0, -1), up=(0, 1, 0), wavelength="500nm")
    with pytest.raises(ValueError, match="parallel"):
        babinet.fsd.lobe(double_slit, origin=(0, 0, 0), direction=(0, 0, -1), up=(0, 0, 3), wavelength="500nm")
    with pytest.raises(FileNotFoundError):
        babinet.fsd.lobe("no/such.ply", wavelength="500nm", **HIT)
    # A grid or sample set too large for memory is an error naming it, not an abort.
    with pytest.raises(ValueError, match="resolution: a 1000000000×1000000000 grid would need"):
        babinet.fsd.lobe(double_slit, wavelength="500nm", resolution=10**9, **HIT)
    with pytest.raises(ValueError, match="sample count: 100000000000000000 samples would need"):
        babinet.fsd.sample(double_slit, wavelength="500nm", samples=10**17, **HIT)

"""Shared fixtures: repository paths, the CLI binary, and small closed meshes."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
CORNELL = ROOT / "scenes" / "cornell-box" / "cornell-box.xml"

#: Cube [-1, 1]³: 8 corners, 12 triangles wound outward.
CUBE_POSITIONS = np.array(
    [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float32
)
CUBE_INDICES = np.array(
    [
        [0, 1, 3], [0, 3, 2],  # x = -1
        [4, 6, 7], [4, 7, 5],  # x = +1
        [0, 4, 5], [0, 5, 1],  # y = -1
        [2, 3, 7], [2, 7, 6],  # y = +1
        [0, 2, 6], [0, 6, 4],  # z = -1
        [1, 5, 7], [1, 7, 3],  # z = +1
    ],
    dtype=np.uint32,
)


def cube(inward: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The cube's (positions, indices); ``inward`` reverses the winding."""
    idx = CUBE_INDICES[:, [0, 2, 1]] if inward else CUBE_INDICES
    return CUBE_POSITIONS.copy(), np.ascontiguousarray(idx)


def quad(half: float, z: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Square [-half, half]² at height ``z``, normal +z."""
    p = np.array([[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]],
                 dtype=np.float32)
    return p, np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)


@pytest.fixture(scope="session")
def cli() -> Path:
    """The babinet CLI binary (built with the `ci` profile if scripts/test has not built it)."""
    for profile in ("ci", "release"):
        exe = ROOT / "target" / profile / "babinet"
        if exe.exists():
            return exe
    subprocess.run(
        ["cargo", "build", "--profile", "ci", "-p", "babinet-cli"], cwd=ROOT, check=True
    )
    return ROOT / "target" / "ci" / "babinet"


@pytest.fixture()
def cornell_path() -> Path:
    return CORNELL


def env_without_pythonpath() -> dict:
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    return env

"""Render the bundled Cornell box over Dask and check it against a local chunked render.

    python3 examples/distributed_render.py                  # a LocalCluster with 2 workers
    python3 examples/distributed_render.py tcp://host:8786  # an existing scheduler
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import babinet
import babinet.distributed

SCENE = Path(__file__).resolve().parents[1] / "scenes" / "cornell-box" / "cornell-box.xml"


def main() -> None:
    from distributed import Client, LocalCluster

    defines = dict(resx=64, resy=64)
    spp, chunk_spp = 32, 4
    if len(sys.argv) > 1:
        client = Client(sys.argv[1])
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=":0"))
    with client:
        result = babinet.distributed.render(
            SCENE, spp, client, seed=0, chunk_spp=chunk_spp, **defines
        )
    local = babinet.render_chunked(babinet.load_scene(SCENE, **defines), spp, chunk_spp, seed=0)
    same = np.array_equal(result.image, local.image)
    print(f"{result.stats.samples} samples; identical to the local chunked render: {same}")
    if not same:
        raise SystemExit("distributed and local renders differ")


if __name__ == "__main__":
    main()

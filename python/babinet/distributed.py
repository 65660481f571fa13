"""Distributed rendering over Dask: the samples of one sensor are split into deterministic
chunks (:func:`babinet.plan_chunks`), rendered on workers, gathered as they finish and summed in
chunk order.

The result is bitwise :func:`babinet.render_chunked` with the same arguments, on any cluster: a
sample's random numbers depend only on (seed, pixel, sample index, dimension), and the chunks are
added in a fixed order. A single ``scene.render(spp=N)`` adds each pixel's samples one by one
into one sum, so it equals the chunked result only up to floating-point reassociation (≈1e-15
relative; sample counts are identical).
"""

from __future__ import annotations

import os
import uuid
from typing import TYPE_CHECKING, Any, Dict, Optional, Union

from ._progress import Progress, ProgressLike
from ._render import RenderResult, default_chunk_spp, merge, plan_chunks, render_partial
from ._scene import Scene, load_scene

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["render"]


def _render_chunk(
    scene: Scene, sensor: int, first: int, count: int, seed: Optional[int], threads: int
) -> RenderResult:
    """Worker task: one sample range (the scattered scene builds its BVH once per worker)."""
    return render_partial(scene, sensor, count, seed, first, threads=threads)


def render(
    scene_or_path: Union[Scene, str, "os.PathLike[str]"],
    spp: Optional[int] = None,
    client: Optional["Client"] = None,
    *,
    seed: Optional[int] = None,
    chunk_spp: Optional[int] = None,
    sensor: int = 0,
    threads: int = 1,
    send_file: bool = False,
    progress: ProgressLike = True,
    **defines: Any,
) -> RenderResult:
    """Renders ``spp`` samples per pixel of ``sensor`` on the Dask cluster of ``client`` (a
    ``distributed.Client``; a scheduler address string connects one; None starts a local
    cluster).

    ``scene_or_path`` is a :class:`babinet.Scene` or a Mitsuba 3 XML path (``defines`` override
    its ``<default>``s). Workers read a path from their own filesystem; ``send_file=True`` sends
    the XML text instead (meshes it references must still be reachable). ``chunk_spp`` (default
    ``ceil(spp / 16)``) fixes the chunks, hence the bits; ``threads`` is the engine threads per
    task (Dask runs one task per worker thread). ``progress`` shows a bar over chunks.
    """
    from distributed import Client, as_completed

    if client is None or isinstance(client, str):
        client = Client(client) if isinstance(client, str) else Client()
    if isinstance(scene_or_path, Scene):
        if defines:
            raise ValueError("defines apply to scene files, not to a babinet.Scene")
        scene = scene_or_path
    elif send_file:
        with open(scene_or_path, encoding="utf-8") as f:
            scene = Scene.from_xml(f.read(), scene_or_path, **defines)
    else:
        scene = load_scene(os.path.abspath(scene_or_path), **defines)
    sensors = scene.sensors
    if not 0 <= sensor < len(sensors):
        raise ValueError(f"sensor {sensor} does not exist: the scene has {len(sensors)}")
    spp = sensors[sensor]["spp"] if spp is None else int(spp)
    chunk_spp = (default_chunk_spp(spp, scene.light_reuse) if chunk_spp is None
                 else int(chunk_spp))
    chunks = plan_chunks(spp, chunk_spp)

    [remote_scene] = client.scatter([scene], broadcast=True)
    run = uuid.uuid4().hex
    futures: Dict[Any, int] = {}
    for index, (first, count) in enumerate(chunks):
        f = client.submit(
            _render_chunk, remote_scene, sensor, first, count, seed, threads,
            key=f"babinet-chunk-{run}-{index}", pure=False,
        )
        futures[f] = index
    bar = Progress(progress, "chunks", unit="chunk")
    done: Dict[int, RenderResult] = {}
    acc: Optional[RenderResult] = None
    next_index = finished = 0
    try:
        for f in as_completed(list(futures)):
            done[futures[f]] = f.result()
            finished += 1
            # Fold the finished prefix in chunk order (keeps memory bounded, bits fixed).
            while next_index in done:
                part = done.pop(next_index)
                acc = part if acc is None else merge([acc, part])
                next_index += 1
            bar.update(finished, len(chunks))
    except BaseException:
        client.cancel(list(futures))
        raise
    finally:
        bar.close()
    assert acc is not None and next_index == len(chunks)
    return acc

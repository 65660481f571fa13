"""Ctrl-C during a render: the process exits cleanly with the partial image."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import numpy as np

from conftest import CORNELL

SCRIPT = r"""
import signal, sys, warnings
import numpy as np
import babinet

# Python's own Ctrl-C handler, also where this runs as a background job of a shell without job
# control, which starts it with SIGINT ignored (POSIX; Python then installs no handler).
signal.signal(signal.SIGINT, signal.default_int_handler)

scene = babinet.load_scene(sys.argv[1], spp=100000, resx=64, resy=64)
state = {"started": False}

def progress(done, total):
    if done > 0 and not state["started"]:
        state["started"] = True
        print("started", flush=True)

with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    result = scene.render(progress=progress, threads=1, seed=0)
np.save(sys.argv[2], result.image)
np.save(sys.argv[3], result.film.counts)
kinds = [w.category.__name__ for w in caught]
print("done", result.interrupted, result.stats.samples, ",".join(kinds), flush=True)
"""


def test_sigint_returns_the_partial_image(tmp_path):
    image, counts = tmp_path / "image.npy", tmp_path / "counts.npy"
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(CORNELL), str(image), str(counts)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "started"
        time.sleep(0.3)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert time.monotonic() - t0 < 20, "the render did not stop promptly"
    fields = out.split()
    assert fields[:2] == ["done", "True"], out + err
    assert int(fields[2]) > 0
    assert "RenderInterrupted" in fields[3]
    c = np.load(counts)
    assert c.shape == (64, 64) and 0 < c.max() < 100000
    img = np.load(image)
    assert img.shape == (64, 64, 3) and np.isfinite(img).all() and img.max() > 0
    assert np.all(img[c == 0] == 0)


def test_the_gil_is_released_while_rendering():
    import threading

    import babinet

    scene = babinet.load_scene(CORNELL, spp=64, resx=64, resy=64)
    ticks = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            ticks[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        t0 = time.monotonic()
        scene.render(threads=1)
        elapsed = time.monotonic() - t0
    finally:
        stop.set()
        t.join()
    assert elapsed > 0.05
    # A Python thread blocked on the GIL would barely tick; a free one ticks millions of times/s.
    assert ticks[0] > 10000 * elapsed, (ticks[0], elapsed)

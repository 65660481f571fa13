//! Rendering from Python: the engine runs on a worker thread with the GIL released while the
//! calling thread polls for signals (Ctrl-C sets the engine's cancel flag and the partial film is
//! returned) and reports progress.

use crate::errors::{catch, convert};
use crate::scene::Scene;
use babinet::render::{render as engine_render, RenderOptions, RenderOutput};
use babinet::spectrum::SensorResponse;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;

/// How often the calling thread checks for signals and reports progress.
const POLL: Duration = Duration::from_millis(50);

type Outcome = Result<babinet::Result<RenderOutput>, String>;

/// Counters shared with the render thread.
#[derive(Default)]
struct Shared {
    cancel: AtomicBool,
    done: AtomicU64,
    total: AtomicU64,
}

/// Blocks (GIL released) until the worker answers or `POLL` passes.
fn wait(
    py: Python<'_>,
    rx: &Mutex<mpsc::Receiver<Outcome>>,
    timeout: Option<Duration>,
) -> Option<Outcome> {
    py.detach(|| {
        let rx = rx.lock().unwrap_or_else(|e| e.into_inner());
        match timeout {
            Some(t) => match rx.recv_timeout(t) {
                Ok(r) => Some(r),
                Err(mpsc::RecvTimeoutError::Timeout) => None,
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    Some(Err("render thread ended without a result".into()))
                }
            },
            None => Some(
                rx.recv()
                    .unwrap_or_else(|_| Err("render thread ended without a result".into())),
            ),
        }
    })
}

/// Renders samples [first_sample, first_sample + spp) of sensor `sensor`. Returns
/// `(sums, counts, stats, interrupted)`: sums float64 [H, W, 3] (CIE XYZ) or [H, W] (monochrome),
/// counts uint32 [H, W], stats a dict. `progress(done, total)` is called from this thread.
/// Ctrl-C (or KeyboardInterrupt raised by `progress`) stops the render and returns what was
/// rendered with `interrupted = True`.
#[pyfunction]
#[pyo3(signature = (scene, sensor=0, spp=None, seed=None, threads=0, first_sample=0, progress=None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn render<'py>(
    py: Python<'py>,
    scene: &Scene,
    sensor: usize,
    spp: Option<u32>,
    seed: Option<u64>,
    threads: usize,
    first_sample: u64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyDict>,
    bool,
)> {
    if sensor >= scene.inner.sensors.len() {
        return Err(PyValueError::new_err(format!(
            "sensor {sensor} does not exist: the scene has {} sensor(s)",
            scene.inner.sensors.len()
        )));
    }
    if spp == Some(0) {
        return Err(PyValueError::new_err("spp must be at least 1"));
    }
    let options = RenderOptions {
        spp,
        seed,
        threads,
        first_sample,
    };
    let shared = Arc::new(Shared::default());
    let (tx, rx) = mpsc::channel::<Outcome>();
    let rx = Mutex::new(rx);
    let worker = {
        let (scene, shared) = (scene.inner.clone(), shared.clone());
        std::thread::Builder::new()
            .name("babinet-render".into())
            .spawn(move || {
                let out = catch(|| {
                    engine_render(&scene, sensor, &options, &shared.cancel, &|d, t| {
                        shared.total.store(t, Ordering::Relaxed);
                        shared.done.fetch_max(d, Ordering::Relaxed);
                    })
                });
                let _ = tx.send(out);
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start a render thread: {e}")))?
    };
    let report = |p: &Bound<'py, PyAny>| -> PyResult<()> {
        p.call1((
            shared.done.load(Ordering::Relaxed),
            shared.total.load(Ordering::Relaxed),
        ))
        .map(|_| ())
    };
    let mut failure: Option<PyErr> = None;
    let outcome = loop {
        if let Some(r) = wait(py, &rx, Some(POLL)) {
            break r;
        }
        let polled = py
            .check_signals()
            .and_then(|_| progress.as_ref().map_or(Ok(()), report));
        if let Err(e) = polled {
            shared.cancel.store(true, Ordering::SeqCst);
            if !e.is_instance_of::<PyKeyboardInterrupt>(py) {
                failure = Some(e);
            }
            break wait(py, &rx, None).expect("blocking wait returns a result");
        }
    };
    let _ = py.detach(|| worker.join());
    if let Some(e) = failure {
        return Err(e);
    }
    let out = convert(py, outcome)?;
    if let Some(p) = &progress {
        report(p)?;
    }
    let film = &out.film;
    let (h, w) = (film.height as usize, film.width as usize);
    let sums = PyArray1::from_slice(py, film.sums());
    let sums = match film.response {
        SensorResponse::Rgb => sums.reshape([h, w, 3])?.into_any(),
        SensorResponse::Monochrome { .. } => sums.reshape([h, w])?.into_any(),
    };
    let counts = PyArray1::from_slice(py, film.counts())
        .reshape([h, w])?
        .into_any();
    let s = out.stats;
    let stats = PyDict::new(py);
    stats.set_item("seconds", s.seconds)?;
    stats.set_item("setup_seconds", s.setup_seconds)?;
    stats.set_item("samples", s.samples)?;
    stats.set_item("rays", s.rays)?;
    stats.set_item("fsd_lobes", s.fsd_lobes)?;
    stats.set_item("invalid_samples", s.invalid_samples)?;
    stats.set_item("threads", s.threads)?;
    Ok((sums, counts, stats, out.interrupted))
}

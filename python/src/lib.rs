//! `manylight._native`: the Rust half of the Python package. The Python half
//! (`python/manylight/`) checks keywords, builds numpy arrays from the bytes returned here and
//! runs the distributed renders; every render goes through `manylight::session`, the code
//! `manylight render` runs, so the same settings and seed give the CLI's image.

use ::render::film::Image;
use ::render::integrator::params::Param;
use ::render::math::Rgb;
use ::render::scene::SceneDescription;
use manylight::session::{self, Plan, RenderRequest};
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

pyo3::create_exception!(
    manylight,
    Error,
    PyValueError,
    "A scene, parameter or image error; the message is the CLI's (`file:line:col: …`)."
);

/// The CLI's message of `e` (what `manylight` prints after `error: `).
fn error(e: anyhow::Error) -> PyErr {
    Error::new_err(format!("{e:#}"))
}

/// A loaded scene description (not yet compiled: every render builds it anew).
#[pyclass(frozen, module = "manylight")]
struct Scene {
    path: PathBuf,
    desc: SceneDescription,
}

#[pymethods]
impl Scene {
    /// What the scene contains, as `manylight info` prints it.
    fn info(&self) -> String {
        manylight::info::describe(&self.path, &self.desc)
    }

    /// The warnings loading produced (each one line, located).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.desc.warnings.clone()
    }

    /// The scene file's path.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The film size (width, height) the file gives.
    #[getter]
    fn size(&self) -> (u32, u32) {
        (self.desc.film.width, self.desc.film.height)
    }

    fn __repr__(&self) -> String {
        format!("manylight.Scene('{}')", self.path.display())
    }
}

/// Loads a Mitsuba XML scene; `defines` are `-D name=value` pairs.
#[pyfunction]
fn load_file(py: Python<'_>, path: PathBuf, defines: Vec<(String, String)>) -> PyResult<Scene> {
    let options = scene::LoadOptions { defines };
    let desc = py
        .detach(|| scene::load_file(&path, &options))
        .map_err(|e| error(e.into()))?;
    Ok(Scene { path, desc })
}

/// The integrator options `render` takes as keywords: (name, is a switch).
#[pyfunction]
fn integrator_options() -> Vec<(&'static str, bool)> {
    session::INTEGRATOR_OPTIONS.to_vec()
}

/// The integrators, (name, description).
#[pyfunction]
fn integrators() -> Vec<(&'static str, &'static str)> {
    manylight::integrators::INTEGRATORS
        .iter()
        .map(|i| (i.name, i.about))
        .collect()
}

/// Runs `f` on a worker thread with the GIL released, checking for signals (Ctrl-C) every
/// 100 ms: on one, sets `cancel` and returns the signal's exception once `f` has stopped.
fn interruptible<T: Send>(
    py: Python<'_>,
    cancel: &AtomicBool,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let mut interrupt: Option<PyErr> = None;
    let out = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = mpsc::channel();
            let worker = s.spawn(move || {
                let out = f();
                let _ = tx.send(());
                out
            });
            while let Err(mpsc::RecvTimeoutError::Timeout) =
                rx.recv_timeout(Duration::from_millis(100))
            {
                if interrupt.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    cancel.store(true, Ordering::SeqCst);
                    interrupt = Some(e);
                }
            }
            worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        })
    });
    match interrupt {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// A progress bar of 1000 steps on stderr, or a hidden one.
fn progress_bar(show: bool) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::with_draw_target(
        Some(1000),
        indicatif::ProgressDrawTarget::stderr(),
    );
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] [{wide_bar}] {percent:>3}% ETA {eta}",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    b
}

/// `render`'s arguments, a dict from the Python side; `options` are (property, value) pairs
/// whose origin is the CLI flag of the same name.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct Args {
    integrator: Option<String>,
    spp: Option<u32>,
    seed: u64,
    width: Option<u32>,
    height: Option<u32>,
    time: Option<f64>,
    passes: Option<String>,
    max_depth: Option<i32>,
    options: Vec<(String, String)>,
}

/// The session's request from `render`'s arguments.
fn request(args: Args) -> PyResult<RenderRequest> {
    if let Some(k) = &args.integrator
        && !manylight::integrators::is_known(k)
    {
        return Err(Error::new_err(format!(
            "unknown integrator '{k}' (supported: {})",
            manylight::integrators::names()
        )));
    }
    let overrides: Vec<Param> = args
        .options
        .iter()
        .map(|(name, value)| session::flag(name, value))
        .collect();
    Ok(RenderRequest {
        integrator: args.integrator,
        spp: args.spp,
        passes: args.passes,
        time: args.time,
        seed: args.seed,
        width: args.width,
        height: args.height,
        max_depth: args.max_depth,
        overrides,
    })
}

/// Prints the loader's and the planner's warnings, as the CLI does.
fn plan(scene: &Scene, request: &RenderRequest) -> PyResult<(SceneDescription, Plan)> {
    let mut desc = scene.desc.clone();
    for w in &desc.warnings {
        eprintln!("{w}");
    }
    let plan = session::prepare(&mut desc, &scene.path, request, &mut |w| eprintln!("{w}"))
        .map_err(error)?;
    Ok((desc, plan))
}

fn rgb_bytes(pixels: &[Rgb]) -> Vec<u8> {
    let mut out = Vec::with_capacity(pixels.len() * 12);
    for p in pixels {
        for c in [p.x, p.y, p.z] {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    out
}

fn f64_bytes(values: &[[f64; 3]]) -> Vec<u8> {
    let mut out = Vec::with_capacity(values.len() * 24);
    for v in values {
        for c in v {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    out
}

/// Renders `scene`; returns (pixels as little-endian float32 RGB rows, width, height, a dict of
/// what was done).
#[pyfunction(name = "render")]
fn render_image<'py>(
    py: Python<'py>,
    scene: &Scene,
    args: Args,
    progress: bool,
) -> PyResult<(
    Bound<'py, PyBytes>,
    u32,
    u32,
    Bound<'py, pyo3::types::PyDict>,
)> {
    let req = request(args)?;
    let (desc, plan) = plan(scene, &req)?;
    let cancel = AtomicBool::new(false);
    let bar = progress_bar(progress);
    let out = interruptible(py, &cancel, || {
        let built = ::render::scene::Scene::build(desc);
        let (out, _) = session::render(
            &plan,
            &built,
            &cancel,
            &|f| bar.set_position((f * 1000.0) as u64),
            &mut |_, _| {},
        );
        out
    })?;
    bar.finish_and_clear();
    if out.passes_done == 0 {
        return Err(PyKeyboardInterrupt::new_err(
            "interrupted before any pass was completed",
        ));
    }
    let info = pyo3::types::PyDict::new(py);
    info.set_item("integrator", &plan.kind)?;
    info.set_item("passes", out.passes_done)?;
    info.set_item("spp", out.spp_done)?;
    info.set_item("seconds", out.seconds)?;
    info.set_item("passes_requested", plan.size.passes)?;
    Ok((
        PyBytes::new(py, &rgb_bytes(&out.image.pixels)),
        plan.width,
        plan.height,
        info,
    ))
}

/// The render's plan without rendering: a dict with `integrator`, `passes` (None: unbounded,
/// by time), `pass_spp`, `width`, `height`.
#[pyfunction]
fn plan_render<'py>(
    py: Python<'py>,
    scene: &Scene,
    args: Args,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let req = request(args)?;
    let mut desc = scene.desc.clone();
    let plan = session::prepare(&mut desc, &scene.path, &req, &mut |_| {}).map_err(error)?;
    let d = pyo3::types::PyDict::new(py);
    d.set_item("integrator", &plan.kind)?;
    d.set_item("passes", plan.size.passes)?;
    d.set_item("pass_spp", plan.size.pass_spp)?;
    d.set_item("width", plan.width)?;
    d.set_item("height", plan.height)?;
    Ok(d)
}

/// Raw sums: (Σ L, Σ L², units counted, width, height, passes done, spp done).
type Sums<'py> = (
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    u64,
    u32,
    u32,
    Vec<u32>,
    u32,
);

/// Renders passes `pass_indices` (1-based) of the render the arguments describe and returns
/// their raw sums: (Σ L as little-endian float64 RGB, Σ L², units counted, width, height,
/// passes done, spp done).
#[pyfunction]
fn render_sums<'py>(
    py: Python<'py>,
    scene: &Scene,
    pass_indices: Vec<u32>,
    args: Args,
) -> PyResult<Sums<'py>> {
    let req = request(args)?;
    let mut desc = scene.desc.clone();
    let plan = session::prepare(&mut desc, &scene.path, &req, &mut |_| {}).map_err(error)?;
    let cancel = AtomicBool::new(false);
    let partial = interruptible(py, &cancel, || {
        let built = ::render::scene::Scene::build(desc);
        session::render_passes(&plan, &built, &pass_indices, &cancel, &|_| {})
    })?
    .map_err(error)?;
    let s = &partial.sums;
    Ok((
        PyBytes::new(py, &f64_bytes(s.sum())),
        PyBytes::new(py, &f64_bytes(s.sum_sq())),
        s.count,
        s.width,
        s.height,
        partial.passes,
        partial.spp_done,
    ))
}

fn image_from(bytes: &[u8], width: u32, height: u32) -> PyResult<Image> {
    let n = width as usize * height as usize;
    if bytes.len() != n * 12 {
        return Err(PyValueError::new_err(format!(
            "{} bytes is not a {width}×{height} float32 RGB image",
            bytes.len()
        )));
    }
    let mut image = Image::new(width, height);
    for (p, px) in bytes.chunks_exact(12).zip(image.pixels.iter_mut()) {
        let c = |i: usize| f32::from_le_bytes(p[4 * i..4 * i + 4].try_into().expect("4 bytes"));
        *px = Rgb::new(c(0), c(1), c(2));
    }
    Ok(image)
}

/// Writes float32 RGB pixels (EXR or PNG by the extension, as `manylight render` does).
#[pyfunction]
fn write_image(path: PathBuf, pixels: &[u8], width: u32, height: u32) -> PyResult<()> {
    let image = image_from(pixels, width, height)?;
    ::render::image_io::write_image(&path, &image).map_err(|e| error(e.into()))
}

/// Reads an image: (float32 RGB bytes, width, height).
#[pyfunction]
fn read_image(py: Python<'_>, path: PathBuf) -> PyResult<(Bound<'_, PyBytes>, u32, u32)> {
    let image = ::render::image_io::read_image(&path).map_err(|e| {
        error(anyhow::Error::from(e).context(format!("cannot read {}", path.display())))
    })?;
    Ok((
        PyBytes::new(py, &rgb_bytes(&image.pixels)),
        image.width,
        image.height,
    ))
}

/// Every metric of a test image against a reference (float32 RGB bytes of the same size), as
/// the JSON text of `manylight compare --json` (without the file names).
#[pyfunction]
#[pyo3(signature = (image, reference, width, height, ldr = false))]
fn compare(
    py: Python<'_>,
    image: &[u8],
    reference: &[u8],
    width: u32,
    height: u32,
    ldr: bool,
) -> PyResult<String> {
    let test = image_from(image, width, height)?;
    let reference = image_from(reference, width, height)?;
    let options = metrics::CompareOptions {
        flip_mode: if ldr {
            metrics::FlipMode::Ldr
        } else {
            metrics::FlipMode::Hdr
        },
        ..Default::default()
    };
    let c = py
        .detach(|| metrics::compare(&test, &reference, &options))
        .map_err(|e| Error::new_err(e.to_string()))?;
    serde_json::to_string(&c.metrics).map_err(|e| Error::new_err(e.to_string()))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add_class::<Scene>()?;
    m.add_function(wrap_pyfunction!(load_file, m)?)?;
    m.add_function(wrap_pyfunction!(integrator_options, m)?)?;
    m.add_function(wrap_pyfunction!(integrators, m)?)?;
    m.add_function(wrap_pyfunction!(render_image, m)?)?;
    m.add_function(wrap_pyfunction!(plan_render, m)?)?;
    m.add_function(wrap_pyfunction!(render_sums, m)?)?;
    m.add_function(wrap_pyfunction!(write_image, m)?)?;
    m.add_function(wrap_pyfunction!(read_image, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    Ok(())
}

//! `granular_gas._native`: the Python module's compiled part. The engine,
//! the run protocol, the renderer and the file formats are the library's
//! (`granular-gas`); this crate only converts: keywords to [`Params`],
//! library errors to Python exceptions, states to NumPy arrays. The Python
//! package (`python/granular_gas/`) re-exports it with its stubs.

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Instant;

use granular::experiment::checkpoint::CheckpointError;
use granular::experiment::files::{self, FileError};
use granular::experiment::gsd::{GsdFrameInfo, GsdWriter};
use granular::experiment::live_gas::LiveGas;
use granular::experiment::run::{Observer, RunError, RunState, Schedule};
use granular::physics::engine::EngineError;
use granular::physics::live::LiveParameter;
use granular::physics::params::{Equilibration, ParamError};
use granular::physics::{Params, Preset, Simulation};
use granular::picture::{self, ColorMode};
use granular::render::Gpu;
use granular::render::color::Palette;
use numpy::{PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

pyo3::create_exception!(
    _native,
    SimulationError,
    PyRuntimeError,
    "The engine stopped: runaway heating or inelastic collapse (the gas is left \
     where it stopped, and refuses to go on: build a new one or load a saved \
     one), or driving with delta >= 3/2 (no steady state; refused before any \
     event, so the gas goes on once delta is set below 3/2)."
);

/// Parameters a `Simulation` takes (the gas); `run` takes these and the
/// protocol's (`RUN_ONLY`).
const GAS_KEYWORDS: [&str; 15] = [
    "n",
    "nu",
    "r",
    "delta",
    "h_dr",
    "f_dr",
    "a",
    "m",
    "v_r",
    "v_floor",
    "t_c",
    "seed",
    "t0",
    "equilibration",
    "t_equil",
];
/// The protocol's parameters, `run` only.
const RUN_ONLY: [&str; 4] = ["t_end", "sample", "transient", "t_max"];

/// A `TypeError` for `value` given as keyword `name`.
fn wrong_type(name: &str, wanted: &str, value: &Bound<'_, PyAny>) -> PyErr {
    let got = value
        .get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string());
    PyTypeError::new_err(format!("{name} must be {wanted}, not {got}"))
}

/// A float keyword (an int is taken; a bool is not a number here).
fn float_of(name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if value.is_instance_of::<PyBool>() || value.is_instance_of::<PyString>() {
        return Err(wrong_type(name, "a number", value));
    }
    value
        .extract::<f64>()
        .map_err(|_| wrong_type(name, "a number", value))
}

/// An integer keyword within `[lo, hi]`; outside, a `ValueError` naming
/// the value and the range.
fn int_of(name: &str, value: &Bound<'_, PyAny>, lo: i128, hi: i128) -> PyResult<i128> {
    if value.is_instance_of::<PyBool>() {
        return Err(wrong_type(name, "an integer", value));
    }
    let v = value
        .extract::<i128>()
        .map_err(|_| wrong_type(name, "an integer", value))?;
    if v < lo || v > hi {
        return Err(PyValueError::new_err(format!(
            "{name} = {v} is outside the allowed range [{lo}, {hi}]"
        )));
    }
    Ok(v)
}

/// An optional float keyword (`None` keeps the default).
fn optional_float(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if value.is_none() {
        Ok(None)
    } else {
        float_of(name, value).map(Some)
    }
}

/// A parameter error as Python reads it: the keyword for the flag.
fn param_error(e: &ParamError) -> PyErr {
    let keyword = e.flag.trim_start_matches("--").replace('-', "_");
    let message = e
        .to_string()
        .replace(&format!("({})", e.flag), &format!("({keyword})"));
    PyValueError::new_err(message)
}

/// A library error as the Python exception a user expects.
fn run_error(e: RunError) -> PyErr {
    match e {
        RunError::Params(p) => param_error(&p),
        RunError::Init(i) => PyValueError::new_err(i.to_string()),
        other => SimulationError::new_err(other.to_string()),
    }
}

fn file_error(e: FileError) -> PyErr {
    match e {
        FileError::Io { path, source } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(format!("{}: {source}", path.display()))
        }
        FileError::Io { .. } | FileError::Unwritable { .. } => PyOSError::new_err(e.to_string()),
        other => PyValueError::new_err(other.to_string()),
    }
}

fn checkpoint_error(e: CheckpointError) -> PyErr {
    match e {
        CheckpointError::File(f) => file_error(f),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// The parameters of `preset` (or the defaults) with `seed` and the
/// keywords in `kwargs` set, every one checked as the command line checks
/// it. `allowed` are the keywords this call takes; `caller` names it in
/// messages.
fn params_from(
    caller: &str,
    preset: Option<&str>,
    seed: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
    allowed: &[&str],
) -> PyResult<Params> {
    let mut p = match preset {
        None => Params::default(),
        Some(name) => Preset::find(name)
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "preset = {name:?} is not a preset; presets: {}",
                    Preset::names().join(", ")
                ))
            })?
            .params(),
    };
    let mut given: Vec<(String, Bound<'_, PyAny>)> = Vec::new();
    if let Some(s) = seed {
        given.push(("seed".into(), s.clone()));
    }
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            given.push((k.extract::<String>()?, v));
        }
    }
    for (name, value) in &given {
        let name = name.as_str();
        if !allowed.contains(&name) {
            let hint = if RUN_ONLY.contains(&name) {
                " (a Simulation runs as far as advance() takes it; t_end, sample, transient \
                 and t_max belong to granular_gas.run)"
                    .to_string()
            } else {
                format!("; it takes preset, {}", allowed.join(", "))
            };
            return Err(PyTypeError::new_err(format!(
                "{caller}() got an unexpected keyword argument '{name}'{hint}"
            )));
        }
        match name {
            "n" => {
                let n = int_of(name, value, i128::MIN, i128::MAX)?;
                match usize::try_from(n) {
                    // its range is checked with the others below
                    Ok(n) => p.n = n,
                    Err(_) => {
                        // the range the command line states, with the value given
                        let mut e = Params { n: 0, ..p.clone() }
                            .validate()
                            .expect_err("0 disks are refused");
                        e.value = n.to_string();
                        return Err(param_error(&e));
                    }
                }
            }
            "seed" => p.seed = int_of(name, value, 0, u64::MAX as i128)? as u64,
            "nu" => p.nu = float_of(name, value)?,
            "r" => p.r = float_of(name, value)?,
            "delta" => p.delta = float_of(name, value)?,
            "h_dr" => p.h_dr = float_of(name, value)?,
            "f_dr" => p.f_dr = float_of(name, value)?,
            "a" => p.a = float_of(name, value)?,
            "m" => p.m = float_of(name, value)?,
            "v_r" => p.v_r = float_of(name, value)?,
            "v_floor" => p.v_floor = float_of(name, value)?,
            "t_c" => p.t_c = float_of(name, value)?,
            "t0" => p.t0 = optional_float(name, value)?,
            "t_equil" => p.t_equil = optional_float(name, value)?,
            "t_end" => p.t_end = float_of(name, value)?,
            "sample" => p.sample = optional_float(name, value)?,
            "transient" => p.transient = optional_float(name, value)?,
            "t_max" => p.t_max = optional_float(name, value)?,
            "equilibration" => {
                p.equilibration = if value.is_none() {
                    None
                } else {
                    let s = value
                        .extract::<String>()
                        .map_err(|_| wrong_type(name, "a string or None", value))?;
                    Some(match s.as_str() {
                        "events" => Equilibration::Events,
                        "monte-carlo" | "monte_carlo" => Equilibration::MonteCarlo,
                        _ => {
                            return Err(PyValueError::new_err(format!(
                                "equilibration = {s:?} is not one of \"events\", \"monte-carlo\""
                            )));
                        }
                    })
                }
            }
            _ => unreachable!("every allowed keyword is matched"),
        }
    }
    p.validate().map_err(|e| param_error(&e))?;
    Ok(p)
}

/// The headless GPU, made once per process (a device takes a while on the
/// software adapter).
fn gpu() -> PyResult<&'static Gpu> {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    GPU.get_or_init(|| Gpu::headless().map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| PyRuntimeError::new_err(format!("no GPU adapter for snapshots: {e}")))
}

/// The wall-clock length of one slice of `advance` between two looks at
/// Ctrl-C, s.
const SLICE_WALL_S: f64 = 0.05;

/// A two-dimensional granular gas of inelastic hard disks with
/// multiplicative driving (Cafiero, Luding and Herrmann, PRL 84, 6014
/// (2000)), simulated event by event.
///
/// Built like a run of the command line: a lattice (or Monte Carlo) start,
/// elastic equilibration, then dissipation and driving switched on at
/// time 0. Same preset, parameters and seed: the same gas, bit for bit, as
/// `granular-gas run`.
///
/// Units: lengths m, times s, speeds m/s, masses kg; temperatures in the
/// paper's units T = E / (N m v_r^2).
#[pyclass(module = "granular_gas", name = "Simulation")]
struct PySimulation {
    gas: LiveGas,
    /// The length of the next slice of `advance`, s of simulated time.
    slice: f64,
    /// Why the engine stopped, once it has (runaway heating, collapse): the
    /// gas is then no longer one a run makes, and goes no further.
    stopped: Option<String>,
}

impl PySimulation {
    fn new_from(gas: LiveGas) -> Self {
        let p = gas.params();
        PySimulation {
            slice: if p.h_dr > 0.0 { 1.0 / p.f_dr } else { 1e-3 },
            gas,
            stopped: None,
        }
    }

    fn sim(&self) -> &Simulation {
        self.gas.simulation()
    }

    /// Advances to `t` in slices of about [`SLICE_WALL_S`] of wall time,
    /// the GIL released in each; between slices Ctrl-C is looked at, and a
    /// KeyboardInterrupt leaves the gas valid at the end of the last slice.
    fn advance_to(&mut self, py: Python<'_>, t: f64) -> PyResult<()> {
        self.refuse_if_stopped()?;
        while self.gas.time() < t {
            let to = (self.gas.time() + self.slice).min(t);
            let gas = &mut self.gas;
            let clock = Instant::now();
            match py.detach(|| gas.advance_to(to)) {
                Ok(()) => {}
                // refused before any event: the gas is as it was
                Err(e @ RunError::Engine(EngineError::UnstableDriving { .. })) => {
                    return Err(run_error(e));
                }
                Err(e) => {
                    self.stopped = Some(e.to_string());
                    return Err(run_error(e));
                }
            }
            let wall = clock.elapsed().as_secs_f64();
            // the next slice aimed at SLICE_WALL_S, changing by at most 4x
            let scale = (SLICE_WALL_S / wall.max(1e-9)).clamp(0.25, 4.0);
            self.slice = (self.slice * scale).max(1e-12);
            py.check_signals()?;
        }
        Ok(())
    }

    /// A gas the engine stopped goes no further (nor is it saved).
    fn refuse_if_stopped(&self) -> PyResult<()> {
        match &self.stopped {
            Some(why) => Err(SimulationError::new_err(format!(
                "this gas stopped ({why}); build a new Simulation or load a saved one"
            ))),
            None => Ok(()),
        }
    }
}

fn check_time(name: &str, t: f64) -> PyResult<()> {
    if !t.is_finite() {
        return Err(PyValueError::new_err(format!(
            "{name} = {t} is not a finite time (s)"
        )));
    }
    Ok(())
}

#[pymethods]
impl PySimulation {
    /// Simulation(preset=None, seed=None, **params)
    ///
    /// preset: a preset's name ("fig1a", "fig3", ...; granular_gas.presets()),
    /// None for the defaults (the paper's N = 1089 gas, homogeneous driving).
    /// params: n, nu, r, delta, h_dr (1/s), f_dr (1/s), a (m), m (kg),
    /// v_r (m/s), v_floor (m/s), t_c (s), seed, t0, equilibration
    /// ("events" | "monte-carlo"), t_equil (s), checked as the command
    /// line checks them: ValueError names a bad value and its range,
    /// TypeError a wrong type or an unknown keyword.
    #[new]
    #[pyo3(signature = (preset=None, seed=None, **params))]
    fn py_new(
        py: Python<'_>,
        preset: Option<&str>,
        seed: Option<&Bound<'_, PyAny>>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let p = params_from("Simulation", preset, seed, params, &GAS_KEYWORDS)?;
        let gas = py.detach(|| LiveGas::new(&p)).map_err(run_error)?;
        Ok(Self::new_from(gas))
    }

    /// Advances the gas by dt seconds of simulated time (dt >= 0). The GIL
    /// is released while the engine runs; Ctrl-C stops it within about
    /// 50 ms of wall time and leaves a valid gas.
    fn advance(&mut self, py: Python<'_>, dt: f64) -> PyResult<()> {
        check_time("dt", dt)?;
        if dt < 0.0 {
            return Err(PyValueError::new_err(format!(
                "dt = {dt} is outside the allowed range [0, inf) s"
            )));
        }
        let t = self.gas.time() + dt;
        self.advance_to(py, t)
    }

    /// Advances the gas to time t, s after switch-on (t >= time).
    fn run_until(&mut self, py: Python<'_>, t: f64) -> PyResult<()> {
        check_time("t", t)?;
        if t < self.gas.time() {
            return Err(PyValueError::new_err(format!(
                "t = {t} is before the gas's time {} s: a gas runs forward only",
                self.gas.time()
            )));
        }
        self.advance_to(py, t)
    }

    /// Changes live parameters as the window's sliders do (r, delta, h_dr),
    /// from the next collision or kick on. Each value is checked against
    /// its range first; on a refusal (ValueError) nothing is changed.
    #[pyo3(signature = (**values))]
    fn set(&mut self, values: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let mut changes = Vec::new();
        for (k, v) in values.into_iter().flat_map(|d| d.iter()) {
            let name: String = k.extract()?;
            let live = LiveParameter::find(&name).ok_or_else(|| {
                PyTypeError::new_err(format!(
                    "set() got an unexpected keyword argument '{name}'; live parameters: {}",
                    LiveParameter::names().join(", ")
                ))
            })?;
            let value = float_of(&name, &v)?;
            live.check(value).map_err(|e| param_error(&e))?;
            changes.push((live.field, value));
        }
        for (field, value) in changes {
            self.gas.set(field, value).map_err(|e| param_error(&e))?;
        }
        Ok(())
    }

    /// Positions at the present, (N, 2) float64, m, wrapped into [0, L),
    /// in disk-identity order (a fresh array each time).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.sim().len();
        // SAFETY: every element is written before the array is handed out.
        let array = unsafe { PyArray2::<f64>::new(py, [n, 2], false) };
        let out = unsafe { array.as_slice_mut() }.expect("a new array is contiguous");
        self.sim().write_positions(out);
        array
    }

    /// Velocities, (N, 2) float64, m/s, in disk-identity order.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.sim().len();
        // SAFETY: every element is written before the array is handed out.
        let array = unsafe { PyArray2::<f64>::new(py, [n, 2], false) };
        let out = unsafe { array.as_slice_mut() }.expect("a new array is contiguous");
        self.sim().write_velocities(out);
        array
    }

    /// Simulated time since switch-on, s.
    #[getter]
    fn time(&self) -> f64 {
        self.gas.time()
    }

    /// Temperature T = E / (N m v_r^2), paper's units, summed afresh.
    #[getter]
    fn temperature(&self) -> f64 {
        self.sim().temperature()
    }

    /// The mean-field steady temperature T_mf of Eq. (4) for the parameters
    /// in force, paper's units; None where none exists (no driving, or
    /// delta >= 3/2).
    #[getter]
    fn t_mf(&self) -> Option<f64> {
        self.gas.t_mf()
    }

    /// Collisions since switch-on.
    #[getter]
    fn collisions(&self) -> u64 {
        self.gas.collisions()
    }

    /// Number of disks N.
    #[getter]
    fn n(&self) -> usize {
        self.sim().len()
    }

    /// Disk diameter 2a, m.
    #[getter]
    fn diameter(&self) -> f64 {
        2.0 * self.sim().geometry().radius
    }

    /// The periodic box as freud and HOOMD take it: {"Lx": L, "Ly": L,
    /// "Lz": 0, "xy": 0, "xz": 0, "yz": 0, "dimensions": 2}, m. (freud
    /// centres its box on the origin: freud.box.Box.from_box(sim.box).wrap(
    /// sim.positions) gives its coordinates.)
    #[getter(r#box)]
    fn box_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = self.sim().geometry().side;
        let d = PyDict::new(py);
        d.set_item("Lx", l)?;
        d.set_item("Ly", l)?;
        d.set_item("Lz", 0.0)?;
        d.set_item("xy", 0.0)?;
        d.set_item("xz", 0.0)?;
        d.set_item("yz", 0.0)?;
        d.set_item("dimensions", 2)?;
        Ok(d)
    }

    /// The parameters in force (live changes included), as a dict of the
    /// keywords `Simulation` takes.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let p = self.gas.params();
        let json = serde_json::to_string(p).expect("parameters serialise");
        let d = py.import("json")?.call_method1("loads", (json,))?;
        for key in RUN_ONLY {
            d.del_item(key)?;
        }
        Ok(d)
    }

    /// A picture of the gas, (size, size, 3) uint8, rows from the top: the
    /// pixels `granular-gas snapshot` writes for the same gas. color:
    /// "uniform" (dark disks on white, like the paper's Fig. 1), "speed"
    /// (|v| over the rms speed) or "order" (local hexatic order q6: the
    /// crystalline clusters); palette: "paper" or "projector". With path,
    /// also writes the PNG (atomically).
    #[pyo3(signature = (color="uniform", size=1024, palette="paper", path=None))]
    fn snapshot<'py>(
        &self,
        py: Python<'py>,
        color: &str,
        size: u32,
        palette: &str,
        path: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let mode = match color {
            "uniform" => ColorMode::Uniform,
            "speed" => ColorMode::Speed,
            "order" | "structure" => ColorMode::Structure,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "color = {color:?} is not one of \"uniform\", \"speed\", \"order\""
                )));
            }
        };
        let palette = match palette {
            "paper" => Palette::PAPER,
            "projector" => Palette::PROJECTOR,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "palette = {palette:?} is not one of \"paper\", \"projector\""
                )));
            }
        };
        const MAX_SIZE: u32 = 16384;
        if !(16..=MAX_SIZE).contains(&size) {
            return Err(PyValueError::new_err(format!(
                "size = {size} is outside the allowed range [16, {MAX_SIZE}] pixels"
            )));
        }
        if let Some(p) = &path {
            files::check_writable(p).map_err(file_error)?;
        }
        let gpu = gpu()?;
        let state = self.sim().state();
        let caption = picture::caption(self.gas.params(), self.gas.time());
        let image = py
            .detach(|| picture::snapshot(gpu, &state, mode, &palette, size, &caption))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        if let Some(p) = &path {
            files::write_png(p, &image.clone().into()).map_err(file_error)?;
        }
        let (w, h) = image.dimensions();
        let rgb: Vec<u8> = image
            .pixels()
            .flat_map(|px| [px.0[0], px.0[1], px.0[2]])
            .collect();
        let array = numpy::PyArray1::from_vec(py, rgb);
        array.reshape([h as usize, w as usize, 3])
    }

    /// Writes the gas to path (the checkpoint container: versioned,
    /// checksummed, atomic). Simulation.load(path) continues it bit for bit.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.refuse_if_stopped()?;
        files::check_writable(&path).map_err(file_error)?;
        self.gas.save(&path).map_err(checkpoint_error)
    }

    /// The gas saved by Simulation.save, or the gas of a checkpoint written
    /// by `granular-gas run --checkpoint`, checked before it is used
    /// (ValueError names the rule a damaged or forged file breaks).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let gas = py
            .detach(|| LiveGas::load(&path))
            .map_err(checkpoint_error)?;
        Ok(Self::new_from(gas))
    }

    /// Writes the present state as the CSV of `granular-gas run --dump`
    /// (box, radius, time; x, y, vx, vy per disk), which `granular-gas
    /// snapshot --from` draws.
    fn write_dump(&self, path: PathBuf) -> PyResult<()> {
        files::check_writable(&path).map_err(file_error)?;
        files::write_dump(&path, &self.sim().state()).map_err(file_error)
    }

    /// Advances the gas to t_end, s, writing a GSD frame (HOOMD-blue's
    /// schema, read by gsd, OVITO, freud) now and every `every` seconds
    /// after, up to t_end. The file appears complete at the end (frames go
    /// to PATH.part first); on an error or Ctrl-C no PATH is written and
    /// the gas stays valid where it stopped. Returns the number of frames.
    fn write_gsd(
        &mut self,
        py: Python<'_>,
        path: PathBuf,
        every: f64,
        t_end: f64,
    ) -> PyResult<u64> {
        check_time("every", every)?;
        check_time("t_end", t_end)?;
        let t0 = self.gas.time();
        if every <= 0.0 {
            return Err(PyValueError::new_err(format!(
                "every = {every} is outside the allowed range (0, inf) s"
            )));
        }
        if t_end < t0 {
            return Err(PyValueError::new_err(format!(
                "t_end = {t_end} is before the gas's time {t0} s"
            )));
        }
        let frames = ((t_end - t0) / every * (1.0 + 1e-12)).floor() + 1.0;
        const MAX_FRAMES: f64 = 1e7;
        if frames > MAX_FRAMES {
            return Err(PyValueError::new_err(format!(
                "every = {every} s makes {frames:e} frames from {t0} to {t_end} s; \
                 the most is {MAX_FRAMES:e}"
            )));
        }
        files::check_writable(&path).map_err(file_error)?;
        let application = format!("granular-gas {}", env!("CARGO_PKG_VERSION"));
        let mut writer =
            GsdWriter::create(&path, &application, self.gas.params().m).map_err(file_error)?;
        let written = (|| -> PyResult<()> {
            for k in 0..frames as u64 {
                let t = (t0 + k as f64 * every).min(t_end);
                self.advance_to(py, t)?;
                let sim = self.gas.simulation();
                let info = GsdFrameInfo {
                    collisions: self.gas.collisions(),
                    temperature: sim.temperature(),
                    kinetic_energy: sim.kinetic_energy(),
                };
                writer.write_frame(&sim.state(), info).map_err(file_error)?;
            }
            self.advance_to(py, t_end)
        })();
        match written {
            Ok(()) => {
                let n = writer.frames();
                writer.finish().map_err(file_error)?;
                Ok(n)
            }
            Err(e) => {
                writer.abandon();
                Err(e)
            }
        }
    }

    fn __repr__(&self) -> String {
        let p = self.gas.params();
        format!(
            "Simulation(n={}, nu={}, r={}, delta={}, h_dr={}, f_dr={}, seed={}; time={} s, \
             T={:.6e})",
            p.n,
            p.nu,
            p.r,
            p.delta,
            p.h_dr,
            p.f_dr,
            p.seed,
            self.gas.time(),
            self.sim().temperature()
        )
    }
}

/// An observer of a run that looks at Ctrl-C after every sample.
struct Interrupt {
    interval: f64,
    pending: Option<PyErr>,
}

impl Observer<Simulation> for Interrupt {
    fn schedule(&self) -> Schedule {
        Schedule::AfterSamples(self.interval)
    }

    fn observe(&mut self, _run: &mut RunState, _wall_s: f64) -> Result<(), RunError> {
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => Ok(()),
            Err(e) => {
                self.pending = Some(e);
                Err(RunError::Output("interrupted".into()))
            }
        }
    }
}

/// run(preset=None, seed=None, **params) -> dict
///
/// One run under the paper's protocol, as `granular-gas run --json`:
/// equilibration, switch-on, samples, transient, steady-state window (and,
/// with t_max, the extension until the window passes its stationarity
/// test). Returns the report as a dict: the window's averages (T, T/T_mf,
/// kurtosis, collision frequency, ...) and the steady-state evidence
/// (transient, drift test, stationary or not). Takes every keyword of
/// Simulation and t_end, sample, transient, t_max (s). The GIL is released
/// while it runs; Ctrl-C stops it after the current sample.
#[pyfunction]
#[pyo3(signature = (preset=None, seed=None, **params))]
fn run<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    seed: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let allowed: Vec<&str> = GAS_KEYWORDS.iter().chain(&RUN_ONLY).copied().collect();
    let p = params_from("run", preset, seed, params, &allowed)?;
    let mut interrupt = Interrupt {
        interval: p.sample_interval(),
        pending: None,
    };
    let result = py.detach(|| -> Result<_, RunError> {
        let mut state = RunState::start(&p, &mut |_| {})?;
        state.drive(&mut [&mut interrupt], &mut |_| {})?;
        Ok(state.finish())
    });
    if let Some(e) = interrupt.pending.take() {
        return Err(e);
    }
    let out = result.map_err(run_error)?;
    let json = serde_json::to_string(&out.report).expect("a report serialises");
    py.import("json")?.call_method1("loads", (json,))
}

/// presets() -> list[str]: the names of the presets.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    Preset::names()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimulation>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

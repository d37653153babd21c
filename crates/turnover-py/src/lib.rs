//! `turnover._core`: the thin PyO3 binding of turnover-core. It converts between Python objects
//! and the engine's types and maps every engine error to a typed Python exception; it holds no
//! physics and no workflow.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use turnover_core::domain::Domain;
use turnover_core::params::{Geometry, ModelParams};
use turnover_core::{checkpoint, lifecycle, Cell, Config, Simulation};

create_exception!(
    _core,
    ConfigError,
    PyValueError,
    "A configuration value is missing, unknown, of the wrong type or out of range."
);
create_exception!(
    _core,
    CheckpointError,
    PyValueError,
    "A checkpoint is truncated, corrupted, of another schema version or not a checkpoint."
);
create_exception!(
    _core,
    SimulationError,
    PyRuntimeError,
    "The simulation cannot continue; the message names the step and the cell."
);

/// Run engine code; a Rust panic (a bug) comes back as Err(message) instead of crossing into
/// Python as a PanicException.
fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, PyErr> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        SimulationError::new_err(format!("internal error in the turnover engine (a bug, please report it): {msg}"))
    })
}

/// `catch_panic` for code that returns a PyResult itself.
fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_panic(f)?
}

fn config_error(e: turnover_core::ConfigError) -> PyErr {
    ConfigError::new_err(e.to_string())
}

/// Python object -> TOML value, strictly by type (a bool is never a number, a string never a bool).
fn to_toml(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let v: i64 =
            obj.extract().map_err(|_| ConfigError::new_err(format!("{path}: integer {obj} is out of range")))?;
        return Ok(toml::Value::Integer(v));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String =
                k.extract().map_err(|_| ConfigError::new_err(format!("{path}: key {k} is not a string")))?;
            let sub = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
            if v.is_none() {
                continue; // None = not given, take the default
            }
            table.insert(key, to_toml(&v, &sub)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items: PyResult<Vec<_>> =
            obj.try_iter()?.enumerate().map(|(k, v)| to_toml(&v?, &format!("{path}[{k}]"))).collect();
        return Ok(toml::Value::Array(items?));
    }
    // numpy scalars and other number-likes
    if obj.hasattr("__index__")? {
        return Ok(toml::Value::Integer(obj.call_method0("__index__")?.extract()?));
    }
    if obj.hasattr("__float__")? {
        return Ok(toml::Value::Float(obj.call_method0("__float__")?.extract()?));
    }
    if obj.hasattr("tolist")? {
        return to_toml(&obj.call_method0("tolist")?, path);
    }
    let type_name = obj.get_type().name()?;
    Err(ConfigError::new_err(format!("{path}: a value of type {type_name} is not allowed in a config")))
}

fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Array(a) => {
            let items: PyResult<Vec<_>> = a.iter().map(|x| from_toml(py, x)).collect();
            PyList::new(py, items?)?.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, from_toml(py, x)?)?;
            }
            d.into_any()
        }
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
    })
}

fn parse_config(obj: &Bound<'_, PyAny>) -> PyResult<Config> {
    Config::from_value(to_toml(obj, "")?).map_err(config_error)
}

#[pyfunction]
fn default_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let mut v = Config::default().to_value();
    if let toml::Value::Table(t) = &mut v {
        t.remove("clones");
    }
    from_toml(py, &v)
}

#[pyfunction]
fn resolve_config<'py>(py: Python<'py>, data: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    from_toml(py, &parse_config(data)?.to_value())
}

#[pyfunction]
fn parse_config_toml<'py>(py: Python<'py>, text: &str, source: &str) -> PyResult<Bound<'py, PyAny>> {
    let cfg = Config::from_toml(text, source).map_err(config_error)?;
    from_toml(py, &cfg.to_value())
}

/// The resolved cell parameters of each clone (its own values, `[model]`'s otherwise), in the
/// order of `clones`, each with `passive` (`CellParams::is_passive`).
#[pyfunction]
fn clone_parameters<'py>(py: Python<'py>, data: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let params = parse_config(data)?.clone_params();
    let mut value = toml::Value::try_from(&params).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if let toml::Value::Array(tables) = &mut value {
        for (table, p) in tables.iter_mut().zip(&params) {
            if let toml::Value::Table(t) = table {
                t.insert("passive".into(), toml::Value::Boolean(p.is_passive()));
            }
        }
    }
    from_toml(py, &value)
}

#[pyfunction]
fn config_to_toml(data: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(parse_config(data)?.to_toml())
}

/// S(E, g_deg): degradation scale of a dead cell, docs/model.md, Degradation (the paper's Eq. (3) corrected); E may be +-inf.
#[pyfunction]
#[pyo3(signature = (e, g))]
fn degradation_scale(e: f64, g: f64) -> f64 {
    lifecycle::degradation_scale(e, g)
}

/// k_deg(E): effective degradation rate, docs/model.md, Degradation (the paper's Eq. (4) corrected); +inf for E = +inf.
/// Omitted parameters take the engine's defaults (`ModelParams::default()`).
#[pyfunction]
#[pyo3(signature = (e, degradation_time = None, threshold = None))]
fn degradation_rate(e: f64, degradation_time: Option<f64>, threshold: Option<f64>) -> f64 {
    let m = ModelParams::default();
    lifecycle::degradation_rate(
        e,
        degradation_time.unwrap_or(m.degradation_time),
        threshold.unwrap_or(m.effective_removal_threshold),
    )
}

/// G(F) = 1/2 (1 - erf(lambda (F/F_stall - 1))), paper Eq. (2), docs/model.md, Growth.
#[pyfunction]
#[pyo3(signature = (force, stall_force = None, steepness = None))]
fn growth_regulation(force: f64, stall_force: Option<f64>, steepness: Option<f64>) -> f64 {
    let m = ModelParams::default();
    lifecycle::growth_regulation(force, stall_force.unwrap_or(m.stall_force), steepness.unwrap_or(m.growth_steepness))
}

/// w(g) = w0 + (1 - w0) g: node weight (softness factor), docs/model.md, Contact force.
#[pyfunction]
#[pyo3(signature = (g, weight_at_birth = None))]
fn node_weight(g: f64, weight_at_birth: Option<f64>) -> f64 {
    lifecycle::node_weight(g, weight_at_birth.unwrap_or(ModelParams::default().node_weight_at_birth))
}

/// The domain of a config (docs/model.md, Parameters: `[geometry]`), so that Python never
/// re-derives dimension, measure, periodicity or wrapping from the geometry's fields.
#[pyclass(module = "turnover._core", name = "Domain", frozen)]
struct PyDomain {
    geometry: Geometry,
    domain: Domain,
}

#[pymethods]
impl PyDomain {
    #[new]
    fn new(config: &Bound<'_, PyAny>) -> PyResult<Self> {
        let geometry = parse_config(config)?.geometry;
        Ok(PyDomain { geometry, domain: Domain::from_geometry(&geometry) })
    }

    /// "periodic-1d", "periodic-2d" or "disk".
    #[getter]
    fn kind(&self) -> &'static str {
        self.geometry.kind()
    }

    /// D: 1 for the ring, 2 for the box and the disk.
    #[getter]
    fn dimension(&self) -> usize {
        if self.domain.is_1d() {
            1
        } else {
            2
        }
    }

    /// A: the ring's length (1D), the box's area, or the disk's area pi R_c^2.
    #[getter]
    fn measure(&self) -> f64 {
        self.domain.measure()
    }

    /// Period of each axis (0.0 = not periodic).
    #[getter]
    fn periods(&self) -> (f64, f64) {
        let p = self.domain.periods();
        (p[0], p[1])
    }

    /// Whether each axis is periodic.
    #[getter]
    fn periodic(&self) -> (bool, bool) {
        let p = self.domain.periods();
        (p[0] > 0.0, p[1] > 0.0)
    }

    /// R_c of the disk's wall; None for the periodic kinds.
    #[getter]
    fn wall_radius(&self) -> Option<f64> {
        match self.geometry {
            Geometry::Disk { radius } => Some(radius),
            _ => None,
        }
    }

    /// Positions (..., 2) mapped into the primary box, as the engine wraps them (identity in the disk).
    fn wrap<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let x = positions.as_array();
        if x.ncols() != 2 {
            return Err(PyValueError::new_err(format!("positions: shape {:?}, expected (n, 2)", x.shape())));
        }
        let out = Array2::from_shape_fn((x.nrows(), 2), |(i, a)| self.domain.wrap([x[[i, 0]], x[[i, 1]]])[a]);
        Ok(out.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        match self.geometry {
            Geometry::Periodic1d { length } => format!("Domain(periodic-1d, length {length})"),
            Geometry::Periodic2d { size } => format!("Domain(periodic-2d, {} x {})", size[0], size[1]),
            Geometry::Disk { radius } => format!("Domain(disk, radius {radius})"),
        }
    }
}

/// One simulation: the Rust `Simulation` behind a Python handle.
#[pyclass(module = "turnover._core")]
struct Engine {
    sim: Simulation,
    /// Set when an internal error interrupted a step: the state may be inconsistent.
    poisoned: bool,
}

impl Engine {
    fn wrap(sim: Simulation) -> Self {
        Engine { sim, poisoned: false }
    }

    /// The simulation, unless an internal error left it inconsistent.
    fn live(&mut self) -> PyResult<&mut Simulation> {
        if self.poisoned {
            return Err(SimulationError::new_err(
                "this simulation stopped after an internal error; restart it from its last checkpoint",
            ));
        }
        Ok(&mut self.sim)
    }

    /// Run `f` on the simulation; a panic poisons it.
    fn run<T>(&mut self, f: impl FnOnce(&mut Simulation) -> PyResult<T>) -> PyResult<T> {
        let sim = self.live()?;
        catch_panic(|| f(sim)).unwrap_or_else(|panic| {
            self.poisoned = true;
            Err(panic)
        })
    }
}

fn column<'py, T: numpy::Element + Copy>(cells: &Bound<'py, PyDict>, key: &str, n: Option<usize>) -> PyResult<Vec<T>> {
    let obj = cells.get_item(key)?.ok_or_else(|| ConfigError::new_err(format!("cells: missing array `{key}`")))?;
    let arr: PyReadonlyArray1<T> = obj.extract().map_err(|_| {
        ConfigError::new_err(format!("cells.{key}: expected a 1-d array of {}", std::any::type_name::<T>()))
    })?;
    let v = arr.as_array().to_vec();
    if let Some(n) = n {
        if v.len() != n {
            return Err(ConfigError::new_err(format!(
                "cells.{key}: has length {}, but `center` has {n} rows",
                v.len()
            )));
        }
    }
    Ok(v)
}

#[pymethods]
impl Engine {
    #[new]
    fn new(config: &Bound<'_, PyAny>, seed: u64) -> PyResult<Self> {
        let cfg = parse_config(config)?;
        guarded(|| Ok(Engine::wrap(Simulation::new(cfg, seed).map_err(config_error)?)))
    }

    #[staticmethod]
    fn from_state(config: &Bound<'_, PyAny>, seed: u64, time: f64, cells: &Bound<'_, PyDict>) -> PyResult<Self> {
        let cfg = parse_config(config)?;
        let center_obj =
            cells.get_item("center")?.ok_or_else(|| ConfigError::new_err("cells: missing array `center`"))?;
        let center: PyReadonlyArray2<f64> =
            center_obj.extract().map_err(|_| ConfigError::new_err("cells.center: expected an (n, 2) float64 array"))?;
        let center = center.as_array();
        if center.ncols() != 2 {
            return Err(ConfigError::new_err(format!("cells.center: has shape {:?}, expected (n, 2)", center.shape())));
        }
        let n = Some(center.nrows());
        let id: Vec<i64> = column(cells, "id", n)?;
        let clone: Vec<i64> = column(cells, "clone", n)?;
        let parent: Vec<i64> = column(cells, "parent", n)?;
        let angle: Vec<f64> = column(cells, "angle", n)?;
        let separation: Vec<f64> = column(cells, "separation", n)?;
        let growth: Vec<f64> = column(cells, "growth_progress", n)?;
        let alive: Vec<bool> = column(cells, "alive", n)?;
        let death: Vec<f64> = column(cells, "death_time", n)?;
        // omitted: NaN, which the engine replaces by a uniform random polarity
        let polarity: Vec<f64> =
            if cells.contains("polarity")? { column(cells, "polarity", n)? } else { vec![f64::NAN; center.nrows()] };
        let mut list = Vec::with_capacity(center.nrows());
        for k in 0..center.nrows() {
            if id[k] < 0 {
                return Err(ConfigError::new_err(format!("cells.id[{k}]: {} must be >= 0", id[k])));
            }
            if clone[k] < 0 {
                return Err(ConfigError::new_err(format!("cells.clone[{k}]: {} must be >= 0", clone[k])));
            }
            list.push(Cell {
                id: id[k] as u64,
                parent: parent[k],
                clone: clone[k].min(u32::MAX as i64) as u32,
                center: [center[[k, 0]], center[[k, 1]]],
                angle: angle[k],
                separation: separation[k],
                growth_progress: growth[k],
                growth_rate: 0.0,
                alive: alive[k],
                death_time: death[k],
                scheduled_death: 0.0,
                polarity: polarity[k],
            });
        }
        guarded(|| {
            let sim = Simulation::from_cells(cfg, seed, time, list)
                .map_err(|e| ConfigError::new_err(format!("cells.{}: {}", e.field, e.message)))?;
            Ok(Engine::wrap(sim))
        })
    }

    #[staticmethod]
    fn from_checkpoint(data: &[u8]) -> PyResult<Self> {
        guarded(|| Ok(Engine::wrap(checkpoint::decode(data).map_err(|e| CheckpointError::new_err(e.to_string()))?)))
    }

    fn checkpoint<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &checkpoint::encode(&self.sim))
    }

    fn advance(&mut self, py: Python<'_>, steps: u64) -> PyResult<()> {
        let advance = |sim: &mut Simulation| sim.advance(steps).map_err(|e| SimulationError::new_err(e.to_string()));
        self.run(|sim| py.detach(|| advance(sim)))
    }

    /// Change the worker-thread count (results do not depend on it).
    fn set_threads(&mut self, threads: usize) -> PyResult<()> {
        self.run(|sim| sim.set_threads(threads).map_err(config_error))
    }

    fn steps_until(&self, time: f64) -> u64 {
        self.sim.steps_until(time)
    }

    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    #[getter]
    fn step(&self) -> u64 {
        self.sim.step_count()
    }

    #[getter]
    fn seed(&self) -> u64 {
        self.sim.seed()
    }

    #[getter]
    fn cell_count(&self) -> usize {
        self.sim.cells().len()
    }

    #[getter]
    fn dt(&self) -> f64 {
        self.sim.config().dt
    }

    /// Neighbour-list builds so far (a performance diagnostic).
    #[getter]
    fn neighbor_builds(&self) -> u64 {
        self.sim.neighbor_builds()
    }

    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_toml(py, &self.sim.config().to_value())
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.sim.cells();
        let n = c.len();
        let one_d = self.sim.domain().is_1d();
        let d = PyDict::new(py);
        d.set_item("time", self.sim.time())?;
        d.set_item("id", c.id.iter().map(|&v| v as i64).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("clone", c.clone.iter().map(|&v| v as i64).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("parent", c.parent.clone().into_pyarray(py))?;
        let center = Array2::from_shape_fn((n, 2), |(i, a)| c.center[i][a]);
        d.set_item("center", center.into_pyarray(py))?;
        d.set_item("angle", c.angle.clone().into_pyarray(py))?;
        d.set_item("separation", c.separation.clone().into_pyarray(py))?;
        d.set_item("growth_progress", c.growth_progress.clone().into_pyarray(py))?;
        d.set_item("death_time", c.death_time.clone().into_pyarray(py))?;
        d.set_item("alive", Array1::from(c.alive.clone()).into_pyarray(py))?;
        d.set_item("polarity", c.polarity.clone().into_pyarray(py))?;
        let nodes: Vec<[[f64; 2]; 2]> = (0..n).map(|i| c.nodes_of(i, one_d)).collect();
        d.set_item("nodes", Array3::from_shape_fn((n, 2, 2), |(i, k, a)| nodes[i][k][a]).into_pyarray(py))?;
        Ok(d)
    }

    /// S of every cell at the current time (1 while alive), in the order of `state()`.
    fn degradation_scales<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        self.sim.degradation_scales().into_pyarray(py)
    }

    fn forces<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.run(|sim| Ok(sim.forces()))?;
        let n = f.backbone_force.len();
        let d = PyDict::new(py);
        d.set_item(
            "node_forces",
            Array3::from_shape_fn((n, 2, 2), |(i, k, a)| f.node_forces[i][k][a]).into_pyarray(py),
        )?;
        d.set_item("backbone_force", f.backbone_force.into_pyarray(py))?;
        Ok(d)
    }

    fn observe<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = self.run(|sim| Ok(sim.observe()))?;
        let n_clones = o.alive.len();
        let d = PyDict::new(py);
        let as_i64 = |v: Vec<u64>| v.into_iter().map(|x| x as i64).collect::<Vec<_>>();
        let tensor = |t: [[f64; 2]; 2]| Array2::from_shape_fn((2, 2), |(p, q)| t[p][q]);
        d.set_item("time", o.time)?;
        d.set_item("step", self.sim.step_count())?;
        d.set_item("alive", as_i64(o.alive).into_pyarray(py))?;
        d.set_item("dead", as_i64(o.dead).into_pyarray(py))?;
        d.set_item("interacting", as_i64(o.interacting).into_pyarray(py))?;
        d.set_item("backbone_force_alive", o.backbone_force_alive.into_pyarray(py))?;
        d.set_item("backbone_force_dead", o.backbone_force_dead.into_pyarray(py))?;
        d.set_item("virial_contact", tensor(o.virial_contact).into_pyarray(py))?;
        d.set_item("virial_backbone", tensor(o.virial_backbone).into_pyarray(py))?;
        d.set_item("virial_wall", tensor(o.virial_wall).into_pyarray(py))?;
        d.set_item("wall_force", o.wall_force)?;
        d.set_item("speed", o.speed.into_pyarray(py))?;
        let polarity = Array2::from_shape_fn((n_clones, 2), |(k, a)| o.polarity[k][a]);
        d.set_item("polarity", polarity.into_pyarray(py))?;
        let contacts = Array2::from_shape_vec((n_clones, n_clones), as_i64(o.contacts)).expect("n_clones^2");
        d.set_item("contacts", contacts.into_pyarray(py))?;
        if let Some(a) = o.annuli {
            let n_a = a.virial.len();
            let n_c = a.alive.len() / n_a.max(1);
            let per_clone = |v: Vec<f64>| Array2::from_shape_vec((n_a, n_c), v).expect("n_a x n_clones");
            d.set_item("annulus_edges", a.edges.into_pyarray(py))?;
            d.set_item("annulus_alive", per_clone(a.alive).into_pyarray(py))?;
            d.set_item("annulus_dead", per_clone(a.dead).into_pyarray(py))?;
            d.set_item("annulus_virial", a.virial.into_pyarray(py))?;
            d.set_item("annulus_backbone_force_alive", a.backbone_force_alive.into_pyarray(py))?;
            d.set_item("annulus_nematic", a.nematic.into_pyarray(py))?;
            d.set_item("annulus_weight", a.weight.into_pyarray(py))?;
        }
        Ok(d)
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", turnover_core::VERSION)?;
    m.add("build_commit", env!("TURNOVER_BUILD_COMMIT"))?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("CheckpointError", py.get_type::<CheckpointError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add_function(wrap_pyfunction!(default_config, m)?)?;
    m.add_function(wrap_pyfunction!(resolve_config, m)?)?;
    m.add_function(wrap_pyfunction!(parse_config_toml, m)?)?;
    m.add_function(wrap_pyfunction!(config_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(clone_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(degradation_scale, m)?)?;
    m.add_function(wrap_pyfunction!(degradation_rate, m)?)?;
    m.add_function(wrap_pyfunction!(growth_regulation, m)?)?;
    m.add_function(wrap_pyfunction!(node_weight, m)?)?;
    m.add_class::<Engine>()?;
    m.add_class::<PyDomain>()?;
    Ok(())
}

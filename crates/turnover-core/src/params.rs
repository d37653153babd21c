//! Configuration: every parameter with its default (the one place defaults live) and its
//! validation. Names and defaults are those of docs/model.md, Parameters; sources are given per
//! field as \[SEED\] (paper), \[INFERRED\], \[INPARTS\] or \[PROPOSED\] (a documented choice).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// The whole configuration of one simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Time step dt of the explicit Euler integrator: 2e-3, the largest step with no measurable
    /// effect on homeostasis and competition (docs/performance.md, decision 0012); the
    /// reference's and InPartS' 1e-3 (docs/model.md, Parameters) is what the paper's study files set.
    pub dt: f64,
    /// Worker threads for the force and move loops; 0 = all cores. Never changes results.
    pub threads: usize,
    pub geometry: Geometry,
    /// The clones; a clone is defined by its degradation factor E alone \[SEED\].
    pub clones: Vec<CloneSpec>,
    pub model: ModelParams,
    pub init: InitParams,
    pub run: RunParams,
    pub neighbors: NeighborParams,
    pub observe: ObserveParams,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            dt: 2e-3,
            threads: 1,
            geometry: Geometry::default(),
            clones: Vec::new(),
            model: ModelParams::default(),
            init: InitParams::default(),
            run: RunParams::default(),
            neighbors: NeighborParams::default(),
            observe: ObserveParams::default(),
        }
    }
}

/// Simulation domain, tagged by `kind`; each kind has only its own size field (docs/model.md,
/// Parameters: `[geometry]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", deny_unknown_fields)]
pub enum Geometry {
    /// Ring of length `length` (default 1000) \[SEED\].
    #[serde(rename = "periodic-1d")]
    Periodic1d {
        #[serde(default = "default_length")]
        length: f64,
    },
    /// Box `size` (default 50 x 50), periodic in x and y \[SEED\].
    #[serde(rename = "periodic-2d")]
    Periodic2d {
        #[serde(default = "default_size")]
        size: [f64; 2],
    },
    /// Disk of radius `radius` (default 25) with a rigid wall \[SEED\].
    #[serde(rename = "disk")]
    Disk {
        #[serde(default = "default_radius")]
        radius: f64,
    },
}

fn default_length() -> f64 {
    1000.0
}

fn default_size() -> [f64; 2] {
    [50.0, 50.0]
}

fn default_radius() -> f64 {
    25.0
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry::Periodic2d { size: default_size() }
    }
}

impl Geometry {
    /// The name of the kind, as written in a config file.
    pub fn kind(&self) -> &'static str {
        match self {
            Geometry::Periodic1d { .. } => "periodic-1d",
            Geometry::Periodic2d { .. } => "periodic-2d",
            Geometry::Disk { .. } => "disk",
        }
    }

    /// The name of the kind's size field.
    fn size_field(kind: &str) -> Option<&'static str> {
        match kind {
            "periodic-1d" => Some("length"),
            "periodic-2d" => Some("size"),
            "disk" => Some("radius"),
            _ => None,
        }
    }
}

/// The cell parameters a clone may set for itself (docs/model.md, Cell types), listed once:
/// each becomes an optional field of `CloneSpec`, a field of the resolved `CellParams`, and a
/// line of their resolution against `[model]`'s field of the same name.
macro_rules! cell_parameters {
    ($($name:ident),* $(,)?) => {
        /// A clone: its degradation factor E and, optionally, its own cell parameters; an
        /// omitted one follows `[model]` (docs/model.md, Cell types).
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct CloneSpec {
            pub name: String,
            /// E of S(E, g_deg); +inf and -inf are the limits of docs/model.md, Degradation.
            pub degradation_factor: f64,
            $(
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $name: Option<f64>,
            )*
        }

        impl CloneSpec {
            /// A clone defined by E alone (every cell parameter from `[model]`).
            pub fn new(name: impl Into<String>, degradation_factor: f64) -> Self {
                CloneSpec { name: name.into(), degradation_factor, $($name: None,)* }
            }

            /// This clone's parameters: its own where given, `model`'s otherwise.
            fn resolve(&self, model: &CellParams) -> CellParams {
                CellParams { $($name: self.$name.unwrap_or(model.$name),)* }
            }
        }

        /// The cell parameters of one clone after resolution (the meaning of each field is
        /// that of `ModelParams`' field of the same name).
        #[derive(Clone, Copy, Debug, PartialEq, Serialize)]
        pub struct CellParams {
            $(pub $name: f64,)*
        }

        impl ModelParams {
            /// The cell parameters of `[model]`, before any clone's overrides.
            fn cell_params(&self) -> CellParams {
                CellParams { $($name: self.$name,)* }
            }
        }
    };
}

cell_parameters!(
    growth_rate,
    growth_steepness,
    stall_force,
    growth_rate_noise,
    death_rate,
    degradation_time,
    mobility_scale,
    self_propulsion,
    rotational_diffusion,
);

impl CellParams {
    /// Passive cells never grow, divide or die (growth_rate = 0 and death_rate = 0); they are
    /// not "competing" (random labels and relabelling skip them).
    pub fn is_passive(&self) -> bool {
        self.growth_rate == 0.0 && self.death_rate == 0.0
    }

    /// Every value in range; `prefix` is "model" or "clones[k]".
    fn validate(&self, prefix: &str) -> Result<(), ConfigError> {
        let f = |name: &str| format!("{prefix}.{name}");
        non_negative(&f("growth_rate"), self.growth_rate)?;
        positive(&f("growth_steepness"), self.growth_steepness)?;
        positive(&f("stall_force"), self.stall_force)?;
        if !(self.growth_rate_noise.is_finite() && (0.0..1.0).contains(&self.growth_rate_noise)) {
            return Err(ConfigError::value(f("growth_rate_noise"), self.growth_rate_noise, "must lie in [0, 1)"));
        }
        non_negative(&f("death_rate"), self.death_rate)?;
        positive(&f("degradation_time"), self.degradation_time)?;
        positive(&f("mobility_scale"), self.mobility_scale)?;
        non_negative(&f("self_propulsion"), self.self_propulsion)?;
        non_negative(&f("rotational_diffusion"), self.rotational_diffusion)
    }
}

/// How contacts of two dead cells combine their degradation scales \[PROPOSED: product\].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DeadContactRule {
    Product,
    Min,
}

/// The polarity of a newborn (docs/model.md, Motility).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DivisionPolarity {
    /// Both daughters keep the mother's theta.
    Inherit,
    /// Each daughter draws theta uniformly in [-pi, pi).
    Random,
}

/// Model parameters (docs/model.md, from Contact force to Degradation, and Parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// R, node radius; the node diameter is the unit length \[SEED\].
    pub node_radius: f64,
    /// K, Hertz prefactor: F = K W delta^{3/2} \[INFERRED from F_stall = 3.16 at delta = 0.1\].
    pub hertz_stiffness: f64,
    /// h_int = K_int / K \[INPARTS `inthardnessfactor` = 1\].
    pub internal_hardness_factor: f64,
    /// K_w, wall stiffness; omitted = K, and it then follows K \[PROPOSED\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_stiffness: Option<f64>,
    /// w(0) of the node weight w(g) = w0 + (1 - w0) g \[PROPOSED, 0.5 from continuity; 1 = no softness\].
    pub node_weight_at_birth: f64,
    /// mu0, mobility scale \[PROPOSED, 1\].
    pub mobility_scale: f64,
    /// mu_par / mu0 \[PROPOSED, 1/2 = isotropic node friction 1\].
    pub mobility_parallel: f64,
    /// mu_perp / mu0 \[PROPOSED, 1/2\].
    pub mobility_perpendicular: f64,
    /// mu_b / mu0 \[PROPOSED, 2\].
    pub mobility_separation: f64,
    /// mu_phi = mu0/(b^2/2 + R^2) if true, else the node-only 2 mu0/b^2 (singular at b = 0,
    /// allowed only with lifecycle = false) \[PROPOSED\].
    pub disk_rotational_drag: bool,
    /// gamma, base growth rate of g \[PROPOSED, 0.1\].
    pub growth_rate: f64,
    /// lambda, steepness of the erf in G(F) \[PROPOSED, 5\].
    pub growth_steepness: f64,
    /// F_stall \[SEED, 3.16\].
    pub stall_force: f64,
    /// Relative noise of a newborn's growth rate: gamma (1 + a xi), xi ~ U(-1, 1) \[SEED: none\].
    pub growth_rate_noise: f64,
    /// k_death \[SEED, 0.01\].
    pub death_rate: f64,
    /// T_deg \[SEED, 10\].
    pub degradation_time: f64,
    /// S threshold that defines k_deg and "interacting" dead cells \[SEED, 0.1\].
    pub effective_removal_threshold: f64,
    /// Dead-dead contact scaling \[PROPOSED: S_i S_j\].
    pub dead_contact_rule: DeadContactRule,
    /// Scale the dead cell's backbone force by S too \[PROPOSED: false, b_eq frozen\].
    pub degrade_backbone: bool,
    /// The backbone also pulls when stretched (same law, sign-symmetric) \[PROPOSED: true\].
    pub backbone_extension: bool,
    /// Daughters' angle = mother's + a xi, xi ~ U(-1, 1), in radians \[PROPOSED: 0\].
    pub division_angle_noise: f64,
    /// f_a, self-propulsion force on the cell centre along the polarity p_i = (cos theta_i,
    /// sin theta_i) (docs/model.md, Motility) \[beyond the paper: 0\].
    pub self_propulsion: f64,
    /// D_r, rotational diffusion of the polarity: d theta = sqrt(2 D_r dt) xi \[beyond the paper: 0\].
    pub rotational_diffusion: f64,
    /// The daughters' polarity: the mother's, or a new uniform one \[PROPOSED: inherit\].
    pub division_polarity: DivisionPolarity,
    /// Growth, death, division on; false gives frozen cells (mechanics only).
    pub lifecycle: bool,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            node_radius: 0.5,
            hertz_stiffness: 100.0,
            internal_hardness_factor: 1.0,
            wall_stiffness: None,
            node_weight_at_birth: 0.5,
            mobility_scale: 1.0,
            mobility_parallel: 0.5,
            mobility_perpendicular: 0.5,
            mobility_separation: 2.0,
            disk_rotational_drag: true,
            growth_rate: 0.1,
            growth_steepness: 5.0,
            stall_force: 3.16,
            growth_rate_noise: 0.0,
            death_rate: 0.01,
            degradation_time: 10.0,
            effective_removal_threshold: 0.1,
            dead_contact_rule: DeadContactRule::Product,
            degrade_backbone: false,
            backbone_extension: true,
            division_angle_noise: 0.0,
            self_propulsion: 0.0,
            rotational_diffusion: 0.0,
            division_polarity: DivisionPolarity::Inherit,
            lifecycle: true,
        }
    }
}

impl ModelParams {
    /// K_w after resolution (defaults to K).
    pub fn wall_k(&self) -> f64 {
        self.wall_stiffness.unwrap_or(self.hertz_stiffness)
    }
}

/// Initialisation protocol (docs/model.md, Initialisation) \[PROPOSED\].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitProtocol {
    /// Protocol 1: during t < 0 every newborn gets a random, non-inherited label.
    RandomLabels,
    /// Protocol 2: equilibrate with E = equilibration_degradation_factor, relabel all at t = 0.
    Relabel,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitParams {
    pub protocol: InitProtocol,
    /// Cells of the random fill per unit area (2D) or length (1D) \[PROPOSED, 0.1\]; not used
    /// when `regions` are given.
    pub density: f64,
    /// E of every cell during t < 0 under protocol "relabel" \[PROPOSED, 0\].
    pub equilibration_degradation_factor: f64,
    /// A fill by region (docs/model.md, Initialisation): each region gets its own cells; empty
    /// = one fill of the whole domain at `density` with random labels.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<Region>,
}

impl Default for InitParams {
    fn default() -> Self {
        InitParams {
            protocol: InitProtocol::RandomLabels,
            density: 0.1,
            equilibration_degradation_factor: 0.0,
            regions: Vec::new(),
        }
    }
}

/// One region of the initial fill: round(density x area) cells whose centres lie in `shape`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    pub shape: RegionShape,
    /// The clone of its cells, by name; omitted = a random competing clone per cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clone: Option<String>,
    /// Cells per unit area.
    pub density: f64,
    /// g of every cell placed, in [0, 1); omitted = uniform in [0, 1) as in the plain fill.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub growth_progress: Option<f64>,
}

/// Where a region lies (2D geometries; lengths in node diameters, the disk's centre is the origin).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum RegionShape {
    Disk {
        radius: f64,
        #[serde(default)]
        center: [f64; 2],
    },
    Annulus {
        inner_radius: f64,
        outer_radius: f64,
        #[serde(default)]
        center: [f64; 2],
    },
    Rectangle {
        lower: [f64; 2],
        upper: [f64; 2],
    },
    /// The domain less every other region.
    Rest,
}

impl RegionShape {
    /// Whether a point lies in the shape (`Rest` is decided by the caller).
    pub fn contains(&self, x: [f64; 2]) -> bool {
        let r = |c: [f64; 2]| ((x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2)).sqrt();
        match *self {
            RegionShape::Disk { radius, center } => r(center) < radius,
            RegionShape::Annulus { inner_radius, outer_radius, center } => {
                (inner_radius..outer_radius).contains(&r(center))
            }
            RegionShape::Rectangle { lower, upper } => {
                (lower[0]..upper[0]).contains(&x[0]) && (lower[1]..upper[1]).contains(&x[1])
            }
            RegionShape::Rest => false,
        }
    }

    /// The shape's area (`Rest`: None, the domain's remainder).
    pub fn area(&self) -> Option<f64> {
        use std::f64::consts::PI;
        match *self {
            RegionShape::Disk { radius, .. } => Some(PI * radius * radius),
            RegionShape::Annulus { inner_radius, outer_radius, .. } => {
                Some(PI * (outer_radius * outer_radius - inner_radius * inner_radius))
            }
            RegionShape::Rectangle { lower, upper } => Some((upper[0] - lower[0]) * (upper[1] - lower[1])),
            RegionShape::Rest => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunParams {
    pub seed: u64,
    /// T_eq: the fill starts at t = -T_eq \[PROPOSED, 1000 >= 15 generations\].
    pub equilibration_time: f64,
    /// t_f \[SEED, 5000\].
    pub final_time: f64,
    /// A population larger than this stops the run with an error (a runaway population would
    /// otherwise exhaust memory).
    pub max_cells: u64,
}

impl Default for RunParams {
    fn default() -> Self {
        RunParams { seed: 1, equilibration_time: 1000.0, final_time: 5000.0, max_cells: 10_000_000 }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NeighborParams {
    /// Verlet skin: pairs within 2R + skin are listed; rebuilt when a node moved skin/2.
    pub skin: f64,
}

impl Default for NeighborParams {
    fn default() -> Self {
        NeighborParams { skin: 0.3 }
    }
}

/// What is recorded and how often (docs/output.md). Used by the run driver; the engine reads
/// `annulus_count`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObserveParams {
    /// Time between observations (from the start, on the grid t = k every).
    pub every: f64,
    /// Time between GSD snapshots of the full state; 0 = none.
    pub snapshot_every: f64,
    /// Time between checkpoints (and rewrites of the observables file).
    pub checkpoint_every: f64,
    /// n_a, equal-area annuli of the disk \[SEED equal area; PROPOSED 10\].
    pub annulus_count: usize,
    /// R of the annuli r_k = R sqrt(k / n_a): the colony's edge; omitted = the wall's radius
    /// (a soft confinement by passive tissue sets it to the colony's radius).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub annulus_radius: Option<f64>,
    /// Named groups of annuli; default wall = outermost, bulk = innermost \[PROPOSED\].
    pub regions: BTreeMap<String, Vec<usize>>,
}

impl Default for ObserveParams {
    fn default() -> Self {
        ObserveParams {
            every: 5.0,
            snapshot_every: 0.0,
            checkpoint_every: 100.0,
            annulus_count: 10,
            annulus_radius: None,
            regions: BTreeMap::new(),
        }
    }
}

impl Config {
    /// Parse TOML text; `source` (a path or label) goes into error messages.
    pub fn from_toml(text: &str, source: &str) -> Result<Config, ConfigError> {
        let table: toml::Table = text.parse().map_err(|e| ConfigError::new(source, format!("not valid TOML: {e}")))?;
        Self::from_value(toml::Value::Table(table))
    }

    /// Deserialize from a TOML value tree (also how Python dicts arrive) and resolve.
    pub fn from_value(value: toml::Value) -> Result<Config, ConfigError> {
        let kind = value.get("geometry").and_then(|g| g.get("kind")).and_then(|k| k.as_str()).map(str::to_owned);
        let cfg: Config = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let message = e.into_inner().message().to_string();
            if path == "geometry" {
                return geometry_error(kind.as_deref(), &message);
            }
            let field = if path == "." { "config".to_string() } else { path };
            ConfigError::new(field, plain_message(&message))
        })?;
        cfg.resolve()
    }

    /// The config as a TOML value tree.
    pub fn to_value(&self) -> toml::Value {
        toml::Value::try_from(self).expect("a config is always representable in TOML")
    }

    /// The resolved config as TOML text; floats are written so that they parse back exactly.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a resolved config is always representable in TOML")
    }

    /// Fill the geometry defaults and validate every value.
    pub fn resolve(mut self) -> Result<Config, ConfigError> {
        let o = &mut self.observe;
        if o.regions.is_empty() && o.annulus_count > 0 {
            o.regions.insert("wall".into(), vec![o.annulus_count - 1]);
            o.regions.insert("bulk".into(), vec![0]);
        }
        self.validate()?;
        Ok(self)
    }

    /// The resolved cell parameters of each clone, in the order of `clones`.
    pub fn clone_params(&self) -> Vec<CellParams> {
        let model = self.model.cell_params();
        self.clones.iter().map(|c| c.resolve(&model)).collect()
    }

    pub fn dimension(&self) -> usize {
        match self.geometry {
            Geometry::Periodic1d { .. } => 1,
            _ => 2,
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        let m = &self.model;
        positive("dt", self.dt)?;
        match self.geometry {
            Geometry::Periodic1d { length } => positive("geometry.length", length)?,
            Geometry::Periodic2d { size } => {
                positive("geometry.size[0]", size[0])?;
                positive("geometry.size[1]", size[1])?;
            }
            Geometry::Disk { radius } => positive("geometry.radius", radius)?,
        }
        if self.threads > 1024 {
            return Err(ConfigError::new(
                "threads",
                format!("{} is more than 1024; use 0 for all cores", self.threads),
            ));
        }
        if self.dt > 0.1 {
            return Err(ConfigError::value("dt", self.dt, "must be <= 0.1 (explicit Euler)"));
        }
        if self.clones.is_empty() {
            return Err(ConfigError::new(
                "clones",
                "at least one clone is required ([[clones]] name, degradation_factor)",
            ));
        }
        for (k, c) in self.clones.iter().enumerate() {
            if c.name.trim().is_empty() {
                return Err(ConfigError::new(format!("clones[{k}].name"), "must not be empty"));
            }
            if c.degradation_factor.is_nan() {
                return Err(ConfigError::value(
                    format!("clones[{k}].degradation_factor"),
                    f64::NAN,
                    "must be a number (inf and -inf allowed)",
                ));
            }
            if self.clones[..k].iter().any(|o| o.name == c.name) {
                return Err(ConfigError::new(
                    format!("clones[{k}].name"),
                    format!("{:?} is used by two clones", c.name),
                ));
            }
        }
        positive("model.node_radius", m.node_radius)?;
        positive("model.hertz_stiffness", m.hertz_stiffness)?;
        positive("model.internal_hardness_factor", m.internal_hardness_factor)?;
        if let Some(k_w) = m.wall_stiffness {
            positive("model.wall_stiffness", k_w)?;
        }
        in_range("model.node_weight_at_birth", m.node_weight_at_birth, 0.0, 1.0, "must lie in (0, 1]", true)?;
        positive("model.mobility_parallel", m.mobility_parallel)?;
        positive("model.mobility_perpendicular", m.mobility_perpendicular)?;
        positive("model.mobility_separation", m.mobility_separation)?;
        m.cell_params().validate("model")?;
        // the merged values: after [model] passed, an error here is the clone's own value
        for (k, p) in self.clone_params().iter().enumerate() {
            p.validate(&format!("clones[{k}]"))?;
        }
        in_range(
            "model.effective_removal_threshold",
            m.effective_removal_threshold,
            0.0,
            1.0,
            "must lie in (0, 1)",
            true,
        )?;
        if m.effective_removal_threshold >= 1.0 {
            return Err(ConfigError::value(
                "model.effective_removal_threshold",
                m.effective_removal_threshold,
                "must lie in (0, 1)",
            ));
        }
        non_negative("model.division_angle_noise", m.division_angle_noise)?;
        if !m.disk_rotational_drag && m.lifecycle {
            return Err(ConfigError::new(
                "model.disk_rotational_drag",
                "false (node-only rotational mobility 2 mu0/b^2) is singular at b = 0 and allowed only with model.lifecycle = false",
            ));
        }
        positive("init.density", self.init.density)?;
        self.validate_regions()?;
        finite("init.equilibration_degradation_factor", self.init.equilibration_degradation_factor)?;
        non_negative("run.equilibration_time", self.run.equilibration_time)?;
        finite("run.final_time", self.run.final_time)?;
        if self.run.final_time < -self.run.equilibration_time {
            return Err(ConfigError::value(
                "run.final_time",
                self.run.final_time,
                "must be >= -run.equilibration_time (the start time)",
            ));
        }
        self.validate_clock()?;
        if self.run.max_cells == 0 {
            return Err(ConfigError::new("run.max_cells", "must be >= 1"));
        }
        positive("neighbors.skin", self.neighbors.skin)?;
        let o = &self.observe;
        positive("observe.every", o.every)?;
        non_negative("observe.snapshot_every", o.snapshot_every)?;
        positive("observe.checkpoint_every", o.checkpoint_every)?;
        if let Some(r) = o.annulus_radius {
            positive("observe.annulus_radius", r)?;
        }
        if o.annulus_count == 0 || o.annulus_count > 10_000 {
            return Err(ConfigError::new(
                "observe.annulus_count",
                format!("{} must lie in 1 to 10000", o.annulus_count),
            ));
        }
        for (name, list) in &o.regions {
            if list.is_empty() {
                return Err(ConfigError::new(format!("observe.regions.{name}"), "must list at least one annulus"));
            }
            if let Some(&k) = list.iter().find(|&&k| k >= o.annulus_count) {
                return Err(ConfigError::new(
                    format!("observe.regions.{name}"),
                    format!("annulus {k} does not exist (annuli are numbered 0 to {})", o.annulus_count - 1),
                ));
            }
        }
        if self.neighbors.skin > 4.0 * m.node_radius {
            return Err(ConfigError::value("neighbors.skin", self.neighbors.skin, "must be <= 2 node diameters"));
        }
        self.validate_size()
    }

    /// Each region names a clone that exists, lies inside the domain, and there is at most one
    /// "rest"; and some clone competes, so that random labels have a clone to draw.
    fn validate_regions(&self) -> Result<(), ConfigError> {
        let params = self.clone_params();
        if params.iter().all(CellParams::is_passive) && self.model.lifecycle {
            return Err(ConfigError::new(
                "clones",
                "every clone is passive (growth_rate = 0 and death_rate = 0); at least one must grow or die",
            ));
        }
        let regions = &self.init.regions;
        if !regions.is_empty() && self.dimension() == 1 {
            return Err(ConfigError::new("init.regions", "regions are for the 2D geometries (periodic-2d, disk)"));
        }
        for (k, region) in regions.iter().enumerate() {
            let field = |name: &str| format!("init.regions[{k}].{name}");
            positive(&field("density"), region.density)?;
            if let Some(g) = region.growth_progress {
                if !(g.is_finite() && (0.0..1.0).contains(&g)) {
                    return Err(ConfigError::value(field("growth_progress"), g, "must lie in [0, 1) (g = 1 divides)"));
                }
            }
            if let Some(name) = &region.clone {
                if !self.clones.iter().any(|c| &c.name == name) {
                    let names: Vec<&str> = self.clones.iter().map(|c| c.name.as_str()).collect();
                    return Err(ConfigError::new(
                        field("clone"),
                        format!("{name:?} is not a clone (the clones are {})", names.join(", ")),
                    ));
                }
            }
            let fits = match region.shape {
                RegionShape::Disk { radius, center } => {
                    positive(&field("shape.radius"), radius)?;
                    self.circle_fits(center, radius)
                }
                RegionShape::Annulus { inner_radius, outer_radius, center } => {
                    non_negative(&field("shape.inner_radius"), inner_radius)?;
                    if !(outer_radius.is_finite() && outer_radius > inner_radius) {
                        return Err(ConfigError::value(
                            field("shape.outer_radius"),
                            outer_radius,
                            "must be finite and > inner_radius",
                        ));
                    }
                    self.circle_fits(center, outer_radius)
                }
                RegionShape::Rectangle { lower, upper } => {
                    if !(0..2).all(|a| lower[a].is_finite() && upper[a].is_finite() && upper[a] > lower[a]) {
                        return Err(ConfigError::new(
                            field("shape"),
                            format!("rectangle lower = {lower:?}, upper = {upper:?}: each upper must exceed its lower"),
                        ));
                    }
                    match self.geometry {
                        Geometry::Periodic2d { size } => (0..2).all(|a| lower[a] >= 0.0 && upper[a] <= size[a]),
                        Geometry::Disk { radius } => [lower, upper, [lower[0], upper[1]], [upper[0], lower[1]]]
                            .iter()
                            .all(|p| (p[0] * p[0] + p[1] * p[1]).sqrt() <= radius),
                        Geometry::Periodic1d { .. } => false,
                    }
                }
                RegionShape::Rest => {
                    if regions[..k].iter().any(|r| r.shape == RegionShape::Rest) {
                        return Err(ConfigError::new(field("shape"), "only one region may be the rest"));
                    }
                    true
                }
            };
            if !fits {
                return Err(ConfigError::new(
                    field("shape"),
                    "must lie inside the domain (the periodic box [0, L) or the disk)",
                ));
            }
        }
        Ok(())
    }

    fn circle_fits(&self, center: [f64; 2], radius: f64) -> bool {
        match self.geometry {
            Geometry::Periodic2d { size } => (0..2).all(|a| center[a] - radius >= 0.0 && center[a] + radius <= size[a]),
            Geometry::Disk { radius: wall } => (center[0] * center[0] + center[1] * center[1]).sqrt() + radius <= wall,
            Geometry::Periodic1d { .. } => false,
        }
    }

    /// The clock t = -T_eq + n dt must resolve a step over the whole run: beyond
    /// |t| = `MAX_CLOCK_STEPS` dt, t + dt rounds to within a millionth of a step of t (the
    /// tolerance of `Simulation::steps_until`), and far beyond it t + dt == t and the run
    /// would never end. Checked for both ends of the run, so the step count is bounded too.
    fn validate_clock(&self) -> Result<(), ConfigError> {
        let limit = MAX_CLOCK_STEPS * self.dt;
        let allowed = format!(
            "the clock t = -run.equilibration_time + n dt resolves a step of dt = {} only for |t| <= 2^32 dt = {}; \
             shorten the run or raise dt",
            short_number(self.dt),
            short_number(limit),
        );
        if self.run.equilibration_time > limit {
            return Err(ConfigError::value("run.equilibration_time", self.run.equilibration_time, &allowed));
        }
        if self.run.final_time.abs() > limit {
            return Err(ConfigError::value("run.final_time", self.run.final_time, &allowed));
        }
        Ok(())
    }

    /// A periodic side must hold three neighbour-search bins (so minimum image is unique),
    /// and a disk must hold one full-grown cell.
    fn validate_size(&self) -> Result<(), ConfigError> {
        let bin = 2.0 * self.model.node_radius + self.neighbors.skin;
        // the neighbour-search grid must fit in memory (2^26 bins: a 10^4 x 10^4 box)
        const MAX_BINS: f64 = (1u64 << 26) as f64;
        let (field, bins) = match self.geometry {
            Geometry::Periodic1d { length } => ("geometry.length", length / bin),
            Geometry::Periodic2d { size } => ("geometry.size", (size[0] / bin) * (size[1] / bin)),
            Geometry::Disk { radius } => ("geometry.radius", (2.0 * (radius + 1.0) / bin).powi(2)),
        };
        if bins > MAX_BINS {
            return Err(ConfigError::new(
                field,
                format!("is too large: {bins:.3e} neighbour-search bins of side 2R + skin, at most {MAX_BINS:.3e} fit in memory"),
            ));
        }
        let check_side = |field: &str, v: f64| {
            if v < 3.0 * bin {
                Err(ConfigError::value(
                    field,
                    v,
                    &format!("is too small: a periodic side must be >= 3 (2R + skin) = {}", short_number(3.0 * bin)),
                ))
            } else {
                Ok(())
            }
        };
        match self.geometry {
            Geometry::Periodic1d { length } => check_side("geometry.length", length),
            Geometry::Periodic2d { size } => {
                check_side("geometry.size[0]", size[0])?;
                check_side("geometry.size[1]", size[1])
            }
            Geometry::Disk { radius: r } => {
                let min = 4.0 * self.model.node_radius;
                if r < min {
                    Err(ConfigError::value(
                        "geometry.radius",
                        r,
                        &format!("is too small: must be >= 4R = {} to hold one cell", short_number(min)),
                    ))
                } else {
                    Ok(())
                }
            }
        }
    }
}

/// An error inside `[geometry]`, named by its field. The table is read as a whole (its `kind`
/// picks the variant), so serde reports only the table; each kind has one size field, which
/// names the rest.
fn geometry_error(kind: Option<&str>, message: &str) -> ConfigError {
    let size_field = kind.and_then(Geometry::size_field);
    if message.starts_with("unknown variant") || message.starts_with("missing field `kind`") {
        return ConfigError::new("geometry.kind", plain_message(message));
    }
    if let (Some(rest), Some(kind), Some(own)) = (message.strip_prefix("unknown field `"), kind, size_field) {
        let given = rest.split('`').next().unwrap_or(rest);
        return ConfigError::new(
            format!("geometry.{given}"),
            format!("is not a parameter of kind {kind:?} (its size is `{own}`)"),
        );
    }
    match size_field {
        Some(own) => ConfigError::new(format!("geometry.{own}"), plain_message(message)),
        None => ConfigError::new("geometry", plain_message(message)),
    }
}

/// |t| / dt beyond which the clock no longer resolves a millionth of a step: 2^32, since an
/// f64 holds 52 bits after the leading one and 2^32 2^-52 = 2^-20 < 1e-6.
pub const MAX_CLOCK_STEPS: f64 = 4_294_967_296.0;

/// A derived number for a message, to 6 significant digits: 3.9, not 3.9000000000000004.
fn short_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..15).contains(&magnitude) {
        let text = format!("{v:.5e}");
        let (mantissa, exponent) = text.split_once('e').expect("exponent format");
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    let decimals = (5 - magnitude).max(0) as usize;
    trim_zeros(&format!("{v:.decimals$}")).to_string()
}

fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

/// serde's message in the words of a config file: "a number" for f64, "an integer >= 0" for
/// u64, and for an unknown key or variant the closest allowed name, if one is close.
fn plain_message(message: &str) -> String {
    let mut text = message
        .replace("expected f64", "expected a number")
        .replace("expected u64", "expected an integer >= 0")
        .replace("expected usize", "expected an integer >= 0")
        .replace("expected an array of length 2", "expected a list of 2 numbers");
    for kind in ["field", "variant"] {
        let Some(rest) = text.strip_prefix(&format!("unknown {kind} `")) else { continue };
        let Some((given, allowed)) = rest.split_once('`') else { continue };
        let names: Vec<&str> = allowed.split('`').skip(1).step_by(2).collect();
        if let Some(close) = closest(given, &names) {
            text = format!("unknown {kind} `{given}`: did you mean `{close}`?");
        }
        break;
    }
    text
}

/// The name within edit distance max(1, len / 3) of `given` (the nearest), if any.
fn closest<'a>(given: &str, names: &[&'a str]) -> Option<&'a str> {
    let bound = (given.chars().count() / 3).max(1);
    names
        .iter()
        .map(|&name| (edit_distance(given, name), name))
        .filter(|&(d, _)| d <= bound)
        .min_by_key(|&(d, _)| d)
        .map(|(_, name)| name)
}

/// Levenshtein distance (insertions, deletions, substitutions) between two strings.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

fn finite(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::value(field, v, "must be a finite number"))
    }
}

fn positive(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::value(field, v, "must be a finite number > 0"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::value(field, v, "must be a finite number >= 0"))
    }
}

/// lo < v <= hi if `open_low`, else lo <= v <= hi.
fn in_range(field: &str, v: f64, lo: f64, hi: f64, allowed: &str, open_low: bool) -> Result<(), ConfigError> {
    let low_ok = if open_low { v > lo } else { v >= lo };
    if v.is_finite() && low_ok && v <= hi {
        Ok(())
    } else {
        Err(ConfigError::value(field, v, allowed))
    }
}

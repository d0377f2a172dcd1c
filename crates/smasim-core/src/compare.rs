//! SMA actuators beside a solenoid and a McKibben muscle of the same envelope (LGH97 §4.3–4.4).
//!
//! "Force at the stroke" is what the paper quotes for a stroke S: the SMA actuator's hot pull when
//! extended S beyond its memorized length (it contracts through S as it pulls), the solenoid's pull at
//! an air gap of S (it closes through S), the McKibben muscle's pull after contracting by S.

use crate::design::{self, transient, Design, Requirement, SearchSpace, Speed};
use crate::error::{Error, Result};
use crate::model::actuator::ActuatorSpec;
use crate::model::comparison::{Comparable, McKibben, Solenoid};
use crate::model::constitutive::Constitutive;
use crate::model::material::Material;
use crate::units::{format_quantity, Dimension};
use std::f64::consts::PI;

/// Density of the disks (acetal), kg/m³, for the structural mass estimate.
pub const DISK_DENSITY: f64 = 1410.0;
/// Thinnest disk counted in the mass estimate, m.
pub const MIN_DISK_THICKNESS: f64 = 0.5e-3;

/// An SMA actuator as a comparison actuator: hot pull over its stroke, mass, speed and power.
#[derive(Debug, Clone)]
pub struct SmaActuator {
    pub name: String,
    pub spec: ActuatorSpec,
    law: Constitutive,
    /// Design stroke S (rest length − memorized length), m.
    pub stroke: f64,
    /// Fibres + disks, kg.
    pub mass: f64,
    pub rise_time: Option<f64>,
    pub power: Option<f64>,
}

impl SmaActuator {
    /// From an actuator: mass = fibres + disks of the envelope diameter (acetal, ≥ 0.5 mm thick);
    /// power = fibres × i² R_hot at the rise-time current; speed from [`transient::speed`].
    pub fn new(
        name: String,
        material: &Material,
        spec: ActuatorSpec,
        envelope_diameter: f64,
        rise_time: Option<f64>,
        current_per_fiber: f64,
    ) -> Self {
        let g = &spec.geometry;
        let stroke = g.rest_length() - g.memorized_length();
        let disks = match g {
            crate::model::geometry::Geometry::Woven(w) => {
                w.disks as f64 * PI * envelope_diameter.powi(2) / 4.0
                    * w.disk_thickness.max(MIN_DISK_THICKNESS)
                    * DISK_DENSITY
            }
            crate::model::geometry::Geometry::Wire(_) => 0.0,
        };
        let strain = g.kinematics(g.rest_length()).strain;
        let r_hot = spec.fiber_resistance(material, 0.0, material.austenite_finish, strain);
        let power = g.fiber_count() as f64 * current_per_fiber * current_per_fiber * r_hot;
        SmaActuator {
            name,
            mass: g.fiber_mass(material.density) + disks,
            law: Constitutive::new(material),
            spec,
            stroke,
            rise_time,
            power: (current_per_fiber > 0.0).then_some(power),
        }
    }

    /// A reported design, with its simulated speed at `speed`.
    pub fn from_design(
        material: &Material,
        d: &Design,
        envelope_diameter: f64,
        speed: &Speed,
    ) -> Result<Self> {
        let spec = transient::design_spec(d)?;
        let rise = transient::rise_time(material, &spec, speed)?;
        Ok(SmaActuator::new(
            format!(
                "SMA {} disks, {} notches, {:.0}°, {:.0} µm",
                d.disks,
                d.notches,
                d.offset_angle_deg,
                d.fiber_diameter_m * 1e6
            ),
            material,
            spec,
            envelope_diameter,
            rise,
            speed.current_per_fiber,
        ))
    }
}

impl Comparable for SmaActuator {
    fn kind(&self) -> &'static str {
        "sma"
    }
    fn name(&self) -> String {
        self.name.clone()
    }
    /// Hot (ξ = 0) pull at length L_rest − x, N [PHYSICS §4].
    fn force_at_travel(&self, travel: f64) -> f64 {
        self.spec
            .mechanics(&self.law, self.spec.geometry.rest_length() - travel, 0.0)
            .force
            .max(0.0)
    }
    fn stroke(&self) -> f64 {
        self.stroke
    }
    fn mass(&self) -> f64 {
        self.mass
    }
    fn rise_time(&self) -> Option<f64> {
        self.rise_time
    }
    fn input_power(&self) -> Option<f64> {
        self.power
    }
}

/// One line of the comparison table (SI; None where a figure does not apply).
#[allow(non_snake_case)]
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    pub kind: &'static str,
    pub name: String,
    pub force_at_stroke_N: Option<f64>,
    pub max_force_N: Option<f64>,
    pub stroke_m: Option<f64>,
    pub mass_kg: Option<f64>,
    pub rise_time_s: Option<f64>,
    pub work_J: Option<f64>,
    pub work_per_mass_J_per_kg: Option<f64>,
    pub power_W: Option<f64>,
}

/// Force at the stroke S as the paper quotes it (see the module doc), N; None when the actuator
/// cannot be displaced by S (a solenoid whose largest gap is shorter, an SMA design of another stroke).
pub fn force_at_stroke(a: &dyn Comparable, stroke: f64) -> Option<f64> {
    stroke_travel(a, stroke).map(|x| a.force_at_travel(x))
}

/// Where [`force_at_stroke`] is taken, as travel from the start of the actuator's working stroke
/// (the abscissa of its force–travel curve), m: S for a McKibben muscle (after contracting by S),
/// its stroke less S for the others (S from the closed or memorized end: travel 0 for an SMA
/// design of that stroke); None when it cannot be displaced by S.
pub fn stroke_travel(a: &dyn Comparable, stroke: f64) -> Option<f64> {
    match a.kind() {
        // pull after contracting by S (zero beyond its free contraction)
        "mckibben" => Some(stroke),
        // the start of travel is S away from the closed / memorized end
        _ => (a.stroke() >= stroke * (1.0 - 1e-9)).then(|| (a.stroke() - stroke).max(0.0)),
    }
}

/// The table row of one actuator.
pub fn row(a: &dyn Comparable, stroke: f64) -> Row {
    let curve = a.curve(201);
    let max = curve.iter().map(|p| p.1).fold(0.0, f64::max);
    let work = a.work();
    let mass = a.mass();
    Row {
        kind: a.kind(),
        name: a.name(),
        force_at_stroke_N: force_at_stroke(a, stroke),
        max_force_N: Some(max),
        stroke_m: Some(a.stroke()),
        mass_kg: Some(mass),
        rise_time_s: a.rise_time(),
        work_J: Some(work),
        work_per_mass_J_per_kg: (mass > 0.0).then(|| work / mass),
        power_W: a.input_power(),
    }
}

/// What `compare` is asked.
#[derive(Debug, Clone)]
pub struct Request {
    pub diameter: f64,
    pub length: f64,
    pub stroke: f64,
    /// McKibben working pressure, Pa.
    pub pressure: f64,
    pub fibers: Vec<f64>,
    /// Current per fibre for the SMA speed; None: the one whose steady rise is 200 K.
    pub current_per_fiber: Option<f64>,
    pub max_stress: Option<f64>,
    pub top: usize,
    pub speed_ambient: f64,
    pub cooling: crate::model::thermal::Cooling,
    /// The law and kinetics of the SMA speed runs (the material preset's).
    pub model: design::Model,
}

/// The actuators compared, with their table rows.
pub struct Comparison {
    pub actuators: Vec<Box<dyn Comparable>>,
    pub rows: Vec<Row>,
}

pub use crate::design::speed::default_current;

/// The strongest SMA designs (largest margin over a nominal 0.1 N) for each fibre, the solenoid
/// scaled to the envelope and the Bridgestone McKibben muscle scaled to it.
pub fn compare(material: &Material, req: &Request) -> Result<Comparison> {
    compare_for(material, req, None)
}

/// As [`compare`]; with a required `force` (N, at the stroke) the SMA designs are instead the
/// lightest of each fibre that pull at least that much (`smasim compare --force`).
pub fn compare_for(material: &Material, req: &Request, force: Option<f64>) -> Result<Comparison> {
    validate(req)?;
    if let Some(f) = force {
        if !(f.is_finite() && f > 0.0 && f <= 1e6) {
            return Err(Error::Input(format!(
                "--force: expected a force above 0 N and at most 1 MN, found {}",
                format_quantity(f, Dimension::Force)
            )));
        }
    }
    let mut actuators = sma_actuators(material, req, force)?;
    if actuators.is_empty() {
        return Err(no_design(req, force));
    }
    let solenoid = Solenoid::microgripper()
        .scaled(req.diameter, req.length)
        .map_err(|e| Error::Input(format!("solenoid: {e}")))?;
    actuators.push(Box::new(solenoid));
    let muscle = McKibben::bridgestone()
        .scaled(req.length, req.diameter, req.pressure)
        .map_err(|e| Error::Input(format!("McKibben muscle: {e}")))?;
    actuators.push(Box::new(muscle));
    let rows: Vec<Row> = actuators
        .iter()
        .map(|a| row(a.as_ref(), req.stroke))
        .collect();
    finite_rows(&rows)?;
    Ok(Comparison { actuators, rows })
}

/// The SMA designs compared, the best `top` of each fibre: by margin over a nominal 0.1 N, or
/// with a required force the lightest that pull it.
fn sma_actuators(
    material: &Material,
    req: &Request,
    force: Option<f64>,
) -> Result<Vec<Box<dyn Comparable>>> {
    let objective = match force {
        Some(_) => design::Objective::Mass,
        None => design::Objective::Margin,
    };
    let mut actuators: Vec<Box<dyn Comparable>> = Vec::new();
    for &d_f in &req.fibers {
        let mut r = Requirement::new(force.unwrap_or(0.1), req.stroke, req.diameter, req.length);
        r.max_stress = req.max_stress;
        let space = SearchSpace {
            fiber_diameters: vec![d_f],
            top: req.top.max(1),
            ..SearchSpace::default()
        };
        let out = design::search(material, &r, &space, objective, None)?;
        let i = req
            .current_per_fiber
            .unwrap_or_else(|| default_current(material, d_f, req.speed_ambient, &req.cooling));
        let speed = Speed {
            current_per_fiber: i,
            ambient: req.speed_ambient,
            cooling: req.cooling.clone(),
            model: req.model,
        };
        for d in out.designs.iter().take(req.top) {
            actuators.push(Box::new(SmaActuator::from_design(
                material,
                d,
                req.diameter,
                &speed,
            )?));
        }
    }
    Ok(actuators)
}

/// Why there is nothing to compare: no SMA design pulls the force, or gives the stroke.
fn no_design(req: &Request, force: Option<f64>) -> Error {
    match force {
        Some(f) => Error::Run(format!(
            "no SMA design pulls {} at a stroke of {} in a Ø{} × {} envelope{}: nothing to compare (try a smaller --force, a longer --length or other --fiber diameters)",
            format_quantity(f, Dimension::Force),
            format_quantity(req.stroke, Dimension::Length),
            format_quantity(req.diameter, Dimension::Length),
            format_quantity(req.length, Dimension::Length),
            req.max_stress
                .map(|s| format!(" within {}", format_quantity(s, Dimension::Pressure)))
                .unwrap_or_default()
        )),
        None => Error::Run(format!(
            "no SMA design gives a stroke of {} in a Ø{} × {} envelope: nothing to compare (try a shorter --stroke, a longer --length or other --fiber diameters)",
            format_quantity(req.stroke, Dimension::Length),
            format_quantity(req.diameter, Dimension::Length),
            format_quantity(req.length, Dimension::Length)
        )),
    }
}

/// Refuses a table with a figure that is not a finite number, naming its row and column.
fn finite_rows(rows: &[Row]) -> Result<()> {
    for r in rows {
        let figures = [
            ("force_at_stroke_N", r.force_at_stroke_N),
            ("max_force_N", r.max_force_N),
            ("stroke_m", r.stroke_m),
            ("mass_kg", r.mass_kg),
            ("rise_time_s", r.rise_time_s),
            ("work_J", r.work_J),
            ("work_per_mass_J_per_kg", r.work_per_mass_J_per_kg),
            ("power_W", r.power_W),
        ];
        if let Some((name, Some(v))) = figures
            .iter()
            .find(|(_, v)| v.is_some_and(|v| !v.is_finite()))
        {
            return Err(Error::Run(format!(
                "{} ({}): {name} is not a finite number ({v}); nothing written",
                r.name, r.kind
            )));
        }
    }
    Ok(())
}

/// The envelope, stroke and drive of a request within what the models accept (exit 2 naming the
/// flag): a 1e300 m envelope would give NaN in the table, a 1 km stroke in a 13 mm envelope no SMA rows.
fn validate(req: &Request) -> Result<()> {
    let len = |v: f64| format_quantity(v, Dimension::Length);
    let within = |flag: &str, v: f64, lo: f64, hi: f64, d: Dimension| -> Result<()> {
        if v >= lo && v <= hi {
            Ok(())
        } else {
            Err(Error::Input(format!(
                "--{flag}: expected {} from {} to {}, found {}",
                d.name(),
                format_quantity(lo, d),
                format_quantity(hi, d),
                format_quantity(v, d)
            )))
        }
    };
    within("diameter", req.diameter, 1e-4, 1.0, Dimension::Length)?;
    within("length", req.length, 1e-4, 10.0, Dimension::Length)?;
    if !(req.stroke > 0.0 && req.stroke < req.length) {
        return Err(Error::Input(format!(
            "--stroke: expected a stroke above 0 and below the envelope length ({}), found {}",
            len(req.length),
            len(req.stroke)
        )));
    }
    within("pressure", req.pressure, 1e3, 1e8, Dimension::Pressure)?;
    for &d in &req.fibers {
        within("fiber", d, 1e-6, 1e-2, Dimension::Length)?;
        if d >= req.diameter {
            return Err(Error::Input(format!(
                "--fiber: a fibre of {} does not fit in an envelope of diameter {}",
                len(d),
                len(req.diameter)
            )));
        }
    }
    if let Some(i) = req.current_per_fiber {
        within("current", i, 1e-6, 1e4, Dimension::Current)?;
    }
    if let Some(s) = req.max_stress {
        within("max-stress", s, 1e3, 1e10, Dimension::Pressure)?;
    }
    if req.top > 100 {
        return Err(Error::Input(format!(
            "--top: at most 100 designs per fibre diameter, found {}",
            req.top
        )));
    }
    Ok(())
}

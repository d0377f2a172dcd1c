//! McKibben pneumatic muscle, Chou & Hannaford's static model [lit, Chou & Hannaford 1996; PHYSICS §6].
//!
//! A braid of threads of length b, each making n turns, at braid angle θ (thread to muscle axis):
//! L = b cos θ, D = b sin θ/(n π). Inflated to gauge pressure P it pulls
//! F = P b² (3 cos² θ − 1)/(4 π n²) = (π D0² P/4)(3 cos² θ − 1), D0 = b/(n π), which falls to zero at
//! θ = acos(1/√3) = 54.74°. Chou & Hannaford's thick-wall correction adds
//! π P [D0 t_k (2 sin θ − 1/sin θ) − t_k²]; an efficiency η scales the result for what the model
//! over-predicts (friction in the braid, bladder elasticity). Angles in radians, pressures in Pa gauge.

use super::{positive, Comparable, ComparisonError, ATMOSPHERE};
use std::f64::consts::PI;

/// The braid angle at which the ideal muscle pulls nothing, acos(1/√3) = 54.7356°, rad.
pub const MAGIC_ANGLE: f64 = 0.955_316_618_124_509_3;
/// Density of aluminium (end fittings), kg/m³.
pub const ALUMINIUM_DENSITY: f64 = 2700.0;
/// Mean density of a rubber bladder plus polymer braid, kg/m³ (rubber ≈ 1100, nylon/polyester 1140–1380).
pub const WALL_DENSITY: f64 = 1150.0;
/// Normal flow of the default valve: 100 Nl/min (a 1/8" port solenoid valve), m³/s at p_atm.
pub const VALVE_FLOW: f64 = 100.0e-3 / 60.0;

/// A McKibben muscle: braid geometry, pressure, corrections and the data its mass and speed need.
#[derive(Debug, Clone, PartialEq)]
pub struct McKibben {
    /// Preset name this muscle was built from (or "custom").
    pub name: String,
    /// Length of one braid thread b, m.
    pub thread_length: f64,
    /// Turns n one thread makes around the muscle over its length.
    pub turns: f64,
    /// Braid angle at rest θ0 (thread to axis), rad; the rest length is b cos θ0.
    pub rest_angle: f64,
    /// Working gauge pressure P, Pa.
    pub pressure: f64,
    /// Rated (maximum) gauge pressure, Pa: `rated_max_force` is the pull at zero contraction there.
    pub rated_pressure: f64,
    /// Bladder + braid wall thickness t_k (thick-wall correction and wall mass), m.
    pub wall_thickness: f64,
    /// Efficiency η = measured / modelled pull (1 = the model as it stands).
    pub efficiency: f64,
    /// Mean density of bladder and braid, kg/m³.
    pub wall_density: f64,
    /// Mass of both end fittings, kg.
    pub fittings_mass: f64,
    /// Choked flow of the supply valve as a normal volume per second at p_atm, m³/s (0: unknown speed).
    pub valve_flow: f64,
    /// Usable stroke, m; None = up to the contraction at which the pull falls to zero.
    pub working_stroke: Option<f64>,
}

impl McKibben {
    /// Builds the ideal muscle (t_k = 0, η = 1) from its rest length L0, rest diameter D_r and rest
    /// angle θ0: b = L0/cos θ0, n = b sin θ0/(π D_r) [Chou & Hannaford 1996]. Mass counts the wall
    /// only once `wall_thickness` is set; speed uses the default valve [`VALVE_FLOW`].
    pub fn from_rest(
        rest_length: f64,
        rest_diameter: f64,
        rest_angle: f64,
        pressure: f64,
    ) -> Result<Self, ComparisonError> {
        positive("rest length", rest_length)?;
        positive("rest diameter", rest_diameter)?;
        positive("pressure", pressure)?;
        if !(rest_angle > 0.0 && rest_angle < MAGIC_ANGLE) {
            return Err(ComparisonError::RestAngle {
                degrees: rest_angle.to_degrees(),
            });
        }
        let thread_length = rest_length / rest_angle.cos();
        Ok(McKibben {
            name: "custom".into(),
            thread_length,
            turns: thread_length * rest_angle.sin() / (PI * rest_diameter),
            rest_angle,
            pressure,
            rated_pressure: pressure,
            wall_thickness: 0.0,
            efficiency: 1.0,
            wall_density: WALL_DENSITY,
            fittings_mass: 0.0,
            valve_flow: VALVE_FLOW,
            working_stroke: None,
        })
    }

    /// The Bridgestone muscle LGH97 §4.4 compare with (Chou & Hannaford 1996): Ø15 × 147 mm at 4 bar.
    ///
    /// Calibration. Given: L0 = 147 mm, D_r = 15 mm, θ0 = 38° (PHYSICS §6), P = 4 bar; assumed:
    /// t_k = 1.0 mm (bladder + braid; neither paper gives it). Fitted: η = 0.8712 to "≈ 50 N at 4 bar
    /// and 25 mm contraction" (model 50.00 N, residual < 0.01 %; the ideal thin-wall model gives 52.8 N,
    /// +5.6 %, and the thick-wall model 57.4 N, +14.8 %). "260 N maximum" cannot be met at 4 bar: at
    /// zero contraction this muscle pulls 128.6 N (−51 %), and no rest angle, wall or η ≤ 1 reaches both
    /// figures at one pressure (their ratio 5.2 needs θ0 ≥ 42.6°, where even the ideal model pulls only
    /// 97 N at rest). It is read as the zero-contraction pull at the rated pressure, fitted to
    /// 8.086 bar (model 260.0 N); LGH97 do not state that pressure, so it is a fit, not a datum.
    /// b = 186.5 mm, n = 2.437 turns, D0 = 24.4 mm; zero pull at θ = 56.1°, 43.0 mm contraction.
    ///
    /// Mass (≈ 17.0 g): wall ρ_w π (D_r − t_k) t_k L0 = 7.4 g with ρ_w = 1150 kg/m³, plus two solid
    /// aluminium end plugs Ø D_r × (2/3) D_r = 9.5 g. Speed: a 100 Nl/min valve (≈ 51 ms rise).
    pub fn bridgestone() -> Self {
        let rest_length = 0.147;
        let rest_diameter = 0.015;
        let mut m = McKibben::from_rest(rest_length, rest_diameter, 38f64.to_radians(), 4.0e5)
            .expect("the Bridgestone preset is valid");
        m.name = "bridgestone".into();
        m.wall_thickness = 1.0e-3;
        m.efficiency = 0.8712;
        m.rated_pressure = 8.086e5;
        m.fittings_mass = end_plugs_mass(rest_diameter);
        m
    }

    /// The same muscle in another envelope: same rest angle θ0, efficiency η, rated pressure, wall
    /// density and valve; t_k ∝ D_r; end plugs Ø D_r × (2/3) D_r (mass ∝ D_r³); a working stroke ∝ L0.
    pub fn scaled(
        &self,
        length: f64,
        diameter: f64,
        pressure: f64,
    ) -> Result<Self, ComparisonError> {
        let mut m = McKibben::from_rest(length, diameter, self.rest_angle, pressure)?;
        let k_d = diameter / self.rest_diameter();
        m.name = format!(
            "{} scaled to Ø{:.1} × {:.1} mm at {:.2} bar",
            self.name,
            diameter * 1e3,
            length * 1e3,
            pressure * 1e-5
        );
        m.rated_pressure = self.rated_pressure;
        m.wall_thickness = self.wall_thickness * k_d;
        m.efficiency = self.efficiency;
        m.wall_density = self.wall_density;
        m.fittings_mass = self.fittings_mass * k_d.powi(3);
        m.valve_flow = self.valve_flow;
        m.working_stroke = self.working_stroke.map(|s| s * length / self.rest_length());
        Ok(m)
    }

    /// Diameter the braid would have at θ = 90°, D0 = b/(n π), m.
    pub fn d0(&self) -> f64 {
        self.thread_length / (self.turns * PI)
    }

    /// Length at braid angle θ, L = b cos θ, m.
    pub fn length_at_angle(&self, angle: f64) -> f64 {
        self.thread_length * angle.cos()
    }

    /// Outer (braid) diameter at braid angle θ, D = b sin θ/(n π), m.
    pub fn diameter_at_angle(&self, angle: f64) -> f64 {
        self.thread_length * angle.sin() / (self.turns * PI)
    }

    /// Rest length L0 = b cos θ0, m.
    pub fn rest_length(&self) -> f64 {
        self.length_at_angle(self.rest_angle)
    }

    /// Rest diameter D_r = b sin θ0/(n π), m.
    pub fn rest_diameter(&self) -> f64 {
        self.diameter_at_angle(self.rest_angle)
    }

    /// Braid angle at length L, θ = acos(L/b) (L ≥ b gives θ = 0), rad.
    pub fn angle_at_length(&self, length: f64) -> f64 {
        (length / self.thread_length).clamp(-1.0, 1.0).acos()
    }

    /// Braid angle after contracting by x from rest, θ = acos((L0 − x)/b), rad.
    pub fn angle_at_contraction(&self, contraction: f64) -> f64 {
        self.angle_at_length(self.rest_length() - contraction)
    }

    /// Ideal thin-wall pull F = (π D0² P/4)(3 cos² θ − 1), N (signed: negative past 54.74°) [Chou & Hannaford 1996].
    pub fn ideal_force(&self, angle: f64, pressure: f64) -> f64 {
        let d0 = self.d0();
        let c = angle.cos();
        PI * d0 * d0 * pressure / 4.0 * (3.0 * c * c - 1.0)
    }

    /// Pull η [(π D0² P/4)(3 cos² θ − 1) + π P (D0 t_k (2 sin θ − 1/sin θ) − t_k²)] at angle θ and
    /// gauge pressure P, N (signed) [Chou & Hannaford 1996, thick-wall; η: PHYSICS §6].
    pub fn force_at_angle_pressure(&self, angle: f64, pressure: f64) -> f64 {
        let t = self.wall_thickness;
        let wall = if t > 0.0 {
            let s = angle.sin();
            PI * pressure * (self.d0() * t * (2.0 * s - 1.0 / s) - t * t)
        } else {
            0.0
        };
        self.efficiency * (self.ideal_force(angle, pressure) + wall)
    }

    /// Pull at braid angle θ and the working pressure, N (signed).
    pub fn force_at_angle(&self, angle: f64) -> f64 {
        self.force_at_angle_pressure(angle, self.pressure)
    }

    /// Pull after contracting by x from rest at the working pressure, N (signed).
    pub fn force_at_contraction(&self, contraction: f64) -> f64 {
        self.force_at_angle(self.angle_at_contraction(contraction))
    }

    /// Maximum pull: zero contraction at the working pressure, N.
    pub fn max_force(&self) -> f64 {
        self.force_at_contraction(0.0)
    }

    /// Zero-contraction pull at the rated pressure, N.
    pub fn rated_max_force(&self) -> f64 {
        self.force_at_angle_pressure(self.rest_angle, self.rated_pressure)
    }

    /// Braid angle at which the pull falls to zero, rad: acos(1/√3) for a thin wall, otherwise the
    /// root of the thick-wall force in [θ0, 90°] by bisection (independent of P and η > 0).
    pub fn zero_force_angle(&self) -> f64 {
        if self.wall_thickness <= 0.0 {
            return MAGIC_ANGLE.max(self.rest_angle);
        }
        // The force is linear in P; evaluate at 1 Pa with η = 1 so only the geometry decides.
        let f = |a: f64| {
            let s = a.sin();
            let (d0, t) = (self.d0(), self.wall_thickness);
            PI * d0 * d0 / 4.0 * (3.0 * a.cos().powi(2) - 1.0)
                + PI * (d0 * t * (2.0 * s - 1.0 / s) - t * t)
        };
        let (mut lo, mut hi) = (self.rest_angle, 0.5 * PI);
        if f(lo) <= 0.0 {
            return lo;
        }
        // f(90°) = −π (D0/2 − t_k)² ≤ 0, so a root is bracketed.
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    /// Contraction at which the pull falls to zero, L0 − b cos θ_zero, m.
    pub fn max_contraction(&self) -> f64 {
        self.rest_length() - self.length_at_angle(self.zero_force_angle())
    }

    /// Air volume at braid angle θ, V = π (D − 2 t_k)²/4 · b cos θ (inside the wall), m³.
    pub fn volume_at_angle(&self, angle: f64) -> f64 {
        let d = (self.diameter_at_angle(angle) - 2.0 * self.wall_thickness).max(0.0);
        PI * d * d / 4.0 * self.length_at_angle(angle)
    }

    /// Air volume at the end of the usable stroke, m³.
    pub fn end_volume(&self) -> f64 {
        self.volume_at_angle(self.angle_at_contraction(self.stroke()))
    }

    /// Mass of bladder + braid, ρ_w π (D_r − t_k) t_k L0, kg (a thin tube at rest).
    pub fn wall_mass(&self) -> f64 {
        let t = self.wall_thickness;
        self.wall_density * PI * (self.rest_diameter() - t) * t * self.rest_length()
    }

    /// Isothermal energy of the air charge for one stroke, E = P V_end ln((P + p_atm)/p_atm), J:
    /// the air added, P V_end/(R T), compressed from the atmosphere at ambient temperature.
    pub fn charge_energy(&self) -> f64 {
        let p = self.pressure;
        p * self.end_volume() * ((p + ATMOSPHERE) / ATMOSPHERE).ln()
    }
}

/// Two solid aluminium end plugs of diameter D and length (2/3) D, kg.
pub fn end_plugs_mass(diameter: f64) -> f64 {
    2.0 * ALUMINIUM_DENSITY * PI * diameter * diameter / 4.0 * (2.0 / 3.0 * diameter)
}

impl Comparable for McKibben {
    fn kind(&self) -> &'static str {
        "mckibben"
    }

    fn name(&self) -> String {
        self.name.clone()
    }

    /// Pull after contracting by x from rest, clamped at zero (a muscle cannot push), N.
    fn force_at_travel(&self, travel: f64) -> f64 {
        self.force_at_contraction(travel).max(0.0)
    }

    /// The working stroke if set, at most the zero-force contraction, m.
    fn stroke(&self) -> f64 {
        let free = self.max_contraction();
        self.working_stroke.map_or(free, |s| s.min(free))
    }

    /// Wall + end fittings, kg (the air, < 0.2 g, is left out).
    fn mass(&self) -> f64 {
        self.wall_mass() + self.fittings_mass
    }

    /// 10–90 % of a linear pressure ramp, 0.8 P V_end/(p_atm Q_n), s: choked, isothermal filling of
    /// the end-of-stroke volume at the valve's normal flow Q_n; tubing dead volume and the slower
    /// unchoked last stage left out, so it is optimistic.
    fn rise_time(&self) -> Option<f64> {
        (self.valve_flow > 0.0)
            .then(|| 0.8 * self.pressure * self.end_volume() / (ATMOSPHERE * self.valve_flow))
    }

    /// Mean pneumatic power while filling, E_charge / t_rise, W.
    fn input_power(&self) -> Option<f64> {
        Some(self.charge_energy() / self.rise_time()?)
    }

    /// The isothermal charge energy (known even without a valve), J.
    fn input_energy(&self) -> Option<f64> {
        Some(self.charge_energy())
    }
}

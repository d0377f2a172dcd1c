//! The hot force of a woven actuator as a function of its design variables, and the exact solver of
//! one search class.
//!
//! A design at the extended end of its stroke has rest gap d, chord c = D sin(β/2) and memorized
//! gap d − δ, where δ = S/N_s is the stroke per cell. These are the exact relations of PHYSICS §4
//! (the same as `Geometry::kinematics`), written in (d, c, δ) so that the search never builds a
//! `Woven` or evaluates a sine in its inner loop; `tests/design.rs` pins them to
//! `ActuatorSpec::mechanics`. With s the fibre area and N_n the notches,
//!
//! ```text
//! F = 2 N_n s · ψ(d, c),   ψ = sin α · SS(ε, 0),   sin α = d/l,   ε = l/l_A − 1,
//! l = √(d² + c²),   l_A = √((d − δ)² + c²)
//! ```
//!
//! so ψ (Pa) does not depend on the notches or the fibre diameter: one class (cells, chord range)
//! serves every (notches, fibre) candidate, which is what makes the exhaustive search cheap.
//!
//! Facts the class solver relies on \[derived; checked in the tests\]:
//! 1. at fixed d, ε and sin α, hence ψ, decrease as c grows;
//! 2. at fixed c, ε(d) has one peak, at d (d − δ) = c², and ψ(d) has one peak (checked numerically
//!    for 10⁻⁴ ≤ δ/c ≤ 10³ with the linear hot branch);
//! 3. at strain ε (k = 1 + ε) the gap fixes the rest: c² = (d² − k²(d − δ)²)/(k² − 1),
//!    sin²α = (k² − 1) d² / (k² δ (2d − δ)), l_A² = δ (2d − δ)/(k² − 1); sin α and l_A grow with d.
//!
//! Hence, for a chord range [c_lo, c_hi] and a strain cap, the strongest and the lightest design at
//! a gap d both use the smallest chord the cap allows, ĉ(d) = max(c_lo, c_ε(d)), and the best hot
//! pull at d, M(d) = ψ(d, ĉ(d)), is continuous and monotone between at most eight breakpoints.

use crate::model::constitutive::Constitutive;

/// Smallest memorized gap d_A the search admits, m: at d_A = 0 the disks would touch at zero strain
/// and `Woven::new` rejects the design.
pub const MIN_MEMORIZED_GAP: f64 = 1e-9;

/// The hot (ξ = 0, austenite) branch of SS(ε, ξ) [PHYSICS §3].
#[derive(Debug, Clone, Copy)]
pub struct Hot {
    law: Constitutive,
}

impl Hot {
    /// Wraps the constitutive law; only its ξ = 0 branch is used.
    pub fn new(law: Constitutive) -> Self {
        Hot { law }
    }

    /// σ = SS(ε, 0), Pa [PHYSICS §3].
    #[inline]
    pub fn stress(&self, strain: f64) -> f64 {
        self.law.stress(strain, 0.0).stress
    }

    /// ∂SS(ε, 0)/∂ε, Pa.
    #[inline]
    pub fn slope(&self, strain: f64) -> f64 {
        self.law.stress(strain, 0.0).dstress_dstrain
    }

    /// Strain at which a hot fibre carries σ (inverse of SS(·, 0)).
    #[inline]
    pub fn strain_at(&self, stress: f64) -> f64 {
        self.law.strain_at(stress, 0.0)
    }
}

/// Geometry of one fibre segment of a design at rest gap d, chord c, stroke per cell δ (SI).
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// l = √(d² + c²), m.
    pub l: f64,
    /// l_A = √((d − δ)² + c²), m.
    pub la: f64,
    /// sin α = d/l.
    pub sin_alpha: f64,
    /// ε = l/l_A − 1.
    pub strain: f64,
}

/// Segment geometry: l = √(d² + c²), l_A = √((d − δ)² + c²), sin α = d/l, ε = l/l_A − 1 [PHYSICS §4].
#[inline]
pub fn point(d: f64, c: f64, delta: f64) -> Point {
    let l = (d * d + c * c).sqrt();
    let da = d - delta;
    let la = (da * da + c * c).sqrt();
    Point {
        l,
        la,
        sin_alpha: d / l,
        strain: l / la - 1.0,
    }
}

/// Hot pull per unit 2 N_n s, ψ = sin α · SS(ε, 0), Pa (F = 2 N_n s ψ) [PHYSICS §4].
#[inline]
pub fn psi(hot: &Hot, d: f64, c: f64, delta: f64) -> f64 {
    let p = point(d, c, delta);
    p.sin_alpha * hot.stress(p.strain)
}

/// dψ/dd along designs of fixed δ and c: (c²/l³) σ + sin α σ' (d/(l l_A) − l (d − δ)/l_A³), Pa/m \[derived\].
#[inline]
pub fn dpsi_dgap(hot: &Hot, d: f64, c: f64, delta: f64) -> f64 {
    let p = point(d, c, delta);
    let deps = d / (p.l * p.la) - p.l * (d - delta) / (p.la * p.la * p.la);
    c * c / (p.l * p.l * p.l) * hot.stress(p.strain) + p.sin_alpha * hot.slope(p.strain) * deps
}

/// k² − 1 = ε (2 + ε) for k = 1 + ε (without cancellation).
#[inline]
fn k2m1(strain: f64) -> f64 {
    strain * (2.0 + strain)
}

/// Squared chord at which gap d has strain ε: c² = (d² − k²(d − δ)²)/(k² − 1), m² (negative: none) \[derived\].
#[inline]
pub fn chord2_at_strain(d: f64, strain: f64, delta: f64) -> f64 {
    let k2 = (1.0 + strain) * (1.0 + strain);
    let da = d - delta;
    (d * d - k2 * da * da) / k2m1(strain)
}

/// sin α of the design at gap d and strain ε: sin²α = (k² − 1) d² / (k² δ (2d − δ)) \[derived\].
#[inline]
pub fn sin_alpha_at_strain(d: f64, strain: f64, delta: f64) -> f64 {
    let k = 1.0 + strain;
    (k2m1(strain) / (delta * (2.0 * d - delta))).sqrt() * d / k
}

/// Gaps where ε(d, c) = ε, d = [k²δ ∓ √(k²δ² − (k² − 1)² c²)]/(k² − 1), m; None if the strain at
/// chord c never reaches ε (c > kδ/(k² − 1)) \[derived\].
#[inline]
pub fn strain_crossings(c: f64, strain: f64, delta: f64) -> Option<(f64, f64)> {
    let k = 1.0 + strain;
    let q = k2m1(strain);
    let disc = k * k * delta * delta - q * q * c * c;
    if disc < 0.0 {
        return None;
    }
    let hi = (k * k * delta + disc.sqrt()) / q;
    // product of the roots: (k²δ² + (k² − 1) c²)/(k² − 1)
    let lo = (k * k * delta * delta + q * c * c) / (q * hi);
    Some((lo, hi))
}

/// Gap of the strain peak at chord c: d (d − δ) = c², d = (δ + √(δ² + 4c²))/2, m \[derived\].
#[inline]
pub fn strain_peak_gap(c: f64, delta: f64) -> f64 {
    0.5 * (delta + (delta * delta + 4.0 * c * c).sqrt())
}

/// Brent tolerance: x converged to `xtol`, f never declared zero early; at most 200 iterations.
struct Tol {
    xtol: f64,
}

impl roots::Convergency<f64> for Tol {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= self.xtol
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= 200
    }
}

/// The crossing of g on [a, b] where g changes sign once, by Brent's method (`roots` crate): returns
/// the evaluated point nearest the crossing on the side where g ≥ 0 (so the caller's constraint
/// g ≥ 0 holds exactly at the returned point). Needs a < b; if g does not change sign (rounding at
/// a caller's bracket), returns the end where g is larger.
pub fn crossing<G: FnMut(f64) -> f64>(mut g: G, a: f64, b: f64) -> f64 {
    let ga = g(a);
    let gb = g(b);
    let a_ok = ga >= 0.0;
    if a_ok == (gb >= 0.0) {
        return if ga >= gb { a } else { b };
    }
    // g is monotone where this is called: the points with g ≥ 0 lie on a's side iff a_ok, and
    // the one nearest the crossing is the last such point Brent evaluates on that side.
    let mut ok = if a_ok { a } else { b };
    let xtol = 1e-14 * a.abs().max(b.abs()) + 1e-300;
    let mut tol = Tol { xtol };
    let _ = roots::find_root_brent(
        a,
        b,
        |x: f64| {
            let y = g(x);
            if y >= 0.0 {
                ok = if a_ok { ok.max(x) } else { ok.min(x) };
            }
            y
        },
        &mut tol,
    );
    ok
}

/// Maximiser of a unimodal function on [lo, hi] from its derivative: lo if h'(lo) ≤ 0, hi if
/// h'(hi) ≥ 0, else the root of h' (Brent).
pub fn argmax_unimodal<D: FnMut(f64) -> f64>(mut dh: D, lo: f64, hi: f64) -> f64 {
    if hi <= lo || dh(lo) <= 0.0 {
        return lo;
    }
    if dh(hi) >= 0.0 {
        return hi;
    }
    // h' > 0 at lo, < 0 at hi: the crossing on the "h' ≥ 0" side is within xtol of the maximum.
    crossing(dh, lo, hi)
}

/// Unrestricted maximiser of ψ(·, c) over d > d_lo (fact 2): expands an upper bracket until ψ
/// decreases, then solves dψ/dd = 0.
pub fn psi_argmax(hot: &Hot, c: f64, delta: f64, d_lo: f64) -> f64 {
    let mut hi = (2.0 * d_lo).max(d_lo + delta + 2.0 * c);
    for _ in 0..80 {
        if dpsi_dgap(hot, hi, c, delta) < 0.0 {
            break;
        }
        hi *= 2.0;
    }
    argmax_unimodal(|d| dpsi_dgap(hot, d, c, delta), d_lo, hi)
}

/// Most breakpoints a class has: d_lo, d_max, two strain crossings at each chord bound, the peak.
const MAX_BP: usize = 8;

/// Disjoint closed gap intervals in increasing order (at most one per class segment), m.
#[derive(Debug, Clone, Copy, Default)]
pub struct Intervals {
    n: usize,
    v: [(f64, f64); MAX_BP],
}

impl Intervals {
    fn push(&mut self, p: f64, q: f64) {
        if self.n > 0 && self.v[self.n - 1].1 >= p {
            let last = &mut self.v[self.n - 1];
            last.1 = last.1.max(q);
        } else if self.n < MAX_BP {
            self.v[self.n] = (p, q);
            self.n += 1;
        }
    }

    /// The intervals as (start, end) pairs.
    pub fn as_slice(&self) -> &[(f64, f64)] {
        &self.v[..self.n]
    }
}

/// One search class: a number of cells (hence δ and the gap range [d_lo, d_max]) and a chord range
/// [c_lo, c_hi], with a strain cap. Everything here is independent of the notches and the fibre.
#[derive(Debug, Clone)]
pub struct Class {
    /// Stroke per cell δ = S/N_s, m.
    pub delta: f64,
    /// Smallest admissible rest gap (memorized gap at its minimum), m.
    pub d_lo: f64,
    /// Largest rest gap the envelope length allows, m.
    pub d_max: f64,
    /// Chord range, m (equal for a fixed angle and notch circle).
    pub c_lo: f64,
    pub c_hi: f64,
    /// Strain cap ε_cap (from the strain and stress limits) and σ(ε_cap), Pa.
    pub eps_cap: f64,
    sigma_cap: f64,
    /// Open gap interval where ε(d, c_lo) > ε_cap: there the chord is raised to c_ε(d).
    cap_lo: Option<(f64, f64)>,
    /// Open gap interval where ε(d, c_hi) > ε_cap: no chord meets the cap there.
    cap_hi: Option<(f64, f64)>,
    n: usize,
    bp: [f64; MAX_BP],
    mv: [f64; MAX_BP],
    bp_in: [bool; MAX_BP],
    seg_in: [bool; MAX_BP],
    /// max M over the admissible gaps, Pa, and the gap where it is reached, m.
    pub psi_max: f64,
    pub d_psi_max: f64,
    /// l_A of the first admissible gap along ĉ (a lower bound of every design's l_A), m.
    pub la_min: f64,
    /// Upper bound of sin α over the class: d_max/√(d_max² + c_lo²).
    pub sin_max: f64,
}

/// Why a class admits no design at all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClassReject {
    /// The envelope length leaves no gap larger than the stroke per cell.
    Envelope,
    /// No admissible gap and chord keeps the strain under the cap; carries the least strain reached.
    Strain(f64),
}

impl Class {
    /// Builds the class and its breakpoints; `Err` if no gap is admissible.
    pub fn new(
        hot: &Hot,
        delta: f64,
        d_lo: f64,
        d_max: f64,
        c_lo: f64,
        c_hi: f64,
        eps_cap: f64,
    ) -> Result<Class, ClassReject> {
        if d_max.partial_cmp(&d_lo) != Some(std::cmp::Ordering::Greater) {
            return Err(ClassReject::Envelope);
        }
        let cap_lo = strain_crossings(c_lo, eps_cap, delta);
        let cap_hi = strain_crossings(c_hi, eps_cap, delta);
        // Admissible set F0 = [d_lo, d_max] \ (a_hi, b_hi); ψ(·, c_lo) is unimodal (fact 2), so its
        // peak splits the gap range into monotone pieces.
        let d_star = argmax_unimodal(|d| dpsi_dgap(hot, d, c_lo, delta), d_lo, d_max);
        let mut bp = [0.0; MAX_BP];
        let mut n = 0;
        bp[n] = d_lo;
        n += 1;
        for x in [
            cap_lo.map(|v| v.0),
            cap_lo.map(|v| v.1),
            cap_hi.map(|v| v.0),
            cap_hi.map(|v| v.1),
            Some(d_star),
        ]
        .into_iter()
        .flatten()
        {
            if x > d_lo && x < d_max {
                bp[n] = x;
                n += 1;
            }
        }
        bp[n] = d_max;
        n += 1;
        bp[..n].sort_by(f64::total_cmp);
        // dedup exact repeats
        let mut m = 1;
        for i in 1..n {
            if bp[i] > bp[m - 1] {
                bp[m] = bp[i];
                m += 1;
            }
        }
        let class = Class {
            delta,
            d_lo,
            d_max,
            c_lo,
            c_hi,
            eps_cap,
            sigma_cap: hot.stress(eps_cap),
            cap_lo,
            cap_hi,
            n: m,
            bp,
            mv: [0.0; MAX_BP],
            bp_in: [false; MAX_BP],
            seg_in: [false; MAX_BP],
            psi_max: f64::NEG_INFINITY,
            d_psi_max: d_lo,
            la_min: f64::INFINITY,
            sin_max: d_max / (d_max * d_max + c_lo * c_lo).sqrt(),
        };
        class.finish(hot)
    }

    /// The same class on the narrower gap range [d_lo', d_max] (a larger least memorized gap):
    /// the breakpoints above d_lo' still split it into monotone pieces, so one evaluation at d_lo'
    /// replaces a new analysis.
    pub fn restrict(&self, hot: &Hot, d_lo: f64) -> Result<Class, ClassReject> {
        if d_lo <= self.d_lo {
            return Ok(self.clone());
        }
        if self.d_max.partial_cmp(&d_lo) != Some(std::cmp::Ordering::Greater) {
            return Err(ClassReject::Envelope);
        }
        let inside = |iv: Option<(f64, f64)>, d: f64| iv.is_some_and(|(a, b)| a < d && d < b);
        let mut c = self.clone();
        c.d_lo = d_lo;
        // Keep the breakpoints above d_lo with their values; evaluate only the new left end.
        let first = (0..self.n).find(|&i| self.bp[i] > d_lo).unwrap_or(self.n);
        c.bp[0] = d_lo;
        c.mv[0] = c.best_psi(hot, d_lo);
        c.bp_in[0] = !inside(c.cap_hi, d_lo);
        let mut n = 1;
        for i in first..self.n {
            c.bp[n] = self.bp[i];
            c.mv[n] = self.mv[i];
            c.bp_in[n] = self.bp_in[i];
            c.seg_in[n] = self.seg_in[i];
            n += 1;
        }
        c.n = n;
        c.seg_in[0] = n > 1 && !inside(c.cap_hi, 0.5 * (d_lo + c.bp[1]));
        c.psi_max = f64::NEG_INFINITY;
        c.d_psi_max = d_lo;
        c.la_min = f64::INFINITY;
        for i in 0..n {
            if c.bp_in[i] {
                if c.mv[i] > c.psi_max {
                    c.psi_max = c.mv[i];
                    c.d_psi_max = c.bp[i];
                }
                if c.la_min.is_infinite() {
                    c.la_min = point(c.bp[i], c.chord_hat(c.bp[i]), c.delta).la;
                }
            }
        }
        if c.psi_max == f64::NEG_INFINITY {
            return Err(c.strain_reject());
        }
        Ok(c)
    }

    fn strain_reject(&self) -> ClassReject {
        let least = point(self.d_lo, self.c_hi, self.delta)
            .strain
            .min(point(self.d_max, self.c_hi, self.delta).strain);
        ClassReject::Strain(least)
    }

    /// Values, admissibility and the class bounds at the breakpoints; `Err` if none is admissible.
    fn finish(mut self, hot: &Hot) -> Result<Class, ClassReject> {
        let inside = |iv: Option<(f64, f64)>, d: f64| iv.is_some_and(|(a, b)| a < d && d < b);
        let n = self.n;
        for i in 0..n {
            let d = self.bp[i];
            self.mv[i] = self.best_psi(hot, d);
            self.bp_in[i] = !inside(self.cap_hi, d);
            self.seg_in[i] = i + 1 < n && !inside(self.cap_hi, 0.5 * (d + self.bp[i + 1]));
            if self.bp_in[i] {
                if self.mv[i] > self.psi_max {
                    self.psi_max = self.mv[i];
                    self.d_psi_max = d;
                }
                if self.la_min.is_infinite() {
                    self.la_min = point(d, self.chord_hat(d), self.delta).la;
                }
            }
        }
        if self.psi_max == f64::NEG_INFINITY {
            return Err(self.strain_reject());
        }
        Ok(self)
    }

    /// The smallest chord the strain cap allows at gap d, ĉ(d) = max(c_lo, c_ε(d)), m.
    #[inline]
    pub fn chord_hat(&self, d: f64) -> f64 {
        match self.cap_lo {
            Some((a, b)) if a < d && d < b => chord2_at_strain(d, self.eps_cap, self.delta)
                .max(0.0)
                .sqrt()
                .max(self.c_lo),
            _ => self.c_lo,
        }
    }

    /// Best hot pull at gap d, M(d) = ψ(d, ĉ(d)), Pa: σ(ε_cap) sin α(d, ε_cap) where the cap binds.
    #[inline]
    pub fn best_psi(&self, hot: &Hot, d: f64) -> f64 {
        match self.cap_lo {
            Some((a, b)) if a < d && d < b => {
                self.sigma_cap * sin_alpha_at_strain(d, self.eps_cap, self.delta)
            }
            _ => psi(hot, d, self.c_lo, self.delta),
        }
    }

    /// Whether gap d is admissible: inside [d_lo, d_max] and some chord in range meets the strain cap.
    #[inline]
    pub fn admissible(&self, d: f64) -> bool {
        d >= self.d_lo && d <= self.d_max && !self.cap_hi.is_some_and(|(a, b)| a < d && d < b)
    }

    /// The smallest admissible gap where M(d) ≥ ψ_req (the lightest design: l_A grows along ĉ), m.
    pub fn first_feasible(&self, hot: &Hot, psi_req: f64) -> Option<f64> {
        for i in 0..self.n {
            if self.bp_in[i] && self.mv[i] >= psi_req {
                return Some(self.bp[i]);
            }
            if i + 1 < self.n && self.seg_in[i] && self.mv[i + 1] >= psi_req {
                return Some(crossing(
                    |d| self.best_psi(hot, d) - psi_req,
                    self.bp[i],
                    self.bp[i + 1],
                ));
            }
        }
        None
    }

    /// Admissible gap intervals where M(d) ≥ ψ_req, in increasing order, m.
    pub fn feasible_intervals(&self, hot: &Hot, psi_req: f64) -> Intervals {
        let mut out = Intervals::default();
        let mut push = |p: f64, q: f64| out.push(p, q);
        for i in 0..self.n {
            let (p, mp) = (self.bp[i], self.mv[i]);
            if self.bp_in[i] && mp >= psi_req {
                push(p, p);
            }
            if i + 1 < self.n && self.seg_in[i] {
                let (q, mq) = (self.bp[i + 1], self.mv[i + 1]);
                let g = |d: f64| self.best_psi(hot, d) - psi_req;
                match (mp >= psi_req, mq >= psi_req) {
                    (true, true) => push(p, q),
                    (true, false) => push(p, crossing(g, p, q)),
                    (false, true) => push(crossing(g, p, q), q),
                    (false, false) => {}
                }
            }
        }
        out
    }

    /// Least strain of a design with ψ ≥ ψ_req: returns (gap, chord, strain). At each gap the chord
    /// is the largest that still meets the force, min(c_hi, c_ψ(d)); the resulting strain is
    /// monotone between the breakpoints (interval ends, the strain peak at c_hi and the crossings
    /// of ψ(·, c_hi) with ψ_req), so the least value is at one of them.
    pub fn least_strain(&self, hot: &Hot, psi_req: f64) -> Option<(f64, f64, f64)> {
        let delta = self.delta;
        let c_hi = self.c_hi;
        let mut best: Option<(f64, f64, f64)> = None;
        let fixed = self.c_lo == self.c_hi;
        for &(p, q) in self.feasible_intervals(hot, psi_req).as_slice() {
            // With one chord ψ(d, c) ≥ ψ_req on the whole interval and ε(·, c) is unimodal: the
            // ends suffice. Otherwise add the strain peak at c_hi and the crossings of ψ(·, c_hi).
            let mut cand = [p, q, p, p, p];
            let mut nc = 2;
            if !fixed {
                let pk = strain_peak_gap(c_hi, delta);
                if pk > p && pk < q {
                    cand[nc] = pk;
                    nc += 1;
                }
                if q > p {
                    let ds = argmax_unimodal(|d| dpsi_dgap(hot, d, c_hi, delta), p, q);
                    let g = |d: f64| psi(hot, d, c_hi, delta) - psi_req;
                    let (gp, gs, gq) = (g(p), g(ds), g(q));
                    if ds > p && (gp >= 0.0) != (gs >= 0.0) {
                        cand[nc] = crossing(g, p, ds);
                        nc += 1;
                    }
                    if ds < q && (gs >= 0.0) != (gq >= 0.0) {
                        cand[nc] = crossing(g, ds, q);
                        nc += 1;
                    }
                }
            }
            for &d in &cand[..nc] {
                let (c, e) = self.strain_at_force(hot, d, psi_req);
                if best.is_none_or(|b| e < b.2) {
                    best = Some((d, c, e));
                }
            }
        }
        best
    }

    /// At a feasible gap d: the largest chord in range with ψ ≥ ψ_req and its strain, (m, –).
    fn strain_at_force(&self, hot: &Hot, d: f64, psi_req: f64) -> (f64, f64) {
        let delta = self.delta;
        let at_hi = point(d, self.c_hi, delta);
        if at_hi.sin_alpha * hot.stress(at_hi.strain) >= psi_req {
            return (self.c_hi, at_hi.strain);
        }
        // ψ(d, ε) = σ(ε) sin α(d, ε) grows with ε: solve on [ε(d, c_hi), ε(d, ĉ(d))].
        let e_lo = at_hi.strain;
        let c_hat = self.chord_hat(d);
        let e_hi = point(d, c_hat, delta).strain;
        let g = |e: f64| hot.stress(e) * sin_alpha_at_strain(d, e, delta) - psi_req;
        if g(e_hi) < 0.0 || e_hi <= e_lo {
            return (c_hat, e_hi);
        }
        let e = crossing(g, e_lo, e_hi);
        let c = chord2_at_strain(d, e, delta).max(0.0).sqrt();
        // into [ĉ, c_hi] without assuming ĉ ≤ c_hi (clamp would panic on an empty interval)
        let c = c.min(self.c_hi).max(c_hat.min(self.c_hi));
        (c, point(d, c, delta).strain)
    }

    /// Least strain at chord c_hi over the admissible gaps (a lower bound of every design's strain).
    pub fn least_strain_bound(&self) -> f64 {
        (0..self.n)
            .filter(|&i| self.bp_in[i])
            .map(|i| point(self.bp[i], self.c_hi, self.delta).strain)
            .fold(f64::INFINITY, f64::min)
    }
}

//! The enumeration. Candidates are grouped in classes that share the stroke per cell, the gap range
//! and the chord range (disks × angle × notch diameter; disks × notch diameter for a continuous
//! angle); the class's exact breakpoint analysis (kernel) is done once, at the smallest least
//! memorized gap of the fibres, and cut at each fibre's own gap when needed.
//!
//! Every candidate is examined and counted, and passes through exact checks in this order (the
//! first that fails names its rejection):
//! 1. the class has an admissible gap at the smallest fibre gap (length, strain: whole class);
//! 2. notch pitch π D ≥ N_n p_min;
//! 3. force bound 2 N_n s · max M ≥ F over the base class (its gaps include every fibre's);
//! 4. the fibre's own gap range is admissible (length, strain);
//! 5. force 2 N_n s · max M ≥ F over that range — exact, M being the best pull at every gap;
//! 6. the rise-time lower bound.
//!
//! A feasible candidate's objective is then either computed, or skipped when a lower bound of it
//! cannot enter the current top N (the threshold is shared between threads; ties are never pruned
//! and the ranking breaks them by enumeration index, so the result does not depend on scheduling).
//! Lower bounds: mass ≥ ρ s 2 N_n N_s l_A(first admissible gap); strain ≥ the class's least
//! strain at c_hi, ≥ σ⁻¹(F/(2 N_n s sin α_max)), and ≥ the strain of any stronger candidate of the
//! same class (its least strain depends on F/(2 N_n s) alone and grows with it; candidates are
//! visited strongest first); margin is exact from the class.

use super::curves::roots_in_gap;
use super::kernel::{point, Class, ClassReject, Hot, MIN_MEMORIZED_GAP};
use super::speed;
use super::*;
use crate::model::constitutive::Constitutive;
use crate::model::material::Material;
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use std::cmp::Ordering as CmpOrdering;
use std::collections::BinaryHeap;
use std::sync::atomic::{AtomicU64, Ordering};

/// Total order key of an f64 that `AtomicU64::fetch_min` respects.
fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

fn unkey(k: u64) -> f64 {
    if k >> 63 == 1 {
        f64::from_bits(k & !(1 << 63))
    } else {
        f64::from_bits(!k)
    }
}

/// One fibre diameter with what the search needs of it.
struct Fiber {
    d: f64,
    area: f64,
    pitch: f64,
    /// Least memorized gap for this fibre, m, and its index in `Ctx::gaps`.
    g_min: f64,
    group: usize,
    t_lb: f64,
    speed_ok: bool,
    heat: Option<(f64, f64)>,
}

/// One (notches, fibre) pair with what every class needs of it.
#[derive(Clone, Copy)]
struct Pair {
    ni: usize,
    fi: usize,
    /// Force factor 2 N_n s, m².
    k: f64,
    /// N_n times the least notch pitch: the pitch rule is π D ≥ this, m.
    pitch_need: f64,
}

/// A class: disks, and either a continuous chord range (angle None) or one angle and diameter.
#[derive(Clone, Copy)]
struct ClassSpec {
    disks: u32,
    angle: Option<f64>,
    notch_diameter: f64,
    c_lo: f64,
    c_hi: f64,
}

struct Ctx<'a> {
    material: &'a Material,
    hot: Hot,
    req: &'a Requirement,
    space: &'a SearchSpace,
    objective: Objective,
    eps_cap: f64,
    cap_is_stress: bool,
    /// Distinct least memorized gaps of the fibres, increasing, m (classes are built for the first
    /// and restricted for the others).
    gaps: Vec<f64>,
    fibers: Vec<Fiber>,
    notches: Vec<u32>,
    /// The (notches, fibre) pairs in the order candidates are visited inside a class: increasing
    /// force factor for mass (light first), decreasing otherwise (strong first).
    order: Vec<Pair>,
    disks: (u32, u32),
    angles: Vec<f64>,
    diameters: Vec<f64>,
    n_classes: usize,
}

impl Ctx<'_> {
    fn class_spec(&self, ci: usize) -> ClassSpec {
        let nd = self.diameters.len();
        match &self.space.angles {
            Angles::Continuous { min, max } => {
                let dd = self.diameters[ci % nd];
                ClassSpec {
                    disks: self.disks.0 + (ci / nd) as u32,
                    angle: None,
                    notch_diameter: dd,
                    c_lo: dd * (0.5 * min).sin(),
                    c_hi: dd * (0.5 * max).sin(),
                }
            }
            Angles::List(_) => {
                let na = self.angles.len();
                let ai = ci % na;
                let di = (ci / na) % nd;
                let disks = self.disks.0 + (ci / (na * nd)) as u32;
                let b = self.angles[ai];
                let dd = self.diameters[di];
                let c = dd * (0.5 * b).sin();
                ClassSpec {
                    disks,
                    angle: Some(b),
                    notch_diameter: dd,
                    c_lo: c,
                    c_hi: c,
                }
            }
        }
    }

    /// Shortest envelope length that leaves the stroke and the least memorized gap of fibre
    /// group g: (N_s + 1) t + S + N_s g_min, m.
    fn needed_length(&self, spec: &ClassSpec, g: usize) -> f64 {
        let ns = (spec.disks - 1) as f64;
        (spec.disks as f64 * self.space.disk_thickness + self.req.stroke + ns * self.gaps[g])
            .max(self.req.min_length())
    }

    /// Least rest gap the contraction limit allows: (S/c_max − N_d t)/N_s, m.
    fn gap_floor(&self, disks: u32) -> f64 {
        let ns = (disks - 1) as f64;
        (self.req.min_length() - disks as f64 * self.space.disk_thickness) / ns
    }

    fn per_class(&self) -> u64 {
        (self.notches.len() * self.fibers.len()) as u64
    }

    fn class(&self, spec: &ClassSpec) -> Result<Class, ClassReject> {
        let ns = (spec.disks - 1) as f64;
        let delta = self.req.stroke / ns;
        let d_lo = (delta + self.gaps[0]).max(self.gap_floor(spec.disks));
        let d_max = (self.req.length - spec.disks as f64 * self.space.disk_thickness) / ns;
        Class::new(
            &self.hot,
            delta,
            d_lo,
            d_max,
            spec.c_lo,
            spec.c_hi,
            self.eps_cap,
        )
    }
}

/// A ranked candidate: what is needed to rebuild its design.
#[derive(Clone, Copy, Debug)]
struct Entry {
    score: f64,
    idx: u64,
    class: usize,
    notches: u32,
    fiber: usize,
    d: f64,
    c: f64,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == CmpOrdering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<CmpOrdering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> CmpOrdering {
        self.score.total_cmp(&o.score).then(self.idx.cmp(&o.idx))
    }
}

/// The best infeasible candidate so far: later stage first, then larger metric, then lower index.
#[derive(Clone, Copy, Debug)]
struct Closest {
    stage: u8,
    metric: f64,
    idx: u64,
    class: usize,
    notches: u32,
    fiber: usize,
}

impl Closest {
    fn better(&self, o: &Closest) -> bool {
        match self.stage.cmp(&o.stage) {
            CmpOrdering::Greater => true,
            CmpOrdering::Less => false,
            CmpOrdering::Equal => {
                self.metric > o.metric || self.metric == o.metric && self.idx < o.idx
            }
        }
    }
}

const STAGE_LENGTH: u8 = 0;
const STAGE_STRAIN: u8 = 1;
const STAGE_PITCH: u8 = 2;
const STAGE_FORCE: u8 = 3;
const STAGE_RISE: u8 = 4;

struct Local {
    heap: BinaryHeap<Entry>,
    stats: SearchStats,
    closest: Option<Closest>,
    /// Per-class scratch, reused across classes.
    scratch: Scratch,
}

impl Local {
    fn new() -> Self {
        Local {
            heap: BinaryHeap::new(),
            stats: SearchStats::default(),
            closest: None,
            scratch: Scratch::default(),
        }
    }

    fn near(&mut self, c: Closest) {
        if self.closest.is_none_or(|o| c.better(&o)) {
            self.closest = Some(c);
        }
    }

    /// Tracks the closest infeasible candidate only while this thread has found nothing feasible:
    /// a shortfall is reported only when no thread has.
    #[inline]
    fn near_if_none(&mut self, c: impl FnOnce() -> Closest) {
        if self.stats.feasible == 0 {
            self.near(c());
        }
    }

    fn threshold(&self, shared: &AtomicU64, top: usize) -> f64 {
        let t = unkey(shared.load(Ordering::Relaxed));
        if self.heap.len() >= top {
            t.min(self.heap.peek().map_or(f64::INFINITY, |e| e.score))
        } else {
            t
        }
    }

    fn offer(&mut self, e: Entry, top: usize, shared: &AtomicU64) {
        if self.heap.len() < top {
            self.heap.push(e);
        } else if self.heap.peek().is_some_and(|w| e < *w) {
            self.heap.pop();
            self.heap.push(e);
        } else {
            return;
        }
        if self.heap.len() >= top {
            if let Some(w) = self.heap.peek() {
                shared.fetch_min(key(w.score), Ordering::Relaxed);
            }
        }
    }

    fn merge(mut self, o: Local, top: usize) -> Local {
        for e in o.heap {
            if self.heap.len() < top {
                self.heap.push(e);
            } else if self.heap.peek().is_some_and(|w| e < *w) {
                self.heap.pop();
                self.heap.push(e);
            }
        }
        self.stats.add(&o.stats);
        if let Some(c) = o.closest {
            self.near(c);
        }
        self
    }
}

/// Searches the space for designs that meet the requirement, best first by `objective`.
///
/// `progress`, if given, is called with the number of candidates just examined (one call per
/// class), from worker threads; the sum of its arguments is `evaluated`. Nothing is printed.
pub fn search(
    material: &Material,
    req: &Requirement,
    space: &SearchSpace,
    objective: Objective,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<SearchOutcome, DesignError> {
    let ctx = prepare(material, req, space, objective)?;
    let top = space.top;
    let shared = AtomicU64::new(key(f64::INFINITY));
    let visit = |mut local: Local, ci| {
        examine(&ctx, &mut local, ci, &shared);
        if let Some(p) = progress {
            p(ctx.per_class());
        }
        local
    };
    // in parallel over the classes with the `parallel` feature (the default), else in order
    #[cfg(feature = "parallel")]
    let local = (0..ctx.n_classes)
        .into_par_iter()
        .fold(Local::new, visit)
        .reduce(Local::new, |a, b| a.merge(b, top));
    #[cfg(not(feature = "parallel"))]
    let local = (0..ctx.n_classes)
        .fold(Local::new(), visit)
        .merge(Local::new(), top);
    let mut entries = local.heap.into_vec();
    entries.sort();
    let mut designs: Vec<Design> = entries.iter().map(|e| make_design(&ctx, e)).collect();
    // Scores that agree to 1e-9 are ties (the mass optimum is degenerate: mass ∝ F S/(σ ε) at the
    // limits); among ties prefer fewer parts: fewer disks, then fewer notches. The sort is stable.
    let score = |k: usize| entries[k].score;
    let mut order: Vec<usize> = (0..designs.len()).collect();
    order.sort_by(|&a, &b| {
        let (sa, sb) = (score(a), score(b));
        if (sa - sb).abs() <= 1e-9 * sa.abs().max(sb.abs()) {
            (designs[a].disks, designs[a].notches).cmp(&(designs[b].disks, designs[b].notches))
        } else {
            sa.total_cmp(&sb)
        }
    });
    designs = order.into_iter().map(|k| designs[k].clone()).collect();
    let infeasible = if local.stats.feasible == 0 {
        local.closest.map(|c| shortfall(&ctx, &c))
    } else {
        None
    };
    Ok(SearchOutcome {
        designs,
        evaluated: local.stats.candidates,
        stats: local.stats,
        objective,
        infeasible,
    })
}

/// The discrete grid of a search: validated inputs and the ranges that defaults resolve to.
struct Grid {
    diameters: Vec<f64>,
    notches: (u32, u32),
    disks: (u32, u32),
    angles: Vec<f64>,
    n_classes: usize,
    total: u64,
}

/// The grid of a search: the requirement and the space validated, and the default notch and disk
/// ranges resolved.
fn grid(req: &Requirement, space: &SearchSpace) -> Result<Grid, DesignError> {
    req.validate()?;
    space.angles.validate()?;
    validate_space(space)?;
    let diameters = notch_diameters(space, req.max_notch_diameter())?;
    let d_big = diameters.iter().cloned().fold(0.0, f64::max);
    let notches = match space.notches {
        Some(range) => checked_range("notches", range)?,
        None => {
            let p = space
                .fiber_diameters
                .iter()
                .map(|&d| req.min_pitch(d))
                .fold(f64::INFINITY, f64::min);
            let n = ((PI * d_big / p) * (1.0 + 1e-12)).floor();
            (2, (n.min(DEFAULT_MAX_NOTCHES as f64) as u32).max(2))
        }
    };
    let disks = match space.disks {
        Some(range) => checked_range("disks", range)?,
        None => (2, default_max_disks(req, space.disk_thickness)),
    };
    let angles = match &space.angles {
        Angles::List(v) => v.clone(),
        Angles::Continuous { .. } => Vec::new(),
    };
    let n_disks = (disks.1 - disks.0 + 1) as usize;
    let n_classes = match &space.angles {
        Angles::Continuous { .. } => n_disks * diameters.len(),
        Angles::List(_) => n_disks * angles.len() * diameters.len(),
    };
    let total = n_classes as u128
        * (notches.1 - notches.0 + 1) as u128
        * space.fiber_diameters.len() as u128;
    if total > 1u128 << 40 {
        return Err(invalid(
            "search space",
            format!("{total} candidates is more than this search handles"),
        ));
    }
    Ok(Grid {
        diameters,
        notches,
        disks,
        angles,
        n_classes,
        total: total as u64,
    })
}

/// The search space's own values: fibre diameters, disk thickness, memorized gap and `top`.
fn validate_space(space: &SearchSpace) -> Result<(), DesignError> {
    if space.fiber_diameters.is_empty() {
        return Err(invalid("fiber_diameters", "the list is empty"));
    }
    if let Some(d) = space
        .fiber_diameters
        .iter()
        .find(|d| !(d.is_finite() && **d > 0.0))
    {
        return Err(invalid("fiber_diameters", format!("{d} m is not > 0")));
    }
    if !(space.disk_thickness.is_finite() && space.disk_thickness >= 0.0) {
        return Err(invalid("disk_thickness", "must be ≥ 0 m"));
    }
    if let Some(g) = space.min_memorized_gap {
        if !(g.is_finite() && g >= 0.0) {
            return Err(invalid("min_memorized_gap", "must be ≥ 0 m"));
        }
    }
    if space.top == 0 {
        return Err(invalid("top", "must be at least 1"));
    }
    Ok(())
}

/// The notch circle diameters searched: the envelope's (less clearance, `d_notch_max`) or a list
/// within it.
fn notch_diameters(space: &SearchSpace, d_notch_max: f64) -> Result<Vec<f64>, DesignError> {
    match &space.notch_diameters {
        NotchDiameters::Envelope => Ok(vec![d_notch_max]),
        NotchDiameters::List(v) => {
            if v.is_empty() {
                return Err(invalid("notch_diameters", "the list is empty"));
            }
            if let Some(d) = v
                .iter()
                .find(|d| !(d.is_finite() && **d > 0.0 && **d <= d_notch_max * (1.0 + 1e-12)))
            {
                return Err(invalid(
                    "notch_diameters",
                    format!("{d} m is not in (0, {d_notch_max}] (envelope less clearance)"),
                ));
            }
            Ok(v.clone())
        }
    }
}

/// A given range of notches or disks, 2 ≤ min ≤ max ≤ 100000.
fn checked_range(name: &'static str, (a, b): (u32, u32)) -> Result<(u32, u32), DesignError> {
    if !(2 <= a && a <= b && b <= 100_000) {
        return Err(invalid(
            name,
            format!("range {a}..={b} must satisfy 2 ≤ min ≤ max ≤ 100000"),
        ));
    }
    Ok((a, b))
}

/// Number of candidates a search of this space examines (its `evaluated`), for sizing a progress
/// bar before the search starts; the same validation as [`search`].
pub fn candidate_count(req: &Requirement, space: &SearchSpace) -> Result<u64, DesignError> {
    Ok(grid(req, space)?.total)
}

/// The search's context: its grid, the strain cap (the strain limit, or the stress limit's
/// strain on the hot branch where that is lower), the fibres and the (notches, fibre) pairs in the
/// order the objective visits them.
fn prepare<'a>(
    material: &'a Material,
    req: &'a Requirement,
    space: &'a SearchSpace,
    objective: Objective,
) -> Result<Ctx<'a>, DesignError> {
    let Grid {
        diameters,
        notches,
        disks,
        angles,
        n_classes,
        total: _,
    } = grid(req, space)?;
    validate_speed(space, objective)?;
    let law = Constitutive::new(material);
    let hot = Hot::new(law);
    let mut eps_cap = req.max_strain;
    let mut cap_is_stress = false;
    if let Some(s) = req.max_stress {
        let e = hot.strain_at(s);
        if e < eps_cap {
            eps_cap = e;
            cap_is_stress = true;
        }
    }
    if !(eps_cap > 0.0 && eps_cap.is_finite()) {
        return Err(invalid("max_stress", "allows no strain at all"));
    }
    let (fibers, gaps) = fibers(material, req, space);
    let notches: Vec<u32> = (notches.0..=notches.1).collect();
    let mut order: Vec<Pair> = notches
        .iter()
        .enumerate()
        .flat_map(|(ni, &nn)| {
            fibers.iter().enumerate().map(move |(fi, f)| Pair {
                ni,
                fi,
                k: 2.0 * nn as f64 * f.area,
                pitch_need: nn as f64 * f.pitch,
            })
        })
        .collect();
    if objective == Objective::Mass {
        order.sort_by(|a, b| a.k.total_cmp(&b.k));
    } else {
        order.sort_by(|a, b| b.k.total_cmp(&a.k));
    }
    Ok(Ctx {
        material,
        hot,
        req,
        space,
        objective,
        eps_cap,
        cap_is_stress,
        gaps,
        fibers,
        notches,
        order,
        disks,
        angles,
        diameters,
        n_classes,
    })
}

/// The speed inputs: a positive current per fibre and ambient where given, and given where the
/// objective is the rise time.
fn validate_speed(space: &SearchSpace, objective: Objective) -> Result<(), DesignError> {
    if let Some(sp) = &space.speed {
        if !(sp.current_per_fiber.is_finite() && sp.current_per_fiber > 0.0) {
            return Err(invalid("current_per_fiber", "must be > 0 A"));
        }
        if !(sp.ambient.is_finite() && sp.ambient > 0.0) {
            return Err(invalid("ambient", "must be > 0 K"));
        }
    } else if objective == Objective::RiseTime {
        return Err(invalid(
            "objective",
            "rise-time needs a current per fibre (SearchSpace::speed)",
        ));
    }
    Ok(())
}

/// The fibres searched, with their pitch, least memorized gap and rise-time bound, and the
/// distinct least gaps (ascending) that group them.
fn fibers(material: &Material, req: &Requirement, space: &SearchSpace) -> (Vec<Fiber>, Vec<f64>) {
    let mut fibers: Vec<Fiber> = space
        .fiber_diameters
        .iter()
        .map(|&d| {
            let (t_lb, heat) = match &space.speed {
                Some(sp) => (
                    speed::rise_time_lower_bound(material, d, sp),
                    Some(speed::heating_constants(material, d, sp)),
                ),
                None => (0.0, None),
            };
            let speed_ok = match (req.max_rise_time, &space.speed) {
                (Some(t), Some(_)) => t_lb <= t,
                _ => true,
            };
            Fiber {
                d,
                area: PI * d * d / 4.0,
                pitch: req.min_pitch(d),
                g_min: space
                    .min_memorized_gap
                    .unwrap_or(MEMORIZED_GAP_PER_DIAMETER * d)
                    .max(MIN_MEMORIZED_GAP),
                group: 0,
                t_lb,
                speed_ok,
                heat,
            }
        })
        .collect();
    let mut gaps: Vec<f64> = fibers.iter().map(|f| f.g_min).collect();
    gaps.sort_by(f64::total_cmp);
    gaps.dedup();
    for f in &mut fibers {
        f.group = gaps.iter().position(|&g| g == f.g_min).unwrap_or(0);
    }
    (fibers, gaps)
}

/// Most disks the envelope allows: rest gaps of at least max(0.5 mm, S/N_s), at most 200.
fn default_max_disks(req: &Requirement, t: f64) -> u32 {
    let mut best = 2;
    for n in 2..=DEFAULT_MAX_DISKS {
        let room = req.length - n as f64 * t;
        if room > req.stroke && room >= DEFAULT_MIN_REST_GAP * (n - 1) as f64 {
            best = n;
        }
    }
    best
}

/// Examines every candidate of class `ci`.
fn examine(ctx: &Ctx, local: &mut Local, ci: usize, shared: &AtomicU64) {
    let spec = ctx.class_spec(ci);
    local.stats.candidates += ctx.per_class();
    let Some(base) = base_class(ctx, local, ci, &spec) else {
        return;
    };
    let scan = ClassScan {
        ci,
        idx0: ci as u64 * ctx.per_class(),
        ns: (spec.disks - 1) as f64,
        pi_d: PI * spec.notch_diameter,
        spec,
        base,
    };
    let mut scratch = std::mem::take(&mut local.scratch);
    scratch.reset(ctx.gaps.len());
    for pair in &ctx.order {
        examine_pair(ctx, local, &scan, &mut scratch, pair, shared);
    }
    local.scratch = scratch;
}

/// The class at the smallest fibre gap, or None with the whole class rejected (counted, and
/// offered as the closest candidate by its first index).
fn base_class(ctx: &Ctx, local: &mut Local, ci: usize, spec: &ClassSpec) -> Option<Class> {
    let per = ctx.per_class();
    let first = |stage, metric| Closest {
        stage,
        metric,
        idx: ci as u64 * per,
        class: ci,
        notches: ctx.notches[0],
        fiber: 0,
    };
    match ctx.class(spec) {
        Ok(c) => Some(c),
        Err(ClassReject::Envelope) => {
            local.stats.rejected_length += per;
            local.near(first(
                STAGE_LENGTH,
                ctx.req.length - ctx.needed_length(spec, 0),
            ));
            None
        }
        Err(ClassReject::Strain(least)) => {
            local.stats.rejected_strain += per;
            local.near(first(STAGE_STRAIN, -least));
            None
        }
    }
}

/// One class being examined: its spec, the class at the smallest fibre gap, and what every
/// candidate of it shares.
struct ClassScan {
    ci: usize,
    spec: ClassSpec,
    base: Class,
    /// Enumeration index of the class's first candidate.
    idx0: u64,
    /// Cells N_s.
    ns: f64,
    /// π D of the notch circle, m.
    pi_d: f64,
}

/// Per-class scratch, per fibre group (kept in `Local` and reused across classes).
#[derive(Default)]
struct Scratch {
    /// The class restricted to the group's gap range, built when first needed.
    restricted: Vec<Option<Result<Class, ClassReject>>>,
    strain: StrainBounds,
}

/// The strain objective's lower bounds in a class. Its least strain depends on ψ_req = F/K alone
/// and does not decrease as ψ_req grows, so (candidates visited by decreasing K) the last strain
/// solved bounds every later candidate's of the same class and group from below.
#[derive(Default)]
struct StrainBounds {
    /// Largest strain solved so far, per group.
    seen: Vec<f64>,
    /// The class's least strain at c_hi, per group (NaN until needed).
    bound: Vec<f64>,
    /// The last threshold and its stress σ(thr).
    sigma_thr: (f64, f64),
}

impl Scratch {
    fn reset(&mut self, n_groups: usize) {
        self.restricted.clear();
        self.restricted.resize(n_groups, None);
        self.strain.seen.clear();
        self.strain.seen.resize(n_groups, 0.0);
        self.strain.bound.clear();
        self.strain.bound.resize(n_groups, f64::NAN);
        self.strain.sigma_thr = (f64::NAN, f64::INFINITY);
    }
}

/// One (notches, fibre) candidate of a class, by its enumeration index.
#[derive(Clone, Copy)]
struct Slot {
    idx: u64,
    class: usize,
    notches: u32,
    fiber: usize,
}

impl Slot {
    fn closest(&self, stage: u8, metric: f64) -> Closest {
        Closest {
            stage,
            metric,
            idx: self.idx,
            class: self.class,
            notches: self.notches,
            fiber: self.fiber,
        }
    }

    fn entry(&self, score: f64, d: f64, c: f64) -> Entry {
        Entry {
            score,
            idx: self.idx,
            class: self.class,
            notches: self.notches,
            fiber: self.fiber,
            d,
            c,
        }
    }
}

/// Examines one (notches, fibre) candidate of a class: the exact checks in order (pitch, force
/// bound over the base class, the fibre group's gap range, force, rise-time bound), counting the
/// first that fails; a feasible candidate is then scored by the objective and offered, unless a
/// lower bound of its score cannot enter the top N.
fn examine_pair(
    ctx: &Ctx,
    local: &mut Local,
    scan: &ClassScan,
    scratch: &mut Scratch,
    pair: &Pair,
    shared: &AtomicU64,
) {
    let slot = Slot {
        idx: scan.idx0 + (pair.ni * ctx.fibers.len() + pair.fi) as u64,
        class: scan.ci,
        notches: ctx.notches[pair.ni],
        fiber: pair.fi,
    };
    let (k, force, fib) = (pair.k, ctx.req.force, &ctx.fibers[pair.fi]);
    // π D/N_n ≥ p_min, as π D ≥ N_n p_min.
    if scan.pi_d < pair.pitch_need {
        local.stats.rejected_pitch += 1;
        local.near_if_none(|| slot.closest(STAGE_PITCH, scan.pi_d / pair.pitch_need));
        return;
    }
    // The base class's range of gaps contains every fibre group's: its best pull bounds them all.
    if k * scan.base.psi_max < force {
        local.stats.rejected_force += 1;
        local.near_if_none(|| slot.closest(STAGE_FORCE, k * scan.base.psi_max / force));
        return;
    }
    let g = fib.group;
    let class = match group_class(ctx, scan, &mut scratch.restricted, g) {
        Ok(c) => c,
        Err(ClassReject::Envelope) => {
            local.stats.rejected_length += 1;
            local.near_if_none(|| {
                let short = ctx.req.length - ctx.needed_length(&scan.spec, g);
                slot.closest(STAGE_LENGTH, short)
            });
            return;
        }
        Err(ClassReject::Strain(least)) => {
            local.stats.rejected_strain += 1;
            local.near_if_none(|| slot.closest(STAGE_STRAIN, -least));
            return;
        }
    };
    let f_max = k * class.psi_max;
    if f_max < force {
        local.stats.rejected_force += 1;
        local.near_if_none(|| slot.closest(STAGE_FORCE, f_max / force));
        return;
    }
    if !fib.speed_ok {
        local.stats.rejected_rise_time += 1;
        local.near_if_none(|| slot.closest(STAGE_RISE, -fib.t_lb));
        return;
    }
    local.stats.feasible += 1;
    let feasible = Feasible {
        class,
        fib,
        group: g,
        k,
        f_max,
        ns: scan.ns,
    };
    score_and_offer(ctx, local, &mut scratch.strain, &feasible, slot, shared);
}

/// A feasible candidate: what its objective needs.
struct Feasible<'a> {
    class: &'a Class,
    fib: &'a Fiber,
    group: usize,
    /// Force factor 2 N_n s, m².
    k: f64,
    /// Its best pull over its gap range, N.
    f_max: f64,
    /// Cells N_s.
    ns: f64,
}

/// Scores a feasible candidate by the objective and offers it to the top N, or counts it as pruned
/// when a lower bound of its score cannot enter.
fn score_and_offer(
    ctx: &Ctx,
    local: &mut Local,
    strain: &mut StrainBounds,
    f: &Feasible,
    slot: Slot,
    shared: &AtomicU64,
) {
    let force = ctx.req.force;
    let psi_req = force / f.k;
    let thr = local.threshold(shared, ctx.space.top);
    let scored = match ctx.objective {
        Objective::Margin => margin_point(f.class, f.f_max, force, thr),
        Objective::Mass => mass_point(ctx, f.class, f.fib, slot.notches, f.ns, psi_req, thr),
        Objective::Strain => strain_point(&ctx.hot, f.class, strain, f.group, psi_req, thr),
        Objective::RiseTime => Some(rise_time_point(ctx, f.class, f.fib, f.k)),
    };
    match scored {
        None => local.stats.pruned_by_objective += 1,
        Some((score, d, c)) => {
            local.stats.solved += 1;
            local.offer(slot.entry(score, d, c), ctx.space.top, shared);
        }
    }
}

/// The class of fibre group `g`: the base class for group 0, else the base class restricted to
/// the group's larger least memorized gap (built once per class and group).
fn group_class<'a>(
    ctx: &Ctx,
    scan: &'a ClassScan,
    restricted: &'a mut [Option<Result<Class, ClassReject>>],
    g: usize,
) -> Result<&'a Class, ClassReject> {
    if g == 0 {
        return Ok(&scan.base);
    }
    let base = &scan.base;
    match restricted[g].get_or_insert_with(|| {
        base.restrict(
            &ctx.hot,
            (base.delta + ctx.gaps[g]).max(ctx.gap_floor(scan.spec.disks)),
        )
    }) {
        Ok(c) => Ok(c),
        Err(e) => Err(*e),
    }
}

/// Margin: exact from the class, at its strongest point; (score −(F_max/F − 1), gap, chord), or
/// None when it cannot enter the top N.
fn margin_point(class: &Class, f_max: f64, force: f64, thr: f64) -> Option<(f64, f64, f64)> {
    let score = -(f_max / force - 1.0);
    if score > thr {
        return None;
    }
    let d = class.d_psi_max;
    Some((score, d, class.chord_hat(d)))
}

/// Mass: the fibre mass at the shortest feasible gap; (score, gap, chord), or None when the
/// lower bound ρ s 2 N_n N_s l_A(first admissible gap) cannot enter the top N.
fn mass_point(
    ctx: &Ctx,
    class: &Class,
    fib: &Fiber,
    nn: u32,
    ns: f64,
    psi_req: f64,
    thr: f64,
) -> Option<(f64, f64, f64)> {
    let per_la = ctx.material.density * fib.area * 2.0 * nn as f64 * ns;
    if per_la * class.la_min > thr {
        return None;
    }
    let d = class
        .first_feasible(&ctx.hot, psi_req)
        .unwrap_or(class.d_psi_max);
    let c = class.chord_hat(d);
    Some((per_la * point(d, c, class.delta).la, d, c))
}

/// Strain: the least fibre strain that still meets the force; (strain, gap, chord), or None when
/// a lower bound (the class's, the last one solved in the group, σ⁻¹(ψ_req / sin α_max)) cannot
/// enter the top N.
fn strain_point(
    hot: &Hot,
    class: &Class,
    bounds: &mut StrainBounds,
    g: usize,
    psi_req: f64,
    thr: f64,
) -> Option<(f64, f64, f64)> {
    // ε ≥ σ⁻¹(ψ_req / sin α_max): compared in stress, σ(thr) cached per threshold.
    if thr != bounds.sigma_thr.0 {
        bounds.sigma_thr = (thr, hot.stress(thr));
    }
    if bounds.bound[g].is_nan() {
        bounds.bound[g] = class.least_strain_bound();
    }
    if bounds.bound[g].max(bounds.seen[g]) > thr || psi_req > class.sin_max * bounds.sigma_thr.1 {
        return None;
    }
    let (d, c, e) = class.least_strain(hot, psi_req).unwrap_or_else(|| {
        let d = class.d_psi_max;
        let c = class.chord_hat(d);
        (d, c, point(d, c, class.delta).strain)
    });
    bounds.seen[g] = bounds.seen[g].max(e);
    Some((e, d, c))
}

/// Rise time: the heating-time estimate at the class's strongest point (∞ without a speed);
/// (score, gap, chord), never pruned.
fn rise_time_point(ctx: &Ctx, class: &Class, fib: &Fiber, k: f64) -> (f64, f64, f64) {
    let d = class.d_psi_max;
    let c = class.chord_hat(d);
    let score = match (&ctx.space.speed, fib.heat) {
        (Some(sp), Some(h)) => {
            let sin_a = point(d, c, class.delta).sin_alpha;
            speed::heating_time_estimate(ctx.material, h, ctx.req.force / (k * sin_a), sp)
        }
        _ => f64::INFINITY,
    };
    (score, d, c)
}

/// Offset angle and notch diameter of a class at chord c (continuous: β = 2 asin(c/D)).
fn angle_and_diameter(spec: &ClassSpec, c: f64) -> (f64, f64) {
    let dd = spec.notch_diameter;
    match spec.angle {
        Some(b) => (b, dd),
        None => (2.0 * (c / dd).clamp(0.0, 1.0).asin(), dd),
    }
}

/// The full report of one candidate at gap d and chord c.
fn design_at(ctx: &Ctx, ci: usize, nn: u32, fi: usize, d: f64, c: f64) -> Design {
    let spec = ctx.class_spec(ci);
    let fib = &ctx.fibers[fi];
    let hot = &ctx.hot;
    let ns = spec.disks - 1;
    let t = ctx.space.disk_thickness;
    let delta = ctx.req.stroke / ns as f64;
    let (beta, dn) = angle_and_diameter(&spec, c);
    let k = 2.0 * nn as f64 * fib.area;
    let p = point(d, c, delta);
    let stress = hot.stress(p.strain);
    let force = k * p.sin_alpha * stress;
    let len = |gap: f64| ns as f64 * gap + spec.disks as f64 * t;
    let length = len(d);
    let roots = roots_in_gap(hot, k, c, delta, fib.g_min, ctx.req.force);
    // Feasible interval at this chord: force, strain cap and envelope.
    let d_max = (ctx.req.length - spec.disks as f64 * t) / ns as f64;
    let d_floor = (delta + fib.g_min).max(ctx.gap_floor(spec.disks));
    let (lo, hi) = Class::new(hot, delta, d_floor, d_max, c, c, ctx.eps_cap)
        .ok()
        .map(|cl| cl.feasible_intervals(hot, ctx.req.force / k))
        .and_then(|iv| {
            iv.as_slice().iter().copied().min_by(|a, b| {
                let da = if d < a.0 { a.0 - d } else { (d - a.1).max(0.0) };
                let db = if d < b.0 { b.0 - d } else { (d - b.1).max(0.0) };
                da.total_cmp(&db)
            })
        })
        .map_or((d, d), |(a, b)| (a.min(d), b.max(d)));
    let heating = match (&ctx.space.speed, fib.heat) {
        (Some(sp), Some(h)) => {
            let e = speed::heating_time_estimate(
                ctx.material,
                h,
                ctx.req.force / (k * p.sin_alpha),
                sp,
            );
            e.is_finite().then_some(e)
        }
        _ => None,
    };
    Design {
        disks: spec.disks,
        notches: nn,
        offset_angle_deg: beta.to_degrees(),
        notch_diameter_m: dn,
        fiber_diameter_m: fib.d,
        disk_thickness_m: t,
        gap_m: d,
        length_m: length,
        memorized_length_m: length - ctx.req.stroke,
        stroke_m: ctx.req.stroke,
        force_N: force,
        margin: force / ctx.req.force - 1.0,
        fiber_strain: p.strain,
        fiber_stress_Pa: stress,
        gain: 1.0 / p.sin_alpha,
        fiber_mass_kg: ctx.material.density * fib.area * p.la * (2 * nn * ns) as f64,
        fiber_count: 2 * nn * ns,
        notch_pitch_m: PI * dn / nn as f64,
        // a design solved onto a 172 MPa stress limit is not short-lived by rounding
        short_lived: stress > LONG_LIFE_STRESS * (1.0 + 1e-9),
        force_root_short_m: roots.short.map(len),
        force_root_long_m: roots.long.map(len),
        max_force_N: roots.max_force,
        max_force_length_m: len(roots.d_max_force),
        feasible_length_min_m: len(lo),
        feasible_length_max_m: len(hi),
        heating_time_estimate_s: heating,
        rise_time_s: None,
        cooling_time_s: None,
    }
}

fn make_design(ctx: &Ctx, e: &Entry) -> Design {
    design_at(ctx, e.class, e.notches, e.fiber, e.d, e.c)
}

fn shortfall(ctx: &Ctx, c: &Closest) -> Shortfall {
    let spec = ctx.class_spec(c.class);
    let fib = &ctx.fibers[c.fiber];
    let candidate = Candidate {
        disks: spec.disks,
        notches: c.notches,
        offset_angle_deg: spec.angle.map(f64::to_degrees),
        notch_diameter_m: spec.notch_diameter,
        fiber_diameter_m: fib.d,
    };
    let mm = |x: f64| x * 1e3;
    let req = ctx.req;
    let limit_name = if ctx.cap_is_stress {
        "stress"
    } else {
        "strain"
    };
    match c.stage {
        STAGE_LENGTH => {
            let need = req.length - c.metric;
            Shortfall {
                requirement: Failing::Length,
                required: need,
                achieved: req.length,
                limited_by: None,
                message: format!(
                    "length: the {:.3} mm envelope leaves no room for the {:.3} mm stroke with {} disks of {:.3} mm: that needs more than {:.3} mm ({:.3} mm short)",
                    mm(req.length), mm(req.stroke), spec.disks, mm(ctx.space.disk_thickness), mm(need), mm(need - req.length)
                ),
                candidate,
                design: None,
            }
        }
        STAGE_STRAIN => {
            let least = -c.metric;
            Shortfall {
                requirement: Failing::Strain,
                required: ctx.eps_cap,
                achieved: least,
                limited_by: None,
                message: format!(
                    "{limit_name}: with {} disks the least fibre strain at this stroke is {:.3} %, above the {:.3} % the {limit_name} limit allows ({:.3} points over)",
                    spec.disks, least * 100.0, ctx.eps_cap * 100.0, (least - ctx.eps_cap) * 100.0
                ),
                candidate,
                design: None,
            }
        }
        STAGE_PITCH => {
            let pitch = PI * spec.notch_diameter / c.notches as f64;
            Shortfall {
                requirement: Failing::NotchPitch,
                required: fib.pitch,
                achieved: pitch,
                limited_by: None,
                message: format!(
                    "notch pitch: {} notches on a {:.3} mm circle are {:.3} mm apart, below the {:.3} mm minimum for {:.0} µm fibre ({:.0} % short)",
                    c.notches, mm(spec.notch_diameter), mm(pitch), mm(fib.pitch), fib.d * 1e6, (1.0 - pitch / fib.pitch) * 100.0
                ),
                candidate,
                design: None,
            }
        }
        _ => speed_or_force_shortfall(ctx, c, &spec, candidate),
    }
}

/// The shortfall of a candidate that fails on force or rise time, with the candidate at its
/// strongest point.
fn speed_or_force_shortfall(
    ctx: &Ctx,
    c: &Closest,
    spec: &ClassSpec,
    candidate: Candidate,
) -> Shortfall {
    let fib = &ctx.fibers[c.fiber];
    let mm = |x: f64| x * 1e3;
    let req = ctx.req;
    let (design, limited_by) = strongest(ctx, c, spec);
    if c.stage == STAGE_RISE {
        let t = req.max_rise_time.unwrap_or(f64::NAN);
        Shortfall {
            requirement: Failing::RiseTime,
            required: t,
            achieved: fib.t_lb,
            limited_by: None,
            message: format!(
                "rise time: the candidates that pull {:.3} N use {:.0} µm fibre or thicker, which cannot heat to A_s in under {:.1} ms at this current (needs ≥ {:.1} ms)",
                req.force, fib.d * 1e6, t * 1e3, fib.t_lb * 1e3
            ),
            candidate,
            design,
        }
    } else {
        let achieved = c.metric * req.force;
        let why = match limited_by {
            Some(Limit::Length) => "limited by the envelope length",
            Some(Limit::Strain) => "limited by the fibre strain limit",
            Some(Limit::Stress) => "limited by the fibre stress limit",
            Some(Limit::Peak) => "at the peak of its force-length curve",
            Some(Limit::MemorizedGap) => "limited by the least memorized gap",
            None => "",
        };
        Shortfall {
            requirement: Failing::Force,
            required: req.force,
            achieved,
            limited_by,
            message: format!(
                "force: the strongest buildable candidate ({} disks, {} notches, {:.0} µm fibre) pulls {:.3} N at {:.3} mm stroke, {:.3} N ({:.1} %) short of {:.3} N, {why}",
                spec.disks, c.notches, fib.d * 1e6, achieved, mm(req.stroke), req.force - achieved, (1.0 - c.metric) * 100.0, req.force
            ),
            candidate,
            design,
        }
    }
}

/// A candidate at its strongest point (its class restricted to the buildable gaps), and what
/// stops it pulling more there; none where the class cannot be built.
fn strongest(ctx: &Ctx, c: &Closest, spec: &ClassSpec) -> (Option<Design>, Option<Limit>) {
    let fib = &ctx.fibers[c.fiber];
    let class = ctx
        .class(spec)
        .and_then(|b| {
            b.restrict(
                &ctx.hot,
                (b.delta + fib.g_min).max(ctx.gap_floor(spec.disks)),
            )
        })
        .ok();
    match &class {
        Some(cl) => {
            let d = cl.d_psi_max;
            let chord = cl.chord_hat(d);
            let lim = if d >= cl.d_max {
                Limit::Length
            } else if d <= cl.d_lo {
                Limit::MemorizedGap
            } else if chord > cl.c_lo
                || point(d, chord, cl.delta).strain >= cl.eps_cap * (1.0 - 1e-9)
            {
                if ctx.cap_is_stress {
                    Limit::Stress
                } else {
                    Limit::Strain
                }
            } else {
                Limit::Peak
            };
            (
                Some(design_at(ctx, c.class, c.notches, c.fiber, d, chord)),
                Some(lim),
            )
        }
        None => (None, None),
    }
}

//! Woven designs whose force requirement holds over the whole stroke, not only at its extended end.
//!
//! A design whose memorized length is the contracted end of its stroke pulls nothing there. For a
//! fixed geometry the hot pull grows with the extension x from the memorized length (the fibre
//! length l = √(d² + c²) and sin α = d/l both grow with the gap), so the least pull over a stroke
//! S that starts at a pre-extension x₀ is the pull at x₀ **[derived]**. Such a design is, at its
//! contracted end, a design of the exact search ([`super::search()`]) for the stroke x₀ in the
//! envelope shortened by S; its rest (extended) state is S further, at gap d + S/N_s with the same
//! memorized gap, where its strain, stress, length and contraction are checked exactly. The
//! pre-extension is searched over [`PRE_EXTENSIONS`] × S and the designs merged by the objective.

use super::kernel::{point, Hot};
use super::*;
use crate::model::constitutive::Constitutive;
use crate::model::material::Material;

/// Pre-extensions x₀ searched, in strokes.
pub const PRE_EXTENSIONS: [f64; 7] = [0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// Fractions of the proportional room x₀/(x₀ + S) the contracted end's strain and stress may use
/// (the strain grows faster than the extension: l = √(d² + c²) is convex in d).
pub const SLACKS: [f64; 3] = [0.97, 0.9, 0.75];

/// Every (pre-extension, slack) pair searched.
fn grid() -> impl Iterator<Item = (f64, f64)> {
    PRE_EXTENSIONS
        .into_iter()
        .flat_map(|k| SLACKS.into_iter().map(move |f| (k, f)))
}

/// Candidates a whole-stroke search examines (every pre-extension's search).
pub fn whole_stroke_candidate_count(
    req: &Requirement,
    space: &SearchSpace,
) -> Result<u64, DesignError> {
    let mut n = 0;
    for (k, f) in grid() {
        if let Some(r) = inner_requirement(req, k, f) {
            n += candidate_count(&r, space).unwrap_or(0);
        }
    }
    if n == 0 {
        candidate_count(req, space)?;
    }
    Ok(n)
}

/// The contracted end's requirement: stroke x₀ = k S, the envelope S shorter, no contraction limit
/// (it is checked at the extended end), and the strain and stress limits scaled by x₀/(x₀ + S): at a
/// fixed geometry the strain grows about in proportion to the extension, so the extended end has
/// room left (it is checked exactly there).
fn inner_requirement(req: &Requirement, k: f64, slack: f64) -> Option<Requirement> {
    let length = req.length - req.stroke;
    let stroke = k * req.stroke;
    let room = slack * k / (1.0 + k);
    (length > stroke).then(|| Requirement {
        stroke,
        length,
        max_contraction: None,
        max_strain: req.max_strain * room,
        max_stress: req.max_stress.map(|s| s * room),
        ..req.clone()
    })
}

/// The design at its extended end, from the design at its contracted end `c` (stroke x₀): gap
/// d + S/N_s, free stroke x₀ + S, same memorized geometry; None if a limit fails there.
fn extended(hot: &Hot, req: &Requirement, cap: f64, c: &Design) -> Option<Design> {
    let ns = (c.disks - 1) as f64;
    let x0 = c.stroke_m;
    let total = x0 + req.stroke;
    let d = c.gap_m + req.stroke / ns;
    let chord = c.notch_diameter_m * (0.5 * c.offset_angle_deg.to_radians()).sin();
    let p = point(d, chord, total / ns);
    let stress = hot.stress(p.strain);
    let length = c.length_m + req.stroke;
    if p.strain > cap * (1.0 + 1e-12)
        || req
            .max_stress
            .is_some_and(|lim| stress > lim * (1.0 + 1e-12))
        || length > req.length * (1.0 + 1e-12)
        || req.max_contraction.is_some_and(|k| req.stroke > k * length)
    {
        return None;
    }
    Some(Design {
        gap_m: d,
        length_m: length,
        memorized_length_m: length - total,
        stroke_m: total,
        // the least pull over the stroke: at its contracted end
        force_N: c.force_N,
        margin: c.force_N / req.force - 1.0,
        fiber_strain: p.strain,
        fiber_stress_Pa: stress,
        gain: 1.0 / p.sin_alpha,
        short_lived: stress > LONG_LIFE_STRESS * (1.0 + 1e-9),
        // the contracted end's Fig. 6 roots and feasible interval, moved to the extended end
        force_root_short_m: c.force_root_short_m.map(|l| l + req.stroke),
        force_root_long_m: c.force_root_long_m.map(|l| l + req.stroke),
        max_force_length_m: c.max_force_length_m + req.stroke,
        feasible_length_min_m: c.feasible_length_min_m + req.stroke,
        feasible_length_max_m: c.feasible_length_max_m + req.stroke,
        ..c.clone()
    })
}

fn score(d: &Design, o: Objective) -> f64 {
    match o {
        Objective::Mass => d.fiber_mass_kg,
        Objective::Margin => -d.margin,
        Objective::Strain => d.fiber_strain,
        Objective::RiseTime => d.heating_time_estimate_s.unwrap_or(f64::INFINITY),
    }
}

/// The best designs whose least hot pull over the whole stroke is at least the force, best first.
/// `stroke_m` of a design is its free stroke x₀ + S (its memorized length is `length_m − stroke_m`),
/// `force_N` the pull at the contracted end.
pub fn search_whole_stroke(
    material: &Material,
    req: &Requirement,
    space: &SearchSpace,
    objective: Objective,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<SearchOutcome, DesignError> {
    let hot = Hot::new(Constitutive::new(material));
    let cap = req
        .max_stress
        .map_or(req.max_strain, |s| req.max_strain.min(hot.strain_at(s)));
    let inner_space = SearchSpace {
        top: space.top.saturating_mul(4).max(space.top),
        ..space.clone()
    };
    let mut all: Vec<Design> = Vec::new();
    let mut stats = SearchStats::default();
    let mut closest: Option<Shortfall> = None;
    let mut searched = false;
    for (k, f) in grid() {
        let Some(r) = inner_requirement(req, k, f) else {
            continue;
        };
        let o = match search(material, &r, &inner_space, objective, progress) {
            Ok(o) => o,
            // a pre-extension the envelope cannot take (every class too long) is skipped
            Err(_) if searched => continue,
            Err(e) => return Err(e),
        };
        searched = true;
        // feasible is counted below, on the designs that take the whole stroke
        stats.add(&SearchStats {
            feasible: 0,
            ..o.stats.clone()
        });
        for d in &o.designs {
            match extended(&hot, req, cap, d) {
                Some(e) => {
                    stats.feasible += 1;
                    all.push(e);
                }
                None => stats.rejected_strain += 1,
            }
        }
        if let Some(mut f) = o.infeasible {
            f.message = format!(
                "over the whole stroke, pre-extended by {:.3} mm (the longest tried): {}",
                r.stroke * 1e3,
                f.message
            );
            closest = Some(f);
        }
    }
    if !searched {
        // no pre-extension fits: the plain search says why
        return search(material, req, space, objective, progress);
    }
    rank(&mut all, objective, space.top);
    let infeasible = if all.is_empty() {
        Some(
            closest
                .filter(|_| stats.feasible == 0 && stats.solved == 0)
                .unwrap_or_else(|| extended_end_shortfall(req, space, cap)),
        )
    } else {
        None
    };
    Ok(SearchOutcome {
        designs: all,
        evaluated: stats.candidates,
        stats,
        objective,
        infeasible,
    })
}

/// The designs best first by the objective, one per discrete choice (the pre-extensions find the
/// same one several times), the first `top` kept; ties (the mass optimum is degenerate) prefer
/// fewer disks, then fewer notches, as `search`.
fn rank(all: &mut Vec<Design>, objective: Objective, top: usize) {
    all.sort_by(|a, b| {
        let (sa, sb) = (score(a, objective), score(b, objective));
        if (sa - sb).abs() <= 1e-9 * sa.abs().max(sb.abs()) {
            (a.disks, a.notches).cmp(&(b.disks, b.notches))
        } else {
            sa.total_cmp(&sb)
        }
    });
    let mut seen: Vec<(u32, u32, u64, u64, u64)> = Vec::new();
    all.retain(|d| {
        let key = (
            d.disks,
            d.notches,
            d.fiber_diameter_m.to_bits(),
            d.offset_angle_deg.to_bits(),
            d.stroke_m.to_bits(),
        );
        let dup = seen.contains(&key);
        if !dup {
            seen.push(key);
        }
        !dup
    });
    all.truncate(top);
}

/// Why no design takes the whole stroke when some pull the force at its contracted end: the
/// extension by the stroke puts each over a limit.
fn extended_end_shortfall(req: &Requirement, space: &SearchSpace, cap: f64) -> Shortfall {
    Shortfall {
        requirement: Failing::Strain,
        required: cap,
        achieved: 0.0,
        limited_by: None,
        candidate: Candidate {
            disks: 0,
            notches: 0,
            offset_angle_deg: None,
            notch_diameter_m: req.max_notch_diameter(),
            fiber_diameter_m: space.fiber_diameters[0],
        },
        design: None,
        message: format!(
            "strain or length at the extended end: every design that pulls {:.3} N at the contracted end of the stroke is over the strain or stress limit, the length or the contraction limit once extended by the {:.3} mm stroke",
            req.force,
            req.stroke * 1e3
        ),
    }
}

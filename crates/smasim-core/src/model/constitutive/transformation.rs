//! The transformation-strain law: ε = c(ξ) σ + τ, c = (1 − ξ)/E_A + ξ/E_M, τ = max(ε_t, ξ D(σ)),
//! with the state ε_t formed at H(σ) = H_sat (1 − exp(−σ/σ_H)) [Lagoudas 2012] and the detwinning
//! strain D(σ) of the trilinear curve [PHYSICS §3.6], Pa.

use super::{Manifold, Moduli, StrainRates, StressState, StressStrainLaw};

/// An argument beyond which e^−x no longer moves the rounded maximum or its weight in f64:
/// e^−50 = 1.9e-22 is far below half an ulp of 1 (1.1e-16), so beyond it sp(x) = x and θ = 1
/// exactly, and on the far side w sp(−x) < 1.9e-22 w is below half an ulp of the ε_t it is added
/// to (at least 50 w there) and θ < 1.9e-22 leaves 1 − θ = 1 (the transcendentals are skipped).
const UNDERFLOW: f64 = 50.0;

/// smax(a, b) = a + w sp((b − a)/w) − w sp(−a/w) for a ≥ 0, sp(x) = ln(1 + eˣ), and its weight
/// θ = ∂/∂b ∈ (0, 1): the maximum rounded over w, exactly a where b = 0 (no detwinning strain adds
/// nothing), within w ln 2 of max(a, b) elsewhere; w = 0 is the exact maximum (θ = 1 where b > a).
#[inline]
fn soft_max(a: f64, b: f64, w: f64) -> (f64, f64) {
    if w <= 0.0 {
        return if b > a { (b, 1.0) } else { (a, 0.0) };
    }
    // beyond |x| = UNDERFLOW, e^−|x| is lost in f64 rounding: the values without the transcendentals
    let sp = |x: f64| {
        if x > UNDERFLOW {
            x
        } else if x < -UNDERFLOW {
            0.0
        } else if x > 0.0 {
            x + (-x).exp().ln_1p()
        } else {
            x.exp().ln_1p()
        }
    };
    let x = (b - a) / w;
    let theta = if x > UNDERFLOW {
        1.0
    } else if x < -UNDERFLOW {
        0.0
    } else if x > 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    };
    (a + w * (sp(x) - sp(-a / w)), theta)
}

/// The transformation-strain law, whose martensite carries an integrated transformation strain ε_t
/// (Lagoudas' H_cur(σ) for martensite formed under stress, detwinning of twinned martensite, kept
/// on unloading) [PHYSICS §3.6].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Transformation;

impl StressStrainLaw for Transformation {
    /// The static law: martensite formed (or detwinned) under the present stress,
    /// τ = ξ max(H(σ), D(σ)) — the state of a wire cooled under its load. Used where no history is
    /// integrated (the design curves, `check`); ∂σ/∂ξ is that of the integrated law at ε_t = ξ H(σ).
    #[inline]
    fn stress(&self, m: &Moduli, eps: f64, xi: f64) -> StressState {
        formed_under_load(m, eps, xi)
    }

    /// The law at a state (ε, ξ, ε_t) (`stress_at`); a NaN ε_t is martensite formed under the
    /// present stress ([`Transformation::stress`]).
    #[inline]
    fn stress_with(&self, m: &Moduli, eps: f64, xi: f64, eps_t: f64) -> StressState {
        if eps_t.is_nan() {
            formed_under_load(m, eps, xi)
        } else {
            stress_at(m, eps, xi, eps_t)
        }
    }

    /// Formed under the load: ε = c(ξ) σ + ξ max(H(σ), D(σ)) [PHYSICS §3.6] (σ ≤ 0 gives 0).
    fn strain_at(&self, m: &Moduli, sigma: f64, xi: f64) -> f64 {
        if sigma <= 0.0 {
            return 0.0;
        }
        compliance(m, xi) * sigma + m.formed_strain(sigma, xi)
    }

    /// ε = c(ξ) σ + smax(ε_t, ξ D(σ)) [PHYSICS §3.6], the inverse of `stress_at` (σ ≤ 0 gives 0).
    fn strain_with(&self, m: &Moduli, sigma: f64, xi: f64, eps_t: f64) -> f64 {
        if sigma <= 0.0 {
            return 0.0;
        }
        let eps_t = eps_t.clamp(0.0, xi.max(0.0) * orientation_bound(m));
        let (d, _) = m.detwinning(sigma);
        let (tau, _) = soft_max(eps_t, xi * d, xi * m.width);
        compliance(m, xi) * sigma + tau
    }

    #[inline]
    fn carries_transformation_strain(&self) -> bool {
        true
    }
}

/// τ = ξ max(H(σ), D(σ)): the static law of [`Transformation::stress`].
fn formed_under_load(m: &Moduli, eps: f64, xi: f64) -> StressState {
    let g = |s: f64| {
        let (h, dh) = m.orientation(s);
        let (d, dd) = m.detwinning(s);
        if d > h {
            (xi * d, xi * dd, d)
        } else {
            (xi * h, xi * dh, h)
        }
    };
    let c = compliance(m, xi);
    let Some((sigma, (_, dtau, per))) = solve(eps, c, 0.0, g) else {
        return StressState::symmetric(0.0, 0.0, 0.0);
    };
    let dc = 1.0 / m.e_m - 1.0 / m.e_a;
    let k = c + dtau;
    let dxi = -(sigma * dc + per) / k;
    StressState {
        stress: sigma,
        dstress_dstrain: 1.0 / k,
        dstress_dxi: dxi,
        dstress_dxi_reverse: dxi,
    }
}

/// Reuss compliance of the phases c(ξ) = (1 − ξ)/E_A + ξ/E_M, 1/Pa.
#[inline]
fn compliance(m: &Moduli, xi: f64) -> f64 {
    (1.0 - xi) / m.e_a + xi / m.e_m
}

/// Solves ε = c σ + τ(σ) for σ ≥ 0 by safeguarded Newton, τ non-decreasing with τ(0) = `tau0`;
/// None when slack (ε ≤ τ(0)). Returns σ and τ's (value, slope, per-martensite strain) at it.
#[inline]
fn solve(
    eps: f64,
    c: f64,
    tau0: f64,
    tau: impl Fn(f64) -> (f64, f64, f64),
) -> Option<(f64, (f64, f64, f64))> {
    if eps <= tau0 {
        return None;
    }
    let (mut lo, mut hi) = (0.0, (eps - tau0) / c);
    let mut s = hi;
    let mut t = tau(s);
    for _ in 0..100 {
        let f = c * s + t.0 - eps;
        if f > 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        if f.abs() <= 1e-15 * eps.abs().max(1e-12) || hi - lo <= 1e-14 * hi {
            break;
        }
        let newton = s - f / (c + t.1);
        s = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        t = tau(s);
    }
    Some((s, t))
}

/// The law at a state (ε, ξ, ε_t) [PHYSICS §3.6]: ε = c(ξ) σ + τ with τ = smax(ε_t, ξ D(σ)), the
/// maximum exact (w = [`Moduli::width`] = 0, the default: the simulator follows the switch to
/// detwinning as a sliding mode) or rounded over ξ w. With θ = ∂τ/∂(ξD) ∈ (0, 1): ∂σ/∂ε = 1/(c + θ ξ D′),
/// ∂σ/∂ξ at fixed ε_t = −(σ c′ + θ D)/(c + θ ξ D′), ∂σ/∂ε_t = −(1 − θ)/(c + θ ξ D′); forming
/// martensite (ε̇_t = H ξ̇) adds ∂σ/∂ε_t H, reverting martensite (ε̇_t = (ε_t/ξ) ξ̇) adds
/// ∂σ/∂ε_t ε_t/ξ.
pub(super) fn stress_at(m: &Moduli, eps: f64, xi: f64, eps_t: f64) -> StressState {
    // only martensite carries transformation strain: 0 ≤ ε_t ≤ ξ h_max
    let eps_t = eps_t.clamp(0.0, xi.max(0.0) * orientation_bound(m));
    let tau = |s: f64| {
        let (d, dd) = m.detwinning(s);
        let (mx, theta) = soft_max(eps_t, xi * d, xi * m.width);
        (mx, theta * xi * dd, theta)
    };
    let c = compliance(m, xi);
    let Some((sigma, (_, dtau, theta))) = solve(eps, c, eps_t, tau) else {
        return StressState::symmetric(0.0, 0.0, 0.0);
    };
    let dc = 1.0 / m.e_m - 1.0 / m.e_a;
    let k = c + dtau;
    let (d, _) = m.detwinning(sigma);
    let (h, _) = m.orientation(sigma);
    let r = recovered_per_fraction(m, xi, eps_t);
    let at_fixed = -(sigma * dc + theta * d) / k;
    let per_strain = -(1.0 - theta) / k;
    StressState {
        stress: sigma,
        dstress_dstrain: 1.0 / k,
        dstress_dxi: at_fixed + per_strain * h,
        dstress_dxi_reverse: at_fixed + per_strain * r,
    }
}

/// ε_t/ξ, the strain per unit martensite, bounded by the largest either curve gives (0 at ξ = 0).
#[inline]
fn recovered_per_fraction(m: &Moduli, xi: f64, eps_t: f64) -> f64 {
    if xi <= 0.0 {
        0.0
    } else {
        (eps_t / xi).clamp(0.0, orientation_bound(m))
    }
}

/// Largest strain per unit martensite either curve reaches in practice, max(H_sat, 2 ε_L), –.
#[inline]
fn orientation_bound(m: &Moduli) -> f64 {
    m.h_sat.max(2.0 * m.eps_l)
}

/// What reverting and forming martensite carry at a state (ε, ξ, ε_t) carrying stress σ
/// [PHYSICS §3.6]: H(σ) for martensite formed now, ε_t/ξ given back by martensite reverting (the
/// terms of ε̇_t = H ξ̇₊ + (ε_t/ξ) ξ̇₋ that the clamped engine integrates; the lumped one adds
/// detwinning through [`manifold`]).
pub(super) fn strain_rates(m: &Moduli, sigma: f64, xi: f64, eps_t: f64) -> StrainRates {
    let eps_t = eps_t.clamp(0.0, xi.max(0.0) * orientation_bound(m));
    let (h, _) = m.orientation(sigma);
    StrainRates {
        forming: h,
        reverting: recovered_per_fraction(m, xi, eps_t),
    }
}

/// The orientation of the martensite at a state, (τ/ξ)/H_sat ∈ [0, 1] with τ = smax(ε_t, ξ D(σ)):
/// its detwinned share, for the resistivity [PHYSICS §1] (0 at ξ = 0).
pub(super) fn orientation_share(m: &Moduli, sigma: f64, xi: f64, eps_t: f64) -> f64 {
    if xi <= 0.0 {
        return 0.0;
    }
    let eps_t = eps_t.clamp(0.0, xi * orientation_bound(m));
    let (d, _) = m.detwinning(sigma);
    let (tau, _) = soft_max(eps_t, xi * d, xi * m.width);
    (tau / xi / m.h_sat).clamp(0.0, 1.0)
}

/// The rates about the detwinning manifold ε_t = ξ D(σ) of a state (ε, ξ, ε_t) carrying σ and
/// moving at (ξ̇, σ̇) [PHYSICS §3.6]: gap x = ξ D − ε_t, below = H ξ̇₊ + D ξ̇₋ (ε_t holds, reverting
/// martensite giving back D per unit), above = below + ξ D′ σ̇₊, along = D ξ̇ + ξ D′ σ̇, and the
/// rate off it, H ξ̇₊ + (ε_t/ξ) ξ̇₋ + θ ξ D′ σ̇₊ ([`strain_rates`]), from one evaluation of the curves.
pub(super) fn manifold(
    m: &Moduli,
    sigma: f64,
    xi: f64,
    eps_t: f64,
    dxi: f64,
    dsigma: f64,
) -> Manifold {
    let held = eps_t.clamp(0.0, xi.max(0.0) * orientation_bound(m));
    let (h, _) = m.orientation(sigma);
    let (d, dd) = m.detwinning(sigma);
    let (_, theta) = soft_max(held, xi * d, xi * m.width);
    let below = h * dxi.max(0.0) + d * dxi.min(0.0);
    Manifold {
        gap: xi * d - eps_t,
        below,
        above: below + xi * dd * dsigma.max(0.0),
        along: d * dxi + xi * dd * dsigma,
        off: h * dxi.max(0.0)
            + recovered_per_fraction(m, xi, held) * dxi.min(0.0)
            + theta * xi * dd * dsigma.max(0.0),
    }
}

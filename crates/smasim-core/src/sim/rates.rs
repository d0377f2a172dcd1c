//! The exact solve of the rate coupling dξ/dt ↔ dT/dt, dσ/dt at one instant [PHYSICS §2–3].
//!
//! For each unit j: ξ̇_j = −p_j max(u̇_A,j, 0) − q_j min(u̇_M,j, 0), with u̇_X,j = a0_j + Σ_k K^X_jk ξ̇_k,
//! K^X_jk = (ΔH/c_p) δ_jk − M_jk / C_X and M_jk = dσ_j/dξ_k along the force balance. The map is
//! piecewise linear in ξ̇; it is solved by trying each active set (heating / cooling / neither per
//! unit) and keeping the consistent one, with no lag and no extra σ–ξ iteration. p_j and q_j come from
//! each unit's return-point memory (`Kinetics::rates_with`), frozen over the evaluation.

use super::{Equilibrium, System};
use crate::model::actuator::Mechanics;

/// Each unit's dT/dt without latent heat (K/s) and its latent coupling ΔH/c_p (K; 0 when a bath
/// holds the temperature).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Heating {
    pub a0: [f64; 2],
    pub latent: [f64; 2],
}

impl System {
    /// dξ/dt of each unit at the current state, and each unit's dσ/dt with it (Pa/s); `a0` is each
    /// unit's dT/dt without latent heat (K/s); `velocity` is dL/dt when the length is a state (a mass
    /// on the output), 0 otherwise. With the transformation-strain law ∂σ/∂ξ depends on the direction
    /// of ξ̇ (forming martensite carries H(σ), reverting gives back ε_t/ξ): the active set picks it.
    pub(crate) fn fraction_rates(
        &mut self,
        eq: &Equilibrium,
        mech: &[Option<Mechanics>; 2],
        heating: Heating,
        xi: [f64; 2],
        temp: [f64; 2],
        velocity: f64,
    ) -> ([f64; 2], [f64; 2]) {
        let Heating { a0, latent } = heating;
        let n = self.units.len();
        let mat = &self.material;
        let rigid = mat.rigid_bands().then_some((
            mat.stress_slope_austenite,
            mat.stress_slope_martensite,
            mat.reference_stress,
        ));
        // dL/dt = Σ_k w_k ξ̇_k, with w by the direction of ξ̇_k (0: forming, 1: reverting)
        let w = |dg: [f64; 2]| {
            if eq.stiffness > 0.0 {
                [-dg[0] / eq.stiffness, -dg[1] / eq.stiffness]
            } else {
                [0.0, 0.0]
            }
        };
        let ws = [w(eq.dg_dxi), w(eq.dg_dxi_reverse)];
        let mut p = [0.0; 2];
        let mut q = [0.0; 2];
        let mut ka = [[[0.0; 2]; 2]; 2];
        let mut km = [[[0.0; 2]; 2]; 2];
        let mut mm = [[[0.0; 2]; 2]; 2];
        let mut a0a = a0;
        let mut a0m = a0;
        let mut s_vel = [0.0; 2];
        for j in 0..n {
            let m = mech[j].as_ref().expect("unit mechanics");
            let (u_a, u_m, slopes) = Slopes::at(mat, rigid, temp[j], m.stress);
            self.probe.1[j] = (u_a, u_m);
            let r = match self.memory.get(j) {
                Some(memory) => self.kinetics.rates_with(u_a, u_m, xi[j], memory),
                None => self.kinetics.rates(u_a, u_m, xi[j]),
            };
            p[j] = r.heating;
            q[j] = r.cooling;
            // dσ_j/dL for unit j's own length; the antagonist's length moves opposite.
            let sign = if j == 0 { 1.0 } else { -1.0 };
            let s_len = m.dstress_dstrain * m.kin.dstrain_dlength * sign;
            // a prescribed motion dL/dt = V adds dσ/dt = s_len V to both effective temperatures
            (a0a[j], a0m[j]) = slopes.driven(a0[j], s_len, velocity);
            s_vel[j] = s_len * velocity;
            for d in 0..2 {
                let own = if d == 0 {
                    m.dstress_dxi
                } else {
                    m.dstress_dxi_reverse
                };
                for k in 0..n {
                    let mut mjk = s_len * ws[d][k];
                    if j == k {
                        mjk += own;
                    }
                    let diag = if j == k { latent[j] } else { 0.0 };
                    mm[d][j][k] = mjk;
                    (ka[d][j][k], km[d][j][k]) = slopes.coupled(diag, mjk);
                }
            }
        }
        // a steering chord may have a small negative coefficient (PHYSICS §2, phase.rs); keep 1 + p K ≥ ½
        for j in 0..n {
            p[j] = p[j].max(-0.5 / ka[1][j][j].abs().max(1e-300));
            q[j] = q[j].max(-0.5 / km[0][j][j].abs().max(1e-300));
        }
        let x = solve_directed(n, a0a, a0m, p, q, ka, km);
        let mut sigma_rate = s_vel;
        for j in 0..n {
            for k in 0..n {
                let d = if x[k] < 0.0 { 1 } else { 0 };
                sigma_rate[j] += mm[d][j][k] * x[k];
            }
        }
        (x, sigma_rate)
    }
}

/// How a unit's effective temperatures u_A, u_M move with its temperature and stress.
#[derive(Debug, Clone, Copy)]
enum Slopes {
    /// One slope per phase: u_X = T − (σ − σ_ref)/C_X [PHYSICS §2] (its closed form keeps the
    /// paper's runs to the last bit).
    Rigid { ca: f64, cm: f64 },
    /// Stress-dependent bands: u̇_X = ∂u_X/∂T Ṫ + ∂u_X/∂σ σ̇ [PHYSICS §2.1], with (∂u_A/∂T,
    /// ∂u_A/∂σ) and (∂u_M/∂T, ∂u_M/∂σ) (1, K/Pa).
    Mapped { ta: f64, sa: f64, tm: f64, sm: f64 },
}

impl Slopes {
    /// The effective temperatures (u_A, u_M) of a unit at temperature T and stress σ, K, and their
    /// slopes there; `rigid` holds (C_A, C_M, σ_ref) where the bands shift rigidly.
    #[inline]
    fn at(
        mat: &crate::model::material::Material,
        rigid: Option<(f64, f64, f64)>,
        t: f64,
        stress: f64,
    ) -> (f64, f64, Self) {
        if let Some((ca, cm, sigma_ref)) = rigid {
            let sigma = stress - sigma_ref;
            (t - sigma / ca, t - sigma / cm, Slopes::Rigid { ca, cm })
        } else {
            let [a, mm] = mat.effective_gradients(t, stress);
            (
                a.0,
                mm.0,
                Slopes::Mapped {
                    ta: a.1,
                    sa: a.2,
                    tm: mm.1,
                    sm: mm.2,
                },
            )
        }
    }

    /// (u̇_A, u̇_M) without transformation: dT/dt = `a0` (K/s), and dσ/dt = `s_len` V from a
    /// prescribed motion dL/dt = V.
    #[inline]
    fn driven(self, a0: f64, s_len: f64, velocity: f64) -> (f64, f64) {
        match self {
            Slopes::Mapped { ta, sa, tm, sm } => (
                ta * a0 + sa * s_len * velocity,
                tm * a0 + sm * s_len * velocity,
            ),
            Slopes::Rigid { ca, cm } => (a0 - s_len * velocity / ca, a0 - s_len * velocity / cm),
        }
    }

    /// The coupling (K^A_jk, K^M_jk) of a latent term `diag` (K) and M_jk = dσ_j/dξ_k (Pa).
    #[inline]
    fn coupled(self, diag: f64, mjk: f64) -> (f64, f64) {
        match self {
            Slopes::Mapped { ta, sa, tm, sm } => (ta * diag + sa * mjk, tm * diag + sm * mjk),
            Slopes::Rigid { ca, cm } => (diag - mjk / ca, diag - mjk / cm),
        }
    }
}

/// Solves ξ̇_j = −p_j [a^A_j + (K^A ξ̇)_j]₊ − q_j [a^M_j + (K^M ξ̇)_j]₋ for n ≤ 2 units by enumerating active sets
/// (p, q ≥ 0 but for the small negative steering corrections of the return-point memory).
#[cfg(test)]
pub(crate) fn solve_active_set(
    n: usize,
    a0a: [f64; 2],
    a0m: [f64; 2],
    p: [f64; 2],
    q: [f64; 2],
    ka: [[f64; 2]; 2],
    km: [[f64; 2]; 2],
) -> [f64; 2] {
    solve_directed(n, a0a, a0m, p, q, [ka, ka], [km, km])
}

/// [`solve_active_set`] with coupling matrices that depend on the direction of each column's ξ̇_k
/// (index 0: forming martensite, the unit's cooling set; 1: reverting, its heating set).
pub(crate) fn solve_directed(
    n: usize,
    a0a: [f64; 2],
    a0m: [f64; 2],
    p: [f64; 2],
    q: [f64; 2],
    ka: [[[f64; 2]; 2]; 2],
    km: [[[f64; 2]; 2]; 2],
) -> [f64; 2] {
    // the active sets each unit may take, in a fixed order (no allocation on this hot path)
    let options = |j: usize| -> ([(bool, bool); 4], usize) {
        let mut v = [(false, false); 4];
        let mut len = 1;
        for (on, set) in [
            (p[j] != 0.0, (true, false)),
            (q[j] != 0.0, (false, true)),
            (p[j] != 0.0 && q[j] != 0.0, (true, true)),
        ] {
            if on {
                v[len] = set;
                len += 1;
            }
        }
        (v, len)
    };
    let (v0, n0) = options(0);
    let (v1, n1) = if n > 1 {
        options(1)
    } else {
        ([(false, false); 4], 1)
    };
    let (o0, o1) = (&v0[..n0], &v1[..n1]);
    let mut best = ([0.0; 2], f64::INFINITY);
    for s0 in o0 {
        for s1 in o1 {
            let set = [*s0, *s1];
            // each column's direction: reverting if only its heating branch is active
            let dir = |k: usize| usize::from(set[k].0 && !set[k].1);
            let ka = |j: usize, k: usize| ka[dir(k)][j][k];
            let km = |j: usize, k: usize| km[dir(k)][j][k];
            // (I + D) x = r with D_jk = [A_j] p_j K^A_jk + [M_j] q_j K^M_jk, r_j = −([A_j] p_j + [M_j] q_j) a0_j
            let mut a = [[0.0; 2]; 2];
            let mut r = [0.0; 2];
            for j in 0..n {
                let (ha, hm) = set[j];
                let pa = if ha { p[j] } else { 0.0 };
                let qm = if hm { q[j] } else { 0.0 };
                for (k, ajk) in a[j].iter_mut().enumerate().take(n) {
                    *ajk = pa * ka(j, k) + qm * km(j, k) + if j == k { 1.0 } else { 0.0 };
                }
                r[j] = -(pa * a0a[j] + qm * a0m[j]);
            }
            let x = if n == 1 {
                if a[0][0] == 0.0 {
                    continue;
                }
                [r[0] / a[0][0], 0.0]
            } else {
                let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
                if det == 0.0 {
                    continue;
                }
                [
                    (r[0] * a[1][1] - a[0][1] * r[1]) / det,
                    (a[0][0] * r[1] - a[1][0] * r[0]) / det,
                ]
            };
            // consistency of the guessed signs of u̇_A, u̇_M
            let mut violation: f64 = 0.0;
            for j in 0..n {
                let ua = a0a[j] + (0..n).map(|k| ka(j, k) * x[k]).sum::<f64>();
                let um = a0m[j] + (0..n).map(|k| km(j, k) * x[k]).sum::<f64>();
                let (ha, hm) = set[j];
                if p[j] != 0.0 {
                    violation += if ha { (-ua).max(0.0) } else { ua.max(0.0) };
                }
                if q[j] != 0.0 {
                    violation += if hm { um.max(0.0) } else { (-um).max(0.0) };
                }
            }
            let scale = a0a[..n]
                .iter()
                .chain(&a0m[..n])
                .map(|v| v.abs())
                .fold(0.0, f64::max);
            if violation <= 1e-12 * scale {
                return x;
            }
            if violation < best.1 {
                best = (x, violation);
            }
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_unit_heating_closed_form() {
        // ξ̇ = −p (a0 + k ξ̇) → ξ̇ = −p a0 / (1 + p k)
        let x = solve_active_set(
            1,
            [10.0, 0.0],
            [10.0, 0.0],
            [0.5, 0.0],
            [0.2, 0.0],
            [[3.0, 0.0], [0.0, 0.0]],
            [[3.0, 0.0], [0.0, 0.0]],
        );
        assert!((x[0] - (-0.5 * 10.0 / (1.0 + 0.5 * 3.0))).abs() < 1e-15);
    }

    #[test]
    fn single_unit_cooling_closed_form() {
        let x = solve_active_set(
            1,
            [-10.0, 0.0],
            [-10.0, 0.0],
            [0.5, 0.0],
            [0.2, 0.0],
            [[3.0, 0.0], [0.0, 0.0]],
            [[2.0, 0.0], [0.0, 0.0]],
        );
        assert!((x[0] - (0.2 * 10.0 / (1.0 + 0.2 * 2.0))).abs() < 1e-15);
    }

    #[test]
    fn no_drive_no_change() {
        let x = solve_active_set(
            1,
            [0.0, 0.0],
            [0.0, 0.0],
            [0.5, 0.0],
            [0.2, 0.0],
            [[3.0, 0.0], [0.0, 0.0]],
            [[2.0, 0.0], [0.0, 0.0]],
        );
        assert_eq!(x[0], 0.0);
    }

    #[test]
    fn a_prescribed_motion_drives_the_transformation_on_its_own() {
        // no heating (a0 = 0) but stretching raises σ, so u_M falls by 5 K/s: cooling branch active,
        // ξ̇ = −q (a^M + k ξ̇) → ξ̇ = −q a^M / (1 + q k) with a^M = −5, and u_A falls too (no heating)
        let x = solve_active_set(
            1,
            [-5.0, 0.0],
            [-5.0, 0.0],
            [0.5, 0.0],
            [0.2, 0.0],
            [[3.0, 0.0], [0.0, 0.0]],
            [[2.0, 0.0], [0.0, 0.0]],
        );
        assert!((x[0] - (0.2 * 5.0 / (1.0 + 0.2 * 2.0))).abs() < 1e-15);
    }
}

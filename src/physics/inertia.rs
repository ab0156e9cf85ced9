//! Singular-perturbation (finite pitch/yaw inertia) corrections to the point-mass model, model §8.
//!
//! The point-mass trajectory turns its velocity instantly; a real rocket leaving the rail still
//! oscillates about its velocity vector (weathercocking) with wave number λ. Model §8 gives the
//! linearised near-launch equations, with φ the flight-path and ψ the attitude perturbation, s the
//! path distance and everything in units where λ = 1:
//!
//! ```text
//! dφ/ds = (ψ − φ − ε)/(2s)        ψ'' + ψ'/(2s) = −(ψ − φ + w/V)        ψ = φ = ψ' = 0 at s = L
//! ```
//!
//! Both corrections are *far-field* linear functionals of the solution: the launcher-length
//! function Φ (Hoult 1976) measures the far-field heading loss under gravity, the wind factor F
//! (Hoult 1979) the far-field heading change caused by a unit wind impulse at σ. Instead of one
//! forward integration per launcher length or per σ (each of which must be averaged over a slowly
//! decaying oscillation), we integrate the *adjoint* system once, backward from the far field:
//!
//! * the adjoint p = (p₁, p₂, p₃) of the state (φ, ψ, ψ') satisfies p₁ + p₂ = 1 (a rigid rotation
//!   of velocity and body shifts the far-field heading by the same angle) and
//!   `dp₁/ds = p₁/(2s) − p₃`, `dp₃/ds = p₁ − 1 + p₃/(2s)`;
//! * the far-field functional is the non-oscillating adjoint solution, known as an asymptotic
//!   series in 1/s, so starting there removes the oscillation exactly instead of averaging it out;
//! * then `F(σ) = 2σ·p₃(σ)` and `d ln Φ / d ln L = p₁(L)`.
//!
//! One backward sweep therefore fills a cubic-Hermite table of both F and ln Φ, with exact
//! derivatives at the nodes, in about 0.2 ms (release build).

use std::sync::OnceLock;

/// Lower end of the table grid in u = ln s (s ≈ 8.3e-7): below it both functions follow their
/// small-s power laws to far better than 1e-6.
const U_MIN: f64 = -14.0;
/// Upper end of the table grid in u = ln s (s ≈ 148): above it the asymptotic series in 1/s are
/// accurate to about 1e-10.
const U_MAX: f64 = 5.0;
/// Grid spacing in u. With exact nodal derivatives the cubic-Hermite error is below 1e-8.
const DU: f64 = 0.05;
/// Number of grid nodes, (U_MAX − U_MIN)/DU + 1.
const NODES: usize = 381;
/// RK4 step scale: the sub-step in s is `STEP_SCALE·min(s, 1)`, i.e. 1/50 of the local length
/// scale (the 1/(2s) terms near the rail, the unit wave length far away).
const STEP_SCALE: f64 = 0.02;

/// Far-field series of the non-oscillating adjoint: p₁ = 1 + A2/s² + A4/s⁴ + A6/s⁶,
/// p₃ = B1/s + B3/s³ + B5/s⁵, from the recursions b₂ₖ₊₁ = (2k + ½)·a₂ₖ and
/// a₂ₖ₊₂ = −(2k + 3/2)·b₂ₖ₊₁ with a₀ = 1.
const B1: f64 = 0.5;
const A2: f64 = -0.75;
const B3: f64 = -15.0 / 8.0;
const A4: f64 = 105.0 / 16.0;
const B5: f64 = 945.0 / 32.0;
const A6: f64 = -10395.0 / 64.0;

/// Values and u-derivatives (u = ln s) of ln Φ and F at one grid node.
#[derive(Clone, Copy, Default)]
struct Node {
    ln_phi: f64,
    d_ln_phi: f64,
    f: f64,
    d_f: f64,
}

/// Precomputed grid; built once, then read lock-free.
struct Table {
    nodes: [Node; NODES],
}

/// Adjoint state carried by the backward sweep: p₁, p₃ and q = ln Φ.
type State = [f64; 3];

/// Φ(λL): universal launcher-length function of model §8 (Hoult 1976).
///
/// Without wind, far from the launcher a finite-inertia rocket released from a rail of length L
/// has lost the same heading as a point mass released at `s_eff = Φ(λL)/λ`, so running the
/// point-mass simulation with that rail length reproduces the far-field trajectory. Exact model
/// (not SKYAERO's curve fit): the table agrees with direct forward solutions to ~1e-9 relative.
///
/// Limits: Φ(x) → Φ(0⁺) ≈ 0.14036 as x → 0, approached like √x (returned for x ≤ 0), and
/// Φ(x) = x + 3/(8x) + … for a long rail, where the rocket behaves like a point mass (Φ/x → 1).
/// NaN gives NaN.
#[must_use]
pub fn launcher_length_factor(lambda_l: f64) -> f64 {
    if lambda_l.is_nan() {
        return f64::NAN;
    }
    let u = if lambda_l > 0.0 {
        lambda_l.ln()
    } else {
        f64::NEG_INFINITY
    };
    if u >= U_MAX {
        return far_field_state(lambda_l)[2].exp();
    }
    let nodes = &table().nodes;
    if u <= U_MIN {
        // Near the rail p₁ ∝ √s, so ln Φ(L) = ln Φ(L_min) − 2·p₁(L_min)·(1 − √(L/L_min)).
        let first = nodes[0];
        let root = (lambda_l.max(0.0) / U_MIN.exp()).sqrt();
        return (first.ln_phi - 2.0 * first.d_ln_phi * (1.0 - root)).exp();
    }
    let (i, t) = locate(u);
    let (a, b) = (nodes[i], nodes[i + 1]);
    hermite(a.ln_phi, a.d_ln_phi, b.ln_phi, b.d_ln_phi, t).exp()
}

/// Simulation launcher length `L_sim = Φ(λL)/λ` in ft, model §8.
///
/// The point-mass engine leaves the rail (or the virtual launcher of an air launch) after
/// `L_sim` instead of the physical length, which makes its far-field heading match the
/// finite-inertia rocket's. A physical length of 0 (or negative) gives the limit Φ(0⁺)/λ, the
/// value a vanishingly short rail tends to. A non-positive or NaN wave number gives NaN.
#[must_use]
pub fn simulation_launcher_length_ft(physical_length_ft: f64, wavenumber_rad_per_ft: f64) -> f64 {
    if wavenumber_rad_per_ft.is_nan() || wavenumber_rad_per_ft <= 0.0 {
        return f64::NAN;
    }
    launcher_length_factor(physical_length_ft * wavenumber_rad_per_ft) / wavenumber_rad_per_ft
}

/// F(σ): wind correction factor, σ = λ·s, model §8 (Hoult 1979).
///
/// The ascending point mass must see `F(σ)·w` instead of the physical wind w so that its
/// far-field heading matches the finite-inertia rocket's: near the launcher the rocket is too
/// slow-turning to respond to wind (F → 0, as 2.507·σ^{3/2}), far away it weathercocks as fast as
/// the point mass (F → 1 − 15/(4σ²)).
///
/// Built for the trajectory hot loop: O(1), no allocation, lock-free after a one-off table
/// build (about 0.2 ms in release). The table agrees with direct forward solutions of the model
/// to ~5e-9 absolute (interpolation and integration error together). σ ≤ 0 gives 0, NaN gives NaN.
#[must_use]
pub fn wind_factor(sigma: f64) -> f64 {
    if sigma.is_nan() {
        return f64::NAN;
    }
    if sigma <= 0.0 {
        return 0.0;
    }
    let u = sigma.ln();
    if u >= U_MAX {
        let inv2 = 1.0 / (sigma * sigma);
        return 1.0 + inv2 * (2.0 * B3 + 2.0 * B5 * inv2);
    }
    let nodes = &table().nodes;
    if u <= U_MIN {
        // Near the rail p₃ ∝ √σ, so F ∝ σ^{3/2}.
        let r = sigma / U_MIN.exp();
        return nodes[0].f * r * r.sqrt();
    }
    let (i, t) = locate(u);
    let (a, b) = (nodes[i], nodes[i + 1]);
    hermite(a.f, a.d_f, b.f, b.d_f, t)
}

/// The shared table, built on first use.
fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| build_table(STEP_SCALE))
}

/// Interval index and local coordinate t ∈ [0, 1] of u inside the grid (U_MIN < u < U_MAX).
fn locate(u: f64) -> (usize, f64) {
    let x = (u - U_MIN) / DU;
    let i = (x.floor() as usize).min(NODES - 2);
    (i, x - i as f64)
}

/// Cubic Hermite interpolation on one grid interval, derivatives taken with respect to u.
fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = 3.0 * t2 - 2.0 * t3;
    let h11 = t3 - t2;
    h00 * y0 + h01 * y1 + DU * (h10 * d0 + h11 * d1)
}

/// Sweeps the adjoint backward from U_MAX to U_MIN and records every node.
fn build_table(step_scale: f64) -> Table {
    let mut nodes = [Node::default(); NODES];
    let mut u = U_MAX;
    let mut y = far_field_state(u.exp());
    nodes[NODES - 1] = node(u, &y);
    for slot in nodes[..NODES - 1].iter_mut().rev() {
        let u_next = u - DU;
        y = integrate(y, u, u_next, step_scale);
        u = u_next;
        *slot = node(u, &y);
    }
    Table { nodes }
}

/// Non-oscillating adjoint and ln Φ at large s from their asymptotic series (error ~ s⁻⁶).
fn far_field_state(s: f64) -> State {
    let inv2 = 1.0 / (s * s);
    let p1 = 1.0 + inv2 * (A2 + inv2 * (A4 + inv2 * A6));
    let p3 = (B1 + inv2 * (B3 + inv2 * B5)) / s;
    let ln_phi = s.ln() - inv2 * (A2 / 2.0 + inv2 * (A4 / 4.0 + inv2 * A6 / 6.0));
    [p1, p3, ln_phi]
}

/// Table entry from the adjoint state at u: F = 2s·p₃, dF/du = 3s·p₃ + 2s²(p₁ − 1),
/// d ln Φ/du = p₁.
fn node(u: f64, y: &State) -> Node {
    let s = u.exp();
    let [p1, p3, ln_phi] = *y;
    Node {
        ln_phi,
        d_ln_phi: p1,
        f: 2.0 * s * p3,
        d_f: 3.0 * s * p3 + 2.0 * s * s * (p1 - 1.0),
    }
}

/// RK4 from u0 to u1 with sub-steps resolving the local length scale min(s, 1).
fn integrate(mut y: State, u0: f64, u1: f64, step_scale: f64) -> State {
    let s_max = u0.max(u1).exp();
    let steps = ((u1 - u0).abs() * s_max.max(1.0) / step_scale)
        .ceil()
        .max(1.0);
    let h = (u1 - u0) / steps;
    let mut u = u0;
    for _ in 0..steps as usize {
        y = rk4_step(y, u, h);
        u += h;
    }
    y
}

/// One classical Runge–Kutta step of the adjoint system in u = ln s.
fn rk4_step(y: State, u: f64, h: f64) -> State {
    let k1 = adjoint_rhs(u, &y);
    let k2 = adjoint_rhs(u + 0.5 * h, &axpy(&y, 0.5 * h, &k1));
    let k3 = adjoint_rhs(u + 0.5 * h, &axpy(&y, 0.5 * h, &k2));
    let k4 = adjoint_rhs(u + h, &axpy(&y, h, &k3));
    std::array::from_fn(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]))
}

/// y + a·k, component-wise.
fn axpy(y: &State, a: f64, k: &State) -> State {
    std::array::from_fn(|j| y[j] + a * k[j])
}

/// Adjoint equations in u = ln s: dp₁/du = p₁/2 − s·p₃, dp₃/du = s(p₁ − 1) + p₃/2,
/// d ln Φ/du = p₁.
fn adjoint_rhs(u: f64, y: &State) -> State {
    let s = u.exp();
    let [p1, p3, _] = *y;
    [0.5 * p1 - s * p3, s * (p1 - 1.0) + 0.5 * p3, p1]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Asserts that `value` rounds to `check` at 4 decimals.
    fn assert_4_digits(value: f64, check: f64) {
        assert!(
            ((value * 1e4).round() - check * 1e4).abs() < 0.5,
            "{value} does not round to {check}"
        );
    }

    /// Forward solution of the model §8 equations (λ = 1) from s0 with state (φ, ψ, ψ') and
    /// gravity parameter ε, integrated in ln s to s_end. Returns lim φ(s) + (ε/2)·ln s, read off at
    /// s_end with the far-field adjoint weights (p₁, 1 − p₁, p₃), which are blind to the decaying
    /// oscillation, plus the analytic tail of the gravity forcing beyond s_end.
    fn direct_far_field(s0: f64, x0: [f64; 3], eps: f64, s_end: f64) -> f64 {
        let rhs = |u: f64, x: &[f64; 3]| {
            let s = u.exp();
            let [phi, psi, dpsi] = *x;
            [
                0.5 * (psi - phi - eps),
                s * dpsi,
                -0.5 * dpsi - s * (psi - phi),
            ]
        };
        let (mut u, u_end) = (s0.ln(), s_end.ln());
        let mut x = x0;
        while u < u_end {
            let h = (0.01 / u.exp().max(1.0)).min(u_end - u);
            let k1 = rhs(u, &x);
            let k2 = rhs(u + 0.5 * h, &axpy(&x, 0.5 * h, &k1));
            let k3 = rhs(u + 0.5 * h, &axpy(&x, 0.5 * h, &k2));
            let k4 = rhs(u + h, &axpy(&x, h, &k3));
            x = std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]));
            u += h;
        }
        let [p1, p3, ln_phi] = far_field_state(s_end);
        p1 * x[0] + (1.0 - p1) * x[1] + p3 * x[2] + 0.5 * eps * ln_phi
    }

    /// Φ straight from the model: match φ → −½ ln s + C to a point mass released at e^{2C}.
    fn direct_phi(lambda_l: f64, s_end: f64) -> f64 {
        (2.0 * direct_far_field(lambda_l, [0.0; 3], 1.0, s_end)).exp()
    }

    /// F straight from the model: unit wind impulse at σ, F = −2σ·φ(∞).
    fn direct_f(sigma: f64, s_end: f64) -> f64 {
        -2.0 * sigma * direct_far_field(sigma, [0.0, 0.0, -1.0], 0.0, s_end)
    }

    #[test]
    fn launcher_length_check_values() {
        let checks = [
            (0.01, 0.1802),
            (0.1, 0.3038),
            (0.216, 0.4246),
            (0.5, 0.6972),
            (1.0, 1.1684),
            (2.0, 2.1249),
            (5.0, 5.0666),
        ];
        for (x, check) in checks {
            assert_4_digits(launcher_length_factor(x), check);
        }
    }

    #[test]
    fn manual_simulation_launcher_length() {
        // The manual's 23.59 ft uses the rounded λ = 0.0180 rad/ft (λL = 0.216, as in the table);
        // λ = 2π/350 exactly would give 23.62 ft.
        let l_sim = simulation_launcher_length_ft(12.0, 0.018);
        assert!((l_sim - 23.59).abs() < 0.005, "{l_sim}");
        assert!((l_sim - 23.5362).abs() / 23.5362 < 0.003);
    }

    #[test]
    fn wind_factor_check_values() {
        let checks = [
            (0.1, 0.0469),
            (0.5, 0.2682),
            (1.0, 0.4644),
            (2.0, 0.6843),
            (5.0, 0.8968),
            (10.0, 0.9670),
            (20.0, 0.9910),
        ];
        for (sigma, check) in checks {
            assert_4_digits(wind_factor(sigma), check);
        }
    }

    #[test]
    fn table_matches_direct_solution_off_grid() {
        for sigma in [3e-4, 0.0137, 0.333, 1.2345, 7.77, 33.3, 120.0] {
            let (table, direct) = (wind_factor(sigma), direct_f(sigma, 3000.0));
            assert!(
                (table - direct).abs() < 2e-8,
                "F({sigma}): {table} vs {direct}"
            );
        }
        for x in [3e-4, 0.0137, 0.216, 1.2345, 7.77, 33.3] {
            let (table, direct) = (launcher_length_factor(x), direct_phi(x, 3000.0));
            assert!(
                (table / direct - 1.0).abs() < 1e-8,
                "Φ({x}): {table} vs {direct}"
            );
        }
    }

    #[test]
    fn direct_solution_converged_in_end_point() {
        for sigma in [0.1, 2.0, 20.0] {
            assert!((direct_f(sigma, 1500.0) - direct_f(sigma, 3000.0)).abs() < 1e-7);
        }
        for x in [0.01, 1.0] {
            assert!((direct_phi(x, 1500.0) / direct_phi(x, 3000.0) - 1.0).abs() < 1e-7);
        }
    }

    #[test]
    fn table_converged_in_step_size() {
        assert!((U_MIN + (NODES - 1) as f64 * DU - U_MAX).abs() < 1e-12);
        let (coarse, fine) = (build_table(STEP_SCALE), build_table(STEP_SCALE / 4.0));
        for (a, b) in coarse.nodes.iter().zip(fine.nodes.iter()) {
            assert!((a.f - b.f).abs() < 1e-9);
            assert!((a.ln_phi - b.ln_phi).abs() < 1e-9);
        }
    }

    #[test]
    fn interpolation_error_is_small() {
        // Interval midpoints are where cubic-Hermite interpolation is worst.
        for k in (0..NODES - 1).step_by(20) {
            let sigma = (U_MIN + (k as f64 + 0.5) * DU).exp();
            let (table, direct) = (wind_factor(sigma), direct_f(sigma, 3000.0));
            assert!(
                (table - direct).abs() < 2e-8,
                "F({sigma}): {table} vs {direct}"
            );
            let (table, direct) = (launcher_length_factor(sigma), direct_phi(sigma, 3000.0));
            assert!(
                (table / direct - 1.0).abs() < 1e-8,
                "Φ({sigma}): {table} vs {direct}"
            );
        }
    }

    #[test]
    fn monotone_and_limits() {
        let mut last = (0.0, 0.0);
        for k in 0..=4000 {
            let x = 10f64.powf(-8.0 + k as f64 * 0.003);
            let now = (wind_factor(x), launcher_length_factor(x));
            assert!(now.0 >= last.0 && now.1 >= last.1, "not monotone at {x}");
            last = now;
        }
        assert!(wind_factor(1e-6) < 1e-8);
        assert!((wind_factor(1e4) - 1.0).abs() < 1e-7);
        assert_eq!(wind_factor(f64::INFINITY), 1.0);
    }

    #[test]
    fn tails_are_continuous() {
        let (below, above) = (U_MIN.exp() * (1.0 - 1e-12), U_MIN.exp() * (1.0 + 1e-12));
        assert!((wind_factor(below) - wind_factor(above)).abs() < 1e-15);
        let rel = launcher_length_factor(below) / launcher_length_factor(above) - 1.0;
        assert!(rel.abs() < 1e-12);
        let (below, above) = (U_MAX.exp() * (1.0 - 1e-12), U_MAX.exp() * (1.0 + 1e-12));
        assert!((wind_factor(below) - wind_factor(above)).abs() < 1e-9);
        let rel = launcher_length_factor(below) / launcher_length_factor(above) - 1.0;
        assert!(rel.abs() < 1e-9);
    }

    #[test]
    fn short_rail_limit() {
        let phi0 = launcher_length_factor(0.0);
        assert_eq!(launcher_length_factor(-1.0), phi0);
        assert!((launcher_length_factor(1e-12) - phi0).abs() < 1e-6);
        assert!((direct_phi(1e-7, 3000.0) / launcher_length_factor(1e-7) - 1.0).abs() < 1e-5);
        let lambda = 0.018;
        assert_eq!(simulation_launcher_length_ft(0.0, lambda), phi0 / lambda);
    }

    #[test]
    fn long_rail_behaves_like_point_mass() {
        let ratios: Vec<f64> = [1.0, 10.0, 100.0, 1000.0]
            .iter()
            .map(|&x| launcher_length_factor(x) / x)
            .collect();
        assert!(ratios.windows(2).all(|w| w[1] < w[0]));
        assert!((ratios[3] - 1.0).abs() < 1e-6);
        assert!(((launcher_length_factor(100.0) - 100.0) * 100.0 - 0.375).abs() < 1e-3);
    }

    #[test]
    fn bad_inputs_never_panic() {
        assert!(wind_factor(f64::NAN).is_nan());
        assert!(launcher_length_factor(f64::NAN).is_nan());
        assert_eq!(wind_factor(-3.0), 0.0);
        assert_eq!(wind_factor(0.0), 0.0);
        assert!(simulation_launcher_length_ft(12.0, 0.0).is_nan());
        assert!(simulation_launcher_length_ft(12.0, f64::NAN).is_nan());
        assert!(simulation_launcher_length_ft(f64::NAN, 0.018).is_nan());
        assert_eq!(launcher_length_factor(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn table_builds_fast() {
        let start = std::time::Instant::now();
        let _ = build_table(STEP_SCALE);
        assert!(start.elapsed().as_millis() < 50);
    }
}

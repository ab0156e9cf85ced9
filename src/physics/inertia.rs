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
mod tests;

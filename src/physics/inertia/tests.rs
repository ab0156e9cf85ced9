//! Tests of the finite-inertia wind factor and the simulation launcher length (model §8).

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

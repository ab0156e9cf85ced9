//! Classical fourth-order Runge–Kutta (model §2, S24) and the root finder that places adaptive
//! events inside a step. Both work on a fixed-size state array: nothing allocates.

use super::model::State;

/// One RK4 step of size `dt` from (t, y) for dy/dt = f(t, y) (the engine, which always knows
/// the derivative at the start, calls [`rk4_step_from`]).
#[cfg(test)]
pub fn rk4_step(f: &impl Fn(f64, &State) -> State, t: f64, y: &State, dt: f64) -> State {
    rk4_step_from(f, t, y, &f(t, y), dt)
}

/// One RK4 step when the derivative at the start, `k1`, is already known (the engine evaluates
/// it once per step for the Solution columns and the maxima).
pub fn rk4_step_from(
    f: &impl Fn(f64, &State) -> State,
    t: f64,
    y: &State,
    k1: &State,
    dt: f64,
) -> State {
    let k1 = *k1;
    let y2 = axpy(y, &k1, dt / 2.0);
    let k2 = f(t + dt / 2.0, &y2);
    let y3 = axpy(y, &k2, dt / 2.0);
    let k3 = f(t + dt / 2.0, &y3);
    let y4 = axpy(y, &k3, dt);
    let k4 = f(t + dt, &y4);
    let mut out = *y;
    for i in 0..out.len() {
        out[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

fn axpy(y: &State, k: &State, a: f64) -> State {
    let mut out = *y;
    for i in 0..out.len() {
        out[i] += a * k[i];
    }
    out
}

/// Find τ in (0, dt] where `g(τ)` changes sign, given g(0) and g(dt) of opposite signs (or
/// g(dt) = 0), by the Illinois variant of regula falsi; converges to `tol_s`.
pub fn find_crossing(g: impl Fn(f64) -> f64, g0: f64, dt: f64, g_dt: f64, tol_s: f64) -> f64 {
    let (mut a, mut fa) = (0.0, g0);
    let (mut b, mut fb) = (dt, g_dt);
    if fb == 0.0 {
        return b;
    }
    let mut side = 0;
    for _ in 0..100 {
        if (b - a).abs() <= tol_s {
            break;
        }
        let c = if (fb - fa).abs() > 0.0 {
            (a * fb - b * fa) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        let c = if c <= a.min(b) || c >= a.max(b) {
            0.5 * (a + b)
        } else {
            c
        };
        let fc = g(c);
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa /= 2.0;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb /= 2.0;
            }
            side = 1;
        }
    }
    // Return the end of the bracket on the far side of the crossing, so the event state has
    // really reached the condition.
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −y (harmonic oscillator in the first two slots), exact solution cos t.
    fn oscillator(_t: f64, y: &State) -> State {
        [y[1], -y[0], 0.0, 0.0, 0.0, 0.0]
    }

    /// Error of the state (cos t, −sin t) after integrating to t = 2 with step dt.
    fn error_at_two(dt: f64) -> f64 {
        let n = (2.0 / dt).round() as usize;
        let mut y = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for k in 0..n {
            y = rk4_step(&oscillator, k as f64 * dt, &y, dt);
        }
        ((y[0] - 2f64.cos()).powi(2) + (y[1] + 2f64.sin()).powi(2)).sqrt()
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Halving dt cuts the error about 16×.
        let e1 = error_at_two(0.1);
        let e2 = error_at_two(0.05);
        let ratio = e1 / e2;
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }

    #[test]
    fn finds_a_root() {
        let r = find_crossing(|x| x * x - 2.0, -2.0, 2.0, 2.0, 1e-12);
        assert!((r - 2f64.sqrt()).abs() < 1e-11, "{r}");
        assert!(r * r - 2.0 >= 0.0);
    }
}

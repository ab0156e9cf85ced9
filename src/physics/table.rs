//! Linear interpolation in tabulated data, SKYAERO's only interpolator (S6). Lookups are a
//! binary search over a short sorted slice: no allocation, safe on any input.

/// Index `i` such that `xs[i] <= x < xs[i+1]`, clamped to `[0, len-2]`; `xs` sorted, len ≥ 2.
fn segment(xs: &[f64], x: f64) -> usize {
    let upper = xs.partition_point(|&v| v <= x);
    upper.saturating_sub(1).min(xs.len().saturating_sub(2))
}

/// y(x) by linear interpolation, clamped to the end values outside the table (model §6: Cd is
/// clamped at the table ends). An empty table gives 0, a single point gives its value.
pub fn interpolate_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    match xs.len().min(ys.len()) {
        0 => 0.0,
        1 => ys[0],
        n => {
            if x <= xs[0] {
                ys[0]
            } else if x >= xs[n - 1] {
                ys[n - 1]
            } else {
                let i = segment(&xs[..n], x);
                lerp(xs[i], ys[i], xs[i + 1], ys[i + 1], x)
            }
        }
    }
}

/// The straight line through (x0, y0) and (x1, y1) at x.
pub fn lerp(x0: f64, y0: f64, x1: f64, y1: f64, x: f64) -> f64 {
    let dx = x1 - x0;
    if dx == 0.0 {
        y0
    } else {
        y0 + (y1 - y0) * (x - x0) / dx
    }
}

/// Index of the segment containing `x` for callers that need more than the value (the motor's
/// impulse integral); `None` outside `[xs[0], xs[last]]` or for fewer than two points.
pub fn segment_within(xs: &[f64], x: f64) -> Option<usize> {
    let n = xs.len();
    if n < 2 || !(x >= xs[0] && x <= xs[n - 1]) {
        return None;
    }
    Some(segment(xs, x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_clamps() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 10.0, 30.0];
        assert_eq!(interpolate_clamped(&xs, &ys, 0.5), 5.0);
        assert_eq!(interpolate_clamped(&xs, &ys, 2.0), 20.0);
        assert_eq!(interpolate_clamped(&xs, &ys, -1.0), 0.0);
        assert_eq!(interpolate_clamped(&xs, &ys, 9.0), 30.0);
        assert_eq!(interpolate_clamped(&xs, &ys, 3.0), 30.0);
        assert_eq!(interpolate_clamped(&[], &[], 1.0), 0.0);
        assert_eq!(interpolate_clamped(&[2.0], &[7.0], 1.0), 7.0);
        assert!(interpolate_clamped(&xs, &ys, f64::NAN).is_nan());
    }

    #[test]
    fn segments() {
        let xs = [0.0, 1.0, 3.0];
        assert_eq!(segment_within(&xs, 0.0), Some(0));
        assert_eq!(segment_within(&xs, 1.0), Some(1));
        assert_eq!(segment_within(&xs, 3.0), Some(1));
        assert_eq!(segment_within(&xs, 3.1), None);
        assert_eq!(segment_within(&xs, f64::NAN), None);
    }
}

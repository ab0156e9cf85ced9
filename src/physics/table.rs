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

/// A segment finder for one sorted table: a uniform grid of buckets over [xs[0], xs[last]], each
/// remembering the segment at its left edge, so a lookup is a multiply and a step or two instead
/// of a binary search over a 150-point drag curve. It returns exactly the segment the binary
/// search does (the scan corrects any start), so results are bit-identical. Unsorted or
/// non-finite tables get no buckets and fall back to the search.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SegmentIndex {
    x0: f64,
    inv_width: f64,
    starts: Vec<u32>,
}

impl SegmentIndex {
    /// The index of a table's x values.
    pub fn new(xs: &[f64]) -> SegmentIndex {
        let n = xs.len();
        let sorted = xs.iter().all(|x| x.is_finite()) && xs.windows(2).all(|w| w[0] <= w[1]);
        if n < 3 || !sorted || xs[n - 1] <= xs[0] {
            return SegmentIndex::default();
        }
        let buckets = 2 * n;
        let width = (xs[n - 1] - xs[0]) / buckets as f64;
        let starts = (0..buckets)
            .map(|b| segment(xs, xs[0] + b as f64 * width) as u32)
            .collect();
        SegmentIndex {
            x0: xs[0],
            inv_width: 1.0 / width,
            starts,
        }
    }

    /// `segment(xs, x)` for the table this index was built from, `x` inside the table.
    #[inline]
    fn segment(&self, xs: &[f64], x: f64) -> usize {
        if self.starts.is_empty() {
            return segment(xs, x);
        }
        let b = ((x - self.x0) * self.inv_width) as usize;
        let mut i = self.starts[b.min(self.starts.len() - 1)] as usize;
        let last = xs.len() - 2;
        while i > 0 && xs[i] > x {
            i -= 1;
        }
        while i < last && xs[i + 1] <= x {
            i += 1;
        }
        i
    }
}

/// [`interpolate_clamped`] with a [`SegmentIndex`] of `xs`: the same value, found faster.
#[inline]
pub fn interpolate_indexed(xs: &[f64], ys: &[f64], index: &SegmentIndex, x: f64) -> f64 {
    match xs.len().min(ys.len()) {
        0 => 0.0,
        1 => ys[0],
        n => {
            if x <= xs[0] {
                ys[0]
            } else if x >= xs[n - 1] {
                ys[n - 1]
            } else if n == xs.len() {
                let i = index.segment(xs, x);
                lerp(xs[i], ys[i], xs[i + 1], ys[i + 1], x)
            } else {
                interpolate_clamped(xs, ys, x)
            }
        }
    }
}

/// [`segment_within`] with a [`SegmentIndex`] of `xs`.
#[inline]
pub fn segment_within_indexed(xs: &[f64], index: &SegmentIndex, x: f64) -> Option<usize> {
    let n = xs.len();
    if n < 2 || !(x >= xs[0] && x <= xs[n - 1]) {
        return None;
    }
    Some(index.segment(xs, x))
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

#[cfg(test)]
/// Index of the segment containing `x` by bisection, the reference [`segment_within_indexed`] is
/// tested against; `None` outside `[xs[0], xs[last]]` or for fewer than two points.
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
    fn the_index_finds_the_binary_search_segment() {
        let tables: [Vec<f64>; 4] = [
            vec![0.0, 0.3, 0.3, 0.9, 1.0, 1.1, 2.5, 5.0],
            (0..150).map(|i| (i as f64 * 0.037).powi(2)).collect(),
            vec![0.0, 1.0, 3.0],
            vec![1.0, 0.0, 2.0, 3.0], // unsorted: falls back
        ];
        for xs in &tables {
            let ys: Vec<f64> = xs.iter().map(|x| x.sin() + 3.0).collect();
            let idx = SegmentIndex::new(xs);
            let (lo, hi) = (xs[0] - 0.5, xs[xs.len() - 1] + 0.5);
            for k in 0..=5_000 {
                let x = lo + (hi - lo) * k as f64 / 5_000.0;
                for x in [x, xs[k % xs.len()]] {
                    assert_eq!(
                        interpolate_indexed(xs, &ys, &idx, x).to_bits(),
                        interpolate_clamped(xs, &ys, x).to_bits(),
                        "{x}"
                    );
                    assert_eq!(segment_within_indexed(xs, &idx, x), segment_within(xs, x));
                }
            }
        }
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

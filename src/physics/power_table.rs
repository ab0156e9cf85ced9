//! x^e by table: the troposphere's pressure ratio p/p_b = (T/T_b)^e (model §4) costs a libm
//! `pow` per call, a third of a flight's time. The exponent e = −g_s/(R·α) of SKYAERO's
//! troposphere is a constant, so one table serves every run: cubic Hermite interpolation on a
//! uniform grid in x with the exact values and slopes e·x^(e−1) at the nodes. Its error is
//! below 1e-12 relative (tested against `powf` on a dense sample) — 10⁴ times smaller than the
//! workbook's own five-digit check values — but not zero, so only the dispersion fast path uses
//! it; `run` keeps `powf` and its outputs bit for bit.

/// x^e on [lo, hi].
#[derive(Debug, Clone, PartialEq)]
pub struct PowerTable {
    exponent: f64,
    lo: f64,
    hi: f64,
    step: f64,
    inv_step: f64,
    /// (x_i^e, step·e·x_i^(e−1)) at each node.
    nodes: Vec<(f64, f64)>,
}

impl PowerTable {
    /// A table of x^`exponent` on [lo, hi] with `intervals` equal intervals.
    pub fn new(exponent: f64, lo: f64, hi: f64, intervals: usize) -> PowerTable {
        let step = (hi - lo) / intervals as f64;
        let nodes = (0..=intervals)
            .map(|i| {
                let x = lo + i as f64 * step;
                let v = x.powf(exponent);
                (v, step * exponent * v / x)
            })
            .collect();
        PowerTable {
            exponent,
            lo,
            hi,
            step,
            inv_step: 1.0 / step,
            nodes,
        }
    }

    /// The exponent tabulated.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// x^e, or `None` outside the table (the caller falls back to `powf`).
    #[inline]
    pub fn get(&self, x: f64) -> Option<f64> {
        if !(x >= self.lo && x <= self.hi) {
            return None;
        }
        let u = (x - self.lo) * self.inv_step;
        let i = (u as usize).min(self.nodes.len() - 2);
        let t = u - i as f64;
        let (y0, m0) = self.nodes[i];
        let (y1, m1) = self.nodes[i + 1];
        let s = 1.0 - t;
        // Cubic Hermite basis.
        let h00 = (1.0 + 2.0 * t) * s * s;
        let h10 = t * s * s;
        let h01 = t * t * (3.0 - 2.0 * t);
        let h11 = t * t * (t - 1.0);
        Some(h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1)
    }

    /// The node spacing.
    pub fn step(&self) -> f64 {
        self.step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_power_table_keeps_its_error_bound() {
        // Cubic Hermite error ≤ h⁴/384·max|f⁗|; relative to x^e on [0.5, 1.05] that is
        // h⁴/384·|e(e−1)(e−2)(e−3)|/0.5⁴ (plus rounding). SKYAERO's troposphere exponent is
        // about 5.26 (g_s/(R·α), α = 0.00356 °R/ft).
        for e in [5.255_876, -5.255_876, 0.5, 11.0] {
            let t = PowerTable::new(e, 0.5, 1.05, 2048);
            let h = t.step();
            let bound =
                h.powi(4) / 384.0 * (e * (e - 1.0) * (e - 2.0) * (e - 3.0)).abs() / 0.0625 + 1e-15;
            let mut worst: f64 = 0.0;
            for k in 0..=200_003 {
                let x = 0.5 + 0.55 * k as f64 / 200_003.0;
                let exact = x.powf(e);
                worst = worst.max((t.get(x).unwrap() - exact).abs() / exact);
            }
            assert!(worst <= bound, "e = {e}: {worst:e} > {bound:e}");
            if e.abs() < 6.0 {
                assert!(worst < 1e-12, "e = {e}: {worst:e}");
            }
        }
        let t = PowerTable::new(2.0, 0.5, 1.0, 8);
        assert_eq!(t.get(0.4), None);
        assert_eq!(t.get(f64::NAN), None);
        assert_eq!(t.get(1.0), Some(1.0));
        // A cubic Hermite reproduces a quadratic exactly.
        assert!((t.get(0.77).unwrap() - 0.77 * 0.77).abs() < 1e-15);
    }
}

//! Powers of x by table: in the troposphere (model §4) p/p_b = x^e, ρ/ρ_b = x^(e−1) and
//! a/a_b = x^½ with x = T/T_b, which `run` computes with a libm `pow`, a division and a square
//! root per call — a third of a flight's time, all latency. The exponent e = −g_s/(R·α) of
//! SKYAERO's troposphere is a constant, so one table serves every run: cubic Hermite
//! interpolation on a uniform grid in x with the exact values and slopes e·x^(e−1) at the
//! nodes, the three powers sharing one set of basis weights. Its error is below 1e-12 relative
//! (tested against `powf` on a dense sample, and bounded by h⁴/384·max|f⁗|) — 10⁴ times
//! smaller than the workbook's own five-digit check values — but not zero, so only the
//! dispersion fast path uses it; `run` keeps `powf` and its outputs bit for bit.

/// How many powers one table holds.
pub const POWERS: usize = 3;

/// x^e₀, x^e₁, x^e₂ on [lo, hi].
#[derive(Debug, Clone, PartialEq)]
pub struct PowerTable {
    exponents: [f64; POWERS],
    lo: f64,
    hi: f64,
    step: f64,
    inv_step: f64,
    /// Per node: (x_i^e, step·e·x_i^(e−1)) of each power.
    nodes: Vec<[(f64, f64); POWERS]>,
}

impl PowerTable {
    /// A table of x^`exponents` on [lo, hi] with `intervals` equal intervals.
    pub fn new(exponents: [f64; POWERS], lo: f64, hi: f64, intervals: usize) -> PowerTable {
        let step = (hi - lo) / intervals as f64;
        let nodes = (0..=intervals)
            .map(|i| {
                let x = lo + i as f64 * step;
                exponents.map(|e| {
                    let v = x.powf(e);
                    (v, step * e * v / x)
                })
            })
            .collect();
        PowerTable {
            exponents,
            lo,
            hi,
            step,
            inv_step: 1.0 / step,
            nodes,
        }
    }

    /// The exponents tabulated.
    pub fn exponents(&self) -> [f64; POWERS] {
        self.exponents
    }

    /// The powers of x, or `None` outside the table (the caller computes them exactly).
    #[inline]
    pub fn get(&self, x: f64) -> Option<[f64; POWERS]> {
        if !(x >= self.lo && x <= self.hi) {
            return None;
        }
        let u = (x - self.lo) * self.inv_step;
        let i = (u as usize).min(self.nodes.len() - 2);
        let t = u - i as f64;
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        let s = 1.0 - t;
        // Cubic Hermite basis.
        let h00 = (1.0 + 2.0 * t) * s * s;
        let h10 = t * s * s;
        let h01 = t * t * (3.0 - 2.0 * t);
        let h11 = t * t * (t - 1.0);
        let mut out = [0.0; POWERS];
        for k in 0..POWERS {
            out[k] = h00 * a[k].0 + h10 * a[k].1 + h01 * b[k].0 + h11 * b[k].1;
        }
        Some(out)
    }

    #[cfg(test)]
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
            let t = PowerTable::new([e, e - 1.0, 0.5], 0.5, 1.05, 2048);
            let h = t.step();
            let bound =
                h.powi(4) / 384.0 * (e * (e - 1.0) * (e - 2.0) * (e - 3.0)).abs() / 0.0625 + 1e-15;
            let mut worst: f64 = 0.0;
            for k in 0..=200_003 {
                let x = 0.5 + 0.55 * k as f64 / 200_003.0;
                let exact = x.powf(e);
                let got = t.get(x).unwrap();
                worst = worst.max((got[0] - exact).abs() / exact);
                let sqrt = x.sqrt();
                assert!((got[2] - sqrt).abs() / sqrt < 1e-14);
            }
            assert!(worst <= bound, "e = {e}: {worst:e} > {bound:e}");
            if e.abs() < 6.0 {
                assert!(worst < 1e-12, "e = {e}: {worst:e}");
            }
        }
        let t = PowerTable::new([2.0, 3.0, 1.0], 0.5, 1.0, 8);
        assert_eq!(t.get(0.4), None);
        assert_eq!(t.get(f64::NAN), None);
        assert_eq!(t.get(1.0), Some([1.0; 3]));
        // A cubic Hermite reproduces a cubic exactly.
        let g = t.get(0.77).unwrap();
        assert!((g[0] - 0.77 * 0.77).abs() < 1e-15 && (g[1] - 0.77f64.powi(3)).abs() < 1e-15);
    }
}

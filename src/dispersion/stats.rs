//! Streamed statistics of a study: the impact mean and covariance by Welford's update (one
//! pass, memory flat in the number of runs), the farthest impact, and the 1σ/2σ/3σ impact
//! ellipses from the covariance's eigen-decomposition (nalgebra). Runs are accumulated in run
//! index order, so one machine, many threads or many shards merged give bit-identical numbers.
//!
//! Apogee percentiles are exact order statistics, found by a radix selection that reads the
//! per-run apogees back from the runs files in four passes of 16 bits each (see
//! [`order_statistics`]): memory stays fixed while the runs files carry the O(N) numbers.

use nalgebra::{Matrix2, SymmetricEigen};
use serde::Serialize;

/// What one successful run contributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOutcome {
    /// Apogee altitude, ft MSL.
    pub apogee_ft: f64,
    /// Apogee TALO, s.
    pub apogee_time_s: f64,
    /// Impact distance along the nominal azimuth from the launch point, ft.
    pub downrange_ft: f64,
    /// Impact distance to the right of the nominal azimuth, ft.
    pub crossrange_ft: f64,
    /// Impact TALO, s.
    pub impact_time_s: f64,
    /// Speed at impact of the primary run, ft/s.
    pub impact_speed_fps: f64,
}

/// The running sums (Welford) of a study.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Accumulator {
    ok: u64,
    failed: u64,
    mean: [f64; 2],
    /// Σ(dx·dx), Σ(dx·dy), Σ(dy·dy) about the running mean.
    m2: [f64; 3],
    farthest: Option<(u64, f64, f64)>,
    /// Smallest and largest (downrange, crossrange).
    low: [f64; 2],
    high: [f64; 2],
    apogee_mean_ft: f64,
    apogee_min_ft: f64,
    apogee_max_ft: f64,
    apogee_count: u64,
    failures: Vec<(u64, String)>,
}

/// How many failed runs the summary lists (all are in the runs file).
const LISTED_FAILURES: usize = 20;

impl Accumulator {
    /// Add run `index`'s outcome; call in increasing index order.
    pub fn push(&mut self, index: u64, outcome: &Result<RunOutcome, String>) {
        let o = match outcome {
            Ok(o) => o,
            Err(e) => {
                self.failed += 1;
                if self.failures.len() < LISTED_FAILURES {
                    self.failures.push((index, e.clone()));
                }
                return;
            }
        };
        self.ok += 1;
        let n = self.ok as f64;
        let (x, y) = (o.downrange_ft, o.crossrange_ft);
        let dx = x - self.mean[0];
        let dy = y - self.mean[1];
        self.mean[0] += dx / n;
        self.mean[1] += dy / n;
        self.m2[0] += dx * (x - self.mean[0]);
        self.m2[1] += dx * (y - self.mean[1]);
        self.m2[2] += dy * (y - self.mean[1]);
        if self.ok == 1 {
            (self.low, self.high) = ([x, y], [x, y]);
        }
        self.low = [self.low[0].min(x), self.low[1].min(y)];
        self.high = [self.high[0].max(x), self.high[1].max(y)];
        let r = x.hypot(y);
        if self.farthest.is_none_or(|(_, fx, fy)| r > fx.hypot(fy)) {
            self.farthest = Some((index, x, y));
        }
        if o.apogee_ft.is_finite() {
            self.apogee_count += 1;
            let k = self.apogee_count as f64;
            if self.apogee_count == 1 {
                self.apogee_min_ft = o.apogee_ft;
                self.apogee_max_ft = o.apogee_ft;
            }
            self.apogee_mean_ft += (o.apogee_ft - self.apogee_mean_ft) / k;
            self.apogee_min_ft = self.apogee_min_ft.min(o.apogee_ft);
            self.apogee_max_ft = self.apogee_max_ft.max(o.apogee_ft);
        }
    }

    /// Number of runs that flew.
    pub fn ok(&self) -> u64 {
        self.ok
    }

    /// Number of runs with an apogee (the population of the apogee percentiles).
    pub fn apogee_count(&self) -> u64 {
        self.apogee_count
    }

    /// The statistics, with the apogee order statistics found by the caller (see
    /// [`order_statistics`] and [`PERCENTILES`]).
    pub fn statistics(&self, apogee_percentiles_ft: &[f64]) -> Statistics {
        let covariance = if self.ok > 1 {
            let k = 1.0 / (self.ok - 1) as f64;
            [self.m2[0] * k, self.m2[1] * k, self.m2[2] * k]
        } else {
            [f64::NAN; 3]
        };
        let p = |i: usize| apogee_percentiles_ft.get(i).copied().unwrap_or(f64::NAN);
        Statistics {
            runs: RunCounts {
                total: self.ok + self.failed,
                ok: self.ok,
                failed: self.failed,
            },
            // + 0.0 turns a negative zero (a mean of zeros and negative zeros) into 0.0, so
            // no output shows "-0".
            mean_impact: ImpactPoint {
                downrange_ft: if self.ok > 0 {
                    self.mean[0] + 0.0
                } else {
                    f64::NAN
                },
                crossrange_ft: if self.ok > 0 {
                    self.mean[1] + 0.0
                } else {
                    f64::NAN
                },
            },
            covariance_ft2: Covariance {
                downrange_downrange: covariance[0],
                downrange_crossrange: covariance[1],
                crossrange_crossrange: covariance[2],
            },
            ellipses: [1.0, 2.0, 3.0].map(|k| ellipse(&covariance, k)).to_vec(),
            impact_extent: (self.ok > 0).then_some(ImpactExtent {
                min_downrange_ft: self.low[0],
                max_downrange_ft: self.high[0],
                min_crossrange_ft: self.low[1],
                max_crossrange_ft: self.high[1],
            }),
            farthest_impact: self.farthest.map(|(run, x, y)| FarthestImpact {
                run,
                downrange_ft: x,
                crossrange_ft: y,
                distance_ft: x.hypot(y),
            }),
            apogee_mean_ft: if self.apogee_count > 0 {
                self.apogee_mean_ft
            } else {
                f64::NAN
            },
            apogee_percentiles: ApogeePercentiles {
                min_ft: if self.apogee_count > 0 {
                    self.apogee_min_ft
                } else {
                    f64::NAN
                },
                p1_ft: p(0),
                p5_ft: p(1),
                p10_ft: p(2),
                p50_ft: p(3),
                p90_ft: p(4),
                p95_ft: p(5),
                p99_ft: p(6),
                max_ft: if self.apogee_count > 0 {
                    self.apogee_max_ft
                } else {
                    f64::NAN
                },
            },
            failures: self
                .failures
                .iter()
                .map(|(run, error)| Failure {
                    run: *run,
                    error: error.clone(),
                })
                .collect(),
        }
    }
}

/// The apogee percentiles reported, in percent.
pub const PERCENTILES: [f64; 7] = [1.0, 5.0, 10.0, 50.0, 90.0, 95.0, 99.0];

/// The 0-based ranks of the nearest-rank percentiles `ps` among `n` values: the p-th percentile
/// is the smallest value with at least p % of the values at or below it, rank ⌈p·n/100⌉.
pub fn percentile_ranks(ps: &[f64], n: u64) -> Vec<u64> {
    ps.iter()
        .map(|p| ((p / 100.0 * n as f64).ceil() as u64).clamp(1, n.max(1)) - 1)
        .collect()
}

/// A total-order key of a finite f64: sorting keys sorts the numbers.
fn key(v: f64) -> u64 {
    let b = v.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

fn from_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The values of 0-based `ranks` in the sorted order of the finite numbers that `pass` yields,
/// exactly, with fixed memory: four passes over the data, each fixing the next 16 bits of every
/// wanted value's order key (a radix selection). `pass` must yield the same numbers each time.
pub fn order_statistics<E>(
    mut pass: impl FnMut(&mut dyn FnMut(f64)) -> Result<(), E>,
    ranks: &[u64],
) -> Result<Vec<f64>, E> {
    let mut prefix = vec![0u64; ranks.len()];
    let mut rest: Vec<u64> = ranks.to_vec();
    let mut counts = vec![0u64; ranks.len() << 16];
    for digit in 0..4u32 {
        counts.iter_mut().for_each(|c| *c = 0);
        let shift = 48 - 16 * digit;
        pass(&mut |v: f64| {
            if !v.is_finite() {
                return;
            }
            let k = key(v);
            let high = if digit == 0 { 0 } else { k >> (shift + 16) };
            let bucket = ((k >> shift) & 0xFFFF) as usize;
            for (r, p) in prefix.iter().enumerate() {
                if *p == high {
                    counts[(r << 16) + bucket] += 1;
                }
            }
        })?;
        for r in 0..ranks.len() {
            let row = &counts[r << 16..(r + 1) << 16];
            let mut below = 0;
            let mut chosen = 0xFFFF;
            for (b, &c) in row.iter().enumerate() {
                if below + c > rest[r] {
                    chosen = b;
                    break;
                }
                below += c;
            }
            rest[r] -= below.min(rest[r]);
            prefix[r] = (prefix[r] << 16) | chosen as u64;
        }
    }
    Ok(prefix.into_iter().map(from_key).collect())
}

/// The k-σ ellipse of a covariance [xx, xy, yy]: semi-axes k·√λ along the eigenvectors.
fn ellipse(c: &[f64; 3], k: f64) -> Ellipse {
    let probability = 1.0 - (-k * k / 2.0).exp();
    if !c.iter().all(|v| v.is_finite()) {
        return Ellipse {
            sigma: k,
            probability,
            semi_major_ft: f64::NAN,
            semi_minor_ft: f64::NAN,
            orientation_deg: f64::NAN,
        };
    }
    let m = Matrix2::new(c[0], c[1], c[1], c[2]);
    let eig = SymmetricEigen::new(m);
    let (major, minor) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
        (0, 1)
    } else {
        (1, 0)
    };
    let v = eig.eigenvectors.column(major);
    // The axis is a line: report its angle in (−90°, 90°].
    let mut angle = v[1].atan2(v[0]).to_degrees();
    if angle > 90.0 {
        angle -= 180.0;
    } else if angle <= -90.0 {
        angle += 180.0;
    }
    Ellipse {
        sigma: k,
        probability,
        semi_major_ft: k * eig.eigenvalues[major].max(0.0).sqrt(),
        semi_minor_ft: k * eig.eigenvalues[minor].max(0.0).sqrt(),
        orientation_deg: angle,
    }
}

/// How many runs there were.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunCounts {
    /// Runs flown (or attempted).
    pub total: u64,
    /// Runs that reached impact.
    pub ok: u64,
    /// Runs that failed (invalid varied deck, no impact...).
    pub failed: u64,
}

/// An impact point in the launcher frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ImpactPoint {
    /// Along the nominal azimuth from the launch point, ft.
    pub downrange_ft: f64,
    /// To the right of the nominal azimuth, ft.
    pub crossrange_ft: f64,
}

/// The impact covariance, ft².
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Covariance {
    /// Var(downrange).
    pub downrange_downrange: f64,
    /// Cov(downrange, crossrange).
    pub downrange_crossrange: f64,
    /// Var(crossrange).
    pub crossrange_crossrange: f64,
}

/// One impact ellipse about the mean impact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipse {
    /// k of the k-σ ellipse.
    pub sigma: f64,
    /// Probability inside it for a bivariate normal, 1 − exp(−k²/2).
    pub probability: f64,
    /// Semi-major axis, ft.
    pub semi_major_ft: f64,
    /// Semi-minor axis, ft.
    pub semi_minor_ft: f64,
    /// Angle of the major axis from downrange towards crossrange, deg.
    pub orientation_deg: f64,
}

impl Ellipse {
    /// `n + 1` points around the ellipse (closed) about `centre`, (downrange, crossrange) ft.
    pub fn outline(&self, centre: ImpactPoint, n: usize) -> Vec<(f64, f64)> {
        let (s, c) = self.orientation_deg.to_radians().sin_cos();
        (0..=n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                let (a, b) = (self.semi_major_ft * t.cos(), self.semi_minor_ft * t.sin());
                (
                    centre.downrange_ft + a * c - b * s,
                    centre.crossrange_ft + a * s + b * c,
                )
            })
            .collect()
    }
}

/// The smallest box holding every impact point, ft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactExtent {
    /// Least downrange.
    pub min_downrange_ft: f64,
    /// Greatest downrange.
    pub max_downrange_ft: f64,
    /// Least crossrange.
    pub min_crossrange_ft: f64,
    /// Greatest crossrange.
    pub max_crossrange_ft: f64,
}

/// The farthest impact from the launch point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FarthestImpact {
    /// Its run index.
    pub run: u64,
    /// Downrange, ft.
    pub downrange_ft: f64,
    /// Crossrange, ft.
    pub crossrange_ft: f64,
    /// Distance from the launch point, ft.
    pub distance_ft: f64,
}

/// Apogee order statistics, ft MSL (nearest-rank percentiles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ApogeePercentiles {
    /// Lowest.
    pub min_ft: f64,
    /// 1st percentile.
    pub p1_ft: f64,
    /// 5th.
    pub p5_ft: f64,
    /// 10th.
    pub p10_ft: f64,
    /// Median.
    pub p50_ft: f64,
    /// 90th.
    pub p90_ft: f64,
    /// 95th.
    pub p95_ft: f64,
    /// 99th.
    pub p99_ft: f64,
    /// Highest.
    pub max_ft: f64,
}

/// A failed run, as listed in the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// Run index.
    pub run: u64,
    /// Why.
    pub error: String,
}

/// Everything a study reports (the `--json` keys).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Statistics {
    /// Run counts.
    pub runs: RunCounts,
    /// Mean impact point.
    pub mean_impact: ImpactPoint,
    /// Sample covariance of the impact points.
    pub covariance_ft2: Covariance,
    /// The 1σ, 2σ and 3σ ellipses.
    pub ellipses: Vec<Ellipse>,
    /// The box holding every impact.
    pub impact_extent: Option<ImpactExtent>,
    /// The farthest impact from the launch point.
    pub farthest_impact: Option<FarthestImpact>,
    /// Mean apogee, ft MSL.
    pub apogee_mean_ft: f64,
    /// Apogee percentiles.
    pub apogee_percentiles: ApogeePercentiles,
    /// The first failed runs.
    pub failures: Vec<Failure>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(x: f64, y: f64, apogee: f64) -> Result<RunOutcome, String> {
        Ok(RunOutcome {
            apogee_ft: apogee,
            apogee_time_s: 1.0,
            downrange_ft: x,
            crossrange_ft: y,
            impact_time_s: 2.0,
            impact_speed_fps: 20.0,
        })
    }

    #[test]
    fn welford_matches_the_two_pass_covariance() {
        let pts: Vec<(f64, f64)> = (0..500)
            .map(|i| {
                let t = i as f64;
                (
                    1000.0 + (t * 0.37).sin() * 50.0,
                    (t * 0.91).cos() * 20.0 + 0.1 * t,
                )
            })
            .collect();
        let mut acc = Accumulator::default();
        for (i, &(x, y)) in pts.iter().enumerate() {
            acc.push(i as u64, &ok(x, y, 1.0));
        }
        acc.push(500, &Err("broken".into()));
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let cxy = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / (n - 1.0);
        let s = acc.statistics(&[]);
        assert!((s.mean_impact.downrange_ft - mx).abs() < 1e-9);
        assert!((s.covariance_ft2.downrange_crossrange - cxy).abs() < 1e-9);
        assert_eq!(s.runs.failed, 1);
        assert_eq!(s.failures[0].run, 500);
    }

    #[test]
    fn ellipse_of_a_rotated_covariance() {
        // Axes 30 and 10 ft at 30°: Σ = R diag(900, 100) Rᵀ.
        let (s, c) = 30f64.to_radians().sin_cos();
        let cov = [
            900.0 * c * c + 100.0 * s * s,
            (900.0 - 100.0) * s * c,
            900.0 * s * s + 100.0 * c * c,
        ];
        let e = ellipse(&cov, 2.0);
        assert!((e.semi_major_ft - 60.0).abs() < 1e-9, "{e:?}");
        assert!((e.semi_minor_ft - 20.0).abs() < 1e-9, "{e:?}");
        assert!((e.orientation_deg - 30.0).abs() < 1e-9, "{e:?}");
        assert!((e.probability - 0.864_664_716_763_387_3).abs() < 1e-15);
        // Every outline point satisfies the quadratic form dᵀ Σ⁻¹ d = k².
        let det = cov[0] * cov[2] - cov[1] * cov[1];
        for (x, y) in e.outline(
            ImpactPoint {
                downrange_ft: 5.0,
                crossrange_ft: -3.0,
            },
            12,
        ) {
            let (dx, dy) = (x - 5.0, y + 3.0);
            let q = (cov[2] * dx * dx - 2.0 * cov[1] * dx * dy + cov[0] * dy * dy) / det;
            assert!((q - 4.0).abs() < 1e-9, "{q}");
        }
    }

    #[test]
    fn order_statistics_are_exact() {
        let xs: Vec<f64> = (0..10_001)
            .map(|i| ((i * 7919) % 10_007) as f64 * 1.5 - 3000.0 + 1e-7 * i as f64)
            .chain([f64::NAN, -0.0, 0.0])
            .collect();
        let mut sorted: Vec<f64> = xs.iter().copied().filter(|v| v.is_finite()).collect();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len() as u64;
        let ranks = percentile_ranks(&PERCENTILES, n);
        let got = order_statistics::<()>(
            |f| {
                xs.iter().for_each(|&v| f(v));
                Ok(())
            },
            &ranks,
        )
        .unwrap();
        for (r, g) in ranks.iter().zip(&got) {
            assert_eq!(g.to_bits(), sorted[*r as usize].to_bits());
        }
        assert_eq!(percentile_ranks(&[50.0], 4), [1]);
        assert_eq!(percentile_ranks(&[1.0, 100.0], 4), [0, 3]);
    }
}

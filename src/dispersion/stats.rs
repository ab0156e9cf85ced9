//! Streamed statistics of a study: the impact mean and covariance by Welford's update (one
//! pass, memory flat in the number of runs), the farthest impact, and the 1σ/2σ/3σ impact
//! ellipses from the covariance's eigen-decomposition (nalgebra). Runs are accumulated in run
//! index order, so one machine, many threads or many shards merged give bit-identical numbers.
//!
//! Apogee percentiles are exact order statistics, found by a radix selection that reads the
//! per-run apogees back from the runs files in four passes of 16 bits each (see
//! [`order_statistics`]): memory stays fixed while the runs files carry the O(N) numbers.

use super::hazard::{
    kinetic_energy_ftlbf, Hazard, HazardCounts, HazardOptions, DISTANCE_PERCENTILES,
    IMPACT_PERCENTILES,
};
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
    /// Weight at impact of the primary run (the stack that lands), lb.
    pub impact_weight_lb: f64,
}

impl RunOutcome {
    /// Distance of the impact from the launcher, ft.
    pub fn distance_ft(&self) -> f64 {
        self.downrange_ft.hypot(self.crossrange_ft)
    }

    /// Kinetic energy at impact ½(W/g₀)V², ft·lbf.
    pub fn impact_energy_ftlbf(&self) -> f64 {
        kinetic_energy_ftlbf(self.impact_weight_lb, self.impact_speed_fps)
    }

    /// What the run gives each order-statistic stream: apogee, impact distance, impact speed,
    /// impact energy.
    fn streams(&self) -> [f64; STREAMS] {
        [
            self.apogee_ft,
            self.distance_ft(),
            self.impact_speed_fps,
            self.impact_energy_ftlbf(),
        ]
    }
}

/// The order-statistic streams of an accumulator: apogee, impact distance, speed, energy.
pub const STREAMS: usize = 4;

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
    options: HazardOptions,
    hazard: HazardCounts,
    /// Finite values of each order-statistic stream.
    finite: [u64; STREAMS],
}

/// How many failed runs the summary lists (all are in the runs file).
const LISTED_FAILURES: usize = 20;

impl Accumulator {
    /// An empty accumulator that also counts the hazard figures `options` asks for.
    pub fn with_hazard(options: HazardOptions) -> Accumulator {
        Accumulator {
            hazard: HazardCounts::new(&options),
            options,
            ..Accumulator::default()
        }
    }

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
        if self.hazard.beyond.len() != self.options.radii_ft.len() {
            self.hazard = HazardCounts::new(&self.options);
        }
        self.hazard.push(
            &self.options,
            o.distance_ft(),
            o.apogee_ft,
            o.impact_speed_fps,
            o.impact_energy_ftlbf(),
        );
        for (f, v) in self.finite.iter_mut().zip(o.streams()) {
            *f += u64::from(v.is_finite());
        }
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

    /// The 0-based ranks each order-statistic stream needs: the apogee at [`PERCENTILES`], the
    /// impact distance at [`DISTANCE_PERCENTILES`] and the containment share, the impact speed
    /// and energy at [`IMPACT_PERCENTILES`].
    pub fn ranks(&self) -> [Vec<u64>; STREAMS] {
        let mut distance = DISTANCE_PERCENTILES.to_vec();
        distance.push(100.0 * self.options.containment);
        let ranks = |ps: &[f64], n: u64| {
            if n > 0 {
                percentile_ranks(ps, n)
            } else {
                Vec::new()
            }
        };
        [
            ranks(&PERCENTILES, self.finite[0]),
            ranks(&distance, self.finite[1]),
            ranks(&IMPACT_PERCENTILES, self.finite[2]),
            ranks(&IMPACT_PERCENTILES, self.finite[3]),
        ]
    }

    /// Feed run `outcome`'s values to `f` as (stream, value): what a pass of
    /// [`order_statistics_many`] over the runs gives for this accumulator's streams, whose
    /// first index is `first`.
    pub fn feed(outcome: &Result<RunOutcome, String>, first: usize, f: &mut dyn FnMut(usize, f64)) {
        if let Ok(o) = outcome {
            for (i, v) in o.streams().into_iter().enumerate() {
                f(first + i, v);
            }
        }
    }

    /// The statistics with every stream's order statistics (at [`Accumulator::ranks`]).
    pub fn statistics_with(&self, values: &[Vec<f64>]) -> Statistics {
        let get = |i: usize| values.get(i).map_or(&[][..], |v| v.as_slice());
        let mut s = self.statistics(get(0));
        s.hazard = Hazard::new(
            &self.options,
            &self.hazard_counts(),
            self.ok,
            self.farthest.map_or(f64::NAN, |(_, x, y)| x.hypot(y)),
            get(1),
            get(2),
            get(3),
        );
        s
    }

    fn hazard_counts(&self) -> HazardCounts {
        if self.hazard.beyond.len() == self.options.radii_ft.len() {
            self.hazard.clone()
        } else {
            HazardCounts::new(&self.options)
        }
    }

    /// The statistics, with the apogee order statistics found by the caller (see
    /// [`order_statistics`] and [`PERCENTILES`]); the hazard percentiles are NaN (see
    /// [`Accumulator::statistics_with`]).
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
            hazard: Hazard::new(
                &self.options,
                &self.hazard_counts(),
                self.ok,
                self.farthest.map_or(f64::NAN, |(_, x, y)| x.hypot(y)),
                &[],
                &[],
                &[],
            ),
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

/// Bits of the order key fixed per pass of [`order_statistics_many`]: eight passes of 256
/// buckets, so a rank costs 2 KiB however many streams a study has.
const DIGIT_BITS: u32 = 8;

/// [`order_statistics`] for many streams in the same passes: `pass` yields (stream, value) for
/// every value of every stream, and `ranks[s]` are the 0-based ranks wanted of stream `s`
/// (among its finite values). Returns each stream's values at its ranks, exactly, in fixed
/// memory (eight passes of eight bits each).
pub fn order_statistics_many<E>(
    mut pass: impl FnMut(&mut dyn FnMut(usize, f64)) -> Result<(), E>,
    ranks: &[Vec<u64>],
) -> Result<Vec<Vec<f64>>, E> {
    const BUCKETS: usize = 1 << DIGIT_BITS;
    // Each wanted rank: its stream, the key prefix fixed so far and the rank within it.
    let mut wanted: Vec<(usize, u64, u64)> = ranks
        .iter()
        .enumerate()
        .flat_map(|(s, rs)| rs.iter().map(move |&r| (s, 0u64, r)))
        .collect();
    // The wanted ranks of each stream.
    let mut of_stream: Vec<Vec<usize>> = vec![Vec::new(); ranks.len()];
    for (w, (s, _, _)) in wanted.iter().enumerate() {
        of_stream[*s].push(w);
    }
    let mut counts = vec![0u64; wanted.len() * BUCKETS];
    if !wanted.is_empty() {
        for digit in 0..64 / DIGIT_BITS {
            counts.iter_mut().for_each(|c| *c = 0);
            let shift = 64 - DIGIT_BITS * (digit + 1);
            pass(&mut |s: usize, v: f64| {
                if !v.is_finite() {
                    return;
                }
                let Some(ws) = of_stream.get(s) else {
                    return;
                };
                let k = key(v);
                let high = if digit == 0 {
                    0
                } else {
                    k >> (shift + DIGIT_BITS)
                };
                let bucket = ((k >> shift) as usize) & (BUCKETS - 1);
                for &w in ws {
                    if wanted[w].1 == high {
                        counts[w * BUCKETS + bucket] += 1;
                    }
                }
            })?;
            for (w, (_, prefix, rest)) in wanted.iter_mut().enumerate() {
                let row = &counts[w * BUCKETS..(w + 1) * BUCKETS];
                let mut below = 0;
                let mut chosen = BUCKETS - 1;
                for (b, &c) in row.iter().enumerate() {
                    if below + c > *rest {
                        chosen = b;
                        break;
                    }
                    below += c;
                }
                *rest -= below.min(*rest);
                *prefix = (*prefix << DIGIT_BITS) | chosen as u64;
            }
        }
    }
    let mut out: Vec<Vec<f64>> = ranks.iter().map(|r| Vec::with_capacity(r.len())).collect();
    for (s, prefix, _) in wanted {
        out[s].push(from_key(prefix));
    }
    Ok(out)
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
    /// The hazard figures: distance percentiles, keep-out radius, exceedance probabilities,
    /// impact speed and energy.
    pub hazard: Hazard,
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
            impact_weight_lb: 1.0,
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

    #[test]
    fn many_streams_give_each_its_exact_order_statistics() {
        let a: Vec<f64> = (0..5_003)
            .map(|i| ((i * 7919) % 5_003) as f64 * -0.25 + 1e-9 * i as f64)
            .collect();
        let b: Vec<f64> = (0..777)
            .map(|i| (i as f64).sin() * 1e5)
            .chain([f64::INFINITY, -0.0])
            .collect();
        let ranks = vec![vec![0, 17, 2_500, 5_002], vec![], vec![3, 776, 777]];
        let got = order_statistics_many::<()>(
            |f| {
                a.iter().for_each(|&v| f(0, v));
                b.iter().for_each(|&v| f(2, v));
                Ok(())
            },
            &ranks,
        )
        .unwrap();
        for (s, data) in [(0usize, &a), (2, &b)] {
            let mut sorted: Vec<f64> = data.iter().copied().filter(|v| v.is_finite()).collect();
            sorted.sort_by(f64::total_cmp);
            for (r, g) in ranks[s].iter().zip(&got[s]) {
                assert_eq!(
                    g.to_bits(),
                    sorted[*r as usize].to_bits(),
                    "stream {s} rank {r}"
                );
            }
        }
        assert!(got[1].is_empty());
    }

    /// Impacts drawn from a known 2-D normal: the share beyond R estimates the closed form
    /// P(|X| > R) = exp(−R²/2σ²) of a circular normal about the launcher, and its 95 %
    /// Clopper–Pearson interval holds the true value in at least 95 % of 200 seeded studies
    /// (the exact interval's coverage is never below its confidence).
    #[test]
    fn beyond_radius_intervals_cover_the_closed_form() {
        use rand_chacha::rand_core::SeedableRng;
        use rand_distr::{Distribution as _, StandardNormal};
        let sigma: f64 = 300.0;
        let radius: f64 = 600.0;
        let truth = (-(radius * radius) / (2.0 * sigma * sigma)).exp();
        let n = 2_000;
        let mut covered = 0;
        for seed in 0..200u64 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut acc = Accumulator::with_hazard(HazardOptions {
                radii_ft: vec![radius],
                ..HazardOptions::default()
            });
            for i in 0..n {
                let x: f64 = StandardNormal.sample(&mut rng);
                let y: f64 = StandardNormal.sample(&mut rng);
                acc.push(i, &ok(sigma * x, sigma * y, 1.0));
            }
            let e = acc.statistics(&[]).hazard.beyond_radius[0];
            assert_eq!(e.runs, n);
            if e.lower <= truth && truth <= e.upper {
                covered += 1;
            }
        }
        assert!(covered >= 190, "covered {covered} of 200");
    }

    #[test]
    fn containment_and_distance_percentiles_are_nearest_rank() {
        let mut acc = Accumulator::with_hazard(HazardOptions {
            containment: 0.9,
            radii_ft: vec![5.5],
            ceiling_ft: Some(2.5),
            ..HazardOptions::default()
        });
        // Distances 1..=10 ft along downrange, apogees 1..=10 ft.
        for i in 1..=10u64 {
            acc.push(i, &ok(i as f64, 0.0, i as f64));
        }
        let ranks = acc.ranks();
        let values: Vec<Vec<f64>> = ranks
            .iter()
            .enumerate()
            .map(|(s, rs)| {
                rs.iter()
                    .map(|&r| if s == 3 { f64::NAN } else { (r + 1) as f64 })
                    .collect()
            })
            .collect();
        let h = acc.statistics_with(&values).hazard;
        assert_eq!(h.containment.radius_ft, 9.0);
        assert_eq!(h.impact_distance.p50_ft, 5.0);
        assert_eq!(h.impact_distance.max_ft, 10.0);
        assert_eq!(h.beyond_radius[0].runs_beyond, 5);
        let c = h.above_ceiling.unwrap();
        assert_eq!((c.runs_beyond, c.runs), (8, 10));
        assert!(c.lower < 0.8 && 0.8 < c.upper);
    }
}

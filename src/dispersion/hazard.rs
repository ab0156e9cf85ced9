//! The hazard figures of a study (range safety): how far from the launcher the impacts fall
//! (distance percentiles and the keep-out radius holding a chosen share of them), how likely a
//! run lands beyond a given radius or climbs above a ceiling — each a count of runs out of n with
//! its exact (Clopper–Pearson) confidence interval — and the speed and kinetic energy at impact.
//!
//! Counts and maxima are streamed with the other statistics; the percentiles are exact order
//! statistics found from the runs file, as the apogee's are, so memory stays flat in the number
//! of runs.

use serde::Serialize;
use statrs::distribution::{Beta, ContinuousCDF};

/// Standard gravity g₀, ft/s²: the weight-to-mass conversion of the kinetic energy.
const G0_FPS2: f64 = 32.174_048_556_430_45;
/// One foot in metres.
const M_PER_FT: f64 = 0.3048;
/// One foot-pound-force in joules (0.3048 m × 4.448 221 615 260 5 N).
const J_PER_FTLBF: f64 = 1.355_817_948_331_400_4;

/// The exact two-sided confidence interval (lower, upper) of a probability from `k` successes in
/// `n` trials (Clopper and Pearson, 1934): the Beta quantiles B(α/2; k, n−k+1) and
/// B(1−α/2; k+1, n−k), with α = 1 − `confidence`. The bounds are 0 for k = 0 and 1 for k = n;
/// with no trials the interval is the whole of [0, 1]. Its coverage is at least `confidence`
/// for every true probability, which is why range safety uses it for rare events.
///
/// ```
/// let (lo, hi) = skyaero::dispersion::clopper_pearson(0, 1000, 0.95);
/// assert_eq!(lo, 0.0);
/// // With none of n beyond, the upper bound is 1 − (α/2)^(1/n) ≈ 3.69/n.
/// assert!((hi - (1.0 - 0.025f64.powf(1.0 / 1000.0))).abs() < 1e-12);
/// ```
pub fn clopper_pearson(k: u64, n: u64, confidence: f64) -> (f64, f64) {
    if n == 0 || !(confidence > 0.0 && confidence < 1.0) {
        return (0.0, 1.0);
    }
    let k = k.min(n);
    let alpha = 1.0 - confidence;
    let (kf, nf) = (k as f64, n as f64);
    // Closed forms at the ends (the Beta with a shape of 1 inverts exactly), the Beta quantile
    // between them.
    let lower = if k == 0 {
        0.0
    } else if k == n {
        (alpha / 2.0).powf(1.0 / nf)
    } else {
        beta_quantile(kf, nf - kf + 1.0, alpha / 2.0)
    };
    let upper = if k == n {
        1.0
    } else if k == 0 {
        1.0 - (alpha / 2.0).powf(1.0 / nf)
    } else {
        beta_quantile(kf + 1.0, nf - kf, 1.0 - alpha / 2.0)
    };
    (lower, upper)
}

/// The `p` quantile of Beta(a, b) (statrs), NaN where the shapes are not valid.
fn beta_quantile(a: f64, b: f64, p: f64) -> f64 {
    Beta::new(a, b).map_or(f64::NAN, |d| d.inverse_cdf(p))
}

/// How many runs a study needs so that, with none of them beyond a line, the upper end of the
/// two-sided `confidence` interval is at most `probability`: n ≥ ln(α/2) / ln(1 − p)
/// (≈ 3.69/p at 95 %). A bound of 1e-4 needs 36,887 runs.
pub fn runs_for_bound(probability: f64, confidence: f64) -> u64 {
    if !(probability > 0.0 && probability < 1.0 && confidence > 0.0 && confidence < 1.0) {
        return u64::MAX;
    }
    let alpha = 1.0 - confidence;
    let n = (alpha / 2.0).ln() / (-probability).ln_1p();
    // A hair below an integer is that integer (the division rounds).
    (n - 1e-9).ceil().max(1.0) as u64
}

/// What a study is asked about its hazards.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HazardOptions {
    /// The share of impacts the keep-out radius holds (`--containment`, default 0.997).
    pub containment: f64,
    /// The radii from the launcher whose exceedance probability is reported, ft (`--radius`).
    pub radii_ft: Vec<f64>,
    /// The apogee ceiling whose exceedance probability is reported, ft MSL (`--ceiling-ft`).
    pub ceiling_ft: Option<f64>,
    /// The confidence of every interval (0.95).
    pub confidence: f64,
}

impl Default for HazardOptions {
    fn default() -> Self {
        HazardOptions {
            containment: 0.997,
            radii_ft: Vec::new(),
            ceiling_ft: None,
            confidence: 0.95,
        }
    }
}

/// The impact-distance percentiles reported, in percent (the containment's comes after).
pub const DISTANCE_PERCENTILES: [f64; 4] = [50.0, 90.0, 99.0, 99.9];
/// The impact speed and energy percentiles reported, in percent.
pub const IMPACT_PERCENTILES: [f64; 3] = [50.0, 90.0, 99.0];

/// Kinetic energy ½(W/g₀)V² of a weight `weight_lb` at `speed_fps`, ft·lbf.
pub fn kinetic_energy_ftlbf(weight_lb: f64, speed_fps: f64) -> f64 {
    0.5 * weight_lb / G0_FPS2 * speed_fps * speed_fps
}

/// ft/s to m/s.
pub fn mps(fps: f64) -> f64 {
    fps * M_PER_FT
}

/// ft·lbf to J.
pub fn joules(ftlbf: f64) -> f64 {
    ftlbf * J_PER_FTLBF
}

/// The streamed part of the hazard figures: counts beyond each radius and above the ceiling,
/// and the largest speed and energy.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct HazardCounts {
    pub beyond: Vec<u64>,
    pub above_ceiling: u64,
    pub with_apogee: u64,
    pub max_speed_fps: f64,
    pub max_energy_ftlbf: f64,
}

impl HazardCounts {
    pub fn new(options: &HazardOptions) -> HazardCounts {
        HazardCounts {
            beyond: vec![0; options.radii_ft.len()],
            max_speed_fps: f64::NAN,
            max_energy_ftlbf: f64::NAN,
            ..HazardCounts::default()
        }
    }

    /// One run that flew: its impact distance from the launcher, apogee, speed and energy.
    pub fn push(
        &mut self,
        options: &HazardOptions,
        distance_ft: f64,
        apogee_ft: f64,
        speed_fps: f64,
        energy_ftlbf: f64,
    ) {
        for (k, r) in self.beyond.iter_mut().zip(&options.radii_ft) {
            if distance_ft > *r {
                *k += 1;
            }
        }
        if apogee_ft.is_finite() {
            self.with_apogee += 1;
            if options.ceiling_ft.is_some_and(|c| apogee_ft > c) {
                self.above_ceiling += 1;
            }
        }
        // f64::max ignores a NaN on either side.
        self.max_speed_fps = self.max_speed_fps.max(speed_fps);
        self.max_energy_ftlbf = self.max_energy_ftlbf.max(energy_ftlbf);
    }
}

/// A count of runs out of n and the probability it estimates, with its interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Exceedance {
    /// The radius from the launcher (ft) or the apogee ceiling (ft MSL).
    pub limit_ft: f64,
    /// Runs beyond the radius (above the ceiling).
    pub runs_beyond: u64,
    /// Runs counted (those that flew; those with an apogee, for the ceiling).
    pub runs: u64,
    /// runs_beyond / runs.
    pub probability: f64,
    /// Lower end of the Clopper–Pearson interval.
    pub lower: f64,
    /// Upper end of the Clopper–Pearson interval.
    pub upper: f64,
}

impl Exceedance {
    /// `k` of `n` beyond `limit_ft`, with its interval at `confidence`.
    pub fn of(limit_ft: f64, k: u64, n: u64, confidence: f64) -> Exceedance {
        let (lower, upper) = clopper_pearson(k, n, confidence);
        Exceedance {
            limit_ft,
            runs_beyond: k,
            runs: n,
            probability: if n > 0 { k as f64 / n as f64 } else { f64::NAN },
            lower,
            upper,
        }
    }
}

/// Impact distance from the launcher, ft (nearest-rank percentiles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DistancePercentiles {
    /// Median.
    pub p50_ft: f64,
    /// 90th percentile.
    pub p90_ft: f64,
    /// 99th.
    pub p99_ft: f64,
    /// 99.9th.
    pub p99_9_ft: f64,
    /// Farthest.
    pub max_ft: f64,
}

/// Percentiles of a quantity at impact, in both unit systems.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactSpeed {
    /// Median, ft/s.
    pub p50_fps: f64,
    /// 90th percentile, ft/s.
    pub p90_fps: f64,
    /// 99th, ft/s.
    pub p99_fps: f64,
    /// Fastest, ft/s.
    pub max_fps: f64,
    /// Median, m/s.
    pub p50_mps: f64,
    /// 90th percentile, m/s.
    pub p90_mps: f64,
    /// 99th, m/s.
    pub p99_mps: f64,
    /// Fastest, m/s.
    pub max_mps: f64,
}

/// Kinetic energy at impact ½(W/g₀)V², in both unit systems.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactEnergy {
    /// Median, ft·lbf.
    pub p50_ftlbf: f64,
    /// 90th percentile, ft·lbf.
    pub p90_ftlbf: f64,
    /// 99th, ft·lbf.
    pub p99_ftlbf: f64,
    /// Largest, ft·lbf.
    pub max_ftlbf: f64,
    /// Median, J.
    pub p50_j: f64,
    /// 90th percentile, J.
    pub p90_j: f64,
    /// 99th, J.
    pub p99_j: f64,
    /// Largest, J.
    pub max_j: f64,
}

/// The keep-out radius: the least distance from the launcher holding `share` of the impacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Containment {
    /// The share asked for.
    pub share: f64,
    /// The radius, ft (the nearest-rank percentile 100·share of the impact distances).
    pub radius_ft: f64,
}

/// The hazard figures of one body of one scenario (the `hazard` key of its statistics).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hazard {
    /// The confidence of the intervals.
    pub confidence: f64,
    /// Impact distance from the launcher.
    pub impact_distance: DistancePercentiles,
    /// The keep-out radius.
    pub containment: Containment,
    /// P(landing beyond R) for each radius asked.
    pub beyond_radius: Vec<Exceedance>,
    /// P(apogee above the ceiling), when one was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub above_ceiling: Option<Exceedance>,
    /// The upper end of the interval when none of the runs is beyond: the smallest probability
    /// this many runs can bound.
    pub upper_bound_with_none_beyond: f64,
    /// Impact speed.
    pub impact_speed: ImpactSpeed,
    /// Kinetic energy at impact.
    pub impact_energy: ImpactEnergy,
}

/// The ranks' values, NaN past the end.
fn at(v: &[f64], i: usize) -> f64 {
    v.get(i).copied().unwrap_or(f64::NAN)
}

impl Hazard {
    /// The figures from the streamed counts, `n` runs that flew, the largest distance, and the
    /// order statistics: `distance` at [`DISTANCE_PERCENTILES`] then the containment share,
    /// `speed` and `energy` at [`IMPACT_PERCENTILES`].
    pub(super) fn new(
        options: &HazardOptions,
        counts: &HazardCounts,
        n: u64,
        max_distance_ft: f64,
        distance: &[f64],
        speed: &[f64],
        energy: &[f64],
    ) -> Hazard {
        let c = options.confidence;
        let s = |i| at(speed, i);
        let e = |i| at(energy, i);
        Hazard {
            confidence: c,
            impact_distance: DistancePercentiles {
                p50_ft: at(distance, 0),
                p90_ft: at(distance, 1),
                p99_ft: at(distance, 2),
                p99_9_ft: at(distance, 3),
                max_ft: if n > 0 { max_distance_ft } else { f64::NAN },
            },
            containment: Containment {
                share: options.containment,
                radius_ft: at(distance, 4),
            },
            beyond_radius: options
                .radii_ft
                .iter()
                .zip(&counts.beyond)
                .map(|(&r, &k)| Exceedance::of(r, k, n, c))
                .collect(),
            above_ceiling: options
                .ceiling_ft
                .map(|h| Exceedance::of(h, counts.above_ceiling, counts.with_apogee, c)),
            upper_bound_with_none_beyond: clopper_pearson(0, n, c).1,
            impact_speed: ImpactSpeed {
                p50_fps: s(0),
                p90_fps: s(1),
                p99_fps: s(2),
                max_fps: counts.max_speed_fps,
                p50_mps: mps(s(0)),
                p90_mps: mps(s(1)),
                p99_mps: mps(s(2)),
                max_mps: mps(counts.max_speed_fps),
            },
            impact_energy: ImpactEnergy {
                p50_ftlbf: e(0),
                p90_ftlbf: e(1),
                p99_ftlbf: e(2),
                max_ftlbf: counts.max_energy_ftlbf,
                p50_j: joules(e(0)),
                p90_j: joules(e(1)),
                p99_j: joules(e(2)),
                max_j: joules(counts.max_energy_ftlbf),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clopper_pearson_ends_are_closed_forms() {
        for n in [1u64, 10, 137, 20_000] {
            let (lo, hi) = clopper_pearson(0, n, 0.95);
            assert_eq!(lo, 0.0);
            let want = 1.0 - 0.025f64.powf(1.0 / n as f64);
            assert!((hi - want).abs() < 1e-14, "{n}: {hi} vs {want}");
            let (lo, hi) = clopper_pearson(n, n, 0.95);
            assert_eq!(hi, 1.0);
            assert!((lo - 0.025f64.powf(1.0 / n as f64)).abs() < 1e-14);
        }
        assert_eq!(clopper_pearson(0, 0, 0.95), (0.0, 1.0));
    }

    #[test]
    fn clopper_pearson_matches_published_values() {
        // k = 5 of n = 20 at 95 %: (0.0866, 0.4910), the exact interval in Agresti & Coull
        // (1998) and every binomial table; k = 1 of 10: (0.00253, 0.44502).
        let (lo, hi) = clopper_pearson(5, 20, 0.95);
        assert!((lo - 0.086_57).abs() < 5e-5, "{lo}");
        assert!((hi - 0.491_04).abs() < 5e-5, "{hi}");
        let (lo, hi) = clopper_pearson(1, 10, 0.95);
        assert!((lo - 0.002_53).abs() < 5e-6, "{lo}");
        assert!((hi - 0.445_02).abs() < 5e-5, "{hi}");
        // Between the ends, each bound is where the binomial tail equals α/2: for k = 1 the
        // lower bound solves 1 − (1 − p)^n = α/2 and for k = n − 1 the upper solves 1 − pⁿ = α/2.
        let n = 50u64;
        let (lo, _) = clopper_pearson(1, n, 0.9);
        assert!(
            (lo - (1.0 - 0.95f64.powf(1.0 / n as f64))).abs() < 1e-10,
            "{lo}"
        );
        let (_, hi) = clopper_pearson(n - 1, n, 0.9);
        assert!((hi - 0.95f64.powf(1.0 / n as f64)).abs() < 1e-10, "{hi}");
    }

    #[test]
    fn runs_for_a_bound_follow_from_the_zero_count_interval() {
        let n = runs_for_bound(1e-4, 0.95);
        assert_eq!(n, 36_887);
        assert!(clopper_pearson(0, n, 0.95).1 <= 1e-4);
        assert!(clopper_pearson(0, n - 1, 0.95).1 > 1e-4);
    }

    #[test]
    fn energy_of_a_pound_at_g0_per_second_squared() {
        // 1 lb at √(2 g₀) ft/s carries 1 ft·lbf; 1 ft·lbf is 1.3558 J.
        let v = (2.0 * G0_FPS2).sqrt();
        assert!((kinetic_energy_ftlbf(1.0, v) - 1.0).abs() < 1e-12);
        assert!((joules(1.0) - 1.355_817_948).abs() < 1e-9);
        assert!((mps(100.0) - 30.48).abs() < 1e-12);
    }
}

//! The descent against the log: the rate under each chute over the stretch where it is steady,
//! and the landing time. A rate is compared over the same altitude band in the simulation and
//! the log, so the air density (and with it the atmosphere model) is the same for both, and a
//! constant error in the log's altitude reference cancels. With the same mass and density, the
//! steady rate goes as 1/√(Cd·S), so the log's rate says what Cd·S the flight really had:
//! Cd·S × (v_sim / v_log)² (docs/validation.md, "The descent").

use super::case::LogPoint;
use super::METRES_PER_FOOT;
use crate::deck::{Deck, PhaseId, PhaseKind};
use crate::sim::Flight;

/// Seconds after a deployment before the descent counts as steady: the canopy inflates within a
/// few time constants and the rocket reaches its terminal rate within v/g, about 2 s at 20 m/s.
pub const SETTLE_S: f64 = 10.0;

/// The thinnest band a rate is measured over, m: below that the log's noise (a few metres)
/// dominates.
pub const MIN_BAND_M: f64 = 100.0;

/// A log sample reached from the previous one faster than this is a recorder glitch, not a
/// descent under a canopy (m/s); the log's descent is cut there.
pub const GLITCH_RATE_MPS: f64 = 100.0;

/// A log that ends this close to the pad has landed, m.
pub const LANDED_AGL_M: f64 = 10.0;

/// The steady descent under one chute configuration.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DescentRate {
    /// The chute phase: `pre-ignition`, `drogue` or `main` (the drogue stays on under the
    /// main, model §6).
    pub chute: &'static str,
    /// Simulated deployment, s after lift-off.
    pub deployed_s: f64,
    /// Simulated altitude at deployment, m above the pad.
    pub deployed_agl_m: f64,
    /// Top of the band the rates are measured over, m above the pad.
    pub band_top_agl_m: f64,
    /// Bottom of the band, m above the pad.
    pub band_bottom_agl_m: f64,
    /// Simulated mean descent rate over the band, m/s.
    pub simulated_rate_mps: f64,
    /// The log's mean descent rate over the band, m/s, when the log covers it.
    pub log_rate_mps: Option<f64>,
    /// Cd·S of every canopy open in this phase, fully open, m² (the deck's).
    pub cd_area_m2: f64,
    /// The Cd·S the log's rate implies at the simulation's mass and density, m².
    pub log_implied_cd_area_m2: Option<f64>,
}

/// The descent of one case: a rate per chute phase and the landing.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct Descent {
    /// One per chute phase flown, in order.
    pub rates: Vec<DescentRate>,
    /// Simulated landing, s after lift-off.
    pub simulated_landing_s: f64,
    /// The log's landing, s, when the log reaches the pad.
    pub log_landing_s: Option<f64>,
    /// The log's last usable sample (after any glitch is cut): (s, m above the pad).
    pub log_end: Option<(f64, f64)>,
}

/// The descent of `flight`, flown from `deck`, against the flight's `log`.
pub fn descent(deck: &Deck, flight: &Flight, log: &[LogPoint]) -> Descent {
    let pad_ft = deck.initial.altitude_ft;
    let sim: Vec<LogPoint> = flight
        .rows
        .iter()
        .map(|r| LogPoint {
            time_s: r.talo_s,
            altitude_agl_m: (r.altitude_ft - pad_ft) * METRES_PER_FOOT,
        })
        .collect();
    let log = steady_descent(log);
    let log_floor = log.last().map(|p| p.altitude_agl_m);
    let mut rates = Vec::new();
    let mut drogue_open = false;
    for ph in &flight.phases {
        let id = PhaseId(ph.number);
        let (Some(start), Some(end)) = (ph.start_s, ph.end_s) else {
            continue;
        };
        if !id.is_chute() {
            continue;
        }
        let cd_area_m2 = cd_area_ft2(deck, id.kind(), drogue_open) * METRES_PER_FOOT.powi(2);
        drogue_open |= id.kind() == PhaseKind::Drogue;
        let deployed_agl_m = altitude_at(&sim, start).unwrap_or(0.0);
        let top = altitude_at(&sim, start + SETTLE_S).unwrap_or(0.0);
        let bottom = altitude_at(&sim, end).unwrap_or(0.0).max(0.0);
        let mut rate = DescentRate {
            chute: match id.kind() {
                PhaseKind::PreIgnitionChute => "pre-ignition",
                PhaseKind::Drogue => "drogue",
                _ => "main",
            },
            deployed_s: start,
            deployed_agl_m,
            band_top_agl_m: top,
            band_bottom_agl_m: bottom,
            simulated_rate_mps: f64::NAN,
            log_rate_mps: None,
            cd_area_m2,
            log_implied_cd_area_m2: None,
        };
        if start + SETTLE_S >= end || top - bottom < MIN_BAND_M {
            rates.push(rate);
            continue;
        }
        rate.simulated_rate_mps = rate_over(&sim, top, bottom).unwrap_or(f64::NAN);
        // The log's rate over the part of the band it covers, compared with the simulation's
        // over the same part.
        if let Some(floor) = log_floor {
            let b = bottom.max(floor);
            if top - b >= MIN_BAND_M {
                if let (Some(vl), Some(vs)) = (rate_over(&log, top, b), rate_over(&sim, top, b)) {
                    rate.band_bottom_agl_m = b;
                    rate.simulated_rate_mps = vs;
                    rate.log_rate_mps = Some(vl);
                    rate.log_implied_cd_area_m2 = Some(cd_area_m2 * (vs / vl).powi(2));
                }
            }
        }
        rates.push(rate);
    }
    Descent {
        rates,
        simulated_landing_s: flight.impact.time_s,
        log_landing_s: log
            .last()
            .filter(|p| p.altitude_agl_m <= LANDED_AGL_M)
            .map(|p| p.time_s),
        log_end: log.last().map(|p| (p.time_s, p.altitude_agl_m)),
    }
}

/// Cd·S of the canopies open in a chute phase of `kind`, ft²: the drogue stays on when the
/// main opens after it (model §6).
fn cd_area_ft2(deck: &Deck, kind: PhaseKind, drogue_open: bool) -> f64 {
    let c = &deck.chutes;
    let of = |ch: &crate::deck::Chute| ch.cd * ch.area_ft2();
    match kind {
        PhaseKind::PreIgnitionChute => of(&c.pre_ignition),
        PhaseKind::Drogue => of(&c.drogue),
        PhaseKind::Main if drogue_open => of(&c.main) + of(&c.drogue),
        PhaseKind::Main => of(&c.main),
        _ => 0.0,
    }
}

/// The log from its highest sample on, cut at the first glitch ([`GLITCH_RATE_MPS`]).
fn steady_descent(log: &[LogPoint]) -> Vec<LogPoint> {
    let Some(top) = log
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.altitude_agl_m.total_cmp(&b.1.altitude_agl_m))
        .map(|(i, _)| i)
    else {
        return Vec::new();
    };
    let mut out: Vec<LogPoint> = vec![log[top]];
    for p in &log[top + 1..] {
        let q = out[out.len() - 1];
        let dt = p.time_s - q.time_s;
        if dt <= 0.0 || ((q.altitude_agl_m - p.altitude_agl_m) / dt).abs() > GLITCH_RATE_MPS {
            break;
        }
        out.push(*p);
    }
    out
}

/// The altitude at `t` on a time-ordered history, linearly between samples.
fn altitude_at(h: &[LogPoint], t: f64) -> Option<f64> {
    let i = h.partition_point(|p| p.time_s < t);
    match (i.checked_sub(1).and_then(|j| h.get(j)), h.get(i)) {
        (_, Some(b)) if b.time_s == t => Some(b.altitude_agl_m),
        (Some(a), Some(b)) => Some(
            a.altitude_agl_m
                + (b.altitude_agl_m - a.altitude_agl_m) * (t - a.time_s) / (b.time_s - a.time_s),
        ),
        (Some(a), None) => Some(a.altitude_agl_m),
        (None, _) => None,
    }
}

/// When a history, past its highest sample, first comes down to `alt`, linearly between
/// samples.
fn time_down_to(h: &[LogPoint], alt: f64) -> Option<f64> {
    let top = h
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.altitude_agl_m.total_cmp(&b.1.altitude_agl_m))?
        .0;
    let h = &h[top..];
    let i = h.iter().position(|p| p.altitude_agl_m <= alt)?;
    if i == 0 {
        return Some(h[0].time_s);
    }
    let (a, b) = (h[i - 1], h[i]);
    let f = (a.altitude_agl_m - alt) / (a.altitude_agl_m - b.altitude_agl_m);
    Some(a.time_s + f * (b.time_s - a.time_s))
}

/// The mean descent rate between altitudes `top` and `bottom` (m/s).
fn rate_over(h: &[LogPoint], top: f64, bottom: f64) -> Option<f64> {
    let (t0, t1) = (time_down_to(h, top)?, time_down_to(h, bottom)?);
    (t1 > t0).then(|| (top - bottom) / (t1 - t0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(rate: f64, from: f64, n: usize) -> Vec<LogPoint> {
        (0..n)
            .map(|i| LogPoint {
                time_s: i as f64 * 0.5,
                altitude_agl_m: from - rate * 0.5 * i as f64,
            })
            .collect()
    }

    #[test]
    fn a_steady_descent_has_its_rate_over_any_band() {
        let log = line(7.5, 3000.0, 600);
        let r = rate_over(&log, 2500.0, 1200.0).unwrap();
        assert!((r - 7.5).abs() < 1e-9, "{r}");
        assert_eq!(rate_over(&log, 2500.0, -10.0), None);
    }

    #[test]
    fn a_glitch_ends_the_log_and_a_climb_before_the_top_is_skipped() {
        let mut log = vec![LogPoint {
            time_s: -1.0,
            altitude_agl_m: 0.0,
        }];
        log.extend(line(8.0, 3000.0, 10));
        // 400 m in half a second: a recorder glitch, not a descent.
        log.push(LogPoint {
            time_s: 5.0,
            altitude_agl_m: 2564.0 - 400.0,
        });
        let d = steady_descent(&log);
        assert_eq!(d.len(), 10);
        assert_eq!(d[0].altitude_agl_m, 3000.0);
        assert_eq!(altitude_at(&d, 0.25), Some(2998.0));
    }
}

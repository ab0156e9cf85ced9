//! Both wind components in one command (model §9, issue 8): SKYAERO flies the in-plane and the
//! cross-plane components in two runs; here one call flies the runs a wind selector asks for
//! and combines them into one predicted impact point, in the trajectory frame (downrange,
//! crossrange) and north/east of the launcher, with the on-line Coriolis correction applied
//! and listed separately.
//!
//! The cross-plane run is flown in the plane, as SKYAERO does; the cross displacement is its
//! impact range less that of a run without wind, so a tilted launcher's own downrange does not
//! count as crossrange (at QE = 90° the reference lands at the launcher and this is SKYAERO's
//! D_c, Figure 15). The in-plane run gives the downrange and carries the Coriolis correction.

use super::engine::RunError;
use super::flight::{Flight, SolutionRow};
use super::prepare::Prepared;
use crate::deck::{Deck, WindComponent};
use crate::physics::coriolis_online::OnlineCoriolis;
use serde::Serialize;

/// The runs a wind selector asks for and the impact point they predict.
#[derive(Debug, Clone, PartialEq)]
pub struct WindFlights {
    /// The selector flown (the deck's, or the command line's).
    pub mode: WindComponent,
    /// The Solution SKYAERO's single run of this selector would give: the in-plane run for
    /// `InPlane` and `Both`, the cross-plane run for `CrossPlane`, the no-wind run for `None`.
    pub primary: Flight,
    /// The cross-plane run of `Both`.
    pub cross: Option<Flight>,
    /// The no-wind run the cross displacement is measured from (`Both`, `CrossPlane`).
    pub reference: Option<Flight>,
    /// The combined impact point.
    pub impact: ImpactPoint,
}

/// A point of the ground in the trajectory frame and north/east of the launcher, ft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GroundPoint {
    /// Along the trajectory azimuth, ft.
    pub downrange_ft: f64,
    /// To the right of the trajectory plane, ft.
    pub crossrange_ft: f64,
    /// North of the launcher, ft.
    pub north_ft: f64,
    /// East of the launcher, ft.
    pub east_ft: f64,
}

impl GroundPoint {
    /// The point at (downrange, crossrange) for a trajectory azimuth (deg from north).
    pub fn from_trajectory(downrange_ft: f64, crossrange_ft: f64, azimuth_deg: f64) -> Self {
        let (s, c) = azimuth_deg.to_radians().sin_cos();
        GroundPoint {
            downrange_ft,
            crossrange_ft,
            north_ft: downrange_ft * c - crossrange_ft * s,
            east_ft: downrange_ft * s + crossrange_ft * c,
        }
    }
}

/// The Coriolis correction applied to the impact point (`impact.coriolis_applied` in JSON).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoriolisApplied {
    /// How it was computed: "on-line" (integrated along the flight, `physics::coriolis_online`).
    pub method: &'static str,
    /// Downrange change, ft.
    pub downrange_change_ft: f64,
    /// Crossrange change, ft.
    pub crossrange_change_ft: f64,
    /// Northward change, ft.
    pub north_change_ft: f64,
    /// Eastward change, ft.
    pub east_change_ft: f64,
    /// Impact time change, s.
    pub time_change_s: f64,
}

impl From<OnlineCoriolis> for CoriolisApplied {
    fn from(c: OnlineCoriolis) -> Self {
        CoriolisApplied {
            method: "on-line",
            downrange_change_ft: c.impact_downrange_change_ft,
            crossrange_change_ft: c.impact_crossrange_change_ft,
            north_change_ft: c.impact_north_change_ft,
            east_change_ft: c.impact_east_change_ft,
            time_change_s: c.impact_time_change_s,
        }
    }
}

/// The predicted impact point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactPoint {
    /// The wind flown, as the selector names it.
    pub wind: WindComponent,
    /// The trajectory azimuth, deg from north.
    pub azimuth_deg: f64,
    /// Impact TALO with the Coriolis time change, s.
    pub predicted_time_s: f64,
    /// The impact point with Coriolis applied.
    #[serde(flatten)]
    pub point: GroundPoint,
    /// The impact point of the runs as flown, before Coriolis.
    pub before_coriolis: GroundPoint,
    /// The correction applied.
    pub coriolis_applied: CoriolisApplied,
}

/// A deck flying one wind component.
pub fn with_component(deck: &Deck, component: WindComponent) -> Deck {
    let mut d = deck.clone();
    d.wind.component = component;
    d
}

/// How many flights the selector's impact point takes: the in-plane and cross-plane runs and
/// the no-wind reference for `Both`, the cross-plane run and the reference for `CrossPlane`.
pub fn flights_per_impact(mode: WindComponent) -> u64 {
    match mode {
        WindComponent::None | WindComponent::InPlane => 1,
        WindComponent::CrossPlane => 2,
        WindComponent::Both => 3,
    }
}

/// Fly the runs the deck's wind selector asks for and combine them.
pub fn fly_winds(deck: &Deck) -> Result<WindFlights, RunError> {
    fly_winds_with(deck, |d| Prepared::new(d)?.fly())
}

/// [`fly_winds`] with each run flown by `fly` (`run`, or the dispersion fast path
/// [`super::fast::fly_winds_fast`]): the same runs, combined the same way.
pub(crate) fn fly_winds_with(
    deck: &Deck,
    fly: impl Fn(Deck) -> Result<Flight, RunError>,
) -> Result<WindFlights, RunError> {
    let mode = deck.wind.component;
    let fly = |c: WindComponent| fly(with_component(deck, c));
    let (primary, cross, reference) = match mode {
        WindComponent::None => (fly(WindComponent::None)?, None, None),
        WindComponent::InPlane => (fly(WindComponent::InPlane)?, None, None),
        WindComponent::CrossPlane => (
            fly(WindComponent::CrossPlane)?,
            None,
            Some(fly(WindComponent::None)?),
        ),
        WindComponent::Both => (
            fly(WindComponent::InPlane)?,
            Some(fly(WindComponent::CrossPlane)?),
            Some(fly(WindComponent::None)?),
        ),
    };
    let x0 = deck.initial.range_ft;
    let az = deck.initial.azimuth_deg;
    // The run that carries the downrange (and the Coriolis correction), and the cross run.
    let (downrange_run, cross_run) = match mode {
        WindComponent::CrossPlane => (reference.as_ref().unwrap_or(&primary), Some(&primary)),
        _ => (&primary, cross.as_ref()),
    };
    let downrange = downrange_run.impact.range_ft - x0;
    let crossrange = match (cross_run, &reference) {
        (Some(c), Some(r)) => c.impact.range_ft - r.impact.range_ft,
        _ => 0.0,
    };
    let c = downrange_run.coriolis_online;
    let impact = ImpactPoint {
        wind: mode,
        azimuth_deg: az,
        predicted_time_s: downrange_run.impact.time_s + c.impact_time_change_s,
        point: GroundPoint::from_trajectory(
            downrange + c.impact_downrange_change_ft,
            crossrange + c.impact_crossrange_change_ft,
            az,
        ),
        before_coriolis: GroundPoint::from_trajectory(downrange, crossrange, az),
        coriolis_applied: c.into(),
    };
    Ok(WindFlights {
        mode,
        primary,
        cross,
        reference,
        impact,
    })
}

impl WindFlights {
    /// The run whose range is the downrange (the in-plane or the no-wind run).
    pub fn downrange_run(&self) -> &Flight {
        match self.mode {
            WindComponent::CrossPlane => self.reference.as_ref().unwrap_or(&self.primary),
            _ => &self.primary,
        }
    }

    /// The ground track at the TALO of each of `rows` of the downrange run (before Coriolis):
    /// downrange from the downrange run, crossrange from the cross run less the reference at
    /// the same TALO (each holds its impact point after it has landed).
    pub fn ground_track(&self, deck: &Deck, rows: &[SolutionRow]) -> Vec<GroundPoint> {
        let x0 = deck.initial.range_ft;
        let cross_run = match self.mode {
            WindComponent::CrossPlane => Some(&self.primary),
            _ => self.cross.as_ref(),
        };
        rows.iter()
            .map(|r| {
                let cross = match (cross_run, &self.reference) {
                    (Some(c), Some(f)) => range_at(&c.rows, r.talo_s) - range_at(&f.rows, r.talo_s),
                    _ => 0.0,
                };
                GroundPoint::from_trajectory(r.range_ft - x0, cross, deck.initial.azimuth_deg)
            })
            .collect()
    }
}

/// The range of a run at TALO `t`, interpolated between its Solution rows (held at the ends).
pub fn range_at(rows: &[SolutionRow], t: f64) -> f64 {
    let k = rows.partition_point(|r| r.talo_s <= t);
    match (k.checked_sub(1).and_then(|i| rows.get(i)), rows.get(k)) {
        (Some(a), Some(b)) if b.talo_s > a.talo_s => {
            a.range_ft + (b.range_ft - a.range_ft) * (t - a.talo_s) / (b.talo_s - a.talo_s)
        }
        (Some(a), _) => a.range_ft,
        (None, Some(b)) => b.range_ft,
        (None, None) => 0.0,
    }
}

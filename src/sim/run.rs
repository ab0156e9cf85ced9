//! One run of a deck: the flights its wind selector asks for, combined into one predicted
//! impact point (model §9, §10). SKYAERO flies the in-plane and the cross-plane wind components
//! in two runs; [`Prepared::fly`] flies the runs the deck's selector asks for and combines them,
//! in the trajectory frame (downrange, crossrange) and north/east of the launcher, with the
//! on-line Coriolis correction applied and listed separately. Every front door (`run`, `batch`,
//! `angles`, `dispersion`, `validate`, `compare`) flies a deck through this one call, so they
//! report the same impact for the same deck.
//!
//! The cross-plane run is flown in the plane, as SKYAERO does; the cross displacement is its
//! impact range less that of a run without wind, so a tilted launcher's own downrange does not
//! count as crossrange (at QE = 90° the reference lands at the launcher and this is SKYAERO's
//! D_c, Figure 15). The in-plane run gives the downrange and carries the Coriolis correction.

use super::error::RunError;
use super::fast::{FAST, FULL};
use super::flight::{Flight, Separation, SolutionRow};
use super::prepare::Prepared;
use crate::deck::{Deck, FlightModel, Warning, WindComponent};
use crate::physics::coriolis_online::OnlineCoriolis;
use serde::Serialize;

/// How closely a run is flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fidelity {
    /// Everything: the Solution rows at the print interval and every event, SKYAERO's steps,
    /// the warnings. What `run` writes.
    #[default]
    Full,
    /// Apogee, impact, events and maxima only, for Monte Carlo studies (`sim::fast`): no
    /// Solution rows, no warnings, descent and coast steps sized by the dynamics; within 1e-6
    /// relative on apogee and 1 ft on impact of [`Fidelity::Full`].
    Fast,
}

/// The result of flying a deck: the flights its wind selector asks for, the predicted impact
/// point they give, and the warnings. Writers and summaries take a `Run`.
///
/// ```
/// let deck = skyaero::example::manual_with_wind();
/// let run = deck.prepare().unwrap().fly(skyaero::Fidelity::Full).unwrap();
/// // Both wind components: the in-plane run, the cross-plane run and the no-wind reference.
/// assert!(run.cross().is_some() && run.reference().is_some());
/// let impact = run.impact();
/// assert!(impact.point.crossrange_ft.abs() > 100.0);
/// assert!(run.apogee().altitude_ft > 10_000.0);
/// ```
#[derive(Debug, Clone)]
pub struct Run {
    prepared: Prepared,
    fidelity: Fidelity,
    primary: Flight,
    cross: Option<Flight>,
    reference: Option<Flight>,
    impact: ImpactPoint,
    warnings: Vec<Warning>,
    /// The three-dimensional flight's impact beside this planar one (`--model both`).
    comparison: Option<ModelComparison>,
}

/// A point of the ground in the trajectory frame and north/east of the launcher, ft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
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
#[non_exhaustive]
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

impl CoriolisApplied {
    /// The three-dimensional model's: nothing is added to the impact point, since the
    /// rotation is in its equations of motion (model §13).
    pub fn in_equations() -> CoriolisApplied {
        CoriolisApplied {
            method: "in the 3-D equations of motion",
            downrange_change_ft: 0.0,
            crossrange_change_ft: 0.0,
            north_change_ft: 0.0,
            east_change_ft: 0.0,
            time_change_s: 0.0,
        }
    }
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
#[non_exhaustive]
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

/// How many flights the selector's impact point takes: the in-plane and cross-plane runs and
/// the no-wind reference for `Both`, the cross-plane run and the reference for `CrossPlane`.
pub fn flights_per_impact(mode: WindComponent) -> u64 {
    match mode {
        WindComponent::None | WindComponent::InPlane => 1,
        WindComponent::CrossPlane => 2,
        WindComponent::Both => 3,
    }
}

impl Prepared {
    /// Fly the runs the deck's wind selector asks for and combine them into one [`Run`]: a
    /// pure, deterministic function of the deck. Takes `&self`, so one prepared run can fly on
    /// many threads.
    pub fn fly(&self, fidelity: Fidelity) -> Result<Run, RunError> {
        let mode = self.deck().wind.component;
        let fly = |c: WindComponent| self.fly_component(c, fidelity);
        // The three-dimensional model flies the whole wind vector in one flight (model §13).
        let space = self.deck().options.model == FlightModel::ThreeD;
        let (primary, cross, reference) = match mode {
            _ if space => (fly(mode)?, None, None),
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
        let impact = combine(self.deck(), &primary, cross.as_ref(), reference.as_ref());
        // The cross-plane run's own findings join the primary's; one of a kind the primary has
        // already said about the same cells (the wind table's top, at a slightly different
        // apogee) is not said twice.
        let mut warnings = primary.warnings.clone();
        for w in cross.iter().flat_map(|c| &c.warnings) {
            if !warnings
                .iter()
                .any(|p| p.code == w.code && p.cells == w.cells)
            {
                warnings.push(w.clone());
            }
        }
        Ok(Run {
            prepared: self.clone(),
            fidelity,
            primary,
            cross,
            reference,
            impact,
            warnings,
            comparison: None,
        })
    }

    /// One wind component of this deck: this prepared run's own model when the deck flies it,
    /// else a variant for it; the fast path tabulates the troposphere in its own copy.
    fn fly_component(&self, c: WindComponent, fidelity: Fidelity) -> Result<Flight, RunError> {
        self.fly_component_from(c, fidelity, None)
    }

    /// [`Prepared::fly_component`] from a separation's state instead of the launcher.
    pub(super) fn fly_component_from(
        &self,
        c: WindComponent,
        fidelity: Fidelity,
        start: Option<&Separation>,
    ) -> Result<Flight, RunError> {
        let own = c == self.deck().wind.component;
        match (fidelity, own) {
            (Fidelity::Full, true) => self.fly_from(self.model(), &FULL, start),
            (Fidelity::Full, false) => {
                let variant = self.for_component(c);
                variant.fly_from(variant.model(), &FULL, start)
            }
            (Fidelity::Fast, true) => {
                let mut model = self.model().clone();
                model.atmosphere.tabulate_troposphere();
                self.fly_from(&model, &FAST, start)
            }
            (Fidelity::Fast, false) => {
                let mut variant = self.for_component(c);
                variant.model_mut().atmosphere.tabulate_troposphere();
                variant.fly_from(variant.model(), &FAST, start)
            }
        }
    }
}

/// Which runs give the downrange (the in-plane or the no-wind run) and the cross displacement
/// (the cross-plane run, measured from the reference) for a selector: the one rule `combine`
/// and the ground track share.
fn legs<'a>(
    mode: WindComponent,
    primary: &'a Flight,
    cross: Option<&'a Flight>,
    reference: Option<&'a Flight>,
) -> (&'a Flight, Option<&'a Flight>) {
    match mode {
        WindComponent::CrossPlane => (reference.unwrap_or(primary), Some(primary)),
        _ => (primary, cross),
    }
}

/// The impact point of the runs of a selector: downrange from the in-plane (or no-wind) run,
/// crossrange from the cross-plane run less the reference, Coriolis from the downrange run.
pub(super) fn combine(
    deck: &Deck,
    primary: &Flight,
    cross: Option<&Flight>,
    reference: Option<&Flight>,
) -> ImpactPoint {
    let mode = deck.wind.component;
    let x0 = deck.initial.range_ft;
    let az = deck.initial.azimuth_deg;
    if let Some(crossrange) = primary.impact.crossrange_ft {
        // A three-dimensional flight lands where it lands: Coriolis is in its equations.
        let point = GroundPoint::from_trajectory(primary.impact.range_ft - x0, crossrange, az);
        return ImpactPoint {
            wind: mode,
            azimuth_deg: az,
            predicted_time_s: primary.impact.time_s,
            point,
            before_coriolis: point,
            coriolis_applied: CoriolisApplied::in_equations(),
        };
    }
    let (downrange_run, cross_run) = legs(mode, primary, cross, reference);
    let downrange = downrange_run.impact.range_ft - x0;
    let crossrange = match (cross_run, reference) {
        (Some(c), Some(r)) => c.impact.range_ft - r.impact.range_ft,
        _ => 0.0,
    };
    let c = downrange_run.coriolis_online;
    ImpactPoint {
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
    }
}

impl Run {
    /// The planar and three-dimensional impact points side by side, when the deck was flown
    /// both ways ([`Prepared::fly_both_models`]).
    pub fn model_comparison(&self) -> Option<&ModelComparison> {
        self.comparison.as_ref()
    }

    pub(super) fn set_model_comparison(&mut self, c: ModelComparison) {
        self.comparison = Some(c);
    }

    /// The equations of motion this run was flown with (model §13).
    pub fn model(&self) -> FlightModel {
        self.deck().options.model
    }

    /// The prepared run flown (its deck, provenance and computed cells).
    pub fn prepared(&self) -> &Prepared {
        &self.prepared
    }

    /// The deck flown.
    pub fn deck(&self) -> &Deck {
        self.prepared.deck()
    }

    /// How closely it was flown.
    pub fn fidelity(&self) -> Fidelity {
        self.fidelity
    }

    /// The Solution SKYAERO's single run of this selector would give: the in-plane run for
    /// `InPlane` and `Both`, the cross-plane run for `CrossPlane`, the no-wind run for `None`.
    pub fn primary(&self) -> &Flight {
        &self.primary
    }

    /// The primary flight, to damage in a writer's tests.
    #[cfg(test)]
    pub(crate) fn primary_mut(&mut self) -> &mut Flight {
        &mut self.primary
    }

    /// The cross-plane run of `Both`.
    pub fn cross(&self) -> Option<&Flight> {
        self.cross.as_ref()
    }

    /// The no-wind run the cross displacement is measured from (`Both`, `CrossPlane`).
    pub fn reference(&self) -> Option<&Flight> {
        self.reference.as_ref()
    }

    /// The predicted impact point, Coriolis applied.
    pub fn impact(&self) -> &ImpactPoint {
        &self.impact
    }

    /// The primary flight's apogee.
    pub fn apogee(&self) -> &super::flight::EventPoint {
        &self.primary.apogee
    }

    /// Everything the user should know: what the reader noticed, the deck's and the flights'
    /// checks (the primary's, then those of the cross-plane run about other things). Empty on
    /// the fast path.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// The run whose range is the downrange (the in-plane or the no-wind run).
    pub fn downrange_run(&self) -> &Flight {
        self.legs().0
    }

    fn legs(&self) -> (&Flight, Option<&Flight>) {
        legs(
            self.impact.wind,
            &self.primary,
            self.cross.as_ref(),
            self.reference.as_ref(),
        )
    }

    /// The ground track at the TALO of each of `rows` of the downrange run (before Coriolis):
    /// downrange from the downrange run, crossrange from the cross run less the reference at
    /// the same TALO (each holds its impact point after it has landed).
    pub fn ground_track(&self, rows: &[SolutionRow]) -> Vec<GroundPoint> {
        let deck = self.deck();
        let x0 = deck.initial.range_ft;
        let cross_run = self.legs().1;
        rows.iter()
            .map(|r| {
                let cross = match (cross_run, &self.reference) {
                    _ if r.crossrange_ft.is_some() => r.crossrange_ft.unwrap_or(0.0),
                    (Some(c), Some(f)) => range_at(&c.rows, r.talo_s) - range_at(&f.rows, r.talo_s),
                    _ => 0.0,
                };
                GroundPoint::from_trajectory(r.range_ft - x0, cross, deck.initial.azimuth_deg)
            })
            .collect()
    }
}

/// The range of a run at TALO `t`, interpolated between its Solution rows (held at the ends).
fn range_at(rows: &[SolutionRow], t: f64) -> f64 {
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

/// The planar and the three-dimensional impact points of one deck, and their difference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ModelComparison {
    /// The planar method's predicted impact point (superposed wind runs, Coriolis applied).
    pub planar: GroundPoint,
    /// Its impact TALO, s.
    pub planar_time_s: f64,
    /// Its apogee, ft MSL.
    pub planar_apogee_ft: f64,
    /// The three-dimensional flight's impact point.
    pub three_d: GroundPoint,
    /// Its impact TALO, s.
    pub three_d_time_s: f64,
    /// Its apogee, ft MSL.
    pub three_d_apogee_ft: f64,
    /// 3-D less planar, along the azimuth, ft.
    pub downrange_difference_ft: f64,
    /// 3-D less planar, across the plane, ft.
    pub crossrange_difference_ft: f64,
    /// Horizontal distance between the two impact points, ft.
    pub difference_ft: f64,
    /// That distance as a share of the planar impact point's distance from the launcher.
    pub share_of_range: f64,
}

impl ModelComparison {
    /// Compare a planar run with a three-dimensional run of the same deck.
    pub fn of(planar: &Run, three_d: &Run) -> ModelComparison {
        let (p, s) = (planar.impact(), three_d.impact());
        let dd = s.point.downrange_ft - p.point.downrange_ft;
        let dc = s.point.crossrange_ft - p.point.crossrange_ft;
        let difference_ft = dd.hypot(dc);
        let range = p.point.downrange_ft.hypot(p.point.crossrange_ft);
        ModelComparison {
            planar: p.point,
            planar_time_s: p.predicted_time_s,
            planar_apogee_ft: planar.apogee().altitude_ft,
            three_d: s.point,
            three_d_time_s: s.predicted_time_s,
            three_d_apogee_ft: three_d.apogee().altitude_ft,
            downrange_difference_ft: dd,
            crossrange_difference_ft: dc,
            difference_ft,
            share_of_range: if range > 0.0 {
                difference_ft / range
            } else {
                f64::NAN
            },
        }
    }
}

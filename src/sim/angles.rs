//! Launcher angles for a desired impact point, automated and closed-loop (model §11, manual
//! §3.3, Figure 15). First the manual's procedure with runs of its own: QE = 90° with
//! the cross wind for D_c, the zero-wind and the in-plane-wind tilt sweeps, then T_C, T_I, T_T,
//! QE and the launcher azimuth by the sheet's interpolation. Then past the manual: fly the full
//! two-component flight at that setting (on-line Coriolis applied), measure the achieved impact
//! and correct the launcher by Newton steps on the tilt vector (T_I, T_C) — a finite-difference
//! Jacobian, then Broyden's updates — until the miss is within the tolerance.

use super::error::RunError;
use super::prepare::Prepared;
use super::run::{Fidelity, Run};
use crate::deck::{Deck, WindComponent};
use crate::physics::launcher_angles::{
    bearing_deg, launcher_angles, LauncherAngles, LauncherAnglesInput,
};
use serde::Serialize;

/// What to aim at and how.
#[derive(Debug, Clone, PartialEq)]
pub struct AnglesRequest {
    /// Desired impact downrange along the deck's trajectory azimuth, ft.
    pub downrange_ft: f64,
    /// Desired impact crossrange, ft (positive to the right of the trajectory plane).
    pub crossrange_ft: f64,
    /// Tilts (90° − QE) of the sweeps, deg, ascending.
    pub tilts_deg: Vec<f64>,
    /// The closed loop stops when the achieved impact is this close to the target, ft.
    pub tolerance_ft: f64,
    /// At most this many closed-loop flights after the manual's setting.
    pub max_iterations: usize,
}

impl Default for AnglesRequest {
    fn default() -> Self {
        AnglesRequest {
            downrange_ft: 0.0,
            crossrange_ft: 0.0,
            tilts_deg: vec![0.0, 2.0, 4.0, 6.0, 8.0],
            tolerance_ft: 10.0,
            max_iterations: 20,
        }
    }
}

/// One flight of the closed loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct AnglesIteration {
    /// 0 is the manual's setting, then one per correction.
    pub iteration: usize,
    /// Quadrant elevation flown, deg.
    pub qe_deg: f64,
    /// True launcher azimuth flown, deg clockwise from north (the trajectory azimuth plus the
    /// tilt's direction; the JSON summary and the sheet give it in [0, 360)).
    pub launcher_azimuth_deg: f64,
    /// Achieved impact along the desired trajectory azimuth, ft (Coriolis applied).
    pub achieved_downrange_ft: f64,
    /// Achieved impact across it, ft.
    pub achieved_crossrange_ft: f64,
    /// Distance from the target, ft.
    pub miss_ft: f64,
}

/// The outcome: the manual's sheet as flown, its setting, and the refined setting.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct AnglesSolution {
    /// The sheet's inputs as this procedure flew them (Figure 15).
    pub sheet: LauncherAnglesInput,
    /// The sheet's setting (model §11).
    pub manual: LauncherAngles,
    /// Every closed-loop flight, the manual's setting first.
    pub iterations: Vec<AnglesIteration>,
    /// The refined setting's flights (their deck: QE and azimuth set, the wind both
    /// components).
    pub flights: Run,
}

impl AnglesSolution {
    /// The last (refined) iteration.
    pub fn last(&self) -> &AnglesIteration {
        self.iterations.last().unwrap_or_else(|| unreachable!())
    }
}

/// Why the procedure found no setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnglesError {
    /// A run failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// Bad request.
    #[error("{0}")]
    Request(String),
    /// No launcher setting lands there.
    #[error("{0}")]
    Unreachable(String),
    /// The closed loop did not get within the tolerance.
    #[error(
        "no setting within {tolerance_ft} ft after {iterations} corrections: the best, QE \
         {qe_deg:.4}° and azimuth {launcher_azimuth_deg:.4}°, misses by {miss_ft:.1} ft"
    )]
    NotConverged {
        /// The tolerance, ft.
        tolerance_ft: f64,
        /// Corrections tried.
        iterations: usize,
        /// Best QE, deg.
        qe_deg: f64,
        /// Best launcher azimuth, deg.
        launcher_azimuth_deg: f64,
        /// Its miss, ft.
        miss_ft: f64,
    },
}

/// The deck at QE and launcher azimuth, flying `component`.
fn setting(deck: &Deck, qe_deg: f64, azimuth_deg: f64, component: WindComponent) -> Deck {
    let mut d = deck.clone();
    d.initial.quadrant_elevation_deg = qe_deg;
    d.initial.azimuth_deg = azimuth_deg;
    d.wind.component = component;
    d
}

/// Fly a setting of the prepared deck (its cells still named in any error).
fn fly_setting(
    p: &Prepared,
    qe_deg: f64,
    azimuth_deg: f64,
    c: WindComponent,
) -> Result<Run, RunError> {
    let deck = setting(p.deck(), qe_deg, azimuth_deg, c);
    Prepared::with_provenance(deck, p.provenance().clone())?.fly(Fidelity::Full)
}

/// The largest tilt the closed loop may use: QE no lower than 30°.
const MAX_TILT_DEG: f64 = 60.0;

/// Run the procedure.
pub fn launcher_settings(
    prepared: &Prepared,
    req: &AnglesRequest,
) -> Result<AnglesSolution, AnglesError> {
    let deck = prepared.deck();
    check_request(deck, req)?;
    let wind = Winds::of(deck);
    let sheet = sheet(prepared, req, wind)?;
    let manual = launcher_angles(&sheet);
    let aim = Aim {
        prepared,
        req,
        wind,
    };
    let (iterations, flights, best) = aim.closed_loop(&manual)?;
    let last = *iterations.last().unwrap_or(&best);
    if last.miss_ft > req.tolerance_ft {
        return Err(AnglesError::NotConverged {
            tolerance_ft: req.tolerance_ft,
            iterations: iterations.len() - 1,
            qe_deg: best.qe_deg,
            launcher_azimuth_deg: bearing_deg(best.launcher_azimuth_deg),
            miss_ft: best.miss_ft,
        });
    }
    Ok(AnglesSolution {
        sheet,
        manual,
        iterations,
        flights,
    })
}

/// The tilts ascending within [0, `MAX_TILT_DEG`], a finite target ahead of the launcher and a
/// positive tolerance.
fn check_request(deck: &Deck, req: &AnglesRequest) -> Result<(), AnglesError> {
    let tilts = &req.tilts_deg;
    if tilts.len() < 2
        || tilts.windows(2).any(|w| w[1] <= w[0])
        || tilts.iter().any(|t| !(0.0..=MAX_TILT_DEG).contains(t))
    {
        return Err(AnglesError::Request(format!(
            "the tilts must be at least two ascending angles from 0° to {MAX_TILT_DEG}°, got {tilts:?}"
        )));
    }
    if req.tolerance_ft.is_nan()
        || req.tolerance_ft <= 0.0
        || !req.downrange_ft.is_finite()
        || !req.crossrange_ft.is_finite()
    {
        return Err(AnglesError::Request(
            "the target must be finite and the tolerance positive".into(),
        ));
    }
    let az = deck.initial.azimuth_deg;
    if req.downrange_ft < 0.0 {
        return Err(AnglesError::Unreachable(format!(
            "the target is {:.1} ft behind the launcher along the trajectory azimuth {az}°: the \
             procedure tilts the launcher towards the target; set the trajectory azimuth to \
             {:.1}° and ask for {:.1} ft downrange",
            -req.downrange_ft,
            (az + 180.0).rem_euclid(360.0),
            -req.downrange_ft
        )));
    }
    Ok(())
}

/// Which wind components the deck can fly: all when it has a profile, else none.
#[derive(Clone, Copy)]
struct Winds {
    has_wind: bool,
}

impl Winds {
    fn of(deck: &Deck) -> Winds {
        Winds {
            has_wind: !deck.wind.profile.is_empty(),
        }
    }

    /// `c`, or no wind for a deck without a profile.
    fn flown(self, c: WindComponent) -> WindComponent {
        if self.has_wind {
            c
        } else {
            WindComponent::None
        }
    }
}

/// The impact downrange of the flights before Coriolis, ft.
fn downrange(f: &Run) -> f64 {
    f.impact().before_coriolis.downrange_ft
}

/// The manual's sheet (Figure 15) from runs of its own: D_c at QE = 90° with the cross wind,
/// and the zero-wind and in-plane-wind tilt sweeps, extended until they reach the target.
fn sheet(
    prepared: &Prepared,
    req: &AnglesRequest,
    wind: Winds,
) -> Result<LauncherAnglesInput, AnglesError> {
    let az = prepared.deck().initial.azimuth_deg;
    let d_c = fly_setting(prepared, 90.0, az, wind.flown(WindComponent::CrossPlane))?
        .impact()
        .before_coriolis
        .crossrange_ft;
    let sweep = |c: WindComponent, t: f64| -> Result<(f64, f64), AnglesError> {
        Ok((downrange(&fly_setting(prepared, 90.0 - t, az, c)?), t))
    };
    let in_plane = wind.flown(WindComponent::InPlane);
    let mut zero_wind = Vec::with_capacity(req.tilts_deg.len());
    let mut in_plane_wind = Vec::with_capacity(req.tilts_deg.len());
    for &t in &req.tilts_deg {
        zero_wind.push(sweep(WindComponent::None, t)?);
        in_plane_wind.push(sweep(in_plane, t)?);
    }
    // A target beyond the sweep: extend it, or say how far the rocket can reach.
    let target_distance = req.downrange_ft.hypot(req.crossrange_ft);
    let mut t = *req.tilts_deg.last().unwrap_or(&0.0);
    while in_plane_wind.iter().all(|p| p.0 < target_distance) {
        let step = if t < 10.0 { 2.0 } else { 5.0 };
        let next = (t + step).min(MAX_TILT_DEG);
        if next <= t {
            break;
        }
        t = next;
        let p = sweep(in_plane, t)?;
        let before = in_plane_wind
            .last()
            .map_or(f64::NEG_INFINITY, |q: &(f64, f64)| q.0);
        zero_wind.push(sweep(WindComponent::None, t)?);
        in_plane_wind.push(p);
        if p.0 < before {
            break; // past the maximum range
        }
    }
    reachable(&in_plane_wind, target_distance, req.tolerance_ft)?;
    let sorted = |mut v: Vec<(f64, f64)>| {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    Ok(LauncherAnglesInput {
        cross_displacement_ft: d_c,
        zero_wind: sorted(zero_wind),
        in_plane_wind: sorted(in_plane_wind),
        desired_in_plane_ft: req.downrange_ft,
        desired_cross_plane_ft: req.crossrange_ft,
        azimuth_deg: az,
    })
}

/// The farthest impact of the sweep (range, tilt) reaches `target_distance` (ft) within the
/// tolerance.
fn reachable(
    sweep: &[(f64, f64)],
    target_distance: f64,
    tolerance_ft: f64,
) -> Result<(), AnglesError> {
    let (best_range, best_tilt) =
        sweep.iter().copied().fold(
            (f64::NEG_INFINITY, 0.0),
            |a, p| if p.0 > a.0 { p } else { a },
        );
    if best_range < target_distance - tolerance_ft {
        return Err(AnglesError::Unreachable(format!(
            "the target is {target_distance:.1} ft from the launcher, but the farthest impact \
             of the tilts flown is {best_range:.1} ft (tilt {best_tilt}°, QE {:.1}°): the \
             rocket cannot reach it",
            90.0 - best_tilt
        )));
    }
    Ok(())
}

/// The closed loop on the tilt vector u = (T_I, T_C): fly the full two-component flight and
/// correct u by Newton steps on the miss.
struct Aim<'a> {
    prepared: &'a Prepared,
    req: &'a AnglesRequest,
    wind: Winds,
}

/// A flight of the closed loop: its flights, its iteration record and its miss vector
/// (downrange, crossrange), ft.
type Shot = (Run, AnglesIteration, [f64; 2]);

/// The tilt step of the finite-difference Jacobian, deg.
const JACOBIAN_STEP_DEG: f64 = 0.1;

/// The longest correction a step may make, deg: a poor first Jacobian cannot throw the
/// launcher over.
const MAX_CORRECTION_DEG: f64 = 5.0;

impl Aim<'_> {
    /// Fly at tilt vector `u`, deg.
    fn fly(&self, u: [f64; 2]) -> Result<Shot, AnglesError> {
        let az = self.prepared.deck().initial.azimuth_deg;
        let (sa, ca) = az.to_radians().sin_cos();
        let total = u[0].hypot(u[1]).min(MAX_TILT_DEG);
        let qe = 90.0 - total;
        let launcher_az = az + u[1].atan2(u[0]).to_degrees();
        let both = self.wind.flown(WindComponent::Both);
        let f = fly_setting(self.prepared, qe, launcher_az, both)?;
        let p = f.impact().point;
        let d = p.north_ft * ca + p.east_ft * sa;
        let c = -p.north_ft * sa + p.east_ft * ca;
        let r = [d - self.req.downrange_ft, c - self.req.crossrange_ft];
        let it = AnglesIteration {
            iteration: 0,
            qe_deg: qe,
            launcher_azimuth_deg: launcher_az,
            achieved_downrange_ft: d,
            achieved_crossrange_ft: c,
            miss_ft: r[0].hypot(r[1]),
        };
        Ok((f, it, r))
    }

    /// Every flight from the manual's setting on, the last one's flights, and the best.
    fn closed_loop(
        &self,
        manual: &LauncherAngles,
    ) -> Result<(Vec<AnglesIteration>, Run, AnglesIteration), AnglesError> {
        let tolerance = self.req.tolerance_ft;
        let mut u = [manual.in_plane_tilt_deg, manual.cross_tilt_deg];
        let (mut flights, first, mut r) = self.fly(u)?;
        let mut iterations = vec![first];
        let mut jac = if first.miss_ft > tolerance {
            self.jacobian(u, r)?
        } else {
            [[0.0; 2]; 2]
        };
        let mut best = first;
        while iterations.last().is_some_and(|i| i.miss_ft > tolerance)
            && iterations.len() <= self.req.max_iterations
        {
            let Some(du) = newton_step(&jac, r) else {
                break;
            };
            let next = [u[0] + du[0], u[1] + du[1]];
            let (f, mut it, rn) = self.fly(next)?;
            it.iteration = iterations.len();
            broyden_update(&mut jac, du, [rn[0] - r[0], rn[1] - r[1]]);
            u = next;
            r = rn;
            flights = f;
            if it.miss_ft < best.miss_ft {
                best = it;
            }
            iterations.push(it);
        }
        Ok((iterations, flights, best))
    }

    /// The Jacobian dr/du at `u`, where the miss is `r`, by finite differences (ft per degree).
    fn jacobian(&self, u: [f64; 2], r: [f64; 2]) -> Result<[[f64; 2]; 2], AnglesError> {
        let h = JACOBIAN_STEP_DEG;
        let mut jac = [[0.0; 2]; 2];
        for k in 0..2 {
            let mut v = u;
            v[k] += h;
            let (_, _, rk) = self.fly(v)?;
            jac[0][k] = (rk[0] - r[0]) / h;
            jac[1][k] = (rk[1] - r[1]) / h;
        }
        Ok(jac)
    }
}

/// The Newton correction −J⁻¹·r, no longer than `MAX_CORRECTION_DEG`; `None` for a singular J.
fn newton_step(jac: &[[f64; 2]; 2], r: [f64; 2]) -> Option<[f64; 2]> {
    let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
    if det.abs() < 1e-9 {
        return None;
    }
    let du = [
        -(jac[1][1] * r[0] - jac[0][1] * r[1]) / det,
        -(jac[0][0] * r[1] - jac[1][0] * r[0]) / det,
    ];
    let len = du[0].hypot(du[1]);
    Some(if len > MAX_CORRECTION_DEG {
        [
            du[0] * MAX_CORRECTION_DEG / len,
            du[1] * MAX_CORRECTION_DEG / len,
        ]
    } else {
        du
    })
}

/// Broyden's update of the Jacobian with the step `du` taken and the change `dr` it made.
fn broyden_update(jac: &mut [[f64; 2]; 2], du: [f64; 2], dr: [f64; 2]) {
    let dd = du[0] * du[0] + du[1] * du[1];
    if dd > 0.0 {
        for i in 0..2 {
            let pred = jac[i][0] * du[0] + jac[i][1] * du[1];
            for k in 0..2 {
                jac[i][k] += (dr[i] - pred) * du[k] / dd;
            }
        }
    }
}

//! What each command's map shows: a run's trajectory, events and predicted impact; a study's
//! impacts, ellipses, keep-out circles, boundary and launcher; a launcher setting and its
//! target.

use super::writer::{Feature, Layer, MapError, MapFormat, MapWriter, Shape};
use crate::deck::Deck;
use crate::dispersion::{records_of, Outline, RunRecord, StudyStatistics};
use crate::geodesy::boundary::Boundary;
use crate::geodesy::{site_of, GeoPoint, LaunchSite, M_PER_FT};
use crate::report::BoosterSummary;
use crate::sim::{AnglesSolution, GroundPoint, Run};
use serde_json::{json, Value as Json};
use std::io::Write;

/// Points on an ellipse or circle outline.
const OUTLINE_POINTS: usize = 72;

fn point_properties(p: GeoPoint, g: &GroundPoint) -> Vec<(&'static str, Json)> {
    vec![
        ("latitude_deg", json!(p.latitude_deg)),
        ("longitude_deg", json!(p.longitude_deg)),
        ("downrange_ft", json!(g.downrange_ft)),
        ("crossrange_ft", json!(g.crossrange_ft)),
        ("north_ft", json!(g.north_ft)),
        ("east_ft", json!(g.east_ft)),
    ]
}

fn launcher(site: LaunchSite, deck: &Deck) -> Feature {
    Feature {
        name: "Launcher".into(),
        layer: Layer::Launcher,
        shape: Shape::Point(site.at, Some(deck.initial.altitude_ft * M_PER_FT)),
        properties: vec![
            ("latitude_deg", json!(site.at.latitude_deg)),
            ("longitude_deg", json!(site.at.longitude_deg)),
            ("altitude_ft", json!(deck.initial.altitude_ft)),
            ("azimuth_deg", json!(deck.initial.azimuth_deg)),
            (
                "quadrant_elevation_deg",
                json!(deck.initial.quadrant_elevation_deg),
            ),
        ],
    }
}

/// A run's features: the launcher, the trajectory (the downrange run's Solution rows over the
/// ground track, before Coriolis), its events, and the predicted impact (Coriolis applied).
fn run_features(
    site: LaunchSite,
    run: &Run,
    out: &mut impl FnMut(Feature) -> Result<(), MapError>,
) -> Result<(), MapError> {
    let deck = run.deck();
    out(launcher(site, deck))?;
    let flight = run.downrange_run();
    let track = run.ground_track(&flight.rows);
    let line: Vec<(GeoPoint, f64)> = flight
        .rows
        .iter()
        .zip(&track)
        .filter(|(r, g)| {
            r.altitude_ft.is_finite() && g.north_ft.is_finite() && g.east_ft.is_finite()
        })
        .map(|(r, g)| (site.place(g.north_ft, g.east_ft), r.altitude_ft * M_PER_FT))
        .collect();
    if line.len() >= 2 {
        out(Feature {
            name: format!("{}: trajectory", deck.title),
            layer: Layer::Trajectory,
            shape: Shape::Line(line),
            properties: vec![("points", json!(flight.rows.len()))],
        })?;
    }
    let times: Vec<f64> = flight.rows.iter().map(|r| r.talo_s).collect();
    for e in &flight.events {
        if e.event.name() == "impact" || !e.altitude_ft.is_finite() {
            continue;
        }
        let Some(g) = at_time(&times, &track, e.time_s) else {
            continue;
        };
        let p = site.place(g.north_ft, g.east_ft);
        let mut properties = vec![
            ("event", json!(e.event.name())),
            ("time_s", json!(e.time_s)),
            ("altitude_ft", json!(e.altitude_ft)),
            ("velocity_fps", json!(e.velocity_fps)),
        ];
        properties.extend(point_properties(p, &g));
        out(Feature {
            name: e.event.name().to_string(),
            layer: Layer::Event,
            shape: Shape::Point(p, Some(e.altitude_ft * M_PER_FT)),
            properties,
        })?;
    }
    let impact = run.impact();
    let p = site.place(impact.point.north_ft, impact.point.east_ft);
    let mut properties = vec![("time_s", json!(impact.predicted_time_s))];
    properties.extend(point_properties(p, &impact.point));
    out(Feature {
        name: "Predicted impact".into(),
        layer: Layer::Impact,
        shape: Shape::Point(p, None),
        properties,
    })
}

/// The ground track at TALO `t`, interpolated between the rows' points.
fn at_time(times: &[f64], track: &[GroundPoint], t: f64) -> Option<GroundPoint> {
    let k = times.partition_point(|&x| x <= t);
    let a = k.checked_sub(1)?;
    let (ga, ta) = (track.get(a)?, times[a]);
    match (track.get(k), times.get(k)) {
        (Some(gb), Some(&tb)) if tb > ta => {
            let f = (t - ta) / (tb - ta);
            let mix = |x: f64, y: f64| x + (y - x) * f;
            Some(GroundPoint {
                downrange_ft: mix(ga.downrange_ft, gb.downrange_ft),
                crossrange_ft: mix(ga.crossrange_ft, gb.crossrange_ft),
                north_ft: mix(ga.north_ft, gb.north_ft),
                east_ft: mix(ga.east_ft, gb.east_ft),
            })
        }
        _ => Some(*ga),
    }
}

/// `run --map`: the trajectory as a 3-D line, the events, the predicted impact, the launcher,
/// and the impact of every stage the flight drops (`boosters`, as the run's report gives them;
/// one that was not flown to the ground has no point).
pub fn write_run_map<W: Write>(
    w: W,
    format: MapFormat,
    run: &Run,
    boosters: &[BoosterSummary],
) -> Result<(), MapError> {
    let site = site_of(run.deck())?;
    let mut map = MapWriter::new(format, w, &run.deck().title)?;
    run_features(site, run, &mut |f| map.feature(&f))?;
    for b in boosters.iter().filter(|b| b.error.is_none()) {
        let g = GroundPoint {
            downrange_ft: b.downrange_ft,
            crossrange_ft: b.crossrange_ft,
            north_ft: b.north_ft,
            east_ft: b.east_ft,
        };
        let p = site.place(g.north_ft, g.east_ft);
        let mut properties = vec![
            ("stage", json!(b.stage)),
            ("separation_time_s", json!(b.separation_time_s)),
            ("weight_lb", json!(b.weight_lb)),
            ("time_s", json!(b.time_s)),
            ("impact_speed_fps", json!(b.impact_speed_fps)),
        ];
        properties.extend(point_properties(p, &g));
        map.feature(&Feature {
            name: format!("Stage {} booster impact", b.stage),
            layer: Layer::BoosterImpact,
            shape: Shape::Point(p, None),
            properties,
        })?;
    }
    map.finish()
}

/// `angles --map`: the refined setting's flight (launcher, trajectory, impact) and the target.
pub fn write_angles_map<W: Write>(
    w: W,
    format: MapFormat,
    solution: &AnglesSolution,
    target_downrange_ft: f64,
    target_crossrange_ft: f64,
) -> Result<(), MapError> {
    let run = &solution.flights;
    let deck = run.deck();
    let site = site_of(deck)?;
    let mut map = MapWriter::new(format, w, &format!("{}: launcher setting", deck.title))?;
    let last = solution.last();
    // The refined flight's deck has the setting's azimuth; the target is in the trajectory
    // frame of the deck the procedure started from (the manual's azimuth Az).
    let az = solution.sheet.azimuth_deg;
    let target = GroundPoint::from_trajectory(target_downrange_ft, target_crossrange_ft, az);
    let p = site.place(target.north_ft, target.east_ft);
    let mut properties = vec![("miss_ft", json!(last.miss_ft))];
    properties.extend(point_properties(p, &target));
    map.feature(&Feature {
        name: "Target".into(),
        layer: Layer::Target,
        shape: Shape::Point(p, None),
        properties,
    })?;
    run_features(site, run, &mut |mut f| {
        if f.layer == Layer::Launcher {
            f.name = format!(
                "Launcher: QE {:.4}°, azimuth {:.4}°",
                last.qe_deg,
                last.launcher_azimuth_deg.rem_euclid(360.0)
            );
            f.properties.push(("setting_qe_deg", json!(last.qe_deg)));
            f.properties.push((
                "setting_azimuth_deg",
                json!(last.launcher_azimuth_deg.rem_euclid(360.0)),
            ));
        }
        map.feature(&f)
    })?;
    map.finish()
}

/// A study's map: what is drawn besides its impacts.
#[derive(Debug, Clone, Copy)]
pub struct DispersionMap<'a> {
    /// The nominal deck (site, launcher, azimuth, title).
    pub nominal: &'a Deck,
    /// Every scenario's statistics (mean impact, ellipses, keep-out radius): one layer each.
    pub study: &'a StudyStatistics,
    /// The range boundary; impacts flagged outside it are drawn in their own style.
    pub boundary: Option<&'a Boundary>,
}

impl DispersionMap<'_> {
    /// A study point (nominal launcher frame) on the ground.
    fn place(
        &self,
        site: LaunchSite,
        downrange_ft: f64,
        crossrange_ft: f64,
    ) -> (GeoPoint, GroundPoint) {
        let g = GroundPoint::from_trajectory(
            downrange_ft,
            crossrange_ft,
            self.nominal.initial.azimuth_deg,
        );
        (site.place(g.north_ft, g.east_ft), g)
    }
}

/// Whether study impacts lie outside a range boundary: the one test of a run's impact against
/// the boundary, made once per run as the study writes it.
#[derive(Debug, Clone, Copy)]
pub struct BoundaryTest<'a> {
    site: LaunchSite,
    azimuth_deg: f64,
    boundary: &'a Boundary,
}

impl<'a> BoundaryTest<'a> {
    /// The test of a study of `nominal` (its site and azimuth) against `boundary`.
    pub fn new(nominal: &Deck, boundary: &'a Boundary) -> Result<BoundaryTest<'a>, MapError> {
        Ok(BoundaryTest {
            site: site_of(nominal)?,
            azimuth_deg: nominal.initial.azimuth_deg,
            boundary,
        })
    }

    /// Whether a study impact (nominal launcher frame, ft) lies outside the boundary.
    pub fn outside(&self, downrange_ft: f64, crossrange_ft: f64) -> bool {
        let g = GroundPoint::from_trajectory(downrange_ft, crossrange_ft, self.azimuth_deg);
        !self
            .boundary
            .contains(self.site.place(g.north_ft, g.east_ft))
    }
}

/// `dispersion --map`: the launcher and the boundary, then one layer per scenario (a KML
/// `Folder`; in GeoJSON each feature's `scenario` property) holding its keep-out circle, its
/// impacts (streamed from `runs()`, one pass over the study's records per scenario, in index
/// order, one feature at a time), then its 1/2/3σ ellipses and mean impact, so that they are
/// drawn above the impacts. An impact its record flags outside the boundary has its own style.
pub fn write_dispersion_map<W, I, E>(
    w: W,
    format: MapFormat,
    m: &DispersionMap,
    mut runs: impl FnMut() -> Result<I, E>,
) -> Result<(), MapError>
where
    W: Write,
    I: IntoIterator<Item = Result<RunRecord, E>>,
    E: std::fmt::Display,
{
    let site = site_of(m.nominal)?;
    let mut map = MapWriter::new(format, w, &format!("{}: dispersion", m.nominal.title))?;
    map.feature(&launcher(site, m.nominal))?;
    if let Some(b) = m.boundary {
        for (i, ring) in b.rings().into_iter().enumerate() {
            map.feature(&Feature {
                name: format!("Range boundary {}", i + 1),
                layer: Layer::Boundary,
                shape: Shape::Polygon(ring),
                properties: Vec::new(),
            })?;
        }
    }
    let runs_err = |e: E| MapError::Runs(e.to_string());
    for sc in &m.study.scenarios {
        let name = sc.scenario.name();
        let tag = || ("scenario", json!(name));
        map.begin_folder(name, &format!("scenario: {name}"))?;
        let s = &sc.statistics;
        let r = s.hazard.containment.radius_ft;
        if s.runs.ok > 0 && r.is_finite() {
            let ring: Vec<GeoPoint> = (0..=OUTLINE_POINTS)
                .map(|i| site.direct(360.0 * i as f64 / OUTLINE_POINTS as f64, r * M_PER_FT))
                .collect();
            map.feature(&Feature {
                name: format!("{name}: keep-out radius {r:.0} ft"),
                layer: Layer::KeepOut,
                shape: Shape::Polygon(ring),
                properties: vec![
                    tag(),
                    ("radius_ft", json!(r)),
                    ("share", json!(s.hazard.containment.share)),
                ],
            })?;
        }
        for rec in records_of(runs().map_err(runs_err)?, sc.scenario) {
            let rec = rec.map_err(runs_err)?;
            let Ok(o) = &rec.outcome else {
                continue;
            };
            let (p, g) = m.place(site, o.downrange_ft, o.crossrange_ft);
            let mut properties = vec![
                tag(),
                ("run", json!(rec.run)),
                ("apogee_ft", json!(o.apogee_ft)),
            ];
            properties.extend(point_properties(p, &g));
            if let Some(out) = rec.outside_boundary {
                properties.push(("outside_boundary", json!(out)));
            }
            map.feature(&Feature {
                name: format!("run {}", rec.run),
                layer: if rec.outside_boundary == Some(true) {
                    Layer::ImpactOutside
                } else {
                    Layer::Impact
                },
                shape: Shape::Point(p, None),
                properties,
            })?;
        }
        if s.runs.ok > 0 {
            for e in &s.ellipses {
                let ring: Vec<GeoPoint> = e
                    .outline(s.mean_impact, OUTLINE_POINTS)
                    .into_iter()
                    .map(|(d, c)| m.place(site, d, c).0)
                    .collect();
                map.feature(&Feature {
                    name: format!("{name}: {}σ ellipse", e.sigma),
                    layer: Layer::Ellipse,
                    shape: Shape::Polygon(ring),
                    properties: vec![
                        tag(),
                        ("sigma", json!(e.sigma)),
                        ("probability", json!(e.probability)),
                        ("semi_major_ft", json!(e.semi_major_ft)),
                        ("semi_minor_ft", json!(e.semi_minor_ft)),
                        ("orientation_deg", json!(e.orientation_deg)),
                    ],
                })?;
            }
            let (p, g) = m.place(
                site,
                s.mean_impact.downrange_ft,
                s.mean_impact.crossrange_ft,
            );
            let mut properties = vec![tag()];
            properties.extend(point_properties(p, &g));
            map.feature(&Feature {
                name: format!("{name}: mean impact"),
                layer: Layer::MeanImpact,
                shape: Shape::Point(p, None),
                properties,
            })?;
        }
        map.end_folder()?;
    }
    map.finish()
}

/// The boundary's rings and the keep-out circles as outlines of the study workbook's impact
/// chart, (downrange, crossrange) ft in the nominal launcher frame. The boundary needs the
/// launch site; without one only the circles are given.
pub fn chart_outlines(
    nominal: &Deck,
    boundary: Option<&Boundary>,
    keep_out_ft: &[f64],
) -> Vec<Outline> {
    let (s, c) = nominal.initial.azimuth_deg.to_radians().sin_cos();
    let mut out = Vec::new();
    if let (Some(b), Some(site)) = (boundary, LaunchSite::of(nominal)) {
        for (k, ring) in b.rings().into_iter().enumerate() {
            let points = ring
                .into_iter()
                .map(|p| {
                    let (n, e) = site.offset_of(p);
                    (n * c + e * s, -n * s + e * c)
                })
                .collect();
            out.push(Outline {
                name: if k == 0 {
                    "range boundary".into()
                } else {
                    format!("range boundary {}", k + 1)
                },
                points,
            });
        }
    }
    for &r in keep_out_ft {
        let points = (0..=OUTLINE_POINTS)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / OUTLINE_POINTS as f64;
                (r * t.cos(), r * t.sin())
            })
            .collect();
        out.push(Outline {
            name: format!("keep-out {r:.0} ft"),
            points,
        });
    }
    out
}

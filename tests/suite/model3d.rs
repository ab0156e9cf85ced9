//! The three-dimensional point mass (model §13) against what is independent of it: an RK4
//! integration of the same equations written here (a body falling through a constant cross
//! wind with the Earth turning), the planar engine's on-line Coriolis perturbation, and every
//! sample flown by `run --model 3d` and `--model both`.

use crate::support::{s, skyaero, text};
use calamine::{open_workbook, Data, DataType, Reader, Xlsx};
use skyaero::deck::{DragPoint, FlightModel, Wind, WindComponent, WindPoint};
use skyaero::example::{manual_single_stage, phase_table};
use skyaero::{Deck, Fidelity};

type V3 = [f64; 3];

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The Earth's rotation rate, rad/s.
const OMEGA: f64 = 7.292_115_9e-5;

/// A body of 61 lb released at 10,000 ft moving north at 300 ft/s, Cd·S constant, falling to
/// 1,000 ft through a wind of 30 ft/s blowing to the east at every height.
fn falling_body() -> Deck {
    let mut deck = manual_single_stage();
    deck.phases = phase_table(&[(1, 9999.0)]);
    deck.initial.altitude_ft = 10_000.0;
    deck.initial.impact_altitude_ft = 1_000.0;
    deck.initial.vx_fps = 300.0;
    deck.initial.vz_fps = 0.0;
    deck.stages[0].drag = [0.0, 5.0]
        .map(|mach| DragPoint {
            mach,
            cd_power_on: 0.5,
            cp_base: 0.0,
        })
        .to_vec();
    deck.wind = Wind {
        component: WindComponent::Both,
        profile: [0.0, 20_000.0]
            .map(|h| WindPoint {
                altitude_agl_ft: h,
                north_fps: 0.0,
                east_fps: 30.0,
            })
            .to_vec(),
    };
    deck.options.model = FlightModel::ThreeD;
    deck
}

/// The same body integrated here, in east-north-up from the point on the ellipsoid below the
/// release, from the model document's formulas: the two-layer troposphere (§4), gravity with
/// the inverse square of the distance from the Earth's centre (§3), drag along the velocity
/// relative to the air (§1), −2Ω×v and −Ω×(Ω×r) (§13). Returns the impact (east, north) and
/// TALO.
fn integrate_falling_body(deck: &Deck) -> (f64, f64, f64) {
    let lat = deck.site.latitude_deg.to_radians();
    let (sp, cp) = lat.sin_cos();
    let omega = [0.0, OMEGA * cp, OMEGA * sp];
    // §3: sea-level gravity on the ellipsoid and the radius there.
    let g0 = 32.087_622_8 * (1.0 + 0.005_302_24 * sp * sp - 0.000_058 * (2.0 * lat).sin().powi(2));
    let (a, b) = (20_925_597.9f64, 20_855_437.3f64);
    let r2 = ((a * a * cp).powi(2) + (b * b * sp).powi(2)) / ((a * cp).powi(2) + (b * sp).powi(2));
    // §4: the troposphere through the launch-day temperature at the site.
    let alpha = -0.003_566_2;
    let t0 = deck.site.launch_temperature_f + 459.67 - alpha * deck.initial.altitude_ft;
    let gs = 32.174;
    let density = |h: f64| {
        let t = t0 + alpha * h;
        let p = 2116.229 * (t / t0).powf(-gs / (1716.0 * alpha));
        p / (1716.0 * t)
    };
    let st = &deck.stages[0];
    let cd_s = 0.5 * st.reference_area_ft2;
    let mass = st.gross_weight_lb() / gs;
    let wind = [30.0, 0.0, 0.0];
    let accel = |r: V3, v: V3| -> V3 {
        let g = g0 * r2 / (r2.sqrt() + r[2]).powi(2);
        let vr = [v[0] - wind[0], v[1] - wind[1], v[2] - wind[2]];
        let speed = (vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]).sqrt();
        let k = 0.5 * density(r[2]) * speed * cd_s / mass;
        let cor = cross(omega, v);
        let cf = cross(omega, cross(omega, r));
        [
            -k * vr[0] - 2.0 * cor[0] - cf[0],
            -k * vr[1] - 2.0 * cor[1] - cf[1],
            -k * vr[2] - g - 2.0 * cor[2] - cf[2],
        ]
    };
    let add = |x: V3, y: V3, h: f64| [x[0] + h * y[0], x[1] + h * y[1], x[2] + h * y[2]];
    let dt = 0.002;
    let mut r = [0.0, 0.0, deck.initial.altitude_ft];
    let mut v = [0.0, deck.initial.vx_fps, deck.initial.vz_fps];
    let ground = deck.initial.impact_altitude_ft;
    for k in 0..1_000_000u32 {
        let (k1r, k1v) = (v, accel(r, v));
        let (k2r, k2v) = (
            add(v, k1v, dt / 2.0),
            accel(add(r, k1r, dt / 2.0), add(v, k1v, dt / 2.0)),
        );
        let (k3r, k3v) = (
            add(v, k2v, dt / 2.0),
            accel(add(r, k2r, dt / 2.0), add(v, k2v, dt / 2.0)),
        );
        let (k4r, k4v) = (add(v, k3v, dt), accel(add(r, k3r, dt), add(v, k3v, dt)));
        let mut rn = r;
        let mut vn = v;
        for i in 0..3 {
            rn[i] += dt / 6.0 * (k1r[i] + 2.0 * k2r[i] + 2.0 * k3r[i] + k4r[i]);
            vn[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        if rn[2] <= ground {
            // Within a 2 ms step the path is straight to far better than the tolerance.
            let f = (r[2] - ground) / (r[2] - rn[2]);
            let t = (f64::from(k) + f) * dt;
            return (r[0] + f * (rn[0] - r[0]), r[1] + f * (rn[1] - r[1]), t);
        }
        r = rn;
        v = vn;
    }
    panic!("the body never landed");
}

#[test]
fn a_constant_cross_wind_lands_where_an_independent_3d_integration_lands() {
    let deck = falling_body();
    let run = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
    let i = run.impact();
    let (east, north, t) = integrate_falling_body(&deck);
    let range = east.hypot(north);
    let miss = (i.point.east_ft - east).hypot(i.point.north_ft - north);
    eprintln!(
        "3-D engine: E {:.4} N {:.4} at {:.5} s; independent: E {east:.4} N {north:.4} at \
         {t:.5} s; {miss:.2e} ft apart",
        i.point.east_ft, i.point.north_ft, i.predicted_time_s
    );
    assert!(miss < 1e-3 * range, "miss {miss} ft of {range} ft");
    assert!((i.predicted_time_s - t).abs() < 1e-3 * t);
    // The wind carried it east, far more than the rotation alone would (a few feet).
    assert!(east > 50.0, "east {east}");
}

#[test]
fn the_rotation_moves_the_impact_as_the_planar_perturbation_says() {
    // The manual rocket without wind, ballistic and on its chutes, launched north and east. The
    // 3-D flight with the rotation less the planar flight without it is the rotation's effect;
    // the planar engine's on-line Coriolis correction is the same effect to first order in Ω.
    for az in [0.0, 90.0] {
        for chutes in [false, true] {
            let mut deck = manual_single_stage();
            deck.initial.azimuth_deg = az;
            if !chutes {
                deck.phases = phase_table(&[(3, 0.0), (4, 6.95), (5, 9999.0)]);
            }
            let planar = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
            let mut space = deck.clone();
            space.options.model = FlightModel::ThreeD;
            let space = space.prepare().unwrap().fly(Fidelity::Full).unwrap();
            let (p, c) = (planar.impact(), &planar.impact().coriolis_applied);
            let dn = space.impact().point.north_ft - p.before_coriolis.north_ft;
            let de = space.impact().point.east_ft - p.before_coriolis.east_ft;
            let dt = space.impact().predicted_time_s - (p.predicted_time_s - c.time_change_s);
            eprintln!(
                "az {az} chutes {chutes}: 3-D ΔN {dn:.3} ΔE {de:.3} Δt {dt:.5}; on-line ΔN {:.3} \
                 ΔE {:.3} Δt {:.5}",
                c.north_change_ft, c.east_change_ft, c.time_change_s
            );
            let size = c.north_change_ft.hypot(c.east_change_ft);
            let miss = (dn - c.north_change_ft).hypot(de - c.east_change_ft);
            assert!(size > 10.0, "a correction worth checking: {size}");
            let bound = bound_ft(size, space.impact().predicted_time_s);
            assert!(
                miss <= bound,
                "az {az} chutes {chutes}: off by {miss} of {size} ft"
            );
        }
    }
}

/// How far the on-line perturbation may be from the 3-D flight, ft, for a correction of
/// `size_ft` over a flight of `flight_s`. The perturbation is first order in Ω: it leaves out
/// −2Ω×δv, whose size relative to −2Ω×v is δv/v ≈ Ω·T, so the terms it drops are at most
/// Ω·T of the correction (0.4 % over a one-minute ballistic flight, 4 % over nine minutes under
/// chutes, where drag damps them further). It also leaves out the centrifugal term, which over
/// these flights moves the impact by under 0.5 ft (Ω²·r·T²/2 with r of a few miles and a
/// minute of ballistic flight; a canopy holds it to the drift speed it induces).
fn bound_ft(size_ft: f64, flight_s: f64) -> f64 {
    OMEGA * flight_s * size_ft + 0.5
}

#[test]
fn the_two_models_are_compared_on_one_run() {
    let deck = skyaero::example::manual_with_wind();
    let (planar, space) = deck
        .prepare()
        .unwrap()
        .fly_both_models(Fidelity::Full)
        .unwrap();
    assert_eq!(planar.model(), FlightModel::Planar);
    assert_eq!(space.model(), FlightModel::ThreeD);
    let c = planar.model_comparison().expect("the comparison");
    assert_eq!(c.planar, planar.impact().point);
    assert_eq!(c.three_d, space.impact().point);
    let d = (c.three_d.north_ft - c.planar.north_ft).hypot(c.three_d.east_ft - c.planar.east_ft);
    assert!((c.difference_ft - d).abs() < 1e-9 * d.max(1.0));
    let range = c.planar.north_ft.hypot(c.planar.east_ft);
    assert!((c.share_of_range - d / range).abs() < 1e-12);
    // The 3-D flight flies the whole wind vector in one flight, with no other runs.
    assert!(space.cross().is_none() && space.reference().is_none());
}

fn sheet(path: &std::path::Path, name: &str) -> calamine::Range<Data> {
    let mut wb: Xlsx<_> = open_workbook(path).unwrap();
    wb.worksheet_range(name).unwrap()
}

#[test]
fn run_model_3d_flies_every_sample() {
    let dir = tempfile::tempdir().unwrap();
    let mut n = 0;
    for entry in std::fs::read_dir("samples").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("xlsx") {
            continue;
        }
        n += 1;
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let input = dir.path().join(format!("{stem}.xlsx"));
        std::fs::copy(&path, &input).unwrap();
        let out = dir.path().join(format!("{stem}.3d.xlsx"));
        let json = dir.path().join(format!("{stem}.json"));
        let o = skyaero(&[
            "run",
            s(&input),
            "--model",
            "3d",
            "-o",
            s(&out),
            "--json",
            s(&json),
        ]);
        assert!(o.status.success(), "{stem}: {}", text(&o));
        assert!(text(&o).contains("3-D model"), "{stem}: {}", text(&o));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(summary["model"], "3d", "{stem}");
        assert!(summary["impact"]["crossrange_ft"].is_number(), "{stem}");
        let solution = sheet(&out, "Solution");
        let headers: Vec<String> = (0..solution.width())
            .filter_map(|c| solution.get((0, c)).map(|v| v.to_string()))
            .collect();
        for h in [
            "East of launcher, ft",
            "North of launcher, ft",
            "Up (above launcher), ft",
        ] {
            assert!(headers.iter().any(|x| x == h), "{stem}: {headers:?}");
        }
        // The last row is the impact: its east/north columns are the impact point's.
        let east_col = headers
            .iter()
            .position(|x| x == "East of launcher, ft")
            .unwrap();
        let last = (1..solution.height())
            .rev()
            .find(|&r| matches!(solution.get((r, 0)), Some(Data::Float(_))))
            .unwrap();
        let east = solution
            .get((last, east_col))
            .and_then(|v| v.as_f64())
            .unwrap();
        let want = summary["impact"]["east_ft"].as_f64().unwrap();
        assert!(
            (east - want).abs() < 1e-6 * want.abs().max(1.0),
            "{stem}: {east} vs {want}"
        );
    }
    assert!(n >= 7, "{n} samples");
}

#[test]
fn run_model_both_reports_the_difference() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("manual-wind.xlsx");
    std::fs::copy("samples/manual-wind.xlsx", &input).unwrap();
    let out = dir.path().join("both.xlsx");
    let json = dir.path().join("both.json");
    let o = skyaero(&[
        "run",
        s(&input),
        "--model",
        "both",
        "-o",
        s(&out),
        "--json",
        s(&json),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let c = &summary["model_comparison"];
    let d = c["difference_ft"].as_f64().unwrap();
    assert!(d > 0.0, "{c}");
    assert!(
        text(&o).contains(&format!("{d:.1} ft from the planar impact point")),
        "{}",
        text(&o)
    );
    // The planar run is the one reported: its impact, with the on-line Coriolis correction.
    assert!(summary.get("model").is_none());
    assert_eq!(summary["impact"]["coriolis_applied"]["method"], "on-line");
    let sheet = sheet(&out, "Planar vs 3-D");
    let cell = sheet.get((9, 3)).and_then(|v| v.as_f64()).unwrap();
    assert!((cell - d).abs() < 1e-9 * d);
}

#[test]
fn a_deck_file_names_the_model() {
    let mut deck = manual_single_stage();
    let planar = serde_json::to_value(&deck).unwrap();
    assert!(
        planar["options"].get("model").is_none(),
        "the default is left implied"
    );
    deck.options.model = FlightModel::ThreeD;
    let text = serde_json::to_string(&deck).unwrap();
    assert!(text.contains(r#""model":"3d""#), "{text}");
    let back: Deck = serde_json::from_str(&text).unwrap();
    assert_eq!(back.options.model, FlightModel::ThreeD);
}

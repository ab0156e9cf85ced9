//! The validation set: the builder of `samples/validation/*.xlsx` and the acceptance
//! test that flies them.
//!
//! The builder makes one input workbook per flight of `samples/validation/data/flights.json`
//! (extracted from RocketPy's example notebooks; the copies of its motor and drag files and the
//! decimated flight logs sit beside it, see scripts/validation-data.py) and one per published
//! case (two theses), using our own converters and template writer. The committed workbooks must
//! be exactly what it writes; `SKYAERO_BLESS=1 cargo test --release --test suite validation::`
//! regenerates them. Every judgement an input needed is written into the workbook's
//! `Validation` sheet.

use serde_json::Value;
use skyaero::convert::{
    combine_power_on_off, parse_drag_csv, read_drag_file, read_thrust_file, DragCurve, DragOptions,
    ThrustCurve, ThrustUnits, KILOGRAMS_PER_LB, NEWTONS_PER_LBF,
};
use skyaero::deck::{
    Chute, DeployTrigger, InitialConditions, Options, Parachutes, Site, Stage, ThrustPoint,
    TimeSteps, Wind,
};
use skyaero::example::{phase_table, rx450};
use skyaero::files::input_workbook;
use skyaero::validation::{
    add_case_sheet, mean_absolute_errors, validate, Case, CaseKind, LogPoint, METRES_PER_FOOT,
};
use skyaero::Deck;

use std::path::{Path, PathBuf};

const DATA: &str = "samples/validation/data";
const OUT: &str = "samples/validation";

/// The yaw wavelength assumed for every amateur rocket: the manual example's 350 ft (a
/// stable rocket of that size; none of the sources states one). It sets the simulation launcher
/// length (model §8) and so the small gravity turn off the rail.
const AMATEUR_YAW_WAVELENGTH_FT: f64 = 350.0;

/// The standard day at a site: 59 °F at sea level less the model's lapse rate (model §4), so
/// that T0 is the standard 518.67 °R whatever the elevation.
fn standard_day_f(elevation_ft: f64) -> f64 {
    59.0 - 0.003_566_2 * elevation_ft
}

fn ft(m: f64) -> f64 {
    m / METRES_PER_FOOT
}

fn ft2(m2: f64) -> f64 {
    m2 / (METRES_PER_FOOT * METRES_PER_FOOT)
}

fn num(v: &Value, path: &str) -> f64 {
    v.pointer(path)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("flights.json: no number at {path}"))
}

fn text(v: &Value, path: &str) -> String {
    v.pointer(path)
        .and_then(Value::as_str)
        .unwrap_or_else(|| panic!("flights.json: no text at {path}"))
        .to_owned()
}

/// The file stem used for a flight: "Juno III" → "juno_iii".
fn slug(name: &str) -> String {
    name.to_lowercase().replace(' ', "_")
}

/// The motor as our converter reads it; CSV tables are headerless seconds and newtons
/// (RocketPy's convention for its CSV curves, stated here rather than guessed).
fn motor(path: &str) -> ThrustCurve {
    let p = Path::new(DATA).join(path);
    let mut curves =
        read_thrust_file(&p, &ThrustUnits::SECONDS_NEWTONS).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(curves.len(), 1, "{path}");
    curves.remove(0)
}

/// The curve cut at `t_end` with the thrust interpolated there, as RocketPy's `burn_time`
/// clips a curve (thrust zero after it).
fn clip(points: &[ThrustPoint], t_end: f64) -> Vec<ThrustPoint> {
    let mut out: Vec<ThrustPoint> = points
        .iter()
        .copied()
        .filter(|p| p.time_s < t_end)
        .collect();
    if let Some(w) = points
        .windows(2)
        .find(|w| w[0].time_s < t_end && w[1].time_s >= t_end)
    {
        let f = w[0].thrust_lbf
            + (w[1].thrust_lbf - w[0].thrust_lbf) * (t_end - w[0].time_s)
                / (w[1].time_s - w[0].time_s);
        out.push(ThrustPoint {
            time_s: t_end,
            thrust_lbf: f,
        });
    }
    out
}

fn impulse_lbf_s(points: &[ThrustPoint]) -> f64 {
    points
        .windows(2)
        .map(|w| 0.5 * (w[0].thrust_lbf + w[1].thrust_lbf) * (w[1].time_s - w[0].time_s))
        .sum()
}

/// RocketPy's `reshape_thrust_curve=(t, I)`: times scaled to end at t, thrust to total I.
fn reshape(points: &[ThrustPoint], t_end: f64, impulse_n_s: f64) -> Vec<ThrustPoint> {
    let k_t = t_end / points.last().map_or(1.0, |p| p.time_s);
    let timed: Vec<ThrustPoint> = points
        .iter()
        .map(|p| ThrustPoint {
            time_s: p.time_s * k_t,
            thrust_lbf: p.thrust_lbf,
        })
        .collect();
    let k_f = impulse_n_s / NEWTONS_PER_LBF / impulse_lbf_s(&timed);
    timed
        .into_iter()
        .map(|p| ThrustPoint {
            time_s: p.time_s,
            thrust_lbf: p.thrust_lbf * k_f,
        })
        .collect()
}

/// A Mach–Cd curve from a file of the data, or from the notebook's inline points written out as
/// CSV, read by our drag converter.
fn curve(flight: &Value, kind: &str) -> (DragCurve, String) {
    let spec = &flight["drag"][kind];
    if let Some(path) = spec.get("path").and_then(Value::as_str) {
        let c = read_drag_file(&Path::new(DATA).join(path), &DragOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        return (c, path.to_owned());
    }
    let points = spec
        .get("points")
        .or_else(|| flight["drag"]["power_off"].get("points"))
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("no {kind} drag points"));
    let factor = if kind == "power_on" {
        flight
            .pointer("/drag/multipliers/power_on")
            .and_then(Value::as_f64)
            .unwrap_or(1.0)
    } else {
        1.0
    };
    let csv: String = points
        .iter()
        .map(|p| format!("{},{}\n", p[0], p[1].as_f64().unwrap_or(f64::NAN) * factor))
        .collect();
    let name = format!("flights.json {kind} points");
    (
        parse_drag_csv(&csv, &name, &DragOptions::default()).unwrap_or_else(|e| panic!("{e}")),
        name,
    )
}

fn chute(cd_s_m2: f64) -> Chute {
    // C_D·S is what the sources give; Cd 1 on S = C_D·S keeps it exact.
    Chute {
        diameter_ft: (4.0 * ft2(cd_s_m2) / std::f64::consts::PI).sqrt(),
        cd: 1.0,
        deploy_time_s: None,
    }
}

fn log(slug: &str) -> Vec<LogPoint> {
    let path = Path::new(DATA).join("logs").join(format!("{slug}.csv"));
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Vec::new();
    };
    text.lines()
        .skip(1)
        .map(|l| {
            let (t, h) = l.split_once(',').unwrap();
            LogPoint {
                time_s: t.parse().unwrap(),
                altitude_agl_m: h.parse().unwrap(),
            }
        })
        .collect()
}

/// One flight of flights.json as a deck and its case.
fn flight_case(f: &Value) -> (Deck, Case) {
    let name = text(f, "/name");
    let elevation_ft = ft(num(f, "/launch/elevation_m"));
    let mut notes = vec![
        format!(
            "Standard day at the site: {:.1} °F at {:.0} ft (the 1976 standard's 59 °F at sea \
             level less the model's lapse rate), no wind; the Validation report gives the apogee \
             change for a day 10 °C warmer. RocketPy flew reanalysis weather where a file existed.",
            standard_day_f(elevation_ft),
            elevation_ft
        ),
        format!(
            "Yaw wavelength {AMATEUR_YAW_WAVELENGTH_FT} ft assumed (the manual example's; no \
             source states one): it only sets the simulation launcher length (model §8)."
        ),
        "Masses: W_p = lift-off − burn-out mass, W_s = burn-out mass, no payload (RocketPy's \
         rocket plus motor masses); propellant burns in proportion to thrust, as in RocketPy."
            .to_owned(),
    ];
    let mut thrust_file = motor(&text(f, "/motor/thrust_source"));
    notes.extend(
        thrust_file
            .warnings
            .iter()
            .map(|w| format!("Motor converter: {w}")),
    );
    let mut points = std::mem::take(&mut thrust_file.points);
    if let Some(reshaped) = f
        .pointer("/motor/reshape_thrust_curve")
        .and_then(Value::as_array)
    {
        let (t, i) = (reshaped[0].as_f64().unwrap(), reshaped[1].as_f64().unwrap());
        points = reshape(&points, t, i);
        notes.push(format!(
            "Thrust curve reshaped as the notebook does (reshape_thrust_curve): times scaled to \
             0–{t} s and thrust to {i} N·s."
        ));
    }
    if let Some(t) = f.pointer("/motor/burn_time_s").and_then(Value::as_f64) {
        let end = points.last().map_or(t, |p| p.time_s);
        if t < end - 1e-9 {
            let before = impulse_lbf_s(&points);
            points = clip(&points, t);
            notes.push(format!(
                "Thrust curve cut at the notebook's burn_time {t} s (it runs to {end} s), as \
                 RocketPy does: {:.0} of {:.0} N·s kept.",
                impulse_lbf_s(&points) * NEWTONS_PER_LBF,
                before * NEWTONS_PER_LBF
            ));
        }
    }
    let liftoff_kg = num(f, "/liftoff_mass_kg");
    let burnout_kg = num(f, "/burnout_mass_kg");
    if let Some(stated) = thrust_file.stated.propellant_weight_lb {
        let used = (liftoff_kg - burnout_kg) / KILOGRAMS_PER_LB;
        if (stated - used).abs() > 0.01 * used {
            notes.push(format!(
                "The motor file states {:.3} kg of propellant; the notebook's {:.3} kg is used.",
                stated * KILOGRAMS_PER_LB,
                liftoff_kg - burnout_kg
            ));
        }
    }
    let sref_ft2 = ft2(num(f, "/reference_area_m2"));
    let exit_area_ft2 = ft2(std::f64::consts::PI * num(f, "/motor/nozzle_radius_m").powi(2));
    let (on, on_name) = curve(f, "power_on");
    let (off, off_name) = curve(f, "power_off");
    let geometry = skyaero::convert::BaseGeometry {
        exit_area_ft2,
        sref_ft2,
    };
    let mut drag = combine_power_on_off((&on, &on_name), (&off, &off_name), Some(geometry))
        .unwrap_or_else(|e| panic!("{e}"));
    notes.push(format!(
        "Drag: power-on {on_name} and power-off {off_name} combined by `convert drag --power-on \
         --power-off` (Cp_base = (Cd_off − Cd_on)·S_ref/A_e, A_e from the nozzle radius), {} rows.",
        drag.points.len()
    ));
    notes.extend(drag.warnings.iter().map(|w| format!("Drag converter: {w}")));
    notes.push(format!(
        "Thrust is the curve as sea-level thrust with A_e = {:.5} ft² from the notebook's nozzle \
         radius, so model §5 adds (p0 − p)·A_e at the site's altitude; RocketPy flies the curve \
         as given. The notebooks' radii are not reliable exit areas; `skyaero validate` reports \
         the apogee without that term.",
        exit_area_ft2
    ));
    if let Some(k) = f
        .pointer("/drag/multipliers/factor")
        .and_then(Value::as_f64)
    {
        for p in &mut drag.points {
            p.cd_power_on *= k;
            p.cp_base *= k;
        }
        notes.push(format!(
            "Cd multiplied by {k} as the notebook does (0.38 from CFD over the curve's Cd at Mach 0.6)."
        ));
    }
    let chutes_json = f["parachutes"].as_array().cloned().unwrap_or_default();
    let mut chutes = Parachutes {
        inflation_time_constant_s: 1.0,
        drogue_trigger: DeployTrigger::Apogee,
        ..Parachutes::default()
    };
    let mut phases = vec![
        (3, 0.0),
        (4, points.last().map_or(0.0, |p| p.time_s)),
        (5, 9999.0),
    ];
    for c in &chutes_json {
        let cds = c["cd_s_m2"].as_f64().unwrap();
        if c["trigger"].as_str() == Some("apogee") {
            chutes.drogue = chute(cds);
            phases.push((12, 9999.0));
        } else {
            let agl = c
                .pointer("/trigger/altitude_agl_m")
                .and_then(Value::as_f64)
                .unwrap();
            chutes.main = chute(cds);
            chutes.main_trigger = DeployTrigger::DescentAltitude {
                altitude_agl_ft: ft(agl),
            };
            phases.push((13, 9999.0));
        }
    }
    notes.push(match chutes_json.len() {
        0 => "No parachute: the notebook flies a ballistic descent.".to_owned(),
        _ => "Parachutes from C_D·S (Cd 1 on S = C_D·S): the apogee-triggered one in the drogue \
              row, one opening at an altitude in the main row; inflation time constant 1 s for \
              RocketPy's lag. They do not affect the apogee."
            .to_owned(),
    });
    notes.push(format!(
        "Source notes (flights.json): {}",
        text(f, "/notes")
    ));
    let deck = Deck {
        title: format!(
            "{name} ({}, {}): validation flight",
            text(f, "/team"),
            num(f, "/year")
        ),
        site: Site {
            launch_temperature_f: standard_day_f(elevation_ft),
            latitude_deg: num(f, "/launch/latitude_deg"),
            longitude_deg: None,
        },
        initial: InitialConditions {
            altitude_ft: elevation_ft,
            range_ft: 0.0,
            vx_fps: 0.0,
            vz_fps: 0.0,
            quadrant_elevation_deg: num(f, "/launch/inclination_deg"),
            physical_launcher_length_ft: ft(num(f, "/launch/rail_length_m")),
            yaw_wavelength_ft: AMATEUR_YAW_WAVELENGTH_FT,
            impact_altitude_ft: elevation_ft,
            azimuth_deg: num(f, "/launch/heading_deg"),
            simulation_launcher_length_ft: None,
            workbook_launcher_length_ft: None,
        },
        phases: phase_table(&phases),
        steps: TimeSteps::default(),
        chutes,
        stages: vec![Stage {
            propellant_weight_lb: (liftoff_kg - burnout_kg) / KILOGRAMS_PER_LB,
            structure_weight_lb: burnout_kg / KILOGRAMS_PER_LB,
            payload_weight_lb: 0.0,
            motor_name: text(f, "/motor/motor_name"),
            thrust_is_vacuum: false,
            nozzle_exit_area_ft2: exit_area_ft2,
            thrust: points,
            drag: drag.points,
            reference_area_ft2: sref_ft2,
        }],
        wind: Wind::default(),
        options: Options::default(),
        acknowledged_warnings: Vec::new(),
    };
    let case = Case {
        name: name.clone(),
        kind: CaseKind::Flight,
        source: format!(
            "RocketPy-Team/RocketPy {} (commit {}), extracted to flights.json",
            text(f, "/notebook"),
            "d41dd11"
        ),
        measured_apogee_agl_m: Some(num(f, "/measured_apogee_m")),
        rocketpy_apogee_agl_m: Some(num(f, "/rocketpy_simulated_apogee_m")),
        reference_apogee_agl_m: None,
        reference: String::new(),
        notes,
        log: log(&slug(&name)),
    };
    (deck, case)
}

/// The Aerobee 150A-like sustainer of the thesis "Analysis of a launch vehicle motion"
/// (Table 2.1).
fn aerobee() -> (Deck, Case) {
    let mut deck = rx450();
    let thrust_lbf = 18_237.708 / NEWTONS_PER_LBF;
    deck.title = "Aerobee 150A-like sustainer: published case".into();
    deck.site = Site {
        launch_temperature_f: 59.0,
        latitude_deg: 32.4,
        longitude_deg: None,
    };
    deck.initial.altitude_ft = 0.0;
    deck.initial.impact_altitude_ft = 0.0;
    deck.initial.quadrant_elevation_deg = 89.0;
    deck.initial.physical_launcher_length_ft = ft(48.768);
    deck.initial.azimuth_deg = 0.0;
    deck.phases = phase_table(&[(3, 0.0), (4, 51.5), (5, 9999.0)]);
    let s = &mut deck.stages[0];
    s.propellant_weight_lb = (900.0 - 279.0 - 68.03) / KILOGRAMS_PER_LB;
    s.structure_weight_lb = 279.0 / KILOGRAMS_PER_LB;
    s.payload_weight_lb = 68.03 / KILOGRAMS_PER_LB;
    s.motor_name = "Aerobee 150A sustainer (18,237.7 N for 51.5 s)".into();
    s.thrust_is_vacuum = false;
    s.nozzle_exit_area_ft2 = 0.0;
    s.thrust = vec![
        ThrustPoint {
            time_s: 0.0,
            thrust_lbf,
        },
        ThrustPoint {
            time_s: 51.5,
            thrust_lbf,
        },
    ];
    s.reference_area_ft2 = ft2(0.114085);
    let case = Case {
        name: "Aerobee 150A".into(),
        kind: CaseKind::Published,
        source: "Analysis of a launch vehicle motion, Table 2.1 (thesis: 2-DOF MATLAB, US1976, flat non-rotating Earth)"
            .into(),
        measured_apogee_agl_m: None,
        rocketpy_apogee_agl_m: None,
        reference_apogee_agl_m: None,
        reference: "the thesis prints its altitude only as a figure".into(),
        notes: vec![
            "Table 2.1 as given: 900 kg total, 279 kg structure, 68.03 kg payload (so 552.97 kg \
             of propellant), 18,237.708 N constant for 51.5 s, 0.114085 m², 1° from vertical \
             (QE 89°), 48.768 m rail."
                .into(),
            "Thrust constant at every altitude (A_e = 0), as the thesis flies it.".into(),
            "Drag ASSUMED: the thesis' RASAero curve is not printed, so the generic slender \
             sounding-rocket curve of the RX-450 sample is used (Cd 0.24 subsonic, 0.38 \
             transonic peak, 0.18 at Mach 5)."
                .into(),
            "Sea level, standard day, no wind; latitude 32.4° N (White Sands, where Aerobees \
             flew) for gravity; yaw wavelength 1500 ft as for the RX-450."
                .into(),
        ],
        log: Vec::new(),
    };
    (deck, case)
}

/// The LAPAN RX-450 of the thesis "Numerical analysis of the RX450 free-motion flight": the
/// committed sample's deck.
fn rx450_case() -> (Deck, Case) {
    let case = Case {
        name: "RX-450".into(),
        kind: CaseKind::Published,
        source: "Numerical analysis of the RX450 free-motion flight (thesis: 6-DOF free flight, COESA atmosphere, WGS84 gravity)".into(),
        measured_apogee_agl_m: Some(84_000.0),
        rocketpy_apogee_agl_m: None,
        reference_apogee_agl_m: Some(92_000.0),
        reference: "thesis 6-DOF: apogee about 92 km, range about 115 km, Mach 4.7, 306 s".into(),
        notes: vec![
            "The deck of samples/rx450.xlsx (95 kN for 16 s, vacuum; 646 kg of propellant, Isp \
             240 s; 1201 kg at lift-off; QE 80°; 10 m rail) flown on a standard day at its 30 ft \
             site instead of the sample's 86 °F, because the thesis flies the COESA (1976 \
             standard) atmosphere."
                .into(),
            "The measured apogee is LAPAN's stated 84 km for its RX-450 flights (RX-450 thesis §1): \
             'about', not a logged value."
                .into(),
            "Drag ASSUMED (the thesis' Missile DATCOM curve is not published): Cd 0.24 subsonic, \
             0.38 transonic peak, 0.18 at Mach 5, Cp_base 0.1."
                .into(),
            "The apogee is above 86 km: the extended atmosphere's upper layers (model §4) are \
             flown."
                .into(),
        ],
        log: Vec::new(),
    };
    let mut deck = rx450();
    deck.title = "LAPAN RX-450, standard day: published case".into();
    deck.site.launch_temperature_f = standard_day_f(deck.initial.altitude_ft);
    (deck, case)
}

/// Every validation case: (file stem, deck, case).
fn cases() -> Vec<(String, Deck, Case)> {
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(DATA).join("flights.json")).unwrap(),
    )
    .unwrap();
    let mut all: Vec<(String, Deck, Case)> = json["flights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let (deck, case) = flight_case(f);
            (slug(&case.name), deck, case)
        })
        .collect();
    let (d, c) = aerobee();
    all.push(("published_aerobee_150a".into(), d, c));
    let (d, c) = rx450_case();
    all.push(("published_rx450".into(), d, c));
    all
}

#[test]
fn validation_workbooks_are_what_the_builder_writes() {
    let bless = std::env::var_os("SKYAERO_BLESS").is_some();
    let cases = cases();
    assert_eq!(cases.len(), 9);
    for (stem, deck, case) in cases {
        let path = PathBuf::from(format!("{OUT}/{stem}.xlsx"));
        let mut wb = input_workbook(&deck).unwrap();
        add_case_sheet(&mut wb, &case).unwrap();
        let bytes = wb.save_to_buffer().unwrap();
        assert!(bytes.len() < 1_000_000, "{stem}: {} bytes", bytes.len());
        if bless {
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            committed == bytes,
            "{} is stale: run SKYAERO_BLESS=1 cargo test --release --test suite validation::",
            path.display()
        );
        // Each reads back to its deck and its case.
        let mut read = skyaero::read_deck(&path).unwrap().deck;
        read.initial.workbook_launcher_length_ft = None;
        assert_eq!(read, deck, "{stem}");
        assert_eq!(
            skyaero::validation::read_case(&path).unwrap(),
            case,
            "{stem}"
        );
    }
}

#[test]
fn rocketpys_published_errors_follow_from_its_simulated_and_measured_apogees() {
    // RocketPy's published errors, as its validation reports them, from flights.json's
    // (simulated, measured) pairs.
    let want = [
        ("Valetudo", -4.0),
        ("Bella Lui", 0.3),
        ("Andromeda", 5.9),
        ("Astra", -6.4),
        ("Prometheus", 7.5),
        ("Juno III", -5.8),
        ("Halcyon", -6.9),
    ];
    let cases = cases();
    for (name, pct) in want {
        let (_, _, c) = cases.iter().find(|(_, _, c)| c.name == name).unwrap();
        let e = c.rocketpy_error_pct().unwrap();
        assert!((e - pct).abs() < 0.05, "{name}: {e}");
    }
}

#[test]
fn the_validation_set_meets_the_acceptance_bounds() {
    let results = validate(Path::new(OUT)).unwrap();
    assert_eq!(results.len(), 9);
    let mut flights = 0;
    for r in &results {
        if r.case.kind == CaseKind::Flight {
            flights += 1;
            let e = r.error_pct.unwrap();
            assert!(e.abs() <= 15.0, "{}: {e:+.1} % from measured", r.case.name);
        }
        // Apogee comes after burnout and the simulated history rises to it.
        assert!(
            r.apogee_time_s > 0.0 && r.simulated_apogee_agl_m > 0.0,
            "{}",
            r.case.name
        );
    }
    assert_eq!(flights, 7);
    let (ours, rocketpy) = mean_absolute_errors(&results);
    assert!((rocketpy - 5.3).abs() < 0.05, "{rocketpy}");
    assert!(
        ours <= rocketpy + 1.0,
        "mean |error| {ours:.2} % vs RocketPy {rocketpy:.2} %"
    );
    let rx = results.iter().find(|r| r.case.name == "RX-450").unwrap();
    assert!(
        (75_000.0..=100_000.0).contains(&rx.simulated_apogee_agl_m),
        "RX-450 apogee {} m",
        rx.simulated_apogee_agl_m
    );
    // Above 86 km the extended atmosphere's upper layers carry the flight (model §4): the
    // deck flies the extended model, and its history has rows above 86 km MSL.
    assert!(
        rx.simulated_apogee_msl_m > 86_000.0,
        "{}",
        rx.simulated_apogee_msl_m
    );
    let deck = skyaero::read_deck(&rx.file).unwrap().deck;
    assert_eq!(
        deck.options.atmosphere,
        skyaero::deck::AtmosphereModel::Extended
    );
    let pad_m = deck.initial.altitude_ft * METRES_PER_FOOT;
    assert!(rx
        .history
        .iter()
        .any(|p| p.altitude_agl_m + pad_m > 86_000.0));
    // Thinner air on a warm day: every (subsonic) flight's apogee rises.
    for r in results.iter().filter(|r| r.case.kind == CaseKind::Flight) {
        assert!(
            r.hot_day_change_pct > 0.0,
            "{}: {}",
            r.case.name,
            r.hot_day_change_pct
        );
    }
}

#[test]
fn skyaero_validate_writes_the_report_the_table_and_the_plot() {
    use calamine::{open_workbook_auto, Data, Reader};
    let dir = tempfile::tempdir().unwrap();
    let (xlsx, md, png) = (
        dir.path().join("report.xlsx"),
        dir.path().join("table.md"),
        dir.path().join("altitude.png"),
    );
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["validate", OUT, "-o"])
        .arg(&xlsx)
        .arg("--markdown")
        .arg(&md)
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&md).unwrap();
    // The apogee table, then the descent table.
    let (table, descent) = text.split_once("\n| Case | Chute |").unwrap();
    // One descent row per chute phase of each of the six logged flights (Prometheus, Andromeda
    // and Juno III fly two chutes).
    let descent_rows: Vec<&str> = descent
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| ---"))
        .collect();
    assert!(descent_rows.len() >= 6, "{descent}");
    assert!(
        descent_rows.iter().any(|l| l.starts_with("| Halcyon |")),
        "{descent}"
    );
    assert_eq!(
        table
            .lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| Case") && !l.starts_with("| ---"))
            .count(),
        9
    );
    assert!(
        table.contains("Mean absolute apogee error over the flights"),
        "{table}"
    );
    let mut wb = open_workbook_auto(&xlsx).unwrap();
    assert_eq!(wb.sheet_names(), ["Summary", "History", "Charts"]);
    let summary = wb.worksheet_range("Summary").unwrap();
    let names: Vec<String> = (1..10)
        .map(|r| match summary.get((r, 0)) {
            Some(Data::String(s)) => s.clone(),
            other => panic!("row {r}: {other:?}"),
        })
        .collect();
    assert!(names.contains(&"Valetudo".to_owned()) && names.contains(&"RX-450".to_owned()));
    // A PNG of the size asked for: signature, then the IHDR width and height.
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1200, 720));
    // Not a validation folder: a clear error, non-zero exit.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["validate", "samples/motors"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no validation workbooks"));
}

#[test]
fn a_workbook_without_a_validation_sheet_is_refused_by_name() {
    let e =
        skyaero::validation::read_case(Path::new("samples/manual-single-stage.xlsx")).unwrap_err();
    assert!(
        e.to_string()
            .contains("no \"Validation\" sheet: not a validation workbook"),
        "{e}"
    );
    // A typed error that keeps calamine's error as its source.
    assert!(
        matches!(e, skyaero::validation::ValidationError::NoCaseSheet { .. }),
        "{e:?}"
    );
    assert!(std::error::Error::source(&e).is_some(), "{e:?}");
    // A flight case must state its measured apogee.
    let mut wb = input_workbook(&rx450()).unwrap();
    let mut case = rx450_case().1;
    case.kind = CaseKind::Flight;
    case.measured_apogee_agl_m = None;
    add_case_sheet(&mut wb, &case).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.xlsx");
    wb.save(&path).unwrap();
    let e = skyaero::validation::read_case(&path).unwrap_err();
    assert!(e.to_string().contains("a flight case needs"), "{e}");
    assert!(
        matches!(
            e,
            skyaero::validation::ValidationError::CaseIncomplete { .. }
        ),
        "{e:?}"
    );
}

#[test]
fn each_simulated_descent_rate_is_its_canopys_terminal_rate() {
    // Independently of the engine: under an open canopy the rocket falls at its terminal rate
    // v = √(2·m·g / (ρ·Cd·S)), with ρ of the standard day (the validation decks fly one) at the
    // band's middle. The rocket's own drag adds under 2 % of Cd·S and the density changes
    // along the band, hence 4 %.
    let results = validate(Path::new(OUT)).unwrap();
    let mut checked = 0;
    for r in results.iter().filter(|r| !r.case.log.is_empty()) {
        let deck = skyaero::read_deck(&r.file).unwrap().deck;
        let s = &deck.stages[0];
        let mass_kg = (s.structure_weight_lb + s.payload_weight_lb) * 0.453_592_37;
        let pad_m = deck.initial.altitude_ft * METRES_PER_FOOT;
        for x in &r.descent.rates {
            if !x.simulated_rate_mps.is_finite() {
                continue;
            }
            let h = pad_m + 0.5 * (x.band_top_agl_m + x.band_bottom_agl_m);
            let rho = 1.225 * (1.0 - 2.255_77e-5 * h).powf(4.2559);
            let v = (2.0 * mass_kg * 9.806_65 / (rho * x.cd_area_m2)).sqrt();
            assert!(
                (x.simulated_rate_mps / v - 1.0).abs() < 0.04,
                "{} under the {}: {:.2} m/s simulated, {v:.2} m/s terminal",
                r.case.name,
                x.chute,
                x.simulated_rate_mps
            );
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} descents checked");
}

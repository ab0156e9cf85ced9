//! Range-safety figures of a study: failure scenarios flown with the same draws, their hazard
//! figures checked against the runs file they come from, shards merging to the single study,
//! and the spent booster of a two-stage rocket reported by `run` and dispersed by a study.

use crate::support::skyaero;
use std::path::Path;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The rows of a runs file as header-keyed maps.
fn rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let body: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
    let mut r = csv::Reader::from_reader(body.as_bytes());
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            head.iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

const UNCERTAINTIES: &str = r#"
[[uncertainty]]
parameter = "thrust_scale"
sigma = 0.03
[[uncertainty]]
parameter = "quadrant_elevation"
sigma = 1.0
[[uncertainty]]
parameter = "azimuth"
sigma = 2.0
[[uncertainty]]
parameter = "wind_speed_scale"
sigma = 0.2
"#;

fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("deck.json"),
        skyaero::example::manual_with_wind().to_json(),
    )
    .unwrap();
    std::fs::write(dir.path().join("u.toml"), UNCERTAINTIES).unwrap();
    dir
}

fn study(dir: &Path, out: &str, extra: &[&str]) {
    let p = |n: &str| dir.join(n).display().to_string();
    let mut args = vec![
        "dispersion".to_string(),
        p("deck.json"),
        "--uncertainties".into(),
        p("u.toml"),
        "--runs".into(),
        "60".into(),
        "--seed".into(),
        "9".into(),
        "-o".into(),
        p(&format!("{out}.xlsx")),
        "--json".into(),
        p(&format!("{out}.json")),
        "--scenario".into(),
        "nominal,ballistic".into(),
        "--scenario".into(),
        "main-fails".into(),
        "--radius".into(),
        "2000,1km".into(),
        "--ceiling-ft".into(),
        "17000".into(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = skyaero(&refs);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn scenarios_share_their_draws_and_their_hazard_figures_match_the_runs_file() {
    let dir = setup();
    study(dir.path(), "s", &[]);
    let j = json(&dir.path().join("s.json"));
    let names: Vec<&str> = j["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["scenario"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["nominal", "ballistic", "main-fails"]);
    // The top level is the first scenario's, as a one-scenario study has it.
    assert_eq!(j["hazard"], j["scenarios"][0]["hazard"]);
    let runs = rows(&dir.path().join("s.runs.csv"));
    assert_eq!(runs.len(), 180);
    // Run i's rows come together, one per scenario, with the same draws.
    for chunk in runs.chunks(3) {
        assert!(chunk.iter().all(|r| r["run"] == chunk[0]["run"]));
        for col in ["thrust_scale", "azimuth_deg"] {
            if let Some(v) = chunk[0].get(col) {
                assert!(chunk.iter().all(|r| &r[col] == v), "{col}");
            }
        }
        let scenarios: Vec<&str> = chunk.iter().map(|r| r["scenario"].as_str()).collect();
        assert_eq!(scenarios, ["nominal", "ballistic", "main-fails"]);
    }
    for (k, name) in names.iter().enumerate() {
        let sc = &j["scenarios"][k];
        let mine: Vec<_> = runs.iter().filter(|r| r["scenario"] == *name).collect();
        let num = |r: &std::collections::HashMap<String, String>, c: &str| -> f64 {
            r[c].parse().unwrap()
        };
        let distances: Vec<f64> = mine
            .iter()
            .map(|r| num(r, "impact_downrange_ft").hypot(num(r, "impact_crossrange_ft")))
            .collect();
        // The counts beyond each radius, recounted from the runs file.
        let radii = [2000.0, 1000.0 / 0.3048];
        for (i, r) in radii.iter().enumerate() {
            let e = &sc["hazard"]["beyond_radius"][i];
            assert!((e["limit_ft"].as_f64().unwrap() - r).abs() < 1e-9);
            let k = distances.iter().filter(|d| *d > r).count() as u64;
            assert_eq!(e["runs_beyond"], k, "{name} R = {r}");
            let (lo, hi) = skyaero::dispersion::clopper_pearson(k, 60, 0.95);
            // (serde_json's default float parser may miss the last bit.)
            assert!((e["lower"].as_f64().unwrap() - lo).abs() <= 1e-15);
            assert!((e["upper"].as_f64().unwrap() - hi).abs() <= 1e-15);
        }
        let above = mine
            .iter()
            .filter(|r| num(r, "apogee_ft") > 17000.0)
            .count() as u64;
        assert_eq!(sc["hazard"]["above_ceiling"]["runs_beyond"], above);
        // The maximum and the nearest-rank median of the distances.
        let mut sorted = distances.clone();
        sorted.sort_by(f64::total_cmp);
        let d = &sc["hazard"]["impact_distance"];
        assert!((d["max_ft"].as_f64().unwrap() / sorted[59] - 1.0).abs() < 1e-15);
        assert!((d["p50_ft"].as_f64().unwrap() / sorted[29] - 1.0).abs() < 1e-15);
        // The energy column is ½(W/g₀)V² of the weight and speed columns.
        for r in &mine {
            let e = 0.5 * num(r, "impact_weight_lb") / 32.174_048_556_430_45
                * num(r, "impact_speed_fps").powi(2);
            assert!((num(r, "impact_energy_ftlbf") / e - 1.0).abs() < 1e-12);
            assert!(
                (num(r, "impact_speed_mps") - 0.3048 * num(r, "impact_speed_fps")).abs() < 1e-9
            );
        }
    }
    // With no chute the rocket lands far faster than under its chutes.
    let speed = |k: usize| {
        j["scenarios"][k]["hazard"]["impact_speed"]["p50_fps"]
            .as_f64()
            .unwrap()
    };
    assert!(speed(1) > 5.0 * speed(0), "{} vs {}", speed(1), speed(0));
    assert!(speed(2) > speed(0) && speed(2) < speed(1));
}

#[test]
fn a_sharded_scenario_study_merges_to_the_single_study() {
    let dir = setup();
    study(dir.path(), "one", &[]);
    for k in 0..2 {
        study(
            dir.path(),
            &format!("p{k}"),
            &["--shard", &format!("{k}/2")],
        );
    }
    let p = |n: &str| dir.path().join(n).display().to_string();
    let o = skyaero(&[
        "dispersion",
        "merge",
        &p("p1.xlsx"),
        &p("p0.xlsx"),
        "-o",
        &p("m.xlsx"),
        "--json",
        &p("m.json"),
        "--radius",
        "2000,1km",
        "--ceiling-ft",
        "17000",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (
        json(&dir.path().join("one.json")),
        json(&dir.path().join("m.json")),
    );
    assert_eq!(a["scenarios"], b["scenarios"]);
}

#[test]
fn the_two_stage_darts_booster_lands_and_is_dispersed() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).display().to_string();
    std::fs::write(
        dir.path().join("dart.json"),
        skyaero::example::two_stage_dart().to_json(),
    )
    .unwrap();
    std::fs::write(dir.path().join("u.toml"), UNCERTAINTIES).unwrap();
    let o = skyaero(&[
        "run",
        &p("dart.json"),
        "-o",
        &p("run.xlsx"),
        "--json",
        &p("run.json"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("stage 1 booster (30.0 lb"), "{out}");
    let run = json(&dir.path().join("run.json"));
    let b = &run["boosters"][0];
    assert_eq!(b["stage"], 1);
    let booster_downrange = b["downrange_ft"].as_f64().unwrap();
    let dart_downrange = run["impact"]["downrange_ft"].as_f64().unwrap();
    assert!(booster_downrange > 0.0 && booster_downrange < dart_downrange);
    assert!(b["time_s"].as_f64().unwrap() > b["separation_time_s"].as_f64().unwrap());
    let o = skyaero(&[
        "dispersion",
        &p("dart.json"),
        "--uncertainties",
        &p("u.toml"),
        "--runs",
        "40",
        "--scenario",
        "ballistic",
        "-o",
        &p("d.xlsx"),
        "--json",
        &p("d.json"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = json(&dir.path().join("d.json"));
    assert_eq!(d["study"]["boosters"][0], 1);
    let sc = &d["scenarios"][0];
    assert_eq!(sc["scenario"], "ballistic");
    assert_eq!(sc["runs"]["ok"], 40);
    let booster = &sc["boosters"][0];
    assert_eq!(booster["stage"], 1);
    assert_eq!(booster["runs"]["ok"], 40);
    // Two footprints: the booster's mean impact is short of the dart's.
    let mean = |s: &serde_json::Value| s["mean_impact"]["downrange_ft"].as_f64().unwrap();
    assert!(mean(booster) > 0.0 && mean(booster) < mean(sc));
    // The nominal booster sits inside its own footprint.
    let sigma = booster["ellipses"][2]["semi_major_ft"].as_f64().unwrap();
    assert!((mean(booster) - booster_downrange).abs() < sigma);
    let runs = rows(&dir.path().join("d.runs.csv"));
    assert_eq!(runs.len(), 40);
    assert!(runs
        .iter()
        .all(|r| !r["stage1_booster_downrange_ft"].is_empty()));
    assert!(runs
        .iter()
        .all(|r| r["stage1_booster_weight_lb"].parse::<f64>().unwrap() > 29.0));
}

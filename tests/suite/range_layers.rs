//! A study of several scenarios on the map, the plot and the workbook: a layer per scenario
//! with its own impacts, ellipses and keep-out circle; the runs outside the range boundary
//! flagged once in the runs file and read back everywhere; `dispersion merge` drawing the same
//! from the merged runs; and the spent booster of `run` on its workbook and map.

use crate::support::reading::repo;
use crate::support::{s, skyaero, text};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The manual rocket with its wind table at a made-up longitude, as a deck file.
fn manual_with_longitude(dir: &Path) -> PathBuf {
    let mut deck = skyaero::read_deck(&repo("samples/manual-wind.xlsx"))
        .unwrap()
        .deck;
    deck.site.longitude_deg = Some(-106.5);
    let path = dir.join("manual.json");
    std::fs::write(&path, deck.to_json()).unwrap();
    path
}

/// A box about the launcher that cuts through both scenarios' clouds of impacts.
fn boundary(dir: &Path) -> PathBuf {
    let path = dir.join("range.geojson");
    std::fs::write(
        &path,
        r#"{"type":"Polygon","coordinates":[[[-106.52,33.98],[-106.486,33.98],[-106.486,34.02],[-106.52,34.02],[-106.52,33.98]]]}"#,
    )
    .unwrap();
    path
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The runs file's rows as column → value maps.
fn rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let body: String = text.lines().skip(1).collect::<Vec<_>>().join("\n");
    let mut r = csv::Reader::from_reader(body.as_bytes());
    let headers = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            headers
                .iter()
                .zip(rec.iter())
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn features(path: &Path) -> Vec<geojson::Feature> {
    match std::fs::read_to_string(path)
        .unwrap()
        .parse::<geojson::GeoJson>()
        .unwrap()
    {
        geojson::GeoJson::FeatureCollection(fc) => fc.features,
        other => panic!("not a FeatureCollection: {other:?}"),
    }
}

fn prop<'a>(f: &'a geojson::Feature, key: &str) -> &'a Value {
    f.property(key).unwrap_or(&Value::Null)
}

/// The KML's folders: (name, placemarks).
fn kml_folders(path: &Path) -> Vec<(String, usize)> {
    let k: kml::Kml = std::fs::read_to_string(path).unwrap().parse().unwrap();
    let mut out = Vec::new();
    fn walk(k: &kml::Kml, out: &mut Vec<(String, usize)>) {
        match k {
            kml::Kml::KmlDocument(d) => d.elements.iter().for_each(|e| walk(e, out)),
            kml::Kml::Document { elements, .. } => elements.iter().for_each(|e| walk(e, out)),
            kml::Kml::Folder(f) => out.push((
                f.name.clone().unwrap_or_default(),
                f.elements
                    .iter()
                    .filter(|e| matches!(e, kml::Kml::Placemark(_)))
                    .count(),
            )),
            _ => {}
        }
    }
    walk(&k, &mut out);
    out
}

/// Fly a study of the manual rocket in two scenarios with a boundary, every output asked for;
/// returns the output directory's path builder.
fn two_scenario_study(dir: &Path, runs: &str, extra: &[&str]) -> std::process::Output {
    let deck = manual_with_longitude(dir);
    let b = boundary(dir);
    let p = |n: &str| dir.join(n).display().to_string();
    let mut args = vec![
        "dispersion".to_string(),
        s(&deck).into(),
        "--uncertainties".into(),
        s(&repo("samples/manual-uncertainties.toml")).into(),
        "--runs".into(),
        runs.into(),
        "--scenario".into(),
        "nominal,ballistic".into(),
        "--boundary".into(),
        s(&b).into(),
    ];
    args.extend(extra.iter().map(|a| {
        if a.starts_with('-') || a.contains('/') {
            a.to_string()
        } else {
            p(a)
        }
    }));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    skyaero(&refs)
}

#[test]
fn each_scenario_is_a_map_layer_with_its_own_impacts_ellipses_and_keep_out_circle() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = two_scenario_study(
        d,
        "60",
        &[
            "-o",
            "s.xlsx",
            "--json",
            "s.json",
            "--map",
            "s.geojson",
            "--map",
            "s.kml",
            "--plot",
            "s.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let report = json(&d.join("s.json"));
    let fs = features(&d.join("s.geojson"));
    let folders = kml_folders(&d.join("s.kml"));
    assert_eq!(
        folders.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
        ["scenario: nominal", "scenario: ballistic"]
    );
    for (k, sc) in report["scenarios"].as_array().unwrap().iter().enumerate() {
        let name = sc["scenario"].as_str().unwrap();
        let mine: Vec<&geojson::Feature> =
            fs.iter().filter(|f| prop(f, "scenario") == name).collect();
        let layer = |l: &str| mine.iter().filter(|f| prop(f, "layer") == l).count();
        let impacts = mine
            .iter()
            .filter(|f| prop(f, "layer").as_str().unwrap().starts_with("impact"))
            .count();
        assert_eq!(impacts as u64, sc["runs"]["ok"].as_u64().unwrap(), "{name}");
        assert_eq!(layer("ellipse"), 3, "{name}");
        assert_eq!(layer("mean_impact"), 1, "{name}");
        assert_eq!(layer("keep_out"), 1, "{name}");
        // Its keep-out circle is its own containment radius, and its ellipses its own.
        let circle = mine
            .iter()
            .find(|f| prop(f, "layer") == "keep_out")
            .unwrap();
        assert_eq!(
            prop(circle, "radius_ft"),
            &sc["hazard"]["containment"]["radius_ft"]
        );
        let one_sigma = mine
            .iter()
            .find(|f| prop(f, "layer") == "ellipse" && prop(f, "sigma").as_f64() == Some(1.0))
            .unwrap();
        assert_eq!(
            prop(one_sigma, "semi_major_ft"),
            &sc["ellipses"][0]["semi_major_ft"]
        );
        // In the file, the scenario's ellipses and mean follow its impacts.
        let at = |f: &&geojson::Feature| fs.iter().position(|g| std::ptr::eq(g, *f)).unwrap();
        let last_impact = mine
            .iter()
            .filter(|f| prop(f, "layer").as_str().unwrap().starts_with("impact"))
            .map(at)
            .max()
            .unwrap();
        let first_ellipse = mine
            .iter()
            .filter(|f| prop(f, "layer") == "ellipse")
            .map(at)
            .min()
            .unwrap();
        assert!(first_ellipse > last_impact, "{name}");
        // The KML folder holds the same features as the GeoJSON layer.
        assert_eq!(folders[k].1, mine.len(), "{name}");
    }
    // The two scenarios land apart: the ballistic mean is not the nominal's.
    let means: Vec<&Value> = fs
        .iter()
        .filter(|f| prop(f, "layer") == "mean_impact")
        .map(|f| prop(f, "downrange_ft"))
        .collect();
    assert_eq!(means.len(), 2);
    assert_ne!(means[0], means[1]);
    let png = std::fs::read(d.join("s.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn the_runs_outside_the_boundary_are_flagged_once_in_the_runs_file_and_read_back_everywhere() {
    use calamine::{open_workbook, Data, Reader, Xlsx};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = two_scenario_study(
        d,
        "50",
        &["-o", "s.xlsx", "--json", "s.json", "--map", "s.geojson"],
    );
    assert!(o.status.success(), "{}", text(&o));
    let report = json(&d.join("s.json"));
    let runs = rows(&d.join("s.runs.csv"));
    assert_eq!(runs.len(), 100);
    // The column's counts are the report's, scenario by scenario.
    for c in report["boundary"]["scenarios"].as_array().unwrap() {
        let name = c["scenario"].as_str().unwrap();
        let flagged = runs
            .iter()
            .filter(|r| r["scenario"] == name && r["outside_boundary"] == "true")
            .count() as u64;
        let clear = runs
            .iter()
            .filter(|r| r["scenario"] == name && r["outside_boundary"] == "false")
            .count() as u64;
        assert_eq!(flagged, c["outside"].as_u64().unwrap(), "{name}");
        assert_eq!(flagged + clear, c["runs"].as_u64().unwrap(), "{name}");
        assert!(flagged > 0 && clear > 0, "the box cuts the {name} cloud");
    }
    // The map's flag is the runs file's, run by run, and agrees with the box itself.
    let flag_of: BTreeMap<(String, String), String> = runs
        .iter()
        .map(|r| {
            (
                (r["scenario"].clone(), r["run"].clone()),
                r["outside_boundary"].clone(),
            )
        })
        .collect();
    let mut seen = 0;
    for f in features(&d.join("s.geojson")) {
        if !prop(&f, "layer").as_str().unwrap().starts_with("impact") {
            continue;
        }
        let key = (
            prop(&f, "scenario").as_str().unwrap().to_string(),
            prop(&f, "run").to_string(),
        );
        let out = prop(&f, "outside_boundary").as_bool().unwrap();
        assert_eq!(flag_of[&key], out.to_string(), "{key:?}");
        assert_eq!(prop(&f, "layer") == "impact_outside", out);
        let lon = prop(&f, "longitude_deg").as_f64().unwrap();
        let lat = prop(&f, "latitude_deg").as_f64().unwrap();
        let inside = (-106.52..=-106.486).contains(&lon) && (33.98..=34.02).contains(&lat);
        assert_eq!(out, !inside, "{key:?}");
        seen += 1;
    }
    assert_eq!(seen, 100);
    // The Runs sheet holds each scenario's rows together, with the flag, and the chart plots
    // each scenario as its own series over its own rows.
    let mut wb: Xlsx<_> = open_workbook(d.join("s.xlsx")).unwrap();
    let sheet = wb.worksheet_range("Runs").unwrap();
    let col = |name: &str| {
        (0..sheet.width())
            .find(|&c| sheet.get((0, c)) == Some(&Data::String(name.into())))
            .unwrap()
    };
    let (scenario, flag) = (col("scenario"), col("outside_boundary"));
    for i in 1..=100 {
        let want = if i <= 50 { "nominal" } else { "ballistic" };
        assert_eq!(
            sheet.get((i, scenario)),
            Some(&Data::String(want.into())),
            "row {i}"
        );
        let run = match sheet.get((i, 0)) {
            Some(Data::Float(v)) => (*v as u64).to_string(),
            other => panic!("row {i}: {other:?}"),
        };
        let f = &flag_of[&(want.to_string(), run)];
        assert_eq!(
            sheet.get((i, flag)),
            Some(&Data::Bool(f == "true")),
            "row {i}"
        );
    }
    let mut package = zip::ZipArchive::new(std::fs::File::open(d.join("s.xlsx")).unwrap()).unwrap();
    let mut chart = String::new();
    std::io::Read::read_to_string(
        &mut package.by_name("xl/charts/chart1.xml").unwrap(),
        &mut chart,
    )
    .unwrap();
    let series: Vec<&str> = chart.split("<c:ser>").skip(1).collect();
    let named = |n: &str| {
        series
            .iter()
            .find(|s| s.contains(&format!("<c:v>{n}</c:v>")))
            .unwrap_or_else(|| panic!("no series {n} in {chart}"))
    };
    assert!(named("nominal impacts").contains("Runs!$F$2:$F$51"));
    assert!(named("ballistic impacts").contains("Runs!$F$52:$F$101"));
    for name in [
        "nominal 1σ/2σ/3σ ellipses",
        "ballistic 1σ/2σ/3σ ellipses",
        "nominal mean impact",
        "ballistic mean impact",
        "launcher",
        "range boundary",
    ] {
        named(name);
    }
    // Each keep-out circle is on the chart with its own radius.
    for sc in report["scenarios"].as_array().unwrap() {
        let r = sc["hazard"]["containment"]["radius_ft"].as_f64().unwrap();
        named(&format!(
            "{} keep-out {r:.0} ft (99.7 %)",
            sc["scenario"].as_str().unwrap()
        ));
    }
    // The impacts come last in the file, so that LibreOffice too paints them first.
    let last_two: Vec<&str> = series[series.len() - 2..].to_vec();
    assert!(last_two[0].contains("<c:v>nominal impacts</c:v>"));
    assert!(last_two[1].contains("<c:v>ballistic impacts</c:v>"));
}

#[test]
fn a_merge_draws_the_map_the_plot_and_the_boundary_from_the_merged_runs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let whole = two_scenario_study(
        d,
        "40",
        &[
            "-o",
            "whole.xlsx",
            "--json",
            "whole.json",
            "--map",
            "whole.geojson",
        ],
    );
    assert!(whole.status.success(), "{}", text(&whole));
    for k in 0..2 {
        // The shards fly without the boundary: the merge flags the runs against its own.
        let deck = d.join("manual.json");
        let shard = format!("{k}/2");
        let out = d.join(format!("shard-{k}.xlsx"));
        let o = skyaero(&[
            "dispersion",
            s(&deck),
            "--uncertainties",
            s(&repo("samples/manual-uncertainties.toml")),
            "--runs",
            "40",
            "--scenario",
            "nominal,ballistic",
            "--shard",
            &shard,
            "-o",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let p = |n: &str| d.join(n).display().to_string();
    let merge = |extra: &[&str]| {
        let mut args = vec![
            "dispersion".to_string(),
            "merge".into(),
            p("shard-0.xlsx"),
            p("shard-1.xlsx"),
            "-o".into(),
            p("merged.xlsx"),
        ];
        args.extend(extra.iter().map(|a| a.to_string()));
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        skyaero(&refs)
    };
    // Without the deck there is no site to draw from: refused before anything is written.
    let o = merge(&["--map", &p("merged.geojson")]);
    assert!(!o.status.success());
    assert!(text(&o).contains("--deck"), "{}", text(&o));
    assert!(!d.join("merged.xlsx").exists());
    // Another deck is not the study's.
    let mut other = skyaero::read_deck(&repo("samples/manual-wind.xlsx"))
        .unwrap()
        .deck;
    other.site.longitude_deg = Some(-100.0);
    std::fs::write(d.join("other.json"), other.to_json()).unwrap();
    let o = merge(&["--deck", &p("other.json"), "--map", &p("merged.geojson")]);
    assert!(!o.status.success());
    assert!(text(&o).contains("is not the deck"), "{}", text(&o));
    let o = merge(&[
        "--deck",
        &p("manual.json"),
        "--boundary",
        &p("range.geojson"),
        "--map",
        &p("merged.geojson"),
        "--plot",
        &p("merged.png"),
        "--json",
        &p("merged.json"),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // The merged study's boundary counts, flags and map are the single study's.
    let (a, b) = (json(&d.join("whole.json")), json(&d.join("merged.json")));
    assert_eq!(a["boundary"]["scenarios"], b["boundary"]["scenarios"]);
    let flags = |f: &str| {
        rows(&d.join(f))
            .into_iter()
            .map(|r| {
                (
                    r["scenario"].clone(),
                    r["run"].clone(),
                    r["outside_boundary"].clone(),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(flags("whole.runs.csv"), flags("merged.runs.csv"));
    let strip = |f: &str| {
        features(&d.join(f))
            .into_iter()
            .map(|f| f.properties)
            .collect::<Vec<_>>()
    };
    assert_eq!(strip("whole.geojson"), strip("merged.geojson"));
    let png = std::fs::read(d.join("merged.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn the_two_stage_darts_booster_is_on_the_run_workbook_and_map() {
    use calamine::{open_workbook, Data, Reader, Xlsx};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut deck = skyaero::read_deck(&repo("samples/two-stage-dart.xlsx"))
        .unwrap()
        .deck;
    deck.site.longitude_deg = Some(-106.5);
    std::fs::write(d.join("dart.json"), deck.to_json()).unwrap();
    let p = |n: &str| d.join(n).display().to_string();
    let o = skyaero(&[
        "run",
        &p("dart.json"),
        "-o",
        &p("dart.xlsx"),
        "--json",
        &p("dart-run.json"),
        "--map",
        &p("dart.geojson"),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("stage 1 booster"), "{}", text(&o));
    let run = json(&d.join("dart-run.json"));
    let b = &run["boosters"][0];
    assert_eq!(b["stage"], 1);
    // On the map: the booster's impact where the report puts it.
    let fs = features(&d.join("dart.geojson"));
    let booster: Vec<&geojson::Feature> = fs
        .iter()
        .filter(|f| prop(f, "layer") == "booster_impact")
        .collect();
    assert_eq!(booster.len(), 1);
    for key in ["downrange_ft", "crossrange_ft", "time_s", "weight_lb"] {
        assert_eq!(prop(booster[0], key), &b[key], "{key}");
    }
    assert_eq!(prop(booster[0], "stage"), 1);
    // On the workbook: a block of the Critical Events sheet with the same numbers.
    let mut wb: Xlsx<_> = open_workbook(d.join("dart.xlsx")).unwrap();
    let sheet = wb.worksheet_range("Critical Events").unwrap();
    let title = (0..sheet.height())
        .find(|&r| match sheet.get((r, 0)) {
            Some(Data::String(t)) => t.starts_with("Dropped stages"),
            _ => false,
        })
        .expect("a dropped-stages block");
    let header = |name: &str| {
        (0..sheet.width())
            .find(|&c| sheet.get((title + 1, c)) == Some(&Data::String(name.into())))
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let row = title + 2;
    assert_eq!(sheet.get((row, 0)), Some(&Data::Float(1.0)));
    let value = |name: &str| match sheet.get((row, header(name))) {
        Some(Data::Float(v)) => *v,
        other => panic!("{name}: {other:?}"),
    };
    let f = |k: &str| b[k].as_f64().unwrap();
    assert_eq!(value("Separation TALO, s"), f("separation_time_s"));
    assert_eq!(value("Weight, lb"), f("weight_lb"));
    assert_eq!(value("Impact TALO, s"), f("time_s"));
    assert_eq!(value("Impact downrange, ft"), f("downrange_ft"));
    assert_eq!(value("Impact crossrange, ft"), f("crossrange_ft"));
    assert_eq!(value("Impact speed, ft/s"), f("impact_speed_fps"));
    // It separated in the air, below the dart's apogee.
    let h = value("Separation altitude, ft MSL");
    assert!(h > deck.initial.altitude_ft && h < run["apogee"]["altitude_ft"].as_f64().unwrap());
}

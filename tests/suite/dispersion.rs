//! Dispersion studies: deterministic for any thread count and any sharding (with merge), equal
//! to the nominal flight when every σ is zero, spread linear in a small σ, and the Dispersion
//! table of a workbook read as the TOML file says the same.

use crate::support::skyaero;

use crate::support::fly_deck;
use skyaero::dispersion::{
    Accumulator, ChuteId, Distribution, Parameter, Study, Uncertainties, Uncertainty,
};
use skyaero::example::manual_single_stage;
use std::path::Path;
use std::process::Command;

fn u(parameter: Parameter, sigma: f64, chute: Option<ChuteId>) -> Uncertainty {
    Uncertainty {
        parameter,
        sigma,
        distribution: Distribution::Normal,
        stage: None,
        chute,
    }
}

/// Every uncertainty parameter a study can vary.
fn all_uncertainties() -> Uncertainties {
    use Parameter::*;
    let d = Some(ChuteId::Drogue);
    let m = Some(ChuteId::Main);
    Uncertainties {
        uncertainty: vec![
            u(ThrustScale, 0.02, None),
            u(BurnTimeScale, 0.02, None),
            u(PropellantWeight, 0.1, None),
            u(StructureWeight, 0.3, None),
            u(CdScale, 0.05, None),
            u(QuadrantElevation, 0.5, None),
            u(Azimuth, 1.0, None),
            u(LaunchTemperature, 5.0, None),
            u(WindSpeedScale, 0.2, None),
            u(WindDirection, 10.0, None),
            u(ChuteCdScale, 0.05, d),
            u(ChuteCdScale, 0.05, m),
            u(DeploymentDelay, 0.5, d),
            u(DeploymentDelay, 0.5, m),
        ],
    }
}

fn windy_manual() -> skyaero::Deck {
    let mut deck = manual_single_stage();
    deck.wind.component = skyaero::WindComponent::InPlane;
    for (h, n) in [(0.0, 8.0), (2_000.0, 15.0), (20_000.0, 30.0)] {
        deck.wind.profile.push(skyaero::deck::WindPoint {
            altitude_agl_ft: h,
            north_fps: n,
            east_fps: 3.0,
        });
    }
    deck
}

/// The windy manual rocket flying both wind components (three runs per impact).
fn both_winds_manual() -> skyaero::Deck {
    let mut deck = windy_manual();
    deck.wind.component = skyaero::WindComponent::Both;
    deck
}

#[test]
fn with_every_sigma_zero_every_run_is_the_nominal_flight() {
    for deck in [both_winds_manual(), windy_manual(), manual_single_stage()] {
        // What `run` predicts for the deck's wind selector: the combined impact point.
        let nominal = deck
            .prepare()
            .unwrap()
            .fly(skyaero::Fidelity::Full)
            .unwrap();
        let (apogee, impact) = (nominal.primary().apogee, *nominal.impact());
        for exact in [true, false] {
            let study = Study {
                nominal: deck.clone(),
                provenance: Default::default(),
                uncertainties: all_uncertainties().scaled(0.0),
                seed: 11,
                runs: 8,
                exact,
                scenarios: Vec::new(),
                boosters: Vec::new(),
            };
            study
                .fly_range(0..8, |r| -> Result<(), ()> {
                    let o = r.outcome.unwrap();
                    assert!(r.deltas.iter().all(|&d| d == 0.0));
                    let what = format!("{:?} exact={exact}", deck.wind.component);
                    if exact {
                        // `--exact` flies `run` itself: bit for bit.
                        assert_eq!(
                            o.apogee_ft.to_bits(),
                            apogee.altitude_ft.to_bits(),
                            "{what}"
                        );
                        assert_eq!(o.apogee_time_s.to_bits(), apogee.time_s.to_bits());
                        assert_eq!(
                            o.downrange_ft.to_bits(),
                            impact.point.downrange_ft.to_bits(),
                            "{what}"
                        );
                        assert_eq!(o.crossrange_ft, impact.point.crossrange_ft, "{what}");
                        assert_eq!(o.impact_time_s.to_bits(), impact.predicted_time_s.to_bits());
                    } else {
                        // The fast path: 1e-6 relative on apogee, 1 ft on impact (src/sim/fast.rs).
                        let a = apogee.altitude_ft;
                        assert!(((o.apogee_ft - a) / a).abs() < 1e-6, "{what}");
                        let d = o.downrange_ft - impact.point.downrange_ft;
                        let c = o.crossrange_ft - impact.point.crossrange_ft;
                        assert!(d.abs() < 1.0 && c.abs() < 1.0, "{what}: {d} {c}");
                        assert!((o.impact_time_s - impact.predicted_time_s).abs() < 0.05);
                    }
                    Ok(())
                })
                .unwrap();
        }
        assert_eq!(
            Study {
                nominal: deck.clone(),
                provenance: Default::default(),
                uncertainties: all_uncertainties(),
                seed: 1,
                runs: 1,
                exact: false,
                scenarios: Vec::new(),
                boosters: Vec::new(),
            }
            .flights_per_run(),
            skyaero::dispersion::flights_per_impact(deck.wind.component)
        );
    }
}

#[test]
fn a_study_with_every_sigma_zero_predicts_the_impact_of_run_wind_both() {
    let dir = tempfile::tempdir().unwrap();
    let zero = dir.path().join("zero.toml");
    std::fs::write(
        &zero,
        toml::to_string(&all_uncertainties().scaled(0.0)).unwrap(),
    )
    .unwrap();
    // The manual rocket under a measured wind that blows it 4,000 ft sideways.
    let deck = concat!(env!("CARGO_MANIFEST_DIR"), "/samples/manual-wind.xlsx");
    let run = skyaero(&[
        "run",
        deck,
        "--wind",
        "both",
        "-o",
        dir.path().join("run.xlsx").to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let run: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let study = skyaero(&[
        "dispersion",
        deck,
        "--uncertainties",
        zero.to_str().unwrap(),
        "--runs",
        "4",
        "--wind",
        "both",
        "-o",
        dir.path().join("d.xlsx").to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert!(
        study.status.success(),
        "{}",
        String::from_utf8_lossy(&study.stderr)
    );
    let stderr = String::from_utf8_lossy(&study.stderr);
    assert!(stderr.contains("flights/s (3 per run"), "{stderr}");
    let study: serde_json::Value = serde_json::from_slice(&study.stdout).unwrap();
    assert_eq!(study["study"]["wind"], "both");
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let (d, c) = (
        f(&run["impact"]["downrange_ft"]),
        f(&run["impact"]["crossrange_ft"]),
    );
    assert!(c.abs() > 1000.0, "the cross wind moves the impact: {c}");
    // The fast path's bound: 1 ft on impact.
    assert!((f(&study["mean_impact"]["downrange_ft"]) - d).abs() < 1.0);
    assert!((f(&study["mean_impact"]["crossrange_ft"]) - c).abs() < 1.0);
    assert!((f(&study["farthest_impact"]["distance_ft"]) - d.hypot(c)).abs() < 1.0);
}

/// Standard deviations of (downrange, crossrange, apogee) over `runs` runs of the in-plane
/// windy deck.
fn spread(uncertainties: Uncertainties, runs: u64) -> (f64, f64, f64) {
    spread_of(windy_manual(), uncertainties, runs)
}

/// Standard deviations of (downrange, crossrange, apogee) over `runs` runs of `deck`.
fn spread_of(deck: skyaero::Deck, uncertainties: Uncertainties, runs: u64) -> (f64, f64, f64) {
    let study = Study {
        nominal: deck,
        provenance: Default::default(),
        uncertainties,
        seed: 5,
        runs,
        exact: false,
        scenarios: Vec::new(),
        boosters: Vec::new(),
    };
    let mut acc = Accumulator::default();
    let mut apogees = Vec::new();
    study
        .fly_range(0..runs, |r| -> Result<(), ()> {
            apogees.push(r.outcome.as_ref().unwrap().apogee_ft);
            acc.push(r.run, &r.outcome);
            Ok(())
        })
        .unwrap();
    let s = acc.statistics(&[]);
    let n = apogees.len() as f64;
    let m = apogees.iter().sum::<f64>() / n;
    let sd = (apogees.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (
        s.covariance_ft2.downrange_downrange.sqrt(),
        s.covariance_ft2.crossrange_crossrange.sqrt(),
        sd,
    )
}

#[test]
fn the_spread_scales_linearly_with_a_small_sigma() {
    // The same seed draws the same z for both: δ doubles exactly, and for small δ the impact
    // moves linearly, so every spread doubles (to the curvature's few per mille).
    let one = |p: Parameter, s: f64| Uncertainties {
        uncertainty: vec![u(p, s, None)],
    };
    let (a, _, ha) = spread(one(Parameter::QuadrantElevation, 0.05), 60);
    let (b, _, hb) = spread(one(Parameter::QuadrantElevation, 0.10), 60);
    assert!(a > 1.0, "QE moves the impact: {a}");
    assert!((b / a - 2.0).abs() < 0.02, "downrange {a} → {b}");
    assert!((hb / ha - 2.0).abs() < 0.02, "apogee {ha} → {hb}");
    // Azimuth: crossrange = R·sin δ, linear to 1e-4 at these angles.
    let (_, ca, _) = spread(one(Parameter::Azimuth, 0.1), 60);
    let (_, cb, _) = spread(one(Parameter::Azimuth, 0.2), 60);
    assert!((cb / ca - 2.0).abs() < 1e-3, "crossrange {ca} → {cb}");
    // And the crossrange σ is R·σ_az in radians (R is the nominal range here).
    let r = fly_deck(&windy_manual()).unwrap().impact.range_ft;
    assert!(
        (ca / (r * 0.1f64.to_radians()) - 1.0).abs() < 0.25,
        "{ca} vs {r}"
    );
    // Wind direction with both components flown: turning the (mostly northerly, downrange)
    // wind gives it a cross component, which moves the impact sideways linearly in δ.
    let (_, wa, _) = spread_of(both_winds_manual(), one(Parameter::WindDirection, 1.0), 40);
    let (_, wb, _) = spread_of(both_winds_manual(), one(Parameter::WindDirection, 2.0), 40);
    assert!((wb / wa - 2.0).abs() < 0.02, "crossrange {wa} → {wb}");
    // The in-plane run alone sees none of that sideways drift.
    let (_, wi, _) = spread(one(Parameter::WindDirection, 1.0), 40);
    assert!(wa > 3.0 * wi, "both {wa} vs in-plane {wi}");
}

/// The statistics of a `--json` file without the output paths.
fn statistics(json: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    let o = v.as_object_mut().unwrap();
    o.remove("workbook");
    o.remove("runs_csv");
    o.remove("study");
    // Only a study that flew its runs flew its nominal deck; a merge did not.
    o.remove("nominal");
    v
}

/// The run rows of a runs file (without its study line, which names the shard).
fn run_rows(csv: &Path) -> Vec<String> {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect()
}

struct Setup {
    dir: tempfile::TempDir,
}

impl Setup {
    fn new() -> Setup {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("deck.json"), windy_manual().to_json()).unwrap();
        let text = toml::to_string(&all_uncertainties()).unwrap();
        std::fs::write(dir.path().join("u.toml"), text).unwrap();
        Setup { dir }
    }
    fn p(&self, name: &str) -> String {
        self.dir.path().join(name).display().to_string()
    }
    fn study(&self, out: &str, extra: &[&str]) -> std::process::Child {
        Command::new(env!("CARGO_BIN_EXE_skyaero"))
            .args([
                "dispersion",
                &self.p("deck.json"),
                "--uncertainties",
                &self.p("u.toml"),
            ])
            .args([
                "--runs",
                "90",
                "--seed",
                "42",
                "-o",
                &self.p(&format!("{out}.xlsx")),
            ])
            .args(["--json", &self.p(&format!("{out}.json"))])
            .args(extra)
            .spawn()
            .unwrap()
    }
}

fn wait(mut c: std::process::Child) {
    assert!(c.wait().unwrap().success());
}

#[test]
fn same_seed_same_results_for_any_threads_and_a_3_way_shard_with_merge() {
    let s = Setup::new();
    wait(s.study("j1", &["-j", "1"]));
    wait(s.study("j2", &["-j", "2"]));
    for k in 0..3 {
        wait(s.study(
            &format!("shard{k}"),
            &["--shard", &format!("{k}/3"), "-j", "1"],
        ));
    }
    let o = skyaero(&[
        "dispersion",
        "merge",
        &s.p("shard2.xlsx"),
        &s.p("shard0.runs.csv"),
        &s.p("shard1.xlsx"),
        "-o",
        &s.p("merged.xlsx"),
        "--json",
        &s.p("merged.json"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j1 = statistics(&s.dir.path().join("j1.json"));
    assert_eq!(j1["runs"]["ok"], 90);
    assert!(j1["ellipses"][0]["semi_major_ft"].as_f64().unwrap() > 10.0);
    assert_eq!(j1, statistics(&s.dir.path().join("j2.json")));
    assert_eq!(j1, statistics(&s.dir.path().join("merged.json")));
    let rows = run_rows(&s.dir.path().join("j1.runs.csv"));
    assert_eq!(rows.len(), 91);
    assert_eq!(rows, run_rows(&s.dir.path().join("j2.runs.csv")));
    assert_eq!(rows, run_rows(&s.dir.path().join("merged.runs.csv")));
    // A shard alone is its own smaller study.
    let one = statistics(&s.dir.path().join("shard1.json"));
    assert_eq!(one["runs"]["total"], 30);
}

#[test]
fn a_4_shard_study_as_parallel_processes_merges_to_the_single_run() {
    let s = Setup::new();
    let single = s.study("single", &["-j", "1"]);
    let shards: Vec<_> = (0..4)
        .map(|k| {
            s.study(
                &format!("part{k}"),
                &["--shard", &format!("{k}/4"), "-j", "1"],
            )
        })
        .collect();
    wait(single);
    shards.into_iter().for_each(wait);
    let parts: Vec<String> = (0..4).map(|k| s.p(&format!("part{k}.xlsx"))).collect();
    let mut args = vec!["dispersion", "merge"];
    args.extend(parts.iter().map(String::as_str));
    let merged = s.p("all.xlsx");
    let merged_json = s.p("all.json");
    args.extend(["-o", &merged, "--json", &merged_json]);
    let o = skyaero(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        statistics(&s.dir.path().join("single.json")),
        statistics(&s.dir.path().join("all.json"))
    );
    // Missing or foreign shards are refused.
    let o = skyaero(&[
        "dispersion",
        "merge",
        &parts[0],
        &parts[1],
        "-o",
        &s.p("x.xlsx"),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing 2, 3"));
    let o = skyaero(&[
        "dispersion",
        "merge",
        &parts[0],
        &parts[1],
        &parts[2],
        &s.p("single.xlsx"),
        "-o",
        &s.p("x.xlsx"),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("another study"));
}

#[test]
fn a_dispersion_table_on_the_input_sheet_is_the_uncertainty_model() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rocket.xlsx");
    let mut wb = skyaero::files::input_workbook(&manual_single_stage()).unwrap();
    let ws = wb.worksheet_from_name("Input").unwrap();
    let (r0, c0) = (300u32, 1u16);
    ws.write_string(r0, c0, "Dispersion").unwrap();
    for (c, h) in ["Parameter", "Chute", "Distribution", "1 sigma"]
        .iter()
        .enumerate()
    {
        ws.write_string(r0 + 1, c0 + c as u16, *h).unwrap();
    }
    ws.write_string(r0 + 2, c0, "Thrust scale").unwrap();
    ws.write_number(r0 + 2, c0 + 3, 0.02).unwrap();
    ws.write_string(r0 + 3, c0, "deployment_delay").unwrap();
    ws.write_string(r0 + 3, c0 + 1, "Main").unwrap();
    ws.write_string(r0 + 3, c0 + 2, "uniform").unwrap();
    ws.write_number(r0 + 3, c0 + 3, 0.5).unwrap();
    wb.save(&path).unwrap();
    let table = skyaero::dispersion::read_dispersion_table(&path)
        .unwrap()
        .unwrap();
    assert_eq!(
        table,
        Uncertainties {
            uncertainty: vec![
                u(Parameter::ThrustScale, 0.02, None),
                Uncertainty {
                    distribution: Distribution::Uniform,
                    ..u(Parameter::DeploymentDelay, 0.5, Some(ChuteId::Main))
                },
            ]
        }
    );
    // A bad entry names its cell.
    let ws = wb.worksheet_from_name("Input").unwrap();
    ws.write_string(r0 + 4, c0, "colour").unwrap();
    ws.write_number(r0 + 4, c0 + 3, 1.0).unwrap();
    wb.save(&path).unwrap();
    let err = skyaero::dispersion::read_dispersion_table(&path)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("Input!B305") && err.contains("colour"),
        "{err}"
    );
    // The command line uses the table when no --uncertainties is given.
    let o = skyaero(&["dispersion", path.to_str().unwrap(), "--runs", "3"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("Input!B305"));
}

#[test]
fn the_runs_sheet_holds_every_run_of_the_runs_file() {
    use calamine::{open_workbook, Data, Reader, Xlsx};
    let s = Setup::new();
    wait(s.study("w", &["-j", "2"]));
    let mut wb: Xlsx<_> = open_workbook(s.p("w.xlsx")).unwrap();
    let runs = wb.worksheet_range("Runs").unwrap();
    let csv = run_rows(&s.dir.path().join("w.runs.csv"));
    // The header and one row per run, streamed into the package.
    assert_eq!(runs.height(), csv.len());
    assert_eq!(runs.get((0, 0)), Some(&Data::String("run".into())));
    for (i, line) in csv.iter().enumerate().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(
            runs.get((i, 0)),
            Some(&Data::Float(fields[0].parse().unwrap()))
        );
        assert_eq!(runs.get((i, 1)), Some(&Data::String(fields[1].into())));
        // Every number exactly as the runs file has it: apogee, impact, the draws.
        for c in [2, 4, 5, 9] {
            let want: f64 = fields[c].parse().unwrap();
            assert_eq!(
                runs.get((i, c)),
                Some(&Data::Float(want)),
                "row {i} col {c}"
            );
        }
    }
    // The chart plots every run: crossrange across, downrange up, from the Runs columns so
    // named, over all the rows (no cache of one point per run is built or kept).
    let column = |name: &str| {
        let c = (0..runs.width())
            .find(|&c| runs.get((0, c)) == Some(&Data::String(name.into())))
            .unwrap();
        char::from(b'A' + c as u8)
    };
    let mut package = zip::ZipArchive::new(std::fs::File::open(s.p("w.xlsx")).unwrap()).unwrap();
    let mut chart = String::new();
    std::io::Read::read_to_string(
        &mut package.by_name("xl/charts/chart1.xml").unwrap(),
        &mut chart,
    )
    .unwrap();
    let last = csv.len();
    for (axis, name) in [
        ("xVal", "impact_crossrange_ft"),
        ("yVal", "impact_downrange_ft"),
    ] {
        let c = column(name);
        let want = format!("<c:{axis}><c:numRef><c:f>Runs!${c}$2:${c}${last}</c:f></c:numRef>");
        assert!(chart.contains(&want), "{want} in {chart}");
    }
    // The summary sheet reads the same mean impact as the JSON.
    let json = statistics(&s.dir.path().join("w.json"));
    let summary = wb.worksheet_range("Dispersion").unwrap();
    let row = (0..summary.height())
        .find(|&r| summary.get((r, 0)) == Some(&Data::String("mean impact crossrange_ft".into())))
        .unwrap();
    assert_eq!(
        summary.get((row, 1)),
        Some(&Data::Float(
            json["mean_impact"]["crossrange_ft"].as_f64().unwrap()
        ))
    );
}

#[test]
fn a_run_that_fails_validation_names_the_input_cell_like_run() {
    // A propellant weight σ of 20 lb on the manual rocket's 10 lb makes about a third of the
    // runs' W_p negative, which validation refuses, citing the cell the value came from.
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/manual-single-stage.xlsx");
    let read = skyaero::read_deck(&input).unwrap();
    let cell = read.provenance.origin_of("stages[0].propellant_weight_lb");
    assert!(cell.starts_with("Input!R7"), "{cell}");
    let study = Study {
        nominal: read.deck,
        provenance: read.provenance,
        uncertainties: Uncertainties {
            uncertainty: vec![u(Parameter::PropellantWeight, 20.0, None)],
        },
        seed: 2,
        runs: 40,
        exact: false,
        scenarios: Vec::new(),
        boosters: Vec::new(),
    };
    let mut failed = 0;
    let mut flew = 0;
    study
        .fly_range(0..40, |r| -> Result<(), ()> {
            match r.outcome {
                Ok(_) => flew += 1,
                Err(e) => {
                    failed += 1;
                    assert!(r.deltas[0] < -10.0, "run {}: {e}", r.run);
                    assert!(e.contains("Input!R7"), "run {}: {e}", r.run);
                    // The same message as the single run's fly.
                    assert_eq!(study.fly(r.run).outcome, Err(e));
                }
            }
            Ok(())
        })
        .unwrap();
    assert!(failed > 3 && flew > 3, "{failed} failed, {flew} flew");
}

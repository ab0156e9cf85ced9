//! Output a user can read at a glance: the maxima users design with are the ascent's,
//! a descent that exceeds them is reported too, the charts cover what the table reports, and
//! the altitude and velocity charts mark the critical events with labelled markers.

use calamine::{open_workbook, Data, Reader, Xlsx};
use skyaero::example::{manual_single_stage, rockoon, rx450};
use skyaero::{Deck, Flight};
use std::io::Read;
use std::path::{Path, PathBuf};

use crate::support::fly_deck;
use crate::support::skyaero;

/// A deck flown and written by `skyaero run` (every Chart Data table it writes).
fn written(deck: &Deck) -> (tempfile::TempDir, PathBuf, Flight) {
    let flight = fly_deck(deck).expect("the deck flies");
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("deck.json");
    std::fs::write(&input, deck.to_json()).unwrap();
    let path = dir.path().join("out.xlsx");
    let o = skyaero(&["run", input.to_str().unwrap(), "-o", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (dir, path, flight)
}

/// The XML of chart `k` (1-based, in the Charts sheet's reading order).
fn chart_xml(path: &Path, k: usize) -> String {
    let file = std::fs::File::open(path).unwrap();
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let mut entry = zip.by_name(&format!("xl/charts/chart{k}.xml")).unwrap();
    let mut xml = String::new();
    entry.read_to_string(&mut xml).unwrap();
    xml
}

/// The text of every `<a:t>` run in a chart: titles, axis titles and data labels.
fn texts(xml: &str) -> Vec<String> {
    xml.split("<a:t>")
        .skip(1)
        .filter_map(|s| s.split("</a:t>").next())
        .map(str::to_string)
        .collect()
}

/// The largest value of `f` over the Solution rows in `[from, to]` TALO.
fn row_max(f: &Flight, from: f64, to: f64, value: fn(&skyaero::flight::SolutionRow) -> f64) -> f64 {
    f.rows
        .iter()
        .filter(|r| r.talo_s >= from && r.talo_s <= to)
        .map(value)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn max_q_and_max_mach_are_the_ascents_and_a_faster_descent_is_reported_too() {
    // RX-450: the body falls ballistically into dense air and impacts at a higher q than the
    // ascent's peak: max q stays the ascent's (what structures are sized by) and the descent's
    // is reported beside it.
    let f = fly_deck(&rx450()).unwrap();
    let apogee = f.apogee.time_s;
    let max_q = f.event("max_q").unwrap();
    assert!(
        max_q.time_s < apogee,
        "max_q at {} s, apogee at {apogee} s",
        max_q.time_s
    );
    // The tracked maximum is at least every printed ascent row's and close to the largest.
    let ascent_rows = row_max(&f, 0.0, apogee, |r| r.dynamic_pressure_psf);
    assert!(max_q.dynamic_pressure_psf >= ascent_rows - 1e-9);
    assert!(max_q.dynamic_pressure_psf <= ascent_rows * 1.01);
    let descent = f
        .event("max_q_descent")
        .expect("the descent exceeds the ascent's q");
    assert!(descent.time_s > apogee);
    assert!(descent.dynamic_pressure_psf > max_q.dynamic_pressure_psf);
    let descent_rows = row_max(&f, apogee, f64::INFINITY, |r| r.dynamic_pressure_psf);
    assert!(descent.dynamic_pressure_psf >= descent_rows - 1e-9);

    // Rockoon: launched at 60,000 ft, it is fastest (in Mach) falling back into the air.
    let f = fly_deck(&rockoon()).unwrap();
    let apogee = f.apogee.time_s;
    let max_mach = f.event("max_mach").unwrap();
    assert!(max_mach.time_s <= apogee);
    let ascent_rows = row_max(&f, 0.0, apogee, |r| r.mach);
    assert!(max_mach.mach >= ascent_rows - 1e-12 && max_mach.mach <= ascent_rows * 1.01);
    if let Some(d) = f.event("max_mach_descent") {
        assert!(d.time_s > apogee && d.mach > max_mach.mach);
    } else {
        assert!(row_max(&f, apogee, f64::INFINITY, |r| r.mach) <= max_mach.mach);
    }

    // Under chutes the descent never exceeds the ascent: no descent entries.
    let f = fly_deck(&manual_single_stage()).unwrap();
    assert!(f.event("max_q_descent").is_none() && f.event("max_mach_descent").is_none());
    assert!(f.event("max_q").unwrap().time_s < f.apogee.time_s);
}

/// The last Chart Data row (1-based) a chart's first series reads.
fn last_value_row(xml: &str) -> u32 {
    let val = xml.split("<c:yVal>").nth(1).unwrap();
    let f = val
        .split("<c:f>")
        .nth(1)
        .unwrap()
        .split("</c:f>")
        .next()
        .unwrap();
    f.rsplit('$').next().unwrap().parse().unwrap()
}

#[test]
fn the_q_chart_covers_the_maxima_the_table_reports() {
    // Dynamic pressure is chart 5. The manual flight's maxima are on the ascent: it ends at
    // apogee and says so; RX-450's descent maximum puts the whole flight on it.
    let (_d, path, f) = written(&manual_single_stage());
    let xml = chart_xml(&path, 5);
    assert!(texts(&xml).iter().any(|t| t.ends_with("(ascent)")));
    let data: Range = sheet(&path);
    let ascent_rows = (1..data.height())
        .filter(|&r| matches!(data.get((r, 0)), Some(Data::Float(t)) if *t <= f.apogee.time_s))
        .count() as u32;
    assert_eq!(last_value_row(&xml), ascent_rows + 1);

    let (_d, path, _) = written(&rx450());
    let xml = chart_xml(&path, 5);
    assert!(!texts(&xml).iter().any(|t| t.contains("(ascent)")));
    let data = sheet(&path);
    let rows = (1..data.height())
        .filter(|&r| matches!(data.get((r, 0)), Some(Data::Float(_))))
        .count() as u32;
    assert_eq!(last_value_row(&xml), rows + 1);
}

type Range = calamine::Range<Data>;

fn sheet(path: &Path) -> Range {
    let mut xlsx: Xlsx<_> = open_workbook(path).unwrap();
    xlsx.worksheet_range("Chart Data").unwrap()
}

#[test]
fn altitude_and_velocity_charts_mark_the_critical_events() {
    let (_d, path, f) = written(&manual_single_stage());
    let expected = [
        "launcher_exit",
        "burnout_1",
        "drogue_deploy",
        "apogee",
        "main_deploy",
        "impact",
    ];
    // The marker table on Chart Data: the flight's own values at each marked event.
    let data = sheet(&path);
    let (hr, col) = (0..data.height())
        .flat_map(|r| (0..data.width()).map(move |c| (r, c)))
        .find(|&(r, c)| matches!(data.get((r, c)), Some(Data::String(s)) if s == "Event marker"))
        .expect("a marker table");
    let names: Vec<String> = (hr + 1..data.height())
        .map_while(|r| match data.get((r, col)) {
            Some(Data::String(s)) => Some(s.clone()),
            _ => None,
        })
        .collect();
    let mut sorted = names.clone();
    sorted.sort();
    let mut want: Vec<String> = expected.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(sorted, want);
    for (k, name) in names.iter().enumerate() {
        let e = f.event(name).unwrap();
        let cell = |c: usize| match data.get((hr + 1 + k, col + c)) {
            Some(Data::Float(v)) => *v,
            other => panic!("{name}: {other:?}"),
        };
        assert_eq!(
            [cell(1), cell(2), cell(3), cell(4)],
            [e.time_s, e.altitude_ft, e.range_ft, e.velocity_fps]
        );
    }
    // Charts 1–3 (altitude vs range, altitude vs time, velocity) carry a marker series whose
    // data labels are the event names, in the table's order; the acceleration chart does not.
    for k in 1..=3 {
        let xml = chart_xml(&path, k);
        assert!(xml.contains("<c:dLbls>"), "chart {k} has no data labels");
        let labels: Vec<String> = texts(&xml)
            .into_iter()
            .filter(|t| names.contains(t))
            .collect();
        assert_eq!(labels, names, "chart {k}");
    }
    let xml = chart_xml(&path, 4);
    assert!(!texts(&xml).iter().any(|t| names.contains(t)));
}

//! `skyaero._native`: the library's one way through (read, prepare, fly, dispersion) for the
//! Python package, and the command line for its `skyaero` script. The Python modules beside it
//! (`python/skyaero`) give the typed objects; this module hands over plain data: JSON text for the
//! serde documents the CLI prints, numpy arrays for the per-row and per-run numbers.
//!
//! Every flight runs with the GIL released, so Python threads fly in parallel, and a study flies
//! on the library's rayon pool exactly as `skyaero dispersion` does: the same `Study`, the same
//! records, and the library's own study statistics over them in the runs file's order, so the
//! numbers are bit-identical, hazard figures and every scenario and booster included.

use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use skyaero::dispersion::{
    kinetic_energy_ftlbf, read_dispersion_table, shard_range, HazardOptions, RunOutcome, RunRecord,
    Scenario, Study, StudyStatistics, Uncertainties,
};
use skyaero::files::error_with_causes;
use skyaero::flight::SOLUTION_COLUMNS;
use skyaero::geodesy::LaunchSite;
use skyaero::outputs::{Format, Kind, OutputPlan};
use skyaero::{
    Deck, Fidelity, GroundPoint, Prepared, Provenance, Run, RunError, Warning, WarningCode,
};
use std::collections::{BTreeMap, HashMap};
use std::convert::Infallible;
use std::ffi::OsString;
use std::path::PathBuf;
use std::time::Instant;

/// The Python exception of class `class` (`skyaero.errors`) carrying `message`.
fn error(py: Python<'_>, class: &str, message: String) -> PyErr {
    let made = py
        .import("skyaero.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call1((message,)));
    match made {
        Ok(value) => PyErr::from_value(value),
        Err(e) => e,
    }
}

/// A run's error as Python sees it: an unusable deck is a `DeckError`, a flight that fails
/// physically a `FlightError` (the CLI's exit 2 and exit 1).
fn run_error(py: Python<'_>, doing: &str, e: &RunError) -> PyErr {
    let class = match e {
        RunError::Deck(_) => "DeckError",
        _ => "FlightError",
    };
    error(py, class, format!("{doing}: {}", error_with_causes(e)))
}

fn fidelity(fast: bool) -> Fidelity {
    if fast {
        Fidelity::Fast
    } else {
        Fidelity::Full
    }
}

/// A validated deck, prepared once: flying it is the flight alone.
#[pyclass(frozen, module = "skyaero._native", name = "Deck")]
struct NativeDeck {
    prepared: Prepared,
    /// The workbook or deck file it was read from.
    source: Option<PathBuf>,
}

impl NativeDeck {
    fn name(&self) -> String {
        match &self.source {
            Some(p) => p.display().to_string(),
            None => "the deck".to_string(),
        }
    }

    fn make(
        py: Python<'_>,
        deck: Deck,
        provenance: Provenance,
        source: Option<PathBuf>,
    ) -> PyResult<NativeDeck> {
        let shown = source
            .as_ref()
            .map_or("the deck".to_string(), |p| p.display().to_string());
        let prepared = Prepared::with_provenance(deck, provenance).map_err(|e| {
            error(
                py,
                "DeckError",
                format!("cannot use {shown}: {}", error_with_causes(&e)),
            )
        })?;
        Ok(NativeDeck { prepared, source })
    }
}

#[pymethods]
impl NativeDeck {
    /// The deck as JSON (the `inspect --deck` document).
    fn to_json(&self) -> String {
        self.prepared.deck().to_json()
    }

    /// The file the deck was read from.
    #[getter]
    fn source(&self) -> Option<PathBuf> {
        self.source.clone()
    }

    /// Where each input came from, by deck field path (`Input!C12 (…)`).
    fn origins(&self) -> BTreeMap<String, String> {
        self.prepared.provenance().origins.clone()
    }

    /// The white cells the workbook carried, by name.
    fn cached(&self) -> BTreeMap<String, f64> {
        self.prepared.provenance().cached.clone()
    }

    /// What the reader noticed, as (code, cells, message): a pickled deck carries them, so
    /// its runs warn as the deck read from the workbook does.
    fn reader_warnings(&self) -> Vec<(&'static str, Vec<String>, String)> {
        self.prepared
            .provenance()
            .warnings
            .iter()
            .map(|w| (w.code.as_str(), w.cells.clone(), w.message.clone()))
            .collect()
    }

    /// A deck from JSON that keeps this deck's source and the origins of the fields not in
    /// `changed` (field paths; a path also drops the fields under it). The carried white cells
    /// are dropped: they were computed from the inputs as they were.
    fn with_json(&self, py: Python<'_>, json: &str, changed: Vec<String>) -> PyResult<NativeDeck> {
        let deck = parse_deck(py, json)?;
        let mut provenance = self.prepared.provenance().clone();
        provenance.origins.retain(|k, _| {
            !changed.iter().any(|c| {
                k == c
                    || k.strip_prefix(c.as_str())
                        .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
            })
        });
        provenance.cached.clear();
        NativeDeck::make(py, deck, provenance, self.source.clone())
    }

    /// Fly the deck: every wind run its selector asks for, with the GIL released.
    fn fly(&self, py: Python<'_>, fast: bool) -> PyResult<NativeRun> {
        let prepared = &self.prepared;
        let run = py
            .detach(|| prepared.fly(fidelity(fast)))
            .map_err(|e| run_error(py, &format!("cannot fly {}", self.name()), &e))?;
        Ok(NativeRun {
            run,
            source: self.source.clone(),
        })
    }

    /// Seconds per flight of `n` flights in a Rust loop (no Python between them): the
    /// in-process reference for the binding's overhead.
    fn time_flights(&self, py: Python<'_>, n: u32, fast: bool) -> PyResult<f64> {
        let prepared = &self.prepared;
        py.detach(|| {
            let started = Instant::now();
            for _ in 0..n.max(1) {
                std::hint::black_box(prepared.fly(fidelity(fast)))?;
            }
            Ok(started.elapsed().as_secs_f64() / f64::from(n.max(1)))
        })
        .map_err(|e: RunError| run_error(py, "cannot fly the deck", &e))
    }
}

fn parse_deck(py: Python<'_>, json: &str) -> PyResult<Deck> {
    Deck::from_json(json).map_err(|e| error(py, "DeckError", format!("not a deck: {e}")))
}

/// Read a workbook (`.xlsx`, `.xlsm`, `.xls`, `.ods`) or a deck file (`.json`, `.toml`).
#[pyfunction]
fn read(py: Python<'_>, path: PathBuf) -> PyResult<NativeDeck> {
    let shown = path.display().to_string();
    let read = py.detach(|| skyaero::read_deck(&path)).map_err(|e| {
        error(
            py,
            "ReadError",
            format!("cannot read {shown}: {}", error_with_causes(&e)),
        )
    })?;
    NativeDeck::make(py, read.deck, read.provenance, Some(path))
}

/// A deck from its JSON, with the origins, carried white cells and reader's warnings (code,
/// cells, message) it had (a pickled deck).
#[pyfunction]
#[pyo3(signature = (json, origins=None, cached=None, source=None, warnings=None))]
fn deck_from_json(
    py: Python<'_>,
    json: &str,
    origins: Option<BTreeMap<String, String>>,
    cached: Option<BTreeMap<String, f64>>,
    source: Option<PathBuf>,
    warnings: Option<Vec<(String, Vec<String>, String)>>,
) -> PyResult<NativeDeck> {
    let deck = parse_deck(py, json)?;
    let warnings = warnings
        .unwrap_or_default()
        .into_iter()
        .map(|(code, cells, message)| {
            let code = WarningCode::parse(&code).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "warning code {code:?}: expected one of {}",
                    WarningCode::list()
                ))
            })?;
            Ok(Warning::at(code, cells, message))
        })
        .collect::<PyResult<Vec<Warning>>>()?;
    let provenance = Provenance {
        origins: origins.unwrap_or_default(),
        cached: cached.unwrap_or_default(),
        warnings,
    };
    NativeDeck::make(py, deck, provenance, source)
}

/// A JSON object with `latitude_deg` and `longitude_deg` of the point `north_ft`, `east_ft` of
/// the launcher added, when there is a launch site (`run --json`'s impact position).
fn with_position(
    mut v: serde_json::Value,
    site: Option<LaunchSite>,
    north_ft: f64,
    east_ft: f64,
) -> serde_json::Value {
    if let (Some(site), Some(fields)) = (site, v.as_object_mut()) {
        let p = site.place(north_ft, east_ft);
        fields.insert("latitude_deg".into(), p.latitude_deg.into());
        fields.insert("longitude_deg".into(), p.longitude_deg.into());
    }
    v
}

/// One flown run of a deck.
#[pyclass(frozen, module = "skyaero._native", name = "Run")]
struct NativeRun {
    run: Run,
    source: Option<PathBuf>,
}

#[pymethods]
impl NativeRun {
    /// The `run --json` document.
    fn summary_json(&self) -> String {
        skyaero::summary_json(&self.run)
    }

    /// One part of the run as JSON: "apogee" and "impact" (the primary flight's events),
    /// "predicted_impact" (the wind runs' impact point, Coriolis applied, with its latitude and
    /// longitude where the deck gives the site's longitude, as `run --json`), "boosters" (each
    /// dropped stage flown to the ground, as `run --json`, with its latitude and longitude),
    /// "events",
    /// "warnings", "cross_plane_impact" (null unless flown), "phases", "derived".
    fn part_json(&self, part: &str) -> PyResult<String> {
        let run = &self.run;
        let flight = run.primary();
        let site = LaunchSite::of(run.deck());
        let text = match part {
            "apogee" => serde_json::to_string(&flight.apogee),
            "impact" => serde_json::to_string(&flight.impact),
            "predicted_impact" => {
                let p = run.impact().point;
                serde_json::to_value(run.impact())
                    .map(|v| with_position(v, site, p.north_ft, p.east_ft))
                    .and_then(|v| serde_json::to_string(&v))
            }
            "boosters" => serde_json::to_string(
                &skyaero::report::booster_summaries(run)
                    .into_iter()
                    .map(|b| {
                        let (north, east) = (b.north_ft, b.east_ft);
                        serde_json::to_value(b).map(|v| with_position(v, site, north, east))
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| PyValueError::new_err(e.to_string()))?,
            ),
            "events" => serde_json::to_string(&flight.events),
            "warnings" => serde_json::to_string(run.warnings()),
            "cross_plane_impact" => serde_json::to_string(&run.cross().map(|c| c.impact)),
            "phases" => serde_json::to_string(&flight.phases),
            "derived" => serde_json::to_string(&flight.derived),
            _ => return Err(PyValueError::new_err(format!("no part {part:?} of a run"))),
        };
        text.map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Whether the run was flown fast (no Solution rows, no warnings).
    #[getter]
    fn fast(&self) -> bool {
        self.run.fidelity() == Fidelity::Fast
    }

    /// The Solution sheet's column names, in its order.
    #[staticmethod]
    fn solution_columns() -> Vec<&'static str> {
        SOLUTION_COLUMNS.iter().map(|q| q.name()).collect()
    }

    /// The flight's Solution rows as one float64 array per column: `which` is "primary" (the
    /// run the downrange comes from), "cross" or "reference" (None where not flown).
    fn solution<'py>(&self, py: Python<'py>, which: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
        let flight = match which {
            "primary" => Some(self.run.primary()),
            "cross" => self.run.cross(),
            "reference" => self.run.reference(),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "flight {which:?}: expected \"primary\", \"cross\" or \"reference\""
                )))
            }
        };
        let Some(flight) = flight else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        for q in SOLUTION_COLUMNS {
            let column: Vec<f64> = flight.rows.iter().map(|r| q.value(r)).collect();
            out.set_item(q.name(), column.into_pyarray(py))?;
        }
        Ok(Some(out))
    }

    /// Write the output workbook (Solution, Critical Events, Phases, charts) to `path`; an
    /// existing file is replaced only when it is a skyaero result, or with `force`.
    fn write_xlsx(&self, py: Python<'_>, path: PathBuf, force: bool) -> PyResult<()> {
        let inputs: Vec<PathBuf> = self.source.iter().cloned().collect();
        let refused =
            |e: &(dyn std::error::Error + 'static)| error(py, "OutputError", error_with_causes(e));
        let mut plan = OutputPlan::new(&inputs, force);
        plan.file(&path, Kind::Result, &[Format::Xlsx])
            .map_err(|e| refused(&e))?;
        let run = &self.run;
        py.detach(|| {
            let inputs: Vec<&std::path::Path> = inputs.iter().map(PathBuf::as_path).collect();
            skyaero::write_output(&path, &inputs, run)
        })
        .map_err(|e| refused(&e))
    }
}

/// The numbers of a run's outcome, in [`RunOutcome`]'s order: the columns of a study's flight
/// and of each of its boosters (a booster's `apogee_ft` is its highest point after separation,
/// its `apogee_time_s` NaN).
const OUTCOME: [&str; 7] = [
    "apogee_ft",
    "apogee_time_s",
    "downrange_ft",
    "crossrange_ft",
    "impact_time_s",
    "impact_speed_fps",
    "impact_weight_lb",
];

fn outcome_values(o: &RunOutcome) -> [f64; 7] {
    [
        o.apogee_ft,
        o.apogee_time_s,
        o.downrange_ft,
        o.crossrange_ft,
        o.impact_time_s,
        o.impact_speed_fps,
        o.impact_weight_lb,
    ]
}

fn outcome_of(v: [f64; 7]) -> RunOutcome {
    RunOutcome {
        apogee_ft: v[0],
        apogee_time_s: v[1],
        downrange_ft: v[2],
        crossrange_ft: v[3],
        impact_time_s: v[4],
        impact_speed_fps: v[5],
        impact_weight_lb: v[6],
    }
}

/// One body's numbers over a study's rows: a value per row of each [`OUTCOME`] column (NaN
/// where the body has none), whether it landed, and why not.
#[derive(Default)]
struct Body {
    values: [Vec<f64>; 7],
    ok: Vec<bool>,
    errors: Vec<Option<String>>,
}

impl Body {
    fn push(&mut self, outcome: &Result<RunOutcome, String>) {
        let values = match outcome {
            Ok(o) => outcome_values(o),
            Err(_) => [f64::NAN; 7],
        };
        for (column, v) in self.values.iter_mut().zip(values) {
            column.push(v);
        }
        self.ok.push(outcome.is_ok());
        self.errors.push(outcome.as_ref().err().cloned());
    }

    fn outcome(&self, row: usize) -> Result<RunOutcome, String> {
        if self.ok[row] {
            Ok(outcome_of(std::array::from_fn(|c| self.values[c][row])))
        } else {
            Err(self.errors[row].clone().unwrap_or_default())
        }
    }
}

/// A study's runs as columns: `bodies[s][0]` is scenario `s`'s flight and `bodies[s][1 + j]` its
/// booster `j`, each with a row per run in `run` order. What the Python `Study` holds as numpy
/// arrays, and what its statistics are computed from.
struct Columns {
    scenarios: Vec<Scenario>,
    boosters: Vec<u8>,
    run: Vec<u64>,
    bodies: Vec<Vec<Body>>,
}

impl Columns {
    fn new(scenarios: Vec<Scenario>, boosters: Vec<u8>) -> Columns {
        let bodies = scenarios
            .iter()
            .map(|_| (0..=boosters.len()).map(|_| Body::default()).collect())
            .collect();
        Columns {
            scenarios,
            boosters,
            run: Vec::new(),
            bodies,
        }
    }

    /// Add a flown record (they come run by run, each run's scenarios in the study's order).
    fn push(&mut self, r: &RunRecord) {
        let Some(s) = self.scenarios.iter().position(|&x| x == r.scenario) else {
            return;
        };
        if s == 0 {
            self.run.push(r.run);
        }
        let bodies = &mut self.bodies[s];
        bodies[0].push(&r.outcome);
        for (j, body) in bodies[1..].iter_mut().enumerate() {
            match r.boosters.get(j) {
                Some(b) => body.push(b),
                None => body.push(&Err("no booster record".to_string())),
            }
        }
    }

    /// The study's statistics, by the library's own study statistics over the records these
    /// columns hold, in the runs file's order.
    fn statistics(&self, options: &HazardOptions) -> StudyStatistics {
        let all = StudyStatistics::of_records(
            &self.scenarios,
            &self.boosters,
            options,
            |f: &mut dyn FnMut(&RunRecord)| {
                for (row, &run) in self.run.iter().enumerate() {
                    for (s, bodies) in self.bodies.iter().enumerate() {
                        let boosters = bodies[1..].iter().map(|b| b.outcome(row)).collect();
                        f(&RunRecord::new(
                            run,
                            self.scenarios[s],
                            Vec::new(),
                            bodies[0].outcome(row),
                            boosters,
                        ));
                    }
                }
                Ok::<(), Infallible>(())
            },
        );
        match all {
            Ok(stats) => stats,
            Err(never) => match never {},
        }
    }

    /// One numpy array per column: `flight` columns of shape (scenarios, runs), `booster`
    /// columns of shape (scenarios, boosters, runs), with the impact energy and, where the
    /// deck has a launch site, the impact latitude and longitude; the failures as (scenario,
    /// body, run, error) with body 0 the flight and 1 + j booster j.
    fn into_py<'py>(
        self,
        py: Python<'py>,
        nominal: &Deck,
        out: &Bound<'py, PyDict>,
    ) -> PyResult<()> {
        let site = LaunchSite::of(nominal);
        let azimuth_deg = nominal.initial.azimuth_deg;
        let (n, b) = (self.run.len(), self.boosters.len());
        let mut errors = Vec::new();
        let flight = PyDict::new(py);
        let booster = PyDict::new(py);
        // Row-major: the flights' columns scenario by scenario, the boosters' scenario by
        // scenario and stage by stage.
        for (dict, bodies, shape) in [
            (
                &flight,
                self.bodies.iter().map(|v| &v[0]).collect::<Vec<_>>(),
                vec![self.scenarios.len(), n],
            ),
            (
                &booster,
                self.bodies
                    .iter()
                    .flat_map(|v| v[1..].iter())
                    .collect::<Vec<_>>(),
                vec![self.scenarios.len(), b, n],
            ),
        ] {
            let joined = |f: &dyn Fn(&Body) -> Vec<f64>| -> Vec<f64> {
                bodies.iter().flat_map(|body| f(body)).collect()
            };
            for (c, name) in OUTCOME.iter().enumerate() {
                let v = joined(&|body: &Body| body.values[c].clone());
                dict.set_item(*name, v.into_pyarray(py).reshape(shape.clone())?)?;
            }
            let energy = joined(&|body: &Body| {
                (0..body.ok.len())
                    .map(|i| kinetic_energy_ftlbf(body.values[6][i], body.values[5][i]))
                    .collect()
            });
            dict.set_item(
                "impact_energy_ftlbf",
                energy.into_pyarray(py).reshape(shape.clone())?,
            )?;
            let ok: Vec<bool> = bodies.iter().flat_map(|body| body.ok.clone()).collect();
            dict.set_item("ok", ok.into_pyarray(py).reshape(shape.clone())?)?;
            if let Some(site) = site {
                // A geodesic per impact: without the GIL, as the flights.
                let (lat, lon) = py.detach(|| {
                    let mut lat = Vec::with_capacity(bodies.len() * n);
                    let mut lon = Vec::with_capacity(bodies.len() * n);
                    for body in &bodies {
                        for i in 0..body.ok.len() {
                            let (d, c) = (body.values[2][i], body.values[3][i]);
                            if body.ok[i] {
                                let g = GroundPoint::from_trajectory(d, c, azimuth_deg);
                                let p = site.place(g.north_ft, g.east_ft);
                                lat.push(p.latitude_deg);
                                lon.push(p.longitude_deg);
                            } else {
                                lat.push(f64::NAN);
                                lon.push(f64::NAN);
                            }
                        }
                    }
                    (lat, lon)
                });
                dict.set_item("latitude_deg", lat.into_pyarray(py).reshape(shape.clone())?)?;
                dict.set_item(
                    "longitude_deg",
                    lon.into_pyarray(py).reshape(shape.clone())?,
                )?;
            }
        }
        for (s, bodies) in self.bodies.iter().enumerate() {
            for (k, body) in bodies.iter().enumerate() {
                for (i, e) in body.errors.iter().enumerate() {
                    if let Some(e) = e {
                        errors.push((s, k, self.run[i], e.clone()));
                    }
                }
            }
        }
        out.set_item("run", self.run.into_pyarray(py))?;
        out.set_item("flight", flight)?;
        out.set_item("booster", booster)?;
        out.set_item("errors", errors)?;
        Ok(())
    }
}

fn statistics_json(s: &StudyStatistics) -> String {
    serde_json::to_string(s).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// The hazard figures asked of a study, checked as `dispersion --containment --radius
/// --ceiling-ft` checks them.
fn hazard_options(
    containment: f64,
    radius_ft: Vec<f64>,
    ceiling_ft: Option<f64>,
) -> PyResult<HazardOptions> {
    if !(containment > 0.0 && containment <= 1.0) {
        return Err(PyValueError::new_err(format!(
            "containment={containment}: expected a share of the impacts in (0, 1], e.g. 0.997"
        )));
    }
    if let Some(r) = radius_ft.iter().find(|r| !(r.is_finite() && **r >= 0.0)) {
        return Err(PyValueError::new_err(format!(
            "radius_ft={r}: expected distances from the launcher ≥ 0 ft, e.g. [3000, 5000]"
        )));
    }
    if let Some(h) = ceiling_ft.filter(|h| !h.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "ceiling_ft={h}: expected an altitude in ft MSL, e.g. 49000"
        )));
    }
    Ok(HazardOptions {
        containment,
        radii_ft: radius_ft,
        ceiling_ft,
        ..HazardOptions::default()
    })
}

/// The scenarios named, in order, each once (none: the nominal deck).
fn scenarios(names: &[String]) -> PyResult<Vec<Scenario>> {
    let mut out = Vec::new();
    for name in names.iter().filter(|n| !n.trim().is_empty()) {
        let s = Scenario::from_name(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "scenario={name:?}: expected one of {}",
                Scenario::ALL.map(Scenario::name).join(", ")
            ))
        })?;
        if !out.contains(&s) {
            out.push(s);
        }
    }
    if out.is_empty() {
        out.push(Scenario::Nominal);
    }
    Ok(out)
}

/// A column of `columns` as a contiguous float64 or bool array of `len` values.
fn column<'py, T: numpy::Element + Clone>(
    columns: &Bound<'py, PyDict>,
    name: &str,
    len: usize,
) -> PyResult<Vec<T>> {
    let item = columns
        .get_item(name)?
        .ok_or_else(|| PyValueError::new_err(format!("the runs have no column {name:?}")))?;
    let array: numpy::PyReadonlyArrayDyn<'py, T> = item.extract()?;
    let values = array.as_slice()?.to_vec();
    if values.len() != len {
        return Err(PyValueError::new_err(format!(
            "column {name:?} has {} values, expected {len} (one per row)",
            values.len()
        )));
    }
    Ok(values)
}

/// The statistics of runs given as columns (the shards of a study merged), as `skyaero
/// dispersion` computes them: the library's study statistics over the records, in the runs
/// file's order. `flight` and `booster` hold the columns `dispersion` gives (shapes
/// (scenarios, runs) and (scenarios, boosters, runs)), `errors` the failures as (scenario,
/// body, run, error). Returns the statistics as JSON.
#[pyfunction]
#[pyo3(signature = (run, flight, booster, errors, scenario_names, boosters, containment, radius_ft, ceiling_ft))]
#[allow(clippy::too_many_arguments)]
fn study_statistics(
    py: Python<'_>,
    run: PyReadonlyArray1<'_, u64>,
    flight: &Bound<'_, PyDict>,
    booster: &Bound<'_, PyDict>,
    errors: Vec<(usize, usize, u64, String)>,
    scenario_names: Vec<String>,
    boosters: Vec<u8>,
    containment: f64,
    radius_ft: Vec<f64>,
    ceiling_ft: Option<f64>,
) -> PyResult<String> {
    let options = hazard_options(containment, radius_ft, ceiling_ft)?;
    let scenarios = scenarios(&scenario_names)?;
    let run = run.as_slice()?.to_vec();
    let (n, b, s) = (run.len(), boosters.len(), scenarios.len());
    let mut flight_values = Vec::new();
    let mut booster_values = Vec::new();
    for name in OUTCOME {
        flight_values.push(column::<f64>(flight, name, s * n)?);
        booster_values.push(column::<f64>(booster, name, s * b * n)?);
    }
    let flight_ok = column::<bool>(flight, "ok", s * n)?;
    let booster_ok = column::<bool>(booster, "ok", s * b * n)?;
    let index: HashMap<u64, usize> = run.iter().enumerate().map(|(i, &r)| (r, i)).collect();
    let mut cols = Columns::new(scenarios, boosters);
    cols.run = run;
    for (k, bodies) in cols.bodies.iter_mut().enumerate() {
        for (j, body) in bodies.iter_mut().enumerate() {
            // The flight's rows of scenario k, or booster j - 1's.
            let (values, ok, at) = if j == 0 {
                (&flight_values, &flight_ok, k * n)
            } else {
                (&booster_values, &booster_ok, (k * b + j - 1) * n)
            };
            body.values = std::array::from_fn(|c| values[c][at..at + n].to_vec());
            body.ok = ok[at..at + n].to_vec();
            body.errors = vec![None; n];
        }
    }
    for (k, j, r, e) in errors {
        let row = index.get(&r).copied();
        if let Some(body) = cols.bodies.get_mut(k).and_then(|v| v.get_mut(j)) {
            if let Some(row) = row {
                body.errors[row] = Some(e);
            }
        }
    }
    let stats = py.detach(|| cols.statistics(&options));
    Ok(statistics_json(&stats))
}

/// The uncertainty model: `text` (TOML or JSON) named `name` in messages, or the Dispersion
/// table of the deck's workbook when `text` is None; checked against the deck.
fn uncertainties(
    py: Python<'_>,
    deck: &NativeDeck,
    text: Option<&str>,
    name: &str,
) -> PyResult<Uncertainties> {
    let model = match text {
        Some(text) => Uncertainties::parse(text, name)
            .map_err(|e| error(py, "UncertaintyError", error_with_causes(&e)))?,
        None => {
            let Some(source) = &deck.source else {
                return Err(error(
                    py,
                    "UncertaintyError",
                    "the deck was not read from a workbook, so it has no Dispersion table: give \
                     uncertainties= (a TOML/JSON file or a list of entries)"
                        .to_string(),
                ));
            };
            read_dispersion_table(source)
                .map_err(|e| error(py, "UncertaintyError", error_with_causes(&e)))?
                .ok_or_else(|| {
                    error(
                        py,
                        "UncertaintyError",
                        format!(
                            "{} has no Dispersion table on its input sheet: add one or give \
                             uncertainties= (a TOML/JSON file or a list of entries)",
                            source.display()
                        ),
                    )
                })?
        }
    };
    model
        .check(deck.prepared.deck().stages.len())
        .map_err(|e| {
            error(
                py,
                "UncertaintyError",
                format!(
                    "cannot use the uncertainties of {name}: {}",
                    error_with_causes(&e)
                ),
            )
        })?;
    Ok(model)
}

/// The uncertainty model resolved as `dispersion` resolves it and checked against the deck, as
/// JSON: what a cluster's workers are given instead of the client's files.
#[pyfunction]
#[pyo3(signature = (deck, text, name))]
fn uncertainties_json(
    py: Python<'_>,
    deck: &NativeDeck,
    text: Option<&str>,
    name: &str,
) -> PyResult<String> {
    let model = uncertainties(py, deck, text, name)?;
    serde_json::to_string(&model).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Fly shard `shard` of `shards` of a study of `runs` runs in `scenario_names` (the failure
/// cases, each run flies every one with the same draws), as `skyaero dispersion` flies it: the
/// runs' columns as numpy arrays (see [`Columns::into_py`]), the δ of every uncertainty, the
/// statistics (JSON), the study's identity, the nominal run and the uncertainties that change
/// nothing.
#[pyfunction]
#[pyo3(signature = (deck, runs, uncertainties_text, uncertainties_name, seed, shard, shards, exact, scenario_names, containment, radius_ft, ceiling_ft))]
#[allow(clippy::too_many_arguments)]
fn dispersion<'py>(
    py: Python<'py>,
    deck: &NativeDeck,
    runs: u64,
    uncertainties_text: Option<&str>,
    uncertainties_name: &str,
    seed: u64,
    shard: u64,
    shards: u64,
    exact: bool,
    scenario_names: Vec<String>,
    containment: f64,
    radius_ft: Vec<f64>,
    ceiling_ft: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if runs == 0 {
        return Err(PyValueError::new_err(
            "runs=0: a study needs at least one run (e.g. runs=1000)",
        ));
    }
    if shards == 0 || shard >= shards {
        return Err(PyValueError::new_err(format!(
            "shard=({shard}, {shards}): expected (k, m) with 0 ≤ k < m, e.g. (0, 4)"
        )));
    }
    let options = hazard_options(containment, radius_ft, ceiling_ft)?;
    let scenarios = scenarios(&scenario_names)?;
    let model = uncertainties(py, deck, uncertainties_text, uncertainties_name)?;
    let inert = model.inert(deck.prepared.deck());
    let mut study = Study {
        nominal: deck.prepared.deck().clone(),
        provenance: deck.prepared.provenance().clone(),
        uncertainties: model,
        seed,
        runs,
        exact,
        scenarios,
        boosters: Vec::new(),
    };
    let nominal = py.detach(|| study.fly_nominal()).map_err(|e| {
        run_error(
            py,
            &format!(
                "{}: the nominal deck does not fly, so no run of the study can start from it",
                deck.name()
            ),
            &e,
        )
    })?;
    py.detach(|| nominal.boosters()).map_err(|e| {
        run_error(
            py,
            &format!(
                "{}: a stage the nominal flight drops does not fly to the ground",
                deck.name()
            ),
            &e,
        )
    })?;
    study.boosters = Study::boosters_of(&nominal);
    let range = shard_range(runs, shard, shards);
    let width = study.uncertainties.uncertainty.len();
    let (cols, deltas, stats) = py.detach(|| {
        let n = (range.end - range.start) as usize;
        let mut cols = Columns::new(study.scenarios(), study.boosters.clone());
        let mut deltas = Vec::with_capacity(n * width);
        let flown = study.fly_range(range.clone(), |r: RunRecord| {
            if r.scenario == cols.scenarios[0] {
                deltas.extend_from_slice(&r.deltas);
            }
            cols.push(&r);
            Ok::<(), Infallible>(())
        });
        if let Err(never) = flown {
            match never {}
        }
        let stats = cols.statistics(&options);
        (cols, deltas, stats)
    });
    let out = PyDict::new(py);
    out.set_item("statistics_json", statistics_json(&stats))?;
    let rows = cols.run.len();
    out.set_item(
        "scenarios",
        cols.scenarios.iter().map(|s| s.name()).collect::<Vec<_>>(),
    )?;
    out.set_item("boosters", cols.boosters.clone())?;
    cols.into_py(py, &study.nominal, &out)?;
    let deltas: Bound<'py, PyArray2<f64>> = deltas.into_pyarray(py).reshape([rows, width])?;
    out.set_item("deltas", deltas)?;
    let columns: Vec<String> = study
        .uncertainties
        .uncertainty
        .iter()
        .map(|u| u.column())
        .collect();
    out.set_item("delta_columns", columns)?;
    out.set_item(
        "uncertainties_json",
        serde_json::to_string(&study.uncertainties).unwrap_or_default(),
    )?;
    out.set_item(
        "hazard_json",
        serde_json::to_string(&options).unwrap_or_default(),
    )?;
    out.set_item(
        "uncertainty_warnings_json",
        serde_json::to_string(&inert).unwrap_or_default(),
    )?;
    out.set_item("title", study.nominal.title.clone())?;
    out.set_item("deck_hash", skyaero::dispersion::deck_hash(&study.nominal))?;
    out.set_item("wind", study.nominal.wind.component.name())?;
    out.set_item("flights_per_run", study.flights_per_run())?;
    out.set_item(
        "nominal",
        NativeRun {
            run: nominal,
            source: deck.source.clone(),
        },
    )?;
    Ok(out)
}

/// The exit status an `ExitCode` stands for.
fn status(code: std::process::ExitCode) -> i32 {
    (0..=u8::MAX)
        .find(|&c| std::process::ExitCode::from(c) == code)
        .map_or(1, i32::from)
}

/// The `skyaero` command line with `argv` (the program name first); returns its exit status.
#[pyfunction]
fn main(py: Python<'_>, argv: Vec<OsString>) -> i32 {
    py.detach(|| status(skyaero::cli::main_with(argv)))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeDeck>()?;
    m.add_class::<NativeRun>()?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(deck_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(dispersion, m)?)?;
    m.add_function(wrap_pyfunction!(study_statistics, m)?)?;
    m.add_function(wrap_pyfunction!(uncertainties_json, m)?)?;
    m.add_function(wrap_pyfunction!(main, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

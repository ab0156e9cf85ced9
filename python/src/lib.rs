//! `skyaero._native`: the library's one way through (read, prepare, fly, dispersion) for the
//! Python package, and the command line for its `skyaero` script. The Python modules beside it
//! (`python/skyaero`) give the typed objects; this module hands over plain data: JSON text for the
//! serde documents the CLI prints, numpy arrays for the per-row and per-run numbers.
//!
//! Every flight runs with the GIL released, so Python threads fly in parallel, and a study flies
//! on the library's rayon pool exactly as `skyaero dispersion` does: the same `Study`, the same
//! runs in the same order into the same `Accumulator`, so the numbers are bit-identical.

use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use skyaero::dispersion::{
    order_statistics, percentile_ranks, read_dispersion_table, shard_range, Accumulator,
    RunOutcome, RunRecord, Statistics, Study, Uncertainties, PERCENTILES,
};
use skyaero::files::error_with_causes;
use skyaero::flight::SOLUTION_COLUMNS;
use skyaero::outputs::{Format, Kind, OutputPlan};
use skyaero::{Deck, Fidelity, Prepared, Provenance, Run, RunError};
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

/// A deck from its JSON, with the origins and carried white cells it had (a pickled deck).
#[pyfunction]
#[pyo3(signature = (json, origins=None, cached=None, source=None))]
fn deck_from_json(
    py: Python<'_>,
    json: &str,
    origins: Option<BTreeMap<String, String>>,
    cached: Option<BTreeMap<String, f64>>,
    source: Option<PathBuf>,
) -> PyResult<NativeDeck> {
    let deck = parse_deck(py, json)?;
    let provenance = Provenance {
        origins: origins.unwrap_or_default(),
        cached: cached.unwrap_or_default(),
        ..Provenance::default()
    };
    NativeDeck::make(py, deck, provenance, source)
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
    /// "predicted_impact" (the wind runs' impact point, Coriolis applied), "events",
    /// "warnings", "cross_plane_impact" (null unless flown), "phases", "derived".
    fn part_json(&self, part: &str) -> PyResult<String> {
        let run = &self.run;
        let flight = run.primary();
        let text = match part {
            "apogee" => serde_json::to_string(&flight.apogee),
            "impact" => serde_json::to_string(&flight.impact),
            "predicted_impact" => serde_json::to_string(run.impact()),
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

/// The columns of a study's runs, one value per run (NaN where a run failed).
#[derive(Default)]
struct Columns {
    run: Vec<u64>,
    ok: Vec<bool>,
    apogee_ft: Vec<f64>,
    apogee_time_s: Vec<f64>,
    downrange_ft: Vec<f64>,
    crossrange_ft: Vec<f64>,
    impact_time_s: Vec<f64>,
    impact_speed_fps: Vec<f64>,
}

/// The statistics of runs in index order, as `skyaero dispersion` computes them: the runs
/// pushed in order into the accumulator, the apogee percentiles as exact order statistics.
fn statistics(
    run: &[u64],
    ok: &[bool],
    outcome: impl Fn(usize) -> RunOutcome,
    errors: &HashMap<u64, String>,
) -> Statistics {
    let mut acc = Accumulator::default();
    for (i, (&index, &flew)) in run.iter().zip(ok).enumerate() {
        let result = if flew {
            Ok(outcome(i))
        } else {
            Err(errors.get(&index).cloned().unwrap_or_default())
        };
        acc.push(index, &result);
    }
    let percentiles = if acc.apogee_count() > 0 {
        let ranks = percentile_ranks(&PERCENTILES, acc.apogee_count());
        let all = order_statistics(
            |f: &mut dyn FnMut(f64)| {
                for (i, &flew) in ok.iter().enumerate() {
                    if flew {
                        f(outcome(i).apogee_ft);
                    }
                }
                Ok::<(), Infallible>(())
            },
            &ranks,
        );
        match all {
            Ok(v) => v,
            Err(never) => match never {},
        }
    } else {
        Vec::new()
    };
    acc.statistics(&percentiles)
}

fn statistics_json(s: &Statistics) -> String {
    serde_json::to_string(s).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// The statistics of runs given as columns (a merge of shards): JSON.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn merged_statistics(
    run: PyReadonlyArray1<'_, u64>,
    ok: PyReadonlyArray1<'_, bool>,
    apogee_ft: PyReadonlyArray1<'_, f64>,
    apogee_time_s: PyReadonlyArray1<'_, f64>,
    downrange_ft: PyReadonlyArray1<'_, f64>,
    crossrange_ft: PyReadonlyArray1<'_, f64>,
    impact_time_s: PyReadonlyArray1<'_, f64>,
    impact_speed_fps: PyReadonlyArray1<'_, f64>,
    errors: HashMap<u64, String>,
) -> PyResult<String> {
    let run = run.as_slice()?;
    let ok = ok.as_slice()?;
    let cols = [
        apogee_ft.as_slice()?,
        apogee_time_s.as_slice()?,
        downrange_ft.as_slice()?,
        crossrange_ft.as_slice()?,
        impact_time_s.as_slice()?,
        impact_speed_fps.as_slice()?,
    ];
    if ok.len() != run.len() || cols.iter().any(|c| c.len() != run.len()) {
        return Err(PyValueError::new_err(
            "every column of the runs must have one value per run",
        ));
    }
    let outcome = |i: usize| RunOutcome {
        apogee_ft: cols[0][i],
        apogee_time_s: cols[1][i],
        downrange_ft: cols[2][i],
        crossrange_ft: cols[3][i],
        impact_time_s: cols[4][i],
        impact_speed_fps: cols[5][i],
        impact_weight_lb: f64::NAN,
    };
    Ok(statistics_json(&statistics(run, ok, outcome, &errors)))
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

/// Fly shard `shard` of `shards` of a study of `runs` runs: the runs' columns as numpy arrays,
/// the δ of every uncertainty, the failures, the statistics (JSON), the study's identity and the
/// nominal run.
#[pyfunction]
#[pyo3(signature = (deck, runs, uncertainties_text, uncertainties_name, seed, shard, shards, exact))]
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
    let model = uncertainties(py, deck, uncertainties_text, uncertainties_name)?;
    let study = Study {
        nominal: deck.prepared.deck().clone(),
        provenance: deck.prepared.provenance().clone(),
        uncertainties: model,
        seed,
        runs,
        exact,
        scenarios: vec![skyaero::dispersion::Scenario::Nominal],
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
    let range = shard_range(runs, shard, shards);
    let width = study.uncertainties.uncertainty.len();
    let (cols, deltas, errors) = py.detach(|| {
        let n = (range.end - range.start) as usize;
        let mut c = Columns::default();
        let mut deltas = Vec::with_capacity(n * width);
        let mut errors = HashMap::new();
        let flown = study.fly_range(range.clone(), |r: RunRecord| {
            c.run.push(r.run);
            deltas.extend_from_slice(&r.deltas);
            let o = match r.outcome {
                Ok(o) => o,
                Err(e) => {
                    errors.insert(r.run, e);
                    RunOutcome {
                        apogee_ft: f64::NAN,
                        apogee_time_s: f64::NAN,
                        downrange_ft: f64::NAN,
                        crossrange_ft: f64::NAN,
                        impact_time_s: f64::NAN,
                        impact_speed_fps: f64::NAN,
                        impact_weight_lb: f64::NAN,
                    }
                }
            };
            c.ok.push(!errors.contains_key(&r.run));
            c.apogee_ft.push(o.apogee_ft);
            c.apogee_time_s.push(o.apogee_time_s);
            c.downrange_ft.push(o.downrange_ft);
            c.crossrange_ft.push(o.crossrange_ft);
            c.impact_time_s.push(o.impact_time_s);
            c.impact_speed_fps.push(o.impact_speed_fps);
            Ok::<(), Infallible>(())
        });
        if let Err(never) = flown {
            match never {}
        }
        (c, deltas, errors)
    });
    let outcome = |i: usize| RunOutcome {
        apogee_ft: cols.apogee_ft[i],
        apogee_time_s: cols.apogee_time_s[i],
        downrange_ft: cols.downrange_ft[i],
        crossrange_ft: cols.crossrange_ft[i],
        impact_time_s: cols.impact_time_s[i],
        impact_speed_fps: cols.impact_speed_fps[i],
        impact_weight_lb: f64::NAN,
    };
    let stats = statistics(&cols.run, &cols.ok, outcome, &errors);
    let out = PyDict::new(py);
    out.set_item("statistics_json", statistics_json(&stats))?;
    let rows = cols.run.len();
    out.set_item("run", cols.run.into_pyarray(py))?;
    out.set_item("ok", cols.ok.into_pyarray(py))?;
    out.set_item("apogee_ft", cols.apogee_ft.into_pyarray(py))?;
    out.set_item("apogee_time_s", cols.apogee_time_s.into_pyarray(py))?;
    out.set_item("downrange_ft", cols.downrange_ft.into_pyarray(py))?;
    out.set_item("crossrange_ft", cols.crossrange_ft.into_pyarray(py))?;
    out.set_item("impact_time_s", cols.impact_time_s.into_pyarray(py))?;
    out.set_item("impact_speed_fps", cols.impact_speed_fps.into_pyarray(py))?;
    let deltas: Bound<'py, PyArray2<f64>> = deltas.into_pyarray(py).reshape([rows, width])?;
    out.set_item("deltas", deltas)?;
    let columns: Vec<String> = study
        .uncertainties
        .uncertainty
        .iter()
        .map(|u| u.column())
        .collect();
    out.set_item("delta_columns", columns)?;
    out.set_item("errors", errors)?;
    out.set_item(
        "uncertainties_json",
        serde_json::to_string(&study.uncertainties).unwrap_or_default(),
    )?;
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
    m.add_function(wrap_pyfunction!(merged_statistics, m)?)?;
    m.add_function(wrap_pyfunction!(uncertainties_json, m)?)?;
    m.add_function(wrap_pyfunction!(main, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

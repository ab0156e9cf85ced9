//! The files of a study or merge: the runs CSV and the statistics in one pass over the runs
//! (each run's impact tested against the range boundary once, as it is written), then the
//! workbook, the maps and the plot drawn from the runs file read back. Nothing per run is held
//! in memory.

use super::report::{BoundaryCount, BoundaryReport};
use super::runs_path;
use anyhow::{Context, Result};
use skyaero::dispersion::{
    DispersionWorkbook, HazardOptions, RunRecord, RunsFileError, RunsReader, RunsWriter,
    StudyAccumulator, StudyHeader, StudyStatistics,
};
use skyaero::geodesy::boundary::{Boundary, OutsideCount};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The range boundary of `--boundary`, read, with the file it came from.
pub(super) struct RangeBoundary {
    pub(super) path: PathBuf,
    pub(super) boundary: Boundary,
}

/// What a study or merge draws besides its workbook: `--map`, `--plot`, and `--boundary`.
pub(super) struct Drawn<'a> {
    pub(super) maps: &'a [PathBuf],
    pub(super) plot: Option<&'a Path>,
    pub(super) boundary: Option<&'a RangeBoundary>,
}

impl Drawn<'_> {
    /// Declare the maps and the plot in the plan.
    pub(super) fn plan(&self, plan: &mut OutputPlan) -> Result<()> {
        super::super::maps::plan(plan, self.maps)?;
        if let Some(png) = self.plot {
            plan.file(png, Kind::Result, &[Format::Png])?;
        }
        Ok(())
    }

    /// Whether anything drawn needs the nominal deck's launch site.
    pub(super) fn needs_site(&self) -> Vec<PathBuf> {
        let mut v = self.maps.to_vec();
        v.extend(self.boundary.map(|b| b.path.clone()));
        v
    }

    /// Whether anything drawn needs the nominal deck at all (a merge is given it by --deck).
    pub(super) fn needs_deck(&self) -> bool {
        !self.maps.is_empty() || self.plot.is_some() || self.boundary.is_some()
    }
}

/// Every output of a study or merge — the workbook, its runs CSV, the JSON report, the maps and
/// the plot — checked before any run is flown or read, so the command fails whole or succeeds
/// whole.
pub(super) fn plan_outputs(
    inputs: &[&Path],
    output: &Path,
    json: Option<&Path>,
    drawn: &Drawn,
    force: bool,
) -> Result<OutputPlan> {
    let mut plan = OutputPlan::new(inputs, force);
    plan.file(output, Kind::Result, &[Format::Xlsx])?;
    plan.file(&runs_path(output), Kind::Result, &[Format::Csv])?;
    if let Some(json) = json.filter(|j| *j != Path::new("-")) {
        plan.file(json, Kind::Result, &[Format::Json])?;
    }
    drawn.plan(&mut plan)?;
    Ok(plan)
}

/// The runs file at `path`, read back.
pub(super) fn open_runs(path: &Path) -> Result<RunsReader<BufReader<File>>> {
    let file = File::open(path).with_context(|| format!("cannot reopen {}", path.display()))?;
    RunsReader::new(BufReader::new(file), &path.display().to_string()).map_err(Into::into)
}

/// The runs file at `path`, read back, for the library's readers (the workbook's Runs sheet).
fn reopen(path: &Path) -> Result<RunsReader<BufReader<File>>, RunsFileError> {
    let shown = path.display().to_string();
    let file = File::open(path).map_err(|e| RunsFileError::Unreadable {
        file: shown.clone(),
        reason: e.to_string(),
    })?;
    RunsReader::new(BufReader::new(file), &shown)
}

/// A study's outputs being staged.
pub(super) struct Study<'a> {
    pub(super) output: &'a Path,
    pub(super) inputs: &'a [&'a Path],
    /// Its `boundary` says whether the runs carry the boundary flag.
    pub(super) header: &'a StudyHeader,
    pub(super) hazard: &'a HazardOptions,
    /// The nominal deck: the launch site and azimuth of the maps, the plot and the boundary.
    pub(super) nominal: Option<&'a skyaero::Deck>,
    pub(super) drawn: Drawn<'a>,
}

impl Study<'_> {
    /// Stream the records `fly` produces into the runs CSV and the statistics, flagging each
    /// run outside the boundary as it goes (the count per scenario in the same pass), then find
    /// the order statistics from the runs file, and save the workbook (its Runs sheet streamed
    /// from the runs file), the maps and the plot. Every file is staged in `set`, to be renamed
    /// into place with the JSON report.
    pub(super) fn write(
        &self,
        set: &mut OutputSet,
        fly: impl FnOnce(&mut (dyn FnMut(RunRecord) -> Result<()> + Send)) -> Result<()>,
    ) -> Result<(StudyStatistics, Option<BoundaryReport>)> {
        let (header, output) = (self.header, self.output);
        let test = match (self.drawn.boundary, self.nominal) {
            (Some(b), Some(nominal)) => {
                Some(skyaero::map::BoundaryTest::new(nominal, &b.boundary)?)
            }
            _ => None,
        };
        let scenarios = header.scenarios();
        let mut outside = vec![OutsideCount::default(); scenarios.len()];
        let csv_path = runs_path(output);
        let mut acc = StudyAccumulator::new(header, self.hazard);
        let mut stats = None;
        let cannot = || format!("cannot write {}", csv_path.display());
        let csv_temp = set.stage_with(&csv_path, |temp| {
            let file = File::create(temp).with_context(cannot)?;
            let mut runs = RunsWriter::new(BufWriter::new(file), header).with_context(cannot)?;
            fly(&mut |mut r: RunRecord| {
                // The one test of this run's impact against the boundary: the runs file keeps
                // it, and the map, the plot and the workbook read it back.
                r.outside_boundary = match (&test, r.impact()) {
                    (Some(t), Some(p)) => Some(t.outside(p.downrange_ft, p.crossrange_ft)),
                    _ => None,
                };
                if let (Some(out), Some(k)) = (
                    r.outside_boundary,
                    scenarios.iter().position(|s| *s == r.scenario),
                ) {
                    outside[k].push(out);
                }
                runs.push(&r).with_context(cannot)?;
                acc.push(&r);
                Ok(())
            })?;
            let mut file = runs.finish().with_context(cannot)?;
            file.flush().with_context(cannot)?;
            file.get_ref().sync_all().with_context(cannot)?;
            stats = Some(acc.finish(|f: &mut dyn FnMut(&RunRecord)| -> Result<()> {
                for r in open_runs(temp)? {
                    f(&r?);
                }
                Ok(())
            })?);
            Ok::<(), anyhow::Error>(())
        })?;
        let stats = stats.context("no statistics")?;
        let first = stats.first().context("no scenario")?.clone();
        let mut book = DispersionWorkbook::new(header)?;
        if let Some(nominal) = self.nominal {
            let boundary = self.drawn.boundary.map(|b| &b.boundary);
            for o in skyaero::map::chart_outlines(nominal, boundary, &[]) {
                book.add_outline(o);
            }
        }
        book.set_study(stats.clone());
        set.stage_with(output, |temp| {
            book.save(&first, || reopen(&csv_temp), temp, self.inputs)
                .with_context(|| format!("cannot write {}", output.display()))
        })?;
        if let Some(nominal) = self.nominal {
            self.draw(set, nominal, &stats, &csv_temp)?;
        }
        let report = self
            .drawn
            .boundary
            .map(|b| BoundaryReport::new(b, &scenarios, outside, self.hazard.confidence));
        Ok((stats, report.transpose()?))
    }

    /// Stage the maps and the plot, each scenario's layer drawn from its own pass over the
    /// runs file.
    fn draw(
        &self,
        set: &mut OutputSet,
        nominal: &skyaero::Deck,
        stats: &StudyStatistics,
        csv: &Path,
    ) -> Result<()> {
        let view = skyaero::map::DispersionMap {
            nominal,
            study: stats,
            boundary: self.drawn.boundary.map(|b| &b.boundary),
        };
        for m in self.drawn.maps {
            super::super::maps::stage(set, m, |w, f| {
                skyaero::map::write_dispersion_map(w, f, &view, || reopen(csv))
            })?;
        }
        if let Some(png) = self.drawn.plot {
            set.stage_with(png, |temp| {
                skyaero::map::plot::write_dispersion_png(temp, &view, || reopen(csv))
                    .with_context(|| format!("cannot draw {}", png.display()))
            })?;
        }
        Ok(())
    }
}

impl BoundaryReport {
    /// The counts of impacts outside `b`, one per scenario (in the study's order).
    fn new(
        b: &RangeBoundary,
        scenarios: &[skyaero::dispersion::Scenario],
        counts: Vec<OutsideCount>,
        confidence: f64,
    ) -> Result<BoundaryReport> {
        let per: Vec<BoundaryCount> = scenarios
            .iter()
            .zip(counts)
            .map(|(&scenario, c)| BoundaryCount {
                scenario,
                outside: c.outside,
                runs: c.n,
                share_outside: c.share(),
                share_outside_interval: skyaero::dispersion::clopper_pearson(
                    c.outside, c.n, confidence,
                ),
            })
            .collect();
        let first = *per.first().context("the study has no scenario")?;
        Ok(BoundaryReport {
            file: b.path.display().to_string(),
            first,
            scenarios: per,
        })
    }
}

//! The altitude histories as a PNG for the documentation (docs/validation.png), drawn with
//! plotters: one panel per logged flight, the flight log against skyaero's standard-day run.

use super::report::CaseResult;
use super::ValidationError;
use plotters::prelude::*;
use std::path::Path;

/// DejaVu Sans Mono (free licence, assets/fonts/DejaVu-LICENSE.txt), embedded so that the plot
/// renders the same on every machine without system fonts.
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono.ttf");

/// Panels per row.
const COLUMNS: usize = 3;

/// Draws every result that has a flight log into a PNG of `width` × `height` pixels. The file
/// is written to a temporary name and moved into place, like every output.
pub fn write_altitude_png(
    output: &Path,
    results: &[CaseResult],
    width: u32,
    height: u32,
) -> Result<(), ValidationError> {
    // A hidden name of this process (ending in .png, which the backend needs), never a file a
    // user might keep beside the plot (the old `plot.tmp.png` was one).
    let name = output
        .file_name()
        .map_or_else(|| "plot".into(), |n| n.to_string_lossy().into_owned());
    let temp = output.with_file_name(format!(".{name}.tmp-{}.png", std::process::id()));
    draw_altitude_png(&temp, output, results, width, height)?;
    std::fs::rename(&temp, output).map_err(|source| {
        let _ = std::fs::remove_file(&temp);
        ValidationError::Move {
            path: output.to_path_buf(),
            source,
        }
    })
}

/// Draw the altitude histories straight into `path` (its name must end in `.png`, which the
/// encoder needs); errors name `output`, the file the user asked for. For a command that
/// stages the plot with its other outputs (`OutputSet::stage_as`).
pub fn draw_altitude_png(
    path: &Path,
    output: &Path,
    results: &[CaseResult],
    width: u32,
    height: u32,
) -> Result<(), ValidationError> {
    // Registering the same family twice is harmless; an unreadable font is a build defect.
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| ValidationError::PlotFont)?;
    let logged: Vec<&CaseResult> = results.iter().filter(|r| !r.case.log.is_empty()).collect();
    if logged.is_empty() {
        return Err(ValidationError::NothingToPlot);
    }
    draw(path, &logged, width, height).map_err(|source| {
        let _ = std::fs::remove_file(path);
        ValidationError::Plot {
            path: output.to_path_buf(),
            source,
        }
    })
}

/// plotters' errors, boxed: their type depends on the backend.
type PlotError = Box<dyn std::error::Error + Send + Sync>;

fn draw(path: &Path, logged: &[&CaseResult], width: u32, height: u32) -> Result<(), PlotError> {
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.titled(
        "Altitude above the pad: flight log (red) and skyaero, standard day, no wind (blue)",
        ("sans-serif", 18),
    )?;
    let rows = logged.len().div_ceil(COLUMNS);
    let panels = body.split_evenly((rows, COLUMNS));
    for (panel, r) in panels.iter().zip(logged) {
        let t_max = r
            .case
            .log
            .iter()
            .map(|p| p.time_s)
            .chain(r.history.iter().map(|p| p.time_s))
            .fold(1.0, f64::max);
        let h_max = r
            .case
            .log
            .iter()
            .map(|p| p.altitude_agl_m)
            .chain(r.history.iter().map(|p| p.altitude_agl_m))
            .fold(1.0, f64::max)
            * 1.1;
        let caption = match r.error_pct {
            Some(e) => format!("{} ({e:+.1} % apogee)", r.case.name),
            None => r.case.name.clone(),
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(caption, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(32)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_max, 0.0..h_max)?;
        chart
            .configure_mesh()
            .x_desc("time after lift-off, s")
            .y_desc("altitude AGL, m")
            .label_style(("sans-serif", 12))
            .draw()?;
        chart.draw_series(LineSeries::new(
            r.case.log.iter().map(|p| (p.time_s, p.altitude_agl_m)),
            RED.stroke_width(2),
        ))?;
        chart.draw_series(LineSeries::new(
            r.history.iter().map(|p| (p.time_s, p.altitude_agl_m)),
            BLUE.stroke_width(2),
        ))?;
    }
    root.present()?;
    Ok(())
}

//! `skyaero convert wind`: a wind CSV (altitude, speed, "from" direction), a University of
//! Wyoming sounding, or a 1/7 power-law boundary layer into SKYAERO's wind table (altitude AGL,
//! N–S and E–W components in ft/s; model §8–§9), printed as CSV or put into a workbook.

use anyhow::{bail, Context, Result};
use skyaero::convert::{
    is_sounding, parse_sounding, parse_wind_csv, wind_table_csv, AltitudeDatum, AltitudeUnit,
    SpeedUnit, WindCsvOptions, WindTable,
};
use skyaero::deck::boundary_layer::PowerLawProfile;
use skyaero::outputs::{Format, Kind, OutputPlan};
use skyaero::read_deck;
use skyaero::WindComponent;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `convert wind`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  skyaero convert wind winds.csv --msl --site-altitude-ft 1898\n  \
skyaero convert wind sounding.txt --into my-rocket.xlsx -o my-rocket-wind.xlsx\n  \
skyaero convert wind --power-law --speed 12 --speed-unit mph --from-deg 270\n\n\
A CSV has a header naming altitude, speed and direction columns (units in the header, e.g. \
altitude_m,speed_kt,direction_deg, or given with --altitude-unit/--speed-unit); the direction \
is where the wind comes FROM. The table written is where the air moves TO: N-S positive \
towards north, E-W positive towards east (manual Figure 3b)."
)]
pub struct WindArgs {
    /// The wind file: a CSV table or a University of Wyoming TEXT:LIST sounding.
    #[arg(required_unless_present = "power_law")]
    file: Option<PathBuf>,
    /// Speed unit of a CSV whose header names none (kt, mps, fps, mph); of --speed too.
    #[arg(long, value_name = "UNIT")]
    speed_unit: Option<SpeedUnit>,
    /// Altitude unit of a CSV whose header names none (m, ft).
    #[arg(long, value_name = "UNIT")]
    altitude_unit: Option<AltitudeUnit>,
    /// The CSV's altitudes are above mean sea level (give --site-altitude-ft).
    #[arg(long, requires = "site_altitude_ft")]
    msl: bool,
    /// Ground altitude of the launch site, ft MSL: subtracted from MSL altitudes (a sounding's
    /// own station elevation is used when this is not given).
    #[arg(long, value_name = "FT")]
    site_altitude_ft: Option<f64>,
    /// Generate a 1/7 power-law boundary layer (model §8) instead of reading a file.
    #[arg(long, conflicts_with = "file", requires_all = ["speed", "from_deg"])]
    power_law: bool,
    /// Power law: wind speed at the reference height (unit: --speed-unit, default mph).
    #[arg(long)]
    speed: Option<f64>,
    /// Power law: the reference height above ground, ft [default: 32.8084, the 10 m anemometer].
    #[arg(long, value_name = "FT", default_value_t = 10.0 / 0.3048, hide_default_value = true)]
    reference_height_ft: f64,
    /// Power law: the direction the wind comes from, degrees clockwise from north.
    #[arg(long, value_name = "DEG")]
    from_deg: Option<f64>,
    /// Power law: top of the boundary layer above ground, ft [default: 1000 m].
    #[arg(long, value_name = "FT", default_value_t = 1000.0 / 0.3048, hide_default_value = true)]
    top_ft: f64,
    /// Put the table into this workbook (or deck) instead of printing CSV.
    #[arg(long, requires = "output")]
    into: Option<PathBuf>,
    /// The new workbook (.xlsx) or deck (.json, .toml) for --into; never the --into file itself.
    /// Without --into the table is printed, so -o alone is an error rather than ignored.
    #[arg(short, long, requires = "into")]
    output: Option<PathBuf>,
    /// Replace an existing -o file (it is never replaced without this).
    #[arg(long)]
    force: bool,
}

/// Run `convert wind`.
pub fn run(a: WindArgs) -> Result<()> {
    // The output is a deck the user goes on to edit: checked before any work.
    let format = match (&a.into, &a.output) {
        (Some(into), Some(output)) => {
            let inputs = [into.as_path(), a.file.as_deref().unwrap_or(into)];
            Some(OutputPlan::new(&inputs, a.force).file(
                output,
                Kind::UserFile,
                &[Format::Xlsx, Format::Json, Format::Toml],
            )?)
        }
        _ => None,
    };
    let table = if a.power_law {
        power_law(&a)?
    } else {
        let file = a.file.as_ref().context("give a wind file or --power-law")?;
        let source = file.display().to_string();
        let bytes = std::fs::read(file).with_context(|| format!("cannot read {source}"))?;
        let text = String::from_utf8_lossy(&bytes);
        if is_sounding(&text) {
            parse_sounding(&text, &source, a.site_altitude_ft)?
        } else {
            let datum = match (a.msl, a.site_altitude_ft) {
                (true, Some(site_altitude_ft)) => AltitudeDatum::Msl { site_altitude_ft },
                _ => AltitudeDatum::Agl,
            };
            let options = WindCsvOptions {
                speed_unit: a.speed_unit,
                altitude_unit: a.altitude_unit,
                datum,
            };
            parse_wind_csv(&text, &source, &options)?
        }
    };
    for w in &table.warnings {
        eprintln!("warning: {w}");
    }
    let top = table.points.last().map_or(0.0, |p| p.altitude_agl_ft);
    eprintln!(
        "wind table: {} levels, 0 to {top:.1} ft AGL (N-S + towards north, E-W + towards east)",
        table.points.len()
    );
    let Some(into) = &a.into else {
        std::io::stdout()
            .lock()
            .write_all(wind_table_csv(&table.points).as_bytes())?;
        return Ok(());
    };
    let output = a.output.as_ref().context("--into needs -o OUTPUT.xlsx")?;
    let mut deck = read_deck(into)
        .with_context(|| format!("cannot read {}", into.display()))?
        .deck;
    deck.wind.profile = table.points;
    if deck.wind.component == WindComponent::None {
        deck.wind.component = WindComponent::Both;
        eprintln!("the wind selector was none: set to both (in-plane and cross-plane runs)");
    }
    super::deck_file::write(
        output,
        format.unwrap_or(Format::Xlsx),
        &[into, a.file.as_deref().unwrap_or(into)],
        &deck,
    )?;
    eprintln!("wrote {} with the wind table", output.display());
    Ok(())
}

/// The power-law table of `--power-law`.
fn power_law(a: &WindArgs) -> Result<WindTable> {
    let (Some(speed), Some(from_deg)) = (a.speed, a.from_deg) else {
        bail!("--power-law needs --speed and --from-deg");
    };
    let unit = a.speed_unit.unwrap_or(SpeedUnit::Mph);
    if !(speed.is_finite() && speed >= 0.0) {
        bail!("--speed must be a non-negative number, got {speed}");
    }
    // Nothing non-finite leaves a converter, and no wind faster than any real one.
    let fastest = skyaero::convert::MAX_WIND_MPS * SpeedUnit::Mps.to_fps();
    if speed * unit.to_fps() > fastest {
        bail!(
            "--speed {speed} is {:.0} ft/s, faster than any real wind ({} m/s): check the \
             number and --speed-unit",
            speed * unit.to_fps(),
            skyaero::convert::MAX_WIND_MPS
        );
    }
    if !from_deg.is_finite() || !a.top_ft.is_finite() {
        bail!(
            "--from-deg and --top-ft must be finite numbers, got {from_deg} and {}",
            a.top_ft
        );
    }
    if !(a.reference_height_ft > 0.0 && a.top_ft >= a.reference_height_ft) {
        bail!(
            "--reference-height-ft must be positive and no higher than --top-ft ({} ft), got {}",
            a.top_ft,
            a.reference_height_ft
        );
    }
    let profile = PowerLawProfile {
        reference_speed_fps: speed * unit.to_fps(),
        reference_height_ft: a.reference_height_ft,
        from_deg,
        top_ft: a.top_ft,
    };
    Ok(WindTable {
        points: profile.table(20),
        warnings: Vec::new(),
    })
}

//! The `--map FILE` outputs shared by `run`, `dispersion` and `angles`: declared in the output
//! plan, refused without a launch-site longitude, staged in the command's output set.

use anyhow::{Context, Result};
use skyaero::map::{MapError, MapFormat};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The `--map` option's help, shared by the commands.
pub const HELP: &str = "Also write a map: FILE.kml (Google Earth) or FILE.geojson (QGIS, web \
maps); repeat the option for both. Needs the launch site's longitude (the Input sheet's \
\"Geodetic Longitude\" cell, or site.longitude_deg in a deck file)";

/// Declare every map in the plan: `.kml` or `.geojson`, results a re-run may replace.
pub fn plan(plan: &mut OutputPlan, maps: &[PathBuf]) -> Result<()> {
    for m in maps {
        plan.file(m, Kind::Result, &[Format::Kml, Format::GeoJson])?;
    }
    Ok(())
}

/// Refuse map outputs for a deck without a longitude, naming the cell to fill.
pub fn need_site(maps: &[PathBuf], deck: &skyaero::Deck, input: &Path) -> Result<()> {
    if maps.is_empty() {
        return Ok(());
    }
    skyaero::geodesy::site_of(deck).with_context(|| {
        format!(
            "cannot write the map {} for {}",
            maps[0].display(),
            input.display()
        )
    })?;
    Ok(())
}

/// Stage one map in `set`, written by `write` in the format its extension names.
pub fn stage(
    set: &mut OutputSet,
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>, MapFormat) -> Result<(), MapError>,
) -> Result<()> {
    let format = MapFormat::of(path)
        .with_context(|| format!("{}: a map is written as .kml or .geojson", path.display()))?;
    let cannot = || format!("cannot write {}", path.display());
    set.stage_with(path, |temp| {
        let file = File::create(temp).with_context(cannot)?;
        let mut w = BufWriter::new(file);
        write(&mut w, format).with_context(cannot)?;
        w.flush().with_context(cannot)?;
        w.get_ref().sync_all().with_context(cannot)?;
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(())
}

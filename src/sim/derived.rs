//! The workbook's computed (white) cells and their cross-check against the values a workbook
//! carries (model §12: "computed (white) cells that a workbook carries are cross-checked").

use super::flight::Derived;
use super::model::Model;
use crate::deck::{Deck, Provenance, Warning, WarningCode};
use crate::physics::inertia::simulation_launcher_length_ft;

/// The white cells of a prepared run.
pub fn derive(model: &Model, simulation_launcher_length_ft: f64) -> Derived {
    Derived {
        sea_level_temperature_r: model.atmosphere.sea_level_temperature_r(),
        tropopause_altitude_ft: model.atmosphere.tropopause_altitude_ft(),
        tropopause_temperature_r: model.atmosphere.tropopause_temperature_r(),
        tropopause_pressure_psf: model.atmosphere.tropopause_pressure_psf(),
        sea_level_density_slug_ft3: model.atmosphere.sea_level_density_slug_ft3(),
        launch_site_g_fps2: model.gravity.sea_level_fps2,
        launch_site_earth_radius_ft: model.gravity.earth_radius_ft,
        pitch_yaw_wavenumber_rad_per_ft: model.wavenumber_rad_per_ft,
        simulation_launcher_length_ft,
    }
}

/// The simulation launcher length flown (model §8), the one rule: a given value, the
/// workbook's cached value in VBA-compatible mode, or the exact Φ(λL)/λ.
pub fn launcher_length(deck: &Deck, vba: bool) -> f64 {
    let carried = deck.initial.workbook_launcher_length_ft;
    match (deck.initial.simulation_launcher_length_ft, carried) {
        (Some(given), _) => given,
        (None, Some(c)) if vba && c.is_finite() && c >= 0.0 => c,
        _ => simulation_launcher_length_ft(
            deck.initial.physical_launcher_length_ft,
            deck.wavenumber_rad_per_ft(),
        ),
    }
}

/// Every computed cell a workbook carries, with its `Provenance::cached` key: the white cells of
/// [`Derived::entries`] and the chutes' S = πD²/4 (model §6, §12). The one list of them.
pub fn computed_cells<'d>(
    deck: &Deck,
    d: &'d Derived,
) -> impl Iterator<Item = (&'static str, f64)> + 'd {
    let c = &deck.chutes;
    let chutes = [
        ("main_chute_sref_ft2", c.main.area_ft2()),
        ("drogue_chute_sref_ft2", c.drogue.area_ft2()),
        ("pre_ignition_chute_sref_ft2", c.pre_ignition.area_ft2()),
    ];
    d.entries().into_iter().chain(chutes)
}

/// One warning per carried computed cell (the white cells, and the chutes' S = πD²/4, which
/// SKYAERO would fly if a user typed over it) that differs from ours by more than 1e-6
/// relative (cached cells hold full doubles), naming the cell, theirs and ours.
pub fn cached_differences(deck: &Deck, provenance: &Provenance, d: &Derived) -> Vec<Warning> {
    computed_cells(deck, d)
        .filter_map(|(key, value)| {
            let theirs = *provenance.cached.get(key)?;
            let scale = value.abs().max(theirs.abs()).max(1e-12);
            ((theirs - value).abs() / scale > 1e-6).then(|| {
                Warning::at(
                    WarningCode::CarriedCellDiffers,
                    vec![provenance.cell_of(&format!("cached.{key}"))],
                    format!(
                        "{}: the workbook carries {theirs} but skyaero computes {value} ({key})",
                        provenance.cached_origin(key)
                    ),
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;
    use crate::deck::EventMode;
    use crate::sim::Prepared;

    fn derived_constants(deck: &Deck) -> Derived {
        *Prepared::unvalidated(deck.clone(), Default::default()).derived()
    }

    #[test]
    fn the_manual_white_cells() {
        // ✔ model §3, §4, §8.
        let d = derived_constants(&manual_single_stage());
        let r = |x: f64, k: f64| (x * k).round() / k;
        assert_eq!(r(d.sea_level_temperature_r, 1e4), 566.4386);
        assert_eq!(r(d.tropopause_altitude_ft, 1e3), 39_190.868);
        assert_eq!(r(d.tropopause_temperature_r, 1e4), 426.6762);
        assert_eq!(r(d.tropopause_pressure_psf, 1e4), 477.0892);
        assert_eq!(r(d.sea_level_density_slug_ft3, 1e4), 0.0022);
        assert_eq!(r(d.launch_site_g_fps2, 1e4), 32.1392);
        assert_eq!(r(d.pitch_yaw_wavenumber_rad_per_ft, 1e4), 0.0180);
    }

    #[test]
    fn carried_cells_that_differ_are_reported() {
        let deck = manual_single_stage();
        let mut p = Provenance::default();
        // The manual's printed radius and fitted launcher length (model §3, §8).
        p.cached
            .insert("launch_site_earth_radius_ft".into(), 20_902_678.394);
        p.cached
            .insert("simulation_launcher_length_ft".into(), 23.5362);
        p.cached.insert("tropopause_altitude_ft".into(), 39_190.868);
        // A Sref typed over the formula: SKYAERO would fly it, skyaero flies πD²/4: say so.
        p.cached.insert("main_chute_sref_ft2".into(), 70.0);
        p.origins.insert(
            "cached.launch_site_earth_radius_ft".into(),
            "Input!C20 (Launch Site Earth radius)".into(),
        );
        let w: Vec<String> = cached_differences(&deck, &p, &derived_constants(&deck))
            .into_iter()
            .map(|w| w.message)
            .collect();
        assert_eq!(w.len(), 3, "{w:?}");
        assert!(
            w.iter()
                .any(|x| x.contains("main_chute_sref_ft2") && x.contains("70")),
            "{w:?}"
        );
        assert!(
            w[0].contains("Input!C20") && w[0].contains("20902678.394"),
            "{w:?}"
        );
    }

    #[test]
    fn vba_mode_flies_the_carried_launcher_length() {
        let mut deck = manual_single_stage();
        deck.initial.workbook_launcher_length_ft = Some(23.5362);
        assert!((derived_constants(&deck).simulation_launcher_length_ft - 23.5362).abs() > 0.05);
        deck.options.event_mode = EventMode::VbaCompatible;
        assert_eq!(
            derived_constants(&deck).simulation_launcher_length_ft,
            23.5362
        );
    }
}

//! The tabulated troposphere (the dispersion fast path) against the exact layer formulas.

use super::*;

#[test]
fn the_tabulated_troposphere_is_within_1e12_of_the_exact_one() {
    for (temperature_f, site_ft) in [(100.0, 1898.0), (-40.0, 0.0), (120.0, 6000.0)] {
        let site = AtmosphereSite {
            launch_temperature_f: temperature_f,
            site_altitude_ft: site_ft,
            latitude_deg: 34.0,
        };
        for model in [AtmosphereModel::Extended, AtmosphereModel::TwoLayer] {
            let exact = Atmosphere::new(model, site);
            let mut fast = exact.clone();
            fast.tabulate_troposphere();
            assert!(fast.is_tabulated());
            for k in 0..20_000 {
                let h = -1_500.0 + k as f64 * 5.0;
                let (a, b) = (exact.at(h), fast.at(h));
                let rel = |x: f64, y: f64| ((x - y) / x).abs();
                assert!(rel(a.pressure_psf, b.pressure_psf) < 1e-12, "{h}");
                assert!(rel(a.density_slug_ft3, b.density_slug_ft3) < 1e-12, "{h}");
                assert_eq!(a.temperature_r, b.temperature_r);
                assert!(
                    rel(a.speed_of_sound_fps, b.speed_of_sound_fps) < 1e-13,
                    "{h}"
                );
            }
            // Above the tropopause nothing changes.
            assert_eq!(exact.at(60_000.0), fast.at(60_000.0));
        }
    }
    // US76's own troposphere has another exponent: left exact.
    let us = Atmosphere::new(
        AtmosphereModel::Us76,
        AtmosphereSite {
            launch_temperature_f: 59.0,
            site_altitude_ft: 0.0,
            latitude_deg: 45.0,
        },
    );
    let mut tabulated = us.clone();
    tabulated.tabulate_troposphere();
    assert_eq!(tabulated.at(10_000.0), us.at(10_000.0));
}

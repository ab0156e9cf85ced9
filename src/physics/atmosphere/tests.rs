//! Tests of the atmosphere against the model document's check values and the US76 tables.

use super::*;

const KG_M3_PER_SLUG_FT3: f64 = N_PER_LBF / M_PER_FT / (M_PER_FT * M_PER_FT * M_PER_FT);

/// The manual's site (model §4 ✔ values): 100 °F, 1898 ft, 34°.
const MANUAL_SITE: AtmosphereSite = AtmosphereSite {
    launch_temperature_f: 100.0,
    site_altitude_ft: 1898.0,
    latitude_deg: 34.0,
};

fn atmosphere(model: AtmosphereModel) -> Atmosphere {
    Atmosphere::new(model, MANUAL_SITE)
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn geometric_ft_of_geopotential_km(km: f64) -> f64 {
    geometric_from_geopotential_ft(km_to_ft(km))
}

/// US76 state in SI: (K, Pa, kg/m³, m/s).
fn si(state: AirState) -> (f64, f64, f64, f64) {
    (
        state.temperature_r / RANKINE_PER_KELVIN,
        state.pressure_psf * PA_PER_PSF,
        state.density_slug_ft3 * KG_M3_PER_SLUG_FT3,
        state.speed_of_sound_fps * M_PER_FT,
    )
}

fn all_models() -> [Atmosphere; 3] {
    [
        atmosphere(AtmosphereModel::Extended),
        atmosphere(AtmosphereModel::TwoLayer),
        atmosphere(AtmosphereModel::Us76),
    ]
}

#[test]
fn white_cells_reproduce_the_manual_check_values() {
    for atm in all_models() {
        assert!((atm.sea_level_temperature_r() - 566.4386).abs() < 5e-5);
        assert!((atm.tropopause_altitude_ft() - 39_190.868).abs() < 5e-4);
        assert!((atm.tropopause_temperature_r() - 426.6762).abs() < 5e-5);
        assert!((atm.tropopause_pressure_psf() - 477.0892).abs() < 5e-5);
        assert!((atm.sea_level_density_slug_ft3() - 0.0022).abs() < 5e-5);
    }
}

#[test]
fn default_model_is_extended() {
    assert_eq!(AtmosphereModel::default(), AtmosphereModel::Extended);
    assert_eq!(
        atmosphere(AtmosphereModel::default()).model(),
        AtmosphereModel::Extended
    );
}

#[test]
fn two_layer_follows_the_model_formulas() {
    let atm = atmosphere(AtmosphereModel::TwoLayer);
    let (t0, h_t) = (atm.sea_level_temperature_r(), atm.tropopause_altitude_ft());
    let (t_t, p_t) = (
        atm.tropopause_temperature_r(),
        atm.tropopause_pressure_psf(),
    );
    let (g, r, alpha) = (
        STANDARD_GRAVITY_FPS2,
        GAS_CONSTANT_FT_LBF_PER_SLUG_R,
        LAPSE_RATE_R_PER_FT,
    );
    for h in [-1400.0, 0.0, 1898.0, 10_000.0, 39_000.0] {
        let s = atm.at(h);
        let t = t0 + alpha * h;
        assert!(relative(s.temperature_r, t) < 1e-14);
        assert!(
            relative(
                s.pressure_psf,
                SEA_LEVEL_PRESSURE_PSF * (t / t0).powf(-g / (r * alpha))
            ) < 1e-13
        );
        assert!(relative(s.density_slug_ft3, s.pressure_psf / (r * t)) < 1e-14);
        assert!(relative(s.speed_of_sound_fps, (HEAT_CAPACITY_RATIO * r * t).sqrt()) < 1e-14);
    }
    for h in [40_000.0, 65_000.0, 100_000.0, 400_000.0, 2.0e6] {
        let s = atm.at(h);
        assert_eq!(s.temperature_r, t_t);
        assert!(relative(s.pressure_psf, p_t * (-(h - h_t) * g / (r * t_t)).exp()) < 1e-12);
    }
    assert!(
        relative(
            atm.at(0.0).density_slug_ft3,
            atm.sea_level_density_slug_ft3()
        ) < 1e-15
    );
}

#[test]
fn extended_equals_two_layer_exactly_below_the_junction() {
    let (ext, two) = (
        atmosphere(AtmosphereModel::Extended),
        atmosphere(AtmosphereModel::TwoLayer),
    );
    let junction_ft = geometric_ft_of_geopotential_km(20.0);
    assert!((junction_ft - 65_823.9).abs() < 0.05);
    let mut h = -1400.0;
    while h < junction_ft {
        assert_eq!(ext.at(h), two.at(h));
        h += 37.0;
    }
    assert_eq!(ext.at(junction_ft - 1e-6), two.at(junction_ft - 1e-6));
    assert_ne!(ext.at(100_000.0), two.at(100_000.0));
}

#[test]
fn us76_ignores_the_site_and_differs_from_extended_in_the_troposphere() {
    let other = AtmosphereSite {
        launch_temperature_f: -20.0,
        site_altitude_ft: 5000.0,
        latitude_deg: 70.0,
    };
    let (a, b) = (
        atmosphere(AtmosphereModel::Us76),
        Atmosphere::new(AtmosphereModel::Us76, other),
    );
    let ext = atmosphere(AtmosphereModel::Extended);
    for h in [0.0, 5000.0, 30_000.0, 200_000.0, 1.0e6] {
        assert_eq!(a.at(h), b.at(h));
    }
    for h in [0.0, 5000.0, 20_000.0] {
        assert!(relative(ext.at(h).temperature_r, a.at(h).temperature_r) > 0.05);
        assert!(relative(ext.at(h).density_slug_ft3, a.at(h).density_slug_ft3) > 0.01);
    }
}

#[test]
fn us76_matches_the_standard_at_its_layer_bases() {
    let atm = atmosphere(AtmosphereModel::Us76);
    // geopotential km, K, Pa, kg/m³ (U.S. Standard Atmosphere 1976)
    let bases = [
        (0.0, 288.15, 101_325.0, 1.2250),
        (11.0, 216.65, 22_632.06, 0.363_92),
        (20.0, 216.65, 5_474.889, 0.088_035),
        (32.0, 228.65, 868.018_7, 0.013_225),
        (47.0, 270.65, 110.906_3, 0.001_427_5),
        (51.0, 270.65, 66.938_87, 8.616_0e-4),
        (71.0, 214.65, 3.956_420, 6.421_1e-5),
    ];
    for (km, t, p, rho) in bases {
        let (tk, pa, kg_m3, _) = si(atm.at(geometric_ft_of_geopotential_km(km)));
        assert!(relative(tk, t) < 1e-9, "T at {km} km: {tk}");
        assert!(relative(pa, p) < 2e-6, "p at {km} km: {pa}");
        assert!(relative(kg_m3, rho) < 1e-4, "rho at {km} km: {kg_m3}");
    }
    let (_, _, _, a0) = si(atm.at(0.0));
    assert!((a0 - 340.294).abs() < 1e-3);
    let (_, _, _, a11) = si(atm.at(geometric_ft_of_geopotential_km(11.0)));
    assert!((a11 - 295.070).abs() < 1e-3);
}

#[test]
fn us76_matches_published_geometric_densities_below_86_km() {
    let atm = atmosphere(AtmosphereModel::Us76);
    let table = [
        (25.0, 4.008e-2),
        (30.0, 1.841e-2),
        (40.0, 3.996e-3),
        (50.0, 1.027e-3),
        (60.0, 3.097e-4),
        (70.0, 8.283e-5),
        (80.0, 1.846e-5),
    ];
    for (km, rho) in table {
        let (_, _, kg_m3, _) = si(atm.at(km_to_ft(km)));
        assert!(relative(kg_m3, rho) < 1e-3, "rho at {km} km: {kg_m3}");
    }
    let (t80, ..) = si(atm.at(km_to_ft(80.0)));
    assert!((t80 - 198.639).abs() < 1e-3);
}

#[test]
fn us76_matches_the_standard_at_and_above_86_km() {
    let atm = atmosphere(AtmosphereModel::Us76);
    // geometric km, K, Pa, kg/m³
    let knots = [
        (86.0, 186.87, 0.373_38, 6.958e-6),
        (100.0, 195.08, 0.032_011, 5.604e-7),
        (150.0, 634.39, 4.5422e-4, 2.076e-9),
        (200.0, 854.56, 8.4736e-5, 2.541e-10),
        (300.0, 976.01, 8.7704e-6, 1.916e-11),
        (500.0, 999.24, 3.0236e-7, 5.215e-13),
        (1000.0, 1000.0, 7.5138e-9, 3.561e-15),
    ];
    for (km, t, p, rho) in knots {
        let (tk, pa, kg_m3, _) = si(atm.at(km_to_ft(km)));
        assert!((tk - t).abs() < 5e-3, "T at {km} km: {tk}");
        assert!(relative(pa, p) < 1e-4, "p at {km} km: {pa}");
        assert!(relative(kg_m3, rho) < 1e-3, "rho at {km} km: {kg_m3}");
    }
    for (km, t) in [
        (110.0, 240.0),
        (120.0, 360.0),
        (130.0, 469.27),
        (400.0, 995.83),
    ] {
        let (tk, ..) = si(atm.at(km_to_ft(km)));
        assert!((tk - t).abs() < 5e-3, "T at {km} km: {tk}");
    }
}

#[test]
fn us76_interpolates_within_half_a_percent_between_knots() {
    let atm = atmosphere(AtmosphereModel::Us76);
    // published values at altitudes that are not knots of the table
    let pressures = [
        (90.0, 0.183_59),
        (95.0, 7.5966e-2),
        (110.0, 7.1042e-3),
        (120.0, 2.5382e-3),
        (130.0, 1.2505e-3),
    ];
    for (km, p) in pressures {
        let (_, pa, ..) = si(atm.at(km_to_ft(km)));
        assert!(relative(pa, p) < 5e-3, "p at {km} km: {pa}");
    }
    let densities = [
        (90.0, 3.416e-6),
        (95.0, 1.393e-6),
        (110.0, 9.708e-8),
        (120.0, 2.222e-8),
        (130.0, 8.152e-9),
        (140.0, 3.831e-9),
        (250.0, 6.073e-11),
        (350.0, 7.014e-12),
        (450.0, 1.184e-12),
        (550.0, 2.384e-13),
        (650.0, 5.712e-14),
        (750.0, 1.788e-14),
        (850.0, 7.824e-15),
        (950.0, 4.453e-15),
    ];
    for (km, rho) in densities {
        let (_, _, kg_m3, _) = si(atm.at(km_to_ft(km)));
        assert!(relative(kg_m3, rho) < 5e-3, "rho at {km} km: {kg_m3}");
    }
}

/// Geometric altitudes (ft) where one formula hands over to the next, with the relative jump
/// allowed in p, ρ and T there.
fn junctions(atm: &Atmosphere) -> Vec<(f64, f64)> {
    let exact = 1e-9;
    let first_layer = match atm.model() {
        AtmosphereModel::TwoLayer => return vec![(atm.tropopause_altitude_ft(), exact)],
        AtmosphereModel::Extended => US76_JUNCTION_LAYER,
        AtmosphereModel::Us76 => 1,
    };
    let mut list: Vec<(f64, f64)> = US76_LAYERS[first_layer..]
        .iter()
        .map(|&(km, _)| (geometric_ft_of_geopotential_km(km), exact))
        .collect();
    if atm.model() == AtmosphereModel::Extended {
        list.push((atm.tropopause_altitude_ft(), exact));
    }
    list.push((UPPER_BASE_FT, 1e-6));
    for km in [80.0, 83.0, Z_ELLIPSE_START_KM, Z_EXPONENTIAL_START_KM] {
        list.push((km_to_ft(km), exact));
    }
    // the standard's rounded ellipse constants leave a 0.27 mK step at 110 km
    list.push((km_to_ft(Z_LINEAR_START_KM), 2e-6));
    for knot in &UPPER_TABLE[1..] {
        list.push((km_to_ft(knot.altitude_km), exact));
    }
    list
}

#[test]
fn pressure_density_and_temperature_are_continuous_at_every_junction() {
    for atm in all_models() {
        for (h, tolerance) in junctions(&atm) {
            let (below, above) = (atm.at(h - 1e-6), atm.at(h + 1e-6));
            let model = atm.model();
            assert!(
                relative(above.pressure_psf, below.pressure_psf) < tolerance,
                "{model:?} p at {h} ft"
            );
            assert!(
                relative(above.density_slug_ft3, below.density_slug_ft3) < tolerance,
                "{model:?} rho at {h} ft"
            );
            assert!(
                relative(above.temperature_r, below.temperature_r) < tolerance,
                "{model:?} T at {h} ft"
            );
        }
    }
}

#[test]
fn table_hand_over_at_86_km_is_continuous_to_one_part_per_million() {
    for atm in [
        atmosphere(AtmosphereModel::Extended),
        atmosphere(AtmosphereModel::Us76),
    ] {
        let (below, above) = (
            atm.layered_state(UPPER_BASE_FT),
            atm.upper_state(UPPER_BASE_FT),
        );
        assert!(relative(above.pressure_psf, below.pressure_psf) < 1e-12);
        assert!(relative(above.density_slug_ft3, below.density_slug_ft3) < 1e-12);
        assert!(relative(above.temperature_r, below.temperature_r) < 1e-6);
        // the standard's sound speed uses molecular-scale temperature below 86 km
        assert!(relative(above.speed_of_sound_fps, below.speed_of_sound_fps) < 3e-4);
    }
}

#[test]
fn extended_carries_the_tropopause_temperature_offset_upward() {
    let (ext, us76) = (
        atmosphere(AtmosphereModel::Extended),
        atmosphere(AtmosphereModel::Us76),
    );
    let offset = ext.tropopause_temperature_r() - 216.65 * RANKINE_PER_KELVIN;
    for km in [
        20.1, 25.0, 40.0, 50.0, 60.0, 75.0, 82.0, 85.9, 86.0, 95.0, 115.0, 200.0, 1000.0, 3000.0,
    ] {
        let h = km_to_ft(km);
        let d = ext.at(h).temperature_r - us76.at(h).temperature_r;
        assert!((d - offset).abs() < 1e-9, "offset at {km} km: {d}");
    }
}

#[test]
fn pressure_and_density_decrease_monotonically_to_beyond_1000_km() {
    for atm in all_models() {
        let mut previous = atm.at(-1400.0);
        let mut h = -1400.0;
        while h < km_to_ft(3000.0) {
            h += if h < km_to_ft(150.0) { 50.0 } else { 1000.0 };
            let s = atm.at(h);
            assert!(
                s.pressure_psf < previous.pressure_psf,
                "{:?} p at {h} ft",
                atm.model()
            );
            assert!(
                s.density_slug_ft3 < previous.density_slug_ft3,
                "{:?} rho at {h} ft",
                atm.model()
            );
            previous = s;
        }
    }
}

#[test]
fn values_stay_finite_and_positive_far_above_1000_km() {
    for atm in all_models() {
        // the pure two-layer stratosphere (scale height 22,757 ft) underflows above ~6000 km
        let top_km = if atm.model() == AtmosphereModel::TwoLayer {
            3000.0
        } else {
            50_000.0
        };
        let altitudes_km = [
            86.0, 500.0, 999.9, 1000.0, 1000.1, 2000.0, 3000.0, 10_000.0, 50_000.0,
        ];
        for km in altitudes_km.into_iter().filter(|&km| km <= top_km) {
            let s = atm.at(km_to_ft(km));
            for v in [
                s.temperature_r,
                s.pressure_psf,
                s.density_slug_ft3,
                s.speed_of_sound_fps,
            ] {
                assert!(
                    v.is_finite() && v > 0.0,
                    "{:?} at {km} km: {s:?}",
                    atm.model()
                );
            }
        }
        for h in [1e30, f64::MAX, f64::INFINITY] {
            let s = atm.at(h);
            assert!(s.temperature_r.is_finite() && s.temperature_r > 0.0);
            assert!(s.pressure_psf >= 0.0 && s.density_slug_ft3 >= 0.0);
            assert!(s.speed_of_sound_fps.is_finite());
        }
    }
}

#[test]
fn nan_in_gives_nan_out() {
    for atm in all_models() {
        let s = atm.at(f64::NAN);
        assert!(s.pressure_psf.is_nan() && s.density_slug_ft3.is_nan());
    }
}

#[test]
fn below_sea_level_the_troposphere_extrapolates() {
    for atm in all_models() {
        let (dead_sea, sea) = (atm.at(-1400.0), atm.at(0.0));
        assert!(dead_sea.temperature_r > sea.temperature_r);
        assert!(dead_sea.pressure_psf > sea.pressure_psf);
        assert!(dead_sea.density_slug_ft3 > sea.density_slug_ft3);
    }
}

#[test]
fn density_at_the_manual_site_decreases_with_altitude() {
    let atm = atmosphere(AtmosphereModel::Extended);
    let mut previous = atm.at(MANUAL_SITE.site_altitude_ft).density_slug_ft3;
    for step in 1..=1000 {
        let rho = atm
            .at(MANUAL_SITE.site_altitude_ft + 60.0 * step as f64)
            .density_slug_ft3;
        assert!(rho < previous);
        previous = rho;
    }
}

#[test]
fn the_corners_are_where_the_temperature_profile_bends_and_nowhere_else() {
    // Found independently: the second difference of a²(h) = γ·R·T on a 10 ft grid up to 86 km
    // is near zero (the geopotential layers curve by ~1e-8 °R per cell in geometric altitude)
    // except in the two cells around a corner, where it is γ·R times the lapse change times the
    // cell (≥ 1e-3 °R). (Between 80 and 86 km the reported kinetic temperature also follows the
    // standard's tabulated molecular-weight ratio, but the speed of sound uses the molecular
    // temperature, which is linear there.)
    let step = 10.0;
    for atm in all_models() {
        let corners = atm.corner_altitudes_ft();
        assert!(corners.windows(2).all(|w| w[0] < w[1]), "{corners:?}");
        let t = |h: f64| atm.at(h).speed_of_sound_fps.powi(2);
        let mut found: Vec<f64> = Vec::new();
        let mut h = step;
        while h < UPPER_BASE_FT - step {
            let bend = (t(h + step) - 2.0 * t(h) + t(h - step)).abs();
            if bend > 1e-2 && found.last().is_none_or(|&f| h - f > 3.0 * step) {
                found.push(h);
            }
            h += step;
        }
        let below: Vec<f64> = corners
            .iter()
            .copied()
            .filter(|&c| c < UPPER_BASE_FT - step)
            .collect();
        found.truncate(12);
        assert_eq!(
            found.len(),
            below.len(),
            "{:?}: {found:?} vs {below:?}",
            atm.model()
        );
        for (f, c) in found.iter().zip(&below) {
            assert!((f - c).abs() <= 2.0 * step, "{:?}: {f} vs {c}", atm.model());
        }
        if atm.model() != AtmosphereModel::TwoLayer {
            // Where the standard's upper atmosphere takes over.
            assert_eq!(corners.last(), Some(&UPPER_BASE_FT));
        }
    }
    // The two-layer model bends once, at the tropopause (✔ 39,190.868 ft at 34°, model §4).
    let two = atmosphere(AtmosphereModel::TwoLayer);
    assert!((two.corner_altitudes_ft()[0] - 39_190.868).abs() < 1e-3);
}

//! The manual's example rocket (User's Manual §2, Figures 2–12) as a deck: the template is
//! pre-filled with it and the tests fly it. Values the manual prints are used as printed; the
//! M1939 thrust curve is the ThrustCurve.org RASP file (AeroTech_M1939W.eng, N converted to lbf,
//! (0, 0) prepended as RASP readers do), and the drag curve is RocketPy's Calisto power-on curve
//! (decimated) with an assumed constant base pressure coefficient of 0.15, because the manual does
//! not print its drag table.

use super::*;

/// AeroTech M1939W, time from ignition (s) and sea-level thrust (lbf).
const M1939_LBF: [(f64, f64); 27] = [
    (0.0, 0.0),
    (0.134, 428.3026),
    (0.406, 454.3737),
    (0.679, 471.1771),
    (0.952, 485.1573),
    (1.225, 494.1775),
    (1.498, 499.0071),
    (1.77, 501.0189),
    (2.042, 501.2972),
    (2.315, 500.3440),
    (2.587, 497.2129),
    (2.86, 486.6493),
    (3.133, 460.1871),
    (3.405, 430.7874),
    (3.677, 405.9294),
    (3.95, 372.8432),
    (4.223, 336.6973),
    (4.496, 301.1208),
    (4.769, 272.7070),
    (5.041, 247.7687),
    (5.313, 217.2796),
    (5.585, 150.6789),
    (5.858, 99.8096),
    (6.131, 34.9252),
    (6.404, 9.2976),
    (6.677, 1.2983),
    (6.95, 0.0),
];

/// Calisto power-on Cd vs Mach (RocketPy), decimated.
const CALISTO_CD: [(f64, f64); 20] = [
    (0.01, 0.3339),
    (0.1, 0.4019),
    (0.2, 0.3882),
    (0.3, 0.3815),
    (0.4, 0.3795),
    (0.5, 0.3812),
    (0.6, 0.3895),
    (0.7, 0.4060),
    (0.8, 0.4011),
    (0.85, 0.4290),
    (0.9, 0.4570),
    (0.95, 0.5267),
    (1.0, 0.6274),
    (1.05, 0.7282),
    (1.1, 0.7123),
    (1.2, 0.6837),
    (1.3, 0.6557),
    (1.5, 0.5991),
    (1.75, 0.5473),
    (2.0, 0.5119),
];

/// Nozzle exit area that reproduces the manual's 84.7183 → 120.0593 lbf vacuum correction:
/// A_e = 35.341 lbf / 2116.229 lbf/ft² (model §5).
pub const MANUAL_NOZZLE_EXIT_AREA_FT2: f64 = 35.341 / 2116.229;

/// The manual's M1939 thrust table in lbf (sea level).
pub fn m1939_thrust() -> Vec<ThrustPoint> {
    M1939_LBF
        .iter()
        .map(|&(time_s, thrust_lbf)| ThrustPoint { time_s, thrust_lbf })
        .collect()
}

/// A drag table from (Mach, power-on Cd) pairs with one base pressure coefficient.
fn drag_table(points: &[(f64, f64)], cp_base: f64) -> Vec<DragPoint> {
    points
        .iter()
        .map(|&(mach, cd_power_on)| DragPoint {
            mach,
            cd_power_on,
            cp_base,
        })
        .collect()
}

/// Calisto drag table with Cp_base = 0.15.
pub fn calisto_drag() -> Vec<DragPoint> {
    drag_table(&CALISTO_CD, 0.15)
}

/// A phase table with the given (phase number, duration) pairs enabled and the rest FALSE.
pub fn phase_table(enabled: &[(u8, f64)]) -> Vec<PhaseSetting> {
    PhaseId::all()
        .map(|id| {
            let found = enabled.iter().find(|(n, _)| *n == id.0);
            PhaseSetting {
                enabled: found.is_some(),
                duration_s: found.map_or(0.0, |(_, d)| *d),
            }
        })
        .collect()
}

/// The manual's single-stage rocket: 100 °F, 1898 ft, 34° N, QE 85°, 12 ft rail, 350 ft yaw
/// wavelength, W_p/W_s/W_PL = 10/41/10 lb, M1939 motor, drogue and main chutes from the schedule.
pub fn manual_single_stage() -> Deck {
    Deck {
        title: "SKYAERO manual example: single stage, AeroTech M1939, drogue and main".into(),
        site: Site {
            launch_temperature_f: 100.0,
            latitude_deg: 34.0,
            longitude_deg: None,
        },
        initial: InitialConditions {
            altitude_ft: 1898.0,
            range_ft: 0.0,
            vx_fps: 0.0,
            vz_fps: 0.0,
            quadrant_elevation_deg: 85.0,
            physical_launcher_length_ft: 12.0,
            yaw_wavelength_ft: 350.0,
            impact_altitude_ft: 1898.0,
            azimuth_deg: 0.0,
            simulation_launcher_length_ft: None,
            workbook_launcher_length_ft: None,
        },
        phases: phase_table(&[(3, 0.0), (4, 6.95), (5, 23.4), (12, 135.0), (13, 9999.0)]),
        steps: TimeSteps::default(),
        chutes: Parachutes::default(),
        stages: vec![Stage {
            propellant_weight_lb: 10.0,
            structure_weight_lb: 41.0,
            payload_weight_lb: 10.0,
            motor_name: "AeroTech M1939".into(),
            thrust_is_vacuum: false,
            nozzle_exit_area_ft2: MANUAL_NOZZLE_EXIT_AREA_FT2,
            thrust: m1939_thrust(),
            drag: calisto_drag(),
            reference_area_ft2: std::f64::consts::PI * (5.0_f64 / 12.0).powi(2) / 4.0,
        }],
        wind: Wind::default(),
        options: Options::default(),
        acknowledged_warnings: vec![Acknowledgement {
            code: WarningCode::MotorMismatch,
            reason: "W_p = 10 lb is the User's Manual's own value (its Figure 9)".into(),
        }],
    }
}

/// Two stages: the manual's M1939 booster pushing a dart-like unpowered upper stage (its own
/// slender drag, no motor) that separates one second after burnout and coasts to impact.
pub fn two_stage_dart() -> Deck {
    let mut d = manual_single_stage();
    d.title = "Two stages: M1939 booster and an unpowered dart".into();
    d.phases = phase_table(&[(3, 0.0), (4, 6.95), (5, 1.0), (8, 9999.0)]);
    d.stages[0].structure_weight_lb = 30.0;
    d.stages[0].payload_weight_lb = 0.0;
    d.stages.push(Stage {
        propellant_weight_lb: 0.0,
        structure_weight_lb: 12.0,
        payload_weight_lb: 3.0,
        motor_name: "(dart: no motor)".into(),
        thrust_is_vacuum: false,
        nozzle_exit_area_ft2: 0.0,
        thrust: Vec::new(),
        drag: drag_table(
            &[
                (0.1, 0.30),
                (0.8, 0.30),
                (1.0, 0.45),
                (1.2, 0.42),
                (2.0, 0.32),
            ],
            0.0,
        ),
        reference_area_ft2: std::f64::consts::PI * (3.0_f64 / 12.0).powi(2) / 4.0,
    });
    d
}

/// Air launch from an aircraft at 15,000 ft MSL and 250 ft/s: one second of free fall, four
/// seconds on the pre-ignition chute, ignition on a 3-inch virtual launcher (manual §3.4), then
/// drogue at apogee and main at 1,500 ft above the ground (skyaero's dual-deploy triggers).
pub fn air_launch() -> Deck {
    let mut d = manual_single_stage();
    d.title = "Air launch with a pre-ignition chute (manual §3.4)".into();
    d.initial.altitude_ft = 15_000.0;
    d.initial.vx_fps = 250.0;
    d.initial.impact_altitude_ft = 2_000.0;
    d.initial.quadrant_elevation_deg = 80.0;
    d.initial.physical_launcher_length_ft = 0.25;
    d.phases = phase_table(&[
        (1, 1.0),
        (2, 4.0),
        (4, 6.95),
        (5, 9999.0),
        (12, 9999.0),
        (13, 9999.0),
    ]);
    d.chutes.drogue_trigger = DeployTrigger::Apogee;
    d.chutes.main_trigger = DeployTrigger::DescentAltitude {
        altitude_agl_ft: 1_500.0,
    };
    d
}

/// Rockoon: launched from a balloon at 60,000 ft MSL over the sea with a 3-inch rail (manual
/// §3.4); the extended atmosphere carries it above the two-layer model's validity.
pub fn rockoon() -> Deck {
    let mut d = manual_single_stage();
    d.title = "Rockoon: balloon launch at 60,000 ft with a 3-inch rail (manual §3.4)".into();
    d.site.launch_temperature_f = 59.0;
    d.initial.altitude_ft = 60_000.0;
    d.initial.impact_altitude_ft = 0.0;
    d.initial.quadrant_elevation_deg = 85.0;
    d.initial.physical_launcher_length_ft = 0.25;
    d.phases = phase_table(&[(1, 0.5), (4, 6.95), (5, 9999.0)]);
    d
}

/// Generic slender sounding-rocket drag, ASSUMED for the RX-450 sample (the thesis does not
/// publish its Missile DATCOM curve): Cd 0.24 subsonic, a transonic peak of 0.38, falling to
/// 0.18 at Mach 5; base pressure coefficient 0.1.
const SOUNDING_ROCKET_CD: [(f64, f64); 11] = [
    (0.0, 0.24),
    (0.6, 0.24),
    (0.9, 0.28),
    (1.1, 0.38),
    (1.3, 0.36),
    (1.6, 0.32),
    (2.0, 0.28),
    (2.5, 0.25),
    (3.0, 0.22),
    (4.0, 0.19),
    (5.0, 0.18),
];

/// The LAPAN RX-450 (from the thesis "Numerical analysis of the RX450 free-motion flight":
/// 1201 kg, 450 mm, 16 s burn at about 95 kN, Isp 240 s, about 90 km apogee). Propellant 95 kN·16 s/(240 s·g0) = 646 kg = 1423.7 lb; motor case 834 − 646 = 188 kg
/// and structure 186.5 kg give W_s = 825.6 lb; the remaining 180.5 kg (398 lb) is payload. The
/// thrust is given as vacuum thrust; the drag curve is assumed (`SOUNDING_ROCKET_CD`).
pub fn rx450() -> Deck {
    let n_to_lbf = 1.0 / 4.448_221_615_260_5;
    let f = 95_000.0 * n_to_lbf;
    let thrust = [(0.0, 0.0), (0.3, f), (15.7, f), (16.0, 0.0)];
    // Scale the plateau so the total impulse is exactly 95 kN × 16 s.
    let impulse: f64 = thrust
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    let scale = f * 16.0 / impulse;
    Deck {
        title: "LAPAN RX-450 sounding rocket; drag curve assumed".into(),
        site: Site {
            launch_temperature_f: 86.0,
            latitude_deg: -7.65,
            longitude_deg: None,
        },
        initial: InitialConditions {
            altitude_ft: 30.0,
            range_ft: 0.0,
            vx_fps: 0.0,
            vz_fps: 0.0,
            quadrant_elevation_deg: 80.0,
            physical_launcher_length_ft: 33.0,
            yaw_wavelength_ft: 1500.0,
            impact_altitude_ft: 0.0,
            azimuth_deg: 180.0,
            simulation_launcher_length_ft: None,
            workbook_launcher_length_ft: None,
        },
        phases: phase_table(&[(3, 0.0), (4, 16.0), (5, 9999.0)]),
        steps: TimeSteps::default(),
        chutes: Parachutes::default(),
        stages: vec![Stage {
            propellant_weight_lb: 646.0 / 0.453_592_37,
            structure_weight_lb: (186.5 + 188.0) / 0.453_592_37,
            payload_weight_lb: 180.5 / 0.453_592_37,
            motor_name: "RX-450 (95 kN, 16 s)".into(),
            thrust_is_vacuum: true,
            nozzle_exit_area_ft2: 1.0,
            thrust: thrust
                .iter()
                .map(|&(time_s, t)| ThrustPoint {
                    time_s,
                    thrust_lbf: t * scale,
                })
                .collect(),
            drag: drag_table(&SOUNDING_ROCKET_CD, 0.1),
            reference_area_ft2: std::f64::consts::PI * (0.45_f64 / 0.3048).powi(2) / 4.0,
        }],
        wind: Wind::default(),
        options: Options::default(),
        acknowledged_warnings: Vec::new(),
    }
}

/// A wind level as a range crew reports it: altitude AGL (ft), speed (mph) and the direction
/// it comes from (deg), as the N–S/E–W components (ft/s) of where the air moves to (model §9).
fn reported_wind(altitude_agl_ft: f64, speed_mph: f64, from_deg: f64) -> WindPoint {
    let speed_fps = speed_mph * 5280.0 / 3600.0;
    let (s, c) = from_deg.to_radians().sin_cos();
    micro(WindPoint {
        altitude_agl_ft,
        north_fps: -speed_fps * c,
        east_fps: -speed_fps * s,
    })
}

/// A wind row with its numbers rounded to 1e-6, as a workbook or a JSON deck would carry them
/// (so the sample decks round-trip through text exactly).
fn micro(p: WindPoint) -> WindPoint {
    let r = |v: f64| (v * 1e6).round() / 1e6;
    WindPoint {
        altitude_agl_ft: r(p.altitude_agl_ft),
        north_fps: r(p.north_fps),
        east_fps: r(p.east_fps),
    }
}

/// A measured-style profile: 10–12 mph at the surface from the west-south-west (tethered
/// balloon), veering and strengthening aloft (synoptic winds) to 45 mph at 15,000 ft.
const MEASURED_STYLE_WIND: [(f64, f64, f64); 10] = [
    (0.0, 10.0, 250.0),
    (33.0, 12.0, 255.0),
    (100.0, 13.0, 258.0),
    (300.0, 15.0, 262.0),
    (1000.0, 18.0, 268.0),
    (2000.0, 22.0, 275.0),
    (4000.0, 27.0, 285.0),
    (7000.0, 33.0, 292.0),
    (10000.0, 38.0, 298.0),
    (15000.0, 45.0, 300.0),
];

/// The manual rocket under a measured-style wind, both components flown.
pub fn manual_with_wind() -> Deck {
    let mut d = manual_single_stage();
    d.title = "Manual rocket under a measured-style wind (10-12 mph surface, shear aloft)".into();
    d.wind = Wind {
        component: WindComponent::Both,
        profile: MEASURED_STYLE_WIND
            .iter()
            .map(|&(h, v, from)| reported_wind(h, v, from))
            .collect(),
    };
    d
}

/// The two-stage dart launched off north (azimuth 65°) in a 1/7 power-law boundary layer,
/// 12 mph at 10 m from 200°, 1000 m thick (model §8), both components flown.
pub fn dart_off_north_with_wind() -> Deck {
    let mut d = two_stage_dart();
    d.title = "Two-stage dart launched at azimuth 65° in a 1/7 power-law wind".into();
    d.initial.azimuth_deg = 65.0;
    d.initial.quadrant_elevation_deg = 86.0;
    let layer = super::boundary_layer::PowerLawProfile {
        reference_speed_fps: 12.0 * 5280.0 / 3600.0,
        reference_height_ft: 10.0 / 0.3048,
        from_deg: 200.0,
        top_ft: 1000.0 / 0.3048,
    };
    d.wind = Wind {
        component: WindComponent::Both,
        profile: layer.table(12).into_iter().map(micro).collect(),
    };
    d
}

/// Every bundled sample: (file stem, deck).
pub fn samples() -> Vec<(&'static str, Deck)> {
    vec![
        ("manual-single-stage", manual_single_stage()),
        ("two-stage-dart", two_stage_dart()),
        ("air-launch", air_launch()),
        ("rockoon", rockoon()),
        ("rx450", rx450()),
        ("manual-wind", manual_with_wind()),
        ("dart-wind-off-north", dart_off_north_with_wind()),
    ]
}

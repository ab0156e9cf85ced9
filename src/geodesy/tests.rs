use super::*;

/// Lines of GeodTest.dat, Karney's published test set for geodesics on WGS-84
/// (GeographicLib, "Test data for geodesics"): lat1 lon1 azi1 lat2 lon2 azi2 s12 (deg, m), the
/// values copied as published (to more digits than an f64 holds), the later columns (a12, m12,
/// S12) left off.
#[allow(clippy::excessive_precision)]
const GEOD_TEST: [[f64; 7]; 6] = [
    [
        0.003311913742,
        0.0,
        90.001862369144,
        0.001762385472585824,
        32.846794581272844,
        90.003358355630087731,
        3656488.4472191,
    ],
    [
        35.602540598169,
        0.0,
        111.870427868602,
        -19.406200172031696834,
        78.995799629955596127,
        126.810557548058637274,
        10299779.6328425,
    ],
    [
        18.725775553796,
        0.0,
        98.927919777265,
        18.724785210853172866,
        0.006615636046166963,
        98.930043600815390181,
        706.2676803,
    ],
    [
        58.439477249568,
        0.0,
        120.188884190371,
        -45.257027614034848134,
        86.24008736666370817,
        139.971022015956878884,
        13935207.2561946,
    ],
    [
        23.287785477695,
        0.0,
        87.82760486416,
        20.452440593866921854,
        35.797365608165841143,
        101.554180235008647064,
        3703998.3106422,
    ],
    [
        47.900780879363,
        0.0,
        148.758779524609,
        47.899309788344023215,
        0.001327005894209747,
        148.759764131627358008,
        191.3088022,
    ],
];

#[test]
fn the_direct_problem_matches_the_published_geodesics() {
    for [lat1, lon1, azi1, lat2, lon2, _azi2, s12] in GEOD_TEST {
        let p = LaunchSite::new(lat1, lon1).direct(azi1, s12);
        // 1e-11° is about a micrometre on the ground.
        assert!((p.latitude_deg - lat2).abs() < 1e-11, "{p:?} vs {lat2}");
        assert!((p.longitude_deg - lon2).abs() < 1e-11, "{p:?} vs {lon2}");
    }
}

#[test]
fn the_inverse_problem_matches_the_published_geodesics() {
    for [lat1, lon1, azi1, lat2, lon2, _azi2, s12] in GEOD_TEST {
        let b = LaunchSite::new(lat1, lon1).bearing_to(GeoPoint {
            latitude_deg: lat2,
            longitude_deg: lon2,
        });
        assert!(
            (b.distance_ft * M_PER_FT - s12).abs() < 1e-6,
            "{} vs {s12}",
            b.distance_ft * M_PER_FT
        );
        assert!((b.azimuth_deg - azi1).abs() < 1e-9, "{b:?} vs {azi1}");
    }
}

#[test]
fn an_offset_placed_then_measured_back_comes_back_within_a_millimetre() {
    let mm_ft = 0.001 / M_PER_FT;
    let sites = [
        (34.0, -106.5),
        (-7.65, 110.4),
        (0.0, 0.0),
        (69.3, 16.0),
        (-45.0, 179.9),
    ];
    let offsets = [
        (10_000.0, 0.0),
        (0.0, -25_000.0),
        (-3_000.5, 4_000.25),
        (150_000.0, 90_000.0),
        (0.1, 0.1),
        (-60_000.0, -1.0),
    ];
    for (lat, lon) in sites {
        let site = LaunchSite::new(lat, lon);
        for (n, e) in offsets {
            let (n2, e2) = site.offset_of(site.place(n, e));
            assert!(
                (n2 - n).abs() < mm_ft && (e2 - e).abs() < mm_ft,
                "{lat},{lon}: {n},{e} -> {n2},{e2}"
            );
        }
    }
}

#[test]
fn north_moves_latitude_only_and_east_at_the_equator_moves_longitude_only() {
    let site = LaunchSite::new(0.0, 10.0);
    let north = site.place(1000.0 / M_PER_FT, 0.0);
    assert!(north.latitude_deg > 0.0 && (north.longitude_deg - 10.0).abs() < 1e-12);
    let east = site.place(0.0, 1000.0 / M_PER_FT);
    assert!(east.latitude_deg.abs() < 1e-12 && east.longitude_deg > 10.0);
    // On the equator a geodesic east is the equator: 1 km is 1000 / (a·π/180) degrees.
    let a: f64 = 6_378_137.0;
    let expected = (1000.0 / a).to_degrees();
    assert!((east.longitude_deg - 10.0 - expected).abs() < 1e-12);
}

#[test]
fn a_deck_without_a_longitude_names_the_cell_to_fill() {
    let deck = crate::deck::example::manual_single_stage();
    let e = site_of(&deck).unwrap_err().to_string();
    assert!(e.contains("C44") && e.contains("Geodetic Longitude"), "{e}");
    let mut deck = deck;
    deck.site.longitude_deg = Some(-106.5);
    assert_eq!(site_of(&deck).unwrap().at.longitude_deg, -106.5);
}

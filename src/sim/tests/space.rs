
#[test]
fn from_a_vertical_launcher_a_cross_wind_drifts_the_3d_flight_as_the_cross_plane_run() {
    // At QE 90° the trajectory plane is any vertical plane: SKYAERO's cross-plane run, which
    // flies the cross wind in the plane, is the 3-D flight turned a quarter turn. Without the
    // rotation the crossranges agree and the 3-D flight stays in its plane.
    let mut deck = example::manual_with_wind();
    deck.initial.quadrant_elevation_deg = 90.0;
    for p in &mut deck.wind.profile {
        p.north_fps = 0.0;
    }
    let planar = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
    let space = fly_3d_without_rotation(&deck);
    let (p, s) = (planar.impact().before_coriolis, space.impact().point);
    assert!(p.crossrange_ft.abs() > 1_000.0, "{p:?}");
    close(s.crossrange_ft, p.crossrange_ft, "crossrange");
    assert!(s.downrange_ft.abs() < 1e-6, "{s:?}");
    let cross = planar.cross().unwrap();
    close(space.primary().impact.time_s, cross.impact.time_s, "impact time");
    close(space.apogee().altitude_ft, cross.apogee.altitude_ft, "apogee");
}

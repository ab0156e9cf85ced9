fn main() {
    let mut deck = skyaero::deck::example::manual_single_stage();
    if std::env::args().any(|a| a == "--vba") {
        deck.options.event_mode = skyaero::deck::EventMode::VbaCompatible;
    }
    for w in [0.0, 0.25, 0.5, 1.0, 5.0] {
        deck.options.chute_fine_step_time_constants = w;
        let mut f = skyaero::run(&deck).unwrap();
        let t = std::time::Instant::now();
        for _ in 0..20 {
            f = skyaero::run(&deck).unwrap();
        }
        let imp = f.event("impact").unwrap();
        eprintln!(
            "window {w}: per run {:?} impact t={:.5} x={:.4} rows {}",
            t.elapsed() / 20,
            imp.time_s,
            imp.range_ft,
            f.rows.len()
        );
        if w == 0.5 {
            for e in &f.events {
                println!(
                    "{:<20} t={:9.4} h={:10.2} x={:9.2} v={:8.2} M={:.3} g={:7.2} q={:.1} ph={}",
                    e.event,
                    e.time_s,
                    e.altitude_ft,
                    e.range_ft,
                    e.velocity_fps,
                    e.mach,
                    e.flight_path_deg,
                    e.dynamic_pressure_psf,
                    e.phase
                );
            }
        }
    }
    deck.options.chute_fine_step_time_constants = 1e6;
    let f = skyaero::run(&deck).unwrap();
    let imp = f.event("impact").unwrap();
    eprintln!(
        "fine throughout: impact t={:.5} x={:.4}",
        imp.time_s, imp.range_ft
    );
}

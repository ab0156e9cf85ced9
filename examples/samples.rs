fn main() {
    for (name, deck) in skyaero::deck::example::samples() {
        match skyaero::run(&deck) {
            Ok(f) => {
                println!(
                    "== {name}: apogee {:.1} ft at {:.2} s, impact {:.1} ft at {:.2} s",
                    f.apogee.altitude_ft, f.apogee.time_s, f.impact.range_ft, f.impact.time_s
                );
                for e in &f.events {
                    println!(
                        "   {:<18} t={:8.3} h={:10.1} x={:9.1} v={:8.1} M={:.2} g={:6.1}",
                        e.event,
                        e.time_s,
                        e.altitude_ft,
                        e.range_ft,
                        e.velocity_fps,
                        e.mach,
                        e.flight_path_deg
                    );
                }
                for w in &f.warnings {
                    println!("   warning: {w}");
                }
            }
            Err(e) => println!("== {name}: ERROR {e}"),
        }
    }
}

//! Fly a SKYAERO workbook and write its output workbook: the one way through the library
//! (read, prepare, fly, write).
//!
//! `cargo run --example fly_workbook -- samples/manual-wind.xlsx /tmp/manual-wind.out.xlsx`

use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let input = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "samples/manual-single-stage.xlsx".into()),
    );
    let output = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("skyaero-example.skyaero.xlsx"));
    let read = skyaero::read_deck(&input)?;
    let run = read.prepare()?.fly(skyaero::Fidelity::Full)?;
    let apogee = run.apogee();
    let impact = run.impact();
    println!("{}: {}", input.display(), run.deck().title);
    println!(
        "  apogee {:.1} ft MSL at {:.2} s",
        apogee.altitude_ft, apogee.time_s
    );
    println!(
        "  predicted impact {:.1} ft north, {:.1} ft east of the launcher at {:.2} s",
        impact.point.north_ft, impact.point.east_ft, impact.predicted_time_s
    );
    for w in run.warnings() {
        println!("  warning [{}]: {}", w.code, w.message);
    }
    skyaero::write_output(&output, &[&input], &run)?;
    println!("  wrote {}", output.display());
    Ok(())
}

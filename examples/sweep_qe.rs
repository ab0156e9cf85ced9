//! Sweep the launcher's quadrant elevation: change a copy of the deck, prepare it and fly it.
//! Each setting is a pure function of its deck, so the sweep can run in any order.
//!
//! `cargo run --example sweep_qe`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = skyaero::example::manual_single_stage();
    println!("{:>6} {:>12} {:>14}", "QE deg", "apogee ft", "downrange ft");
    for qe in [90.0, 88.0, 86.0, 84.0, 82.0, 80.0] {
        let mut deck = base.clone();
        deck.initial.quadrant_elevation_deg = qe;
        let run = deck.prepare()?.fly(skyaero::Fidelity::Full)?;
        println!(
            "{qe:>6.1} {:>12.1} {:>14.1}",
            run.apogee().altitude_ft,
            run.impact().point.downrange_ft
        );
    }
    Ok(())
}

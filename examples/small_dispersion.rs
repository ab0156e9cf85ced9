//! A small Monte Carlo impact dispersion: the manual rocket with its QE, thrust and drag
//! uncertain, flown on the fast path, with the statistics the `dispersion` command prints.
//!
//! `cargo run --release --example small_dispersion`

use skyaero::dispersion::{Accumulator, Study, Uncertainties};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let uncertainties = Uncertainties::parse(
        r#"
        [[uncertainty]]
        parameter = "quadrant_elevation"
        sigma = 0.5

        [[uncertainty]]
        parameter = "thrust_scale"
        sigma = 0.02

        [[uncertainty]]
        parameter = "cd_scale"
        sigma = 0.05
        "#,
        "example uncertainties",
    )?;
    let study = Study {
        nominal: skyaero::example::manual_single_stage(),
        provenance: Default::default(),
        uncertainties,
        seed: 7,
        runs: 500,
        exact: false,
        scenarios: Vec::new(),
        boosters: Vec::new(),
    };
    let nominal = study.fly_nominal()?;
    let mut acc = Accumulator::default();
    study.fly_range(0..study.runs, |r| -> Result<(), std::convert::Infallible> {
        acc.push(r.run, &r.outcome);
        Ok(())
    })?;
    let stats = acc.statistics(&[]);
    println!(
        "nominal impact {:.1} ft downrange; {} runs flew, {} failed",
        nominal.impact().point.downrange_ft,
        stats.runs.ok,
        stats.runs.failed
    );
    println!(
        "mean impact {:.1} ft downrange, {:.1} ft crossrange",
        stats.mean_impact.downrange_ft, stats.mean_impact.crossrange_ft
    );
    for e in &stats.ellipses {
        println!(
            "{}σ ellipse: semi-axes {:.1} × {:.1} ft, major axis {:.1}° from downrange",
            e.sigma, e.semi_major_ft, e.semi_minor_ft, e.orientation_deg
        );
    }
    Ok(())
}

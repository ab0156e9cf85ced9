//! Delimited thrust table text → thrust curve.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(c) = skyaero::convert::parse_thrust_csv(&text, "fuzz.csv", &skyaero::convert::ThrustUnits::SECONDS_NEWTONS) {
        let _ = skyaero::convert::thrust_table_csv(&c);
        let _ = c.discrepancies();
    }
});

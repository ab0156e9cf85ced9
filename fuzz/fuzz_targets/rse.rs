//! RockSim .rse (XML) text → thrust curves.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(curves) = skyaero::convert::parse_rse(&text, "fuzz.rse") {
        for c in &curves {
            let _ = skyaero::convert::thrust_table_csv(c);
            let _ = c.discrepancies();
        }
    }
});

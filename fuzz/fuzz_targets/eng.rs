//! RASP .eng text → thrust curves.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(curves) = skyaero::convert::parse_eng(&text, "fuzz.eng") {
        for c in &curves {
            let _ = skyaero::convert::thrust_table_csv(c);
            let _ = c.discrepancies();
        }
    }
});

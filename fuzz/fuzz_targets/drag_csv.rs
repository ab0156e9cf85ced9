//! Drag table text (plain, RASAero II, OpenRocket) → drag curve. The first byte picks the options:
//! power-on or power-off Cd, a Cp_base or none, base geometry or none.
#![no_main]

use libfuzzer_sys::fuzz_target;
use skyaero::convert::{BaseGeometry, CdKind, DragOptions};

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let options = DragOptions {
        kind: if pick & 1 == 0 {
            CdKind::PowerOn
        } else {
            CdKind::PowerOff
        },
        cp_base: (pick & 2 != 0).then_some(0.15),
        geometry: (pick & 4 != 0).then_some(BaseGeometry {
            exit_area_ft2: 0.05,
            sref_ft2: 0.2,
        }),
    };
    let text = String::from_utf8_lossy(bytes);
    if let Ok(c) = skyaero::convert::parse_drag_csv(&text, "fuzz.csv", &options) {
        let _ = skyaero::convert::drag_table_csv(&c);
    }
});

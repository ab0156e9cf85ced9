//! JSON or TOML deck text (first byte even: JSON, odd: TOML) → deck → validation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use skyaero::Deck;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let deck = if pick & 1 == 0 {
        Deck::from_json(text).ok()
    } else {
        Deck::from_toml(text).ok()
    };
    if let Some(deck) = deck {
        let _ = deck.validate();
    }
});

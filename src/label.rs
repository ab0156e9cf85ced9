//! The one label normaliser: how the reader, `compare` and the converters decide that two
//! spellings of a label, header or sheet name are the same ("Vx (relative), ft/s" and
//! "VX RELATIVE FT/S"). It sits below every layer, so each can use it.

/// Letters and digits only, lower-cased: "Vx (relative), ft/s" → "vxrelativefts". Case, spacing
/// and punctuation do not tell labels apart (W_p = Wp = "W p").
pub fn squash(text: &str) -> String {
    text.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

/// [`squash`] after dropping every bracketed part, "(...)" and "[...]": a column header's name
/// without its unit ("Altitude (m)" → "altitude"; OpenRocket writes a zero-width space as the
/// unit of dimensionless columns).
pub fn squash_name(text: &str) -> String {
    let mut depth = 0_u32;
    let mut name = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth = depth.saturating_sub(1),
            c if depth == 0 => name.push(c),
            _ => {}
        }
    }
    squash(&name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_of_one_label_squash_equal() {
        assert_eq!(squash("Vx (relative), ft/s"), "vxrelativefts");
        assert_eq!(squash("W_p"), squash("w p"));
        assert_eq!(squash(" Critical  Events "), "criticalevents");
        assert_eq!(squash_name("Mach number (\u{200b})"), "machnumber");
        assert_eq!(squash_name("CD Power-Off"), "cdpoweroff");
        assert_eq!(squash_name("Altitude (m) [AGL]"), "altitude");
    }
}

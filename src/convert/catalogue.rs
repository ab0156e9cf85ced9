//! The motors skyaero knows by name: the RASP files shipped in `samples/motors/`, built into the
//! library so a run can check a stage against the motor its name cell names (the
//! propellant weight and the thrust table of a motor whose name is known).
//!
//! A motor is recognised by its designation's class letter and average thrust in newtons
//! ("M1939" in "AeroTech M1939" and in the file's "M1939W"): the part every maker's spelling
//! shares, while the propellant suffix ("W", "T-P", "-BS") is often left out.

use super::eng::parse_eng;
use super::thrust::ThrustCurve;

/// The RASP files built in, with the names they are known by in messages.
const FILES: [(&str, &str); 6] = [
    (
        "samples/motors/AeroTech_K1000T.eng",
        include_str!("../../samples/motors/AeroTech_K1000T.eng"),
    ),
    (
        "samples/motors/AeroTech_L1940X.eng",
        include_str!("../../samples/motors/AeroTech_L1940X.eng"),
    ),
    (
        "samples/motors/AeroTech_M1340W.eng",
        include_str!("../../samples/motors/AeroTech_M1340W.eng"),
    ),
    (
        "samples/motors/AeroTech_M1939W.eng",
        include_str!("../../samples/motors/AeroTech_M1939W.eng"),
    ),
    (
        "samples/motors/Cesaroni_M1670.eng",
        include_str!("../../samples/motors/Cesaroni_M1670.eng"),
    ),
    (
        "samples/motors/Loki_M3464LB.eng",
        include_str!("../../samples/motors/Loki_M3464LB.eng"),
    ),
];

/// A built-in motor: its curve and facts, and the file they come from.
#[derive(Debug, Clone, PartialEq)]
pub struct KnownMotor {
    /// The curve and what the file states.
    pub curve: ThrustCurve,
    /// The file, as the repository names it.
    pub file: &'static str,
}

impl KnownMotor {
    /// How a message names the motor's source: its file in skyaero's motor catalogue, by name
    /// (a user has the catalogue built in, not the repository's folders).
    pub fn source(&self) -> String {
        let name = self.file.rsplit('/').next().unwrap_or(self.file);
        format!("{name} in skyaero's motor catalogue")
    }
}

/// The motor designations a text carries: class letter (A–O) and the average thrust's digits,
/// uppercase ("M1939"), one per word that starts so.
pub fn designations(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter_map(|word| {
            let mut chars = word.chars();
            let class = chars.next()?.to_ascii_uppercase();
            let digits: String = chars.take_while(char::is_ascii_digit).collect();
            (('A'..='O').contains(&class) && digits.len() >= 2).then(|| format!("{class}{digits}"))
        })
        .collect()
}

/// The first designation a name carries.
fn designation(name: &str) -> Option<String> {
    designations(name).into_iter().next()
}

/// The built-in motor a name names, if exactly one has its designation.
pub fn known_motor(name: &str) -> Option<KnownMotor> {
    let wanted = designation(name)?;
    let mut found = FILES.iter().flat_map(|(file, text)| {
        parse_eng(text, file)
            .unwrap_or_default()
            .into_iter()
            .filter(|c| designation(&c.motor_name).as_deref() == Some(wanted.as_str()))
            .map(|curve| KnownMotor { curve, file })
    });
    let first = found.next()?;
    found.next().is_none().then_some(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn designations_ignore_maker_and_propellant() {
        assert_eq!(designation("AeroTech M1939").as_deref(), Some("M1939"));
        assert_eq!(designation("M1939W").as_deref(), Some("M1939"));
        assert_eq!(designation("K1000T-P").as_deref(), Some("K1000"));
        assert_eq!(designation("Cesaroni m1670-BS").as_deref(), Some("M1670"));
        assert_eq!(designation("dart"), None);
        assert_eq!(designation("Z9000"), None);
        assert_eq!(designation(""), None);
        assert_eq!(
            designations("SKYAERO manual example: single stage, AeroTech M1939, drogue"),
            ["M1939"]
        );
        assert!(designations("LAPAN RX-450 sounding rocket").is_empty());
    }

    #[test]
    fn every_built_in_file_parses_and_is_found_by_its_own_name() {
        for (file, text) in FILES {
            let curves = parse_eng(text, file).unwrap();
            assert!(!curves.is_empty(), "{file}");
            for c in curves {
                let k = known_motor(&c.motor_name).unwrap_or_else(|| panic!("{}", c.motor_name));
                assert_eq!(k.file, file);
                assert!(k.curve.stated.propellant_weight_lb.is_some(), "{file}");
            }
        }
        // The manual's spelling finds the M1939W, whose file states 5.656 kg = 12.47 lb.
        let m = known_motor("AeroTech M1939").unwrap();
        let wp = m.curve.stated.propellant_weight_lb.unwrap();
        assert!((wp - 5.656 / 0.45359237).abs() < 1e-9);
        assert!(known_motor("a motor of my own").is_none());
    }
}

//! Directions as launch crews say them: a bearing 0–360° clockwise from north, and a point
//! given as so many feet north or south and east or west, never a negative distance.

/// An azimuth in degrees as a bearing in [0, 360), clockwise from north.
/// One rule with the launcher angles sheet and JSON (`angles::bearing_deg`).
pub fn bearing(azimuth_deg: f64) -> f64 {
    skyaero::angles::bearing_deg(azimuth_deg)
}

/// "3539.0 ft north, 36.6 ft west": the point's offsets from the launcher.
pub fn compass(north_ft: f64, east_ft: f64) -> String {
    let part = |v: f64, plus: &str, minus: &str| {
        let word = if v < 0.0 { minus } else { plus };
        format!("{:.1} ft {word}", v.abs())
    };
    format!(
        "{}, {}",
        part(north_ft, "north", "south"),
        part(east_ft, "east", "west")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_are_clockwise_from_north_in_0_to_360() {
        assert_eq!(bearing(-41.78), 360.0 - 41.78);
        assert_eq!(bearing(65.0), 65.0);
        assert_eq!(bearing(360.0), 0.0);
        assert_eq!(bearing(-0.0), 0.0);
        assert_eq!(bearing(725.0), 5.0);
    }

    #[test]
    fn offsets_are_said_with_their_direction_and_never_negative() {
        assert_eq!(compass(3539.04, -36.56), "3539.0 ft north, 36.6 ft west");
        assert_eq!(compass(-70.46, 4229.0), "70.5 ft south, 4229.0 ft east");
    }
}

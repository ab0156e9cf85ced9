//! RockSim `.rse` motor files: XML with one `<engine>` element per motor.
//!
//! ```text
//! <engine code="E18" mfg="Aerotech" Itot="39.78" avgThrust="18.082" peakThrust="31."
//!         burn-time="2.2" propWt="20.7" initWt="57." dia="24." len="70." Isp="195.96" delays="4,8">
//!   <data> <eng-data t="0." f="0." m="20.7"/> ... </data>
//! </engine>
//! ```
//!
//! Units: N·s, N, s, g and mm. The per-point propellant mass `m` is not read: SKYAERO burns
//! propellant in proportion to thrust (model §5).

use roxmltree::{Document, Node};

use super::error::ConvertError;
use super::thrust::{MotorFacts, PointsBuilder, ThrustCurve};
use super::units::{GRAMS_PER_LB, MILLIMETRES_PER_INCH, NEWTONS_PER_LBF};

/// Reads every `<engine>` of a RockSim `.rse` file; `source` names the file in errors.
///
/// The engine's `code` is its name. `Itot`, `avgThrust`, `peakThrust`, `burn-time`, `Isp`,
/// `propWt`, `initWt`, `dia`, `len`, `mfg` and `delays` (comma separated) become
/// [`ThrustCurve::stated`] in English units, so [`ThrustCurve::discrepancies`] can check the
/// file against its own curve. A curve whose first point is after t = 0 starts from (0, 0).
pub fn parse_rse(text: &str, source: &str) -> Result<Vec<ThrustCurve>, ConvertError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let document = Document::parse(text).map_err(|error| {
        let line = usize::try_from(error.pos().row).ok();
        ConvertError::syntax(source, line, format!("not readable as XML: {error}"))
    })?;
    let engines: Vec<Node> = document
        .descendants()
        .filter(|node| node.has_tag_name("engine"))
        .collect();
    if engines.is_empty() {
        return Err(ConvertError::syntax(
            source,
            None,
            "expected at least one <engine> element",
        ));
    }
    engines
        .into_iter()
        .map(|engine| read_engine(&document, engine, source))
        .collect()
}

fn read_engine(
    document: &Document,
    engine: Node,
    source: &str,
) -> Result<ThrustCurve, ConvertError> {
    let line = line_of(document, engine);
    let attributes = Attributes {
        node: engine,
        source,
        line,
    };
    let Some(code) = engine.attribute("code") else {
        return Err(ConvertError::syntax(
            source,
            Some(line),
            "expected a code=\"...\" attribute naming the <engine>",
        ));
    };
    let stated = MotorFacts {
        total_impulse_lbf_s: attributes.number("Itot")?.map(|v| v / NEWTONS_PER_LBF),
        burn_time_s: attributes.number("burn-time")?,
        average_thrust_lbf: attributes.number("avgThrust")?.map(|v| v / NEWTONS_PER_LBF),
        peak_thrust_lbf: attributes
            .number("peakThrust")?
            .map(|v| v / NEWTONS_PER_LBF),
        specific_impulse_s: attributes.number("Isp")?,
        propellant_weight_lb: attributes.number("propWt")?.map(|v| v / GRAMS_PER_LB),
        total_weight_lb: attributes.number("initWt")?.map(|v| v / GRAMS_PER_LB),
        diameter_in: attributes.number("dia")?.map(|v| v / MILLIMETRES_PER_INCH),
        length_in: attributes.number("len")?.map(|v| v / MILLIMETRES_PER_INCH),
        manufacturer: engine.attribute("mfg").map(str::to_owned),
        delays: engine
            .attribute("delays")
            .map(|d| {
                d.split(',')
                    .map(str::trim)
                    .filter(|d| !d.is_empty())
                    .map(str::to_owned)
                    .collect()
            })
            .unwrap_or_default(),
    };
    let mut points = PointsBuilder::new(source, 1.0, 1.0 / NEWTONS_PER_LBF);
    for point in engine
        .descendants()
        .filter(|node| node.has_tag_name("eng-data"))
    {
        let line = line_of(document, point);
        let at = Attributes {
            node: point,
            source,
            line,
        };
        points.push(at.required("t")?, at.required("f")?, line)?;
    }
    let (points, warnings) = points.finish(code, Some(line))?;
    Ok(ThrustCurve {
        motor_name: code.to_owned(),
        points,
        warnings,
        stated,
    })
}

/// The numeric attributes of one element, read with errors that name its line.
struct Attributes<'a, 'input> {
    node: Node<'a, 'input>,
    source: &'a str,
    line: usize,
}

impl Attributes<'_, '_> {
    /// The attribute as a finite number, or `None` when the element lacks it.
    fn number(&self, name: &str) -> Result<Option<f64>, ConvertError> {
        let Some(text) = self.node.attribute(name) else {
            return Ok(None);
        };
        match text.trim().parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(Some(value)),
            _ => Err(ConvertError::syntax(
                self.source,
                Some(self.line),
                format!("expected a number for {name}=\"...\", found {text:?}"),
            )),
        }
    }

    /// The attribute as a finite number, which the element must have.
    fn required(&self, name: &str) -> Result<f64, ConvertError> {
        self.number(name)?.ok_or_else(|| {
            ConvertError::syntax(
                self.source,
                Some(self.line),
                format!(
                    "expected a {name}=\"...\" attribute on <{}>",
                    self.node.tag_name().name()
                ),
            )
        })
    }
}

fn line_of(document: &Document, node: Node) -> usize {
    usize::try_from(document.text_pos_at(node.range().start).row).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = include_str!("../../tests/data/rse_motor_example_file.rse");

    #[test]
    fn example_file_matches_its_own_header() {
        let curves = parse_rse(EXAMPLE, "rse_motor_example_file.rse").unwrap();
        assert_eq!(curves.len(), 1);
        let e18 = &curves[0];
        assert_eq!(e18.motor_name, "E18");
        let stated = &e18.stated;
        assert_eq!(stated.manufacturer.as_deref(), Some("Aerotech"));
        assert_eq!(stated.delays, ["4", "8"]);
        assert_eq!(stated.burn_time_s, Some(2.2));
        assert!((stated.propellant_weight_lb.unwrap() - 20.7 / 453.59237).abs() < 1e-12);
        assert!((stated.total_weight_lb.unwrap() - 57.0 / 453.59237).abs() < 1e-12);
        assert!((stated.diameter_in.unwrap() - 24.0 / 25.4).abs() < 1e-12);
        assert_eq!(e18.points.len(), 8);
        let summary = e18.integrated();
        // Itot = 39.78 N·s, burn-time 2.2 s, avgThrust 18.082 N, peakThrust 31 N, Isp 195.96 s.
        assert!((summary.total_impulse_lbf_s * NEWTONS_PER_LBF - 39.78).abs() < 1e-9);
        assert_eq!(summary.burn_time_s, 2.2);
        assert!((summary.average_thrust_lbf * NEWTONS_PER_LBF - 18.082).abs() < 0.001);
        assert!((summary.peak_thrust_lbf * NEWTONS_PER_LBF - 31.0).abs() < 1e-9);
        assert!((summary.specific_impulse_s.unwrap() - 195.96).abs() < 0.01);
        assert!(e18.discrepancies().is_empty(), "{:?}", e18.discrepancies());
    }

    #[test]
    fn a_header_that_contradicts_the_curve_is_reported() {
        let text = EXAMPLE.replace("Itot=\"39.78\"", "Itot=\"45.0\"");
        let e18 = &parse_rse(&text, "x.rse").unwrap()[0];
        let found = e18.discrepancies();
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].starts_with("E18: total impulse stated as 10.116 lbf·s"),
            "{found:?}"
        );
        assert!(
            found[0].contains("the curve gives 8.943 lbf·s"),
            "{found:?}"
        );
    }

    #[test]
    fn late_first_point_gets_a_zero_in_front() {
        let text = "<engine-database><engine-list><engine code=\"X\"><data>\
                    <eng-data t=\"0.1\" f=\"10\"/><eng-data t=\"1\" f=\"0\"/>\
                    </data></engine></engine-list></engine-database>";
        let x = &parse_rse(text, "x.rse").unwrap()[0];
        assert_eq!(x.points.len(), 3);
        assert_eq!(x.points[0].time_s, 0.0);
        assert_eq!(x.stated, MotorFacts::default());
    }

    #[test]
    fn malformed_files_name_file_and_line() {
        let point = |attrs: &str| {
            format!(
                "<engine-database>\n<engine code=\"X\">\n<data>\n<eng-data t=\"0\" f=\"1\"/>\n\
                 <eng-data {attrs}/>\n</data>\n</engine>\n</engine-database>\n"
            )
        };
        let cases = [
            (
                point("t=\"0.5\""),
                Some(5),
                "expected a f=\"...\" attribute on <eng-data>",
            ),
            (point("t=\"-1\" f=\"2\""), Some(5), "negative"),
            (point("t=\"1\" f=\"x\""), Some(5), "expected a number for f"),
            (
                point("t=\"1\" f=\"NaN\""),
                Some(5),
                "expected a number for f",
            ),
            (
                "<a>\n<engine code=\"X\">\n<data/>\n</engine>\n</a>".to_owned(),
                Some(2),
                "no thrust points",
            ),
            (
                "<engine-database>\n<engine code=\"X\">\n</engine-database>".to_owned(),
                Some(3),
                "XML",
            ),
            ("<engine-database/>".to_owned(), None, "<engine>"),
            (String::new(), Some(1), "XML"),
            (
                "<engine dia=\"24.\"><eng-data t=\"0\" f=\"1\"/></engine>".to_owned(),
                Some(1),
                "code",
            ),
        ];
        for (text, line, message) in cases {
            let e = parse_rse(&text, "bad.rse").unwrap_err();
            assert_eq!(e.line(), line, "{e}");
            assert_eq!(e.file(), Some("bad.rse"));
            assert!(e.to_string().contains(message), "{e}");
        }
    }
}

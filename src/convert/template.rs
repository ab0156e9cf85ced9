//! The template's own thrust and drag table headers (templates/layout.toml), so that a table
//! copied out of a skyaero or SKYAERO workbook with `--from` converts back without renaming its
//! columns: the input columns are read in the units their deck fields name (`time_s`,
//! `thrust_lbf`), the computed columns (`Time+ignition`, `Vacuum Thrust, lbs`, `Power-off Cd`)
//! are skipped.

use crate::layout::layout;

/// What a header cell of one of the template's stage tables is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TemplateColumn {
    /// An input column filling this deck field of the table's rows (`time_s`, `thrust_lbf`,
    /// `mach`, `cd_power_on`, `cp_base`).
    Input(&'static str),
    /// A computed column: derived from the inputs, not read.
    Computed,
}

/// The meaning of each cell of `header` when it is the header row of the template's stage table
/// `table` (`"thrust"` or `"drag"`): the row must hold the table's anchor column (the thrust
/// input or power-on Cd header) exactly; otherwise `None`, and the row is read as any other
/// file's header — so a user's `Mach,Power-off Cd` is still a power-off table.
///
/// Headers are compared exactly (without case and surrounding blanks), not with their
/// alternatives: an alternative such as a bare `Thrust` states no unit, and units are never
/// guessed.
pub(super) fn template_header(
    table: &str,
    header: &[String],
) -> Option<Vec<Option<TemplateColumn>>> {
    let table = layout().stages.tables.iter().find(|t| t.key == table)?;
    let same = |a: &str, b: &str| a.trim().eq_ignore_ascii_case(b.trim());
    let (_, anchor) = table.anchor_column()?;
    if !header.iter().any(|cell| same(cell, &anchor.header)) {
        return None;
    }
    let meaning = |cell: &String| {
        let column = table.columns.iter().find(|c| same(cell, &c.header))?;
        Some(match &column.field {
            Some(field) => TemplateColumn::Input(field.as_str()),
            None => TemplateColumn::Computed,
        })
    };
    Some(header.iter().map(meaning).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(text: &str) -> Vec<String> {
        text.split('|').map(str::to_owned).collect()
    }

    #[test]
    fn the_template_headers_are_known_by_their_fields() {
        let thrust = template_header(
            "thrust",
            &cells("Time, s|Time+ignition| Sea Level/Vacuum Thrust Input, lbs|Vacuum Thrust, lbs"),
        )
        .unwrap();
        assert_eq!(
            thrust,
            [
                Some(TemplateColumn::Input("time_s")),
                Some(TemplateColumn::Computed),
                Some(TemplateColumn::Input("thrust_lbf")),
                Some(TemplateColumn::Computed),
            ]
        );
        let drag = template_header(
            "drag",
            &cells("Mach|Power-on Cd|Base pressure coefficient|Power-off Cd|notes"),
        )
        .unwrap();
        assert_eq!(
            drag,
            [
                Some(TemplateColumn::Input("mach")),
                Some(TemplateColumn::Input("cd_power_on")),
                Some(TemplateColumn::Input("cp_base")),
                Some(TemplateColumn::Computed),
                None,
            ]
        );
    }

    #[test]
    fn other_headers_are_not_the_templates() {
        assert_eq!(template_header("drag", &cells("Mach|Power-off Cd")), None);
        assert_eq!(template_header("thrust", &cells("Time, s|Thrust")), None);
        assert_eq!(template_header("wind", &cells("x")), None);
    }
}

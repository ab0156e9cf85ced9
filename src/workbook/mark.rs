//! The mark that makes a workbook recognisable as a skyaero result: a custom document property
//! (`docProps/custom.xml`) on every result workbook (`run`, `compare`, `angles`, `validate`,
//! `dispersion`, `batch --summary`). The output policy ([`crate::outputs`]) lets a
//! result replace a file only when that file carries it, so re-running a deck replaces its last
//! result but never a workbook a user made. Templates and `convert --into` workbooks are
//! deliberately left unmarked: they are the user's once written.

use rust_xlsxwriter::DocProperties;
use std::io::Read;
use std::path::Path;

/// The custom property's name; its value says which command wrote the file.
pub const RESULT_PROPERTY: &str = "skyaero-result";

/// What a marked workbook is, the value of [`RESULT_PROPERTY`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultKind {
    /// `skyaero run`'s output workbook.
    Run,
    /// `skyaero compare -o`'s workbook.
    Comparison,
    /// `skyaero angles -o`'s workbook.
    Angles,
    /// `skyaero validate -o`'s report workbook.
    Validation,
    /// `skyaero dispersion`'s (or `dispersion merge`'s) workbook.
    Dispersion,
    /// `skyaero batch --summary`'s workbook.
    Batch,
}

impl ResultKind {
    fn value(self) -> &'static str {
        match self {
            ResultKind::Run => "run",
            ResultKind::Comparison => "comparison",
            ResultKind::Angles => "angles",
            ResultKind::Validation => "validation",
            ResultKind::Dispersion => "dispersion",
            ResultKind::Batch => "batch",
        }
    }
}

/// Document properties carrying the mark.
pub fn result_properties(kind: ResultKind) -> DocProperties {
    DocProperties::new()
        .set_author("skyaero")
        .set_custom_property(RESULT_PROPERTY, kind.value())
}

/// Whether the file is an .xlsx whose custom properties carry the mark. Anything unreadable —
/// not a zip, no custom properties, a huge or malformed part — is not ours.
pub fn is_marked_result(path: &Path) -> bool {
    marked(path).unwrap_or(false)
}

/// custom.xml is a few hundred bytes; a part larger than this is not one we wrote.
const CUSTOM_XML_LIMIT: u64 = 1 << 20;

fn marked(path: &Path) -> Option<bool> {
    let file = std::fs::File::open(path).ok()?;
    let mut zip = zip::ZipArchive::new(file).ok()?;
    let part = zip.by_name("docProps/custom.xml").ok()?;
    if part.size() > CUSTOM_XML_LIMIT {
        return Some(false);
    }
    let mut text = String::new();
    part.take(CUSTOM_XML_LIMIT).read_to_string(&mut text).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    Some(
        doc.descendants()
            .any(|n| n.has_tag_name("property") && n.attribute("name") == Some(RESULT_PROPERTY)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rust_xlsxwriter::Workbook;

    fn save(dir: &Path, name: &str, props: Option<DocProperties>) -> std::path::PathBuf {
        let mut wb = Workbook::new();
        if let Some(p) = props {
            wb.set_properties(&p);
        }
        wb.add_worksheet();
        let path = dir.join(name);
        wb.save(&path).unwrap();
        path
    }

    #[test]
    fn a_marked_workbook_is_recognised_and_others_are_not() {
        let dir = tempfile::tempdir().unwrap();
        let ours = save(
            dir.path(),
            "ours.xlsx",
            Some(result_properties(ResultKind::Run)),
        );
        let plain = save(dir.path(), "plain.xlsx", None);
        let other = save(
            dir.path(),
            "other.xlsx",
            Some(DocProperties::new().set_custom_property("Department", "Finance")),
        );
        let text = dir.path().join("text.xlsx");
        std::fs::write(&text, "not a zip").unwrap();
        assert!(is_marked_result(&ours));
        assert!(!is_marked_result(&plain));
        assert!(!is_marked_result(&other));
        assert!(!is_marked_result(&text));
        assert!(!is_marked_result(&dir.path().join("missing.xlsx")));
    }
}

//! The text of an error with its causes, each said once: what a person reads on the terminal
//! (`cli::errors::render`) and in a batch summary's `error` column. A library error names its
//! own cause only through `source()`, so its `Display` alone would drop the reason ("cannot
//! open x.xlsx as a workbook" without "invalid Zip archive").

use std::error::Error;

/// The error and its causes, joined by ": ". A cause already contained in what is written is
/// dropped, and a cause that starts by naming what the text already names ("deck.json: …"
/// after "cannot read deck.json") loses that prefix.
pub fn with_causes(e: &(dyn Error + 'static)) -> String {
    let mut out = String::new();
    let mut cause: Option<&(dyn Error + 'static)> = Some(e);
    while let Some(c) = cause {
        cause = c.source();
        let text = c.to_string();
        if out.contains(&text) {
            continue;
        }
        let text = match text.split_once(": ") {
            Some((prefix, rest)) if prefix.len() >= 3 && out.contains(prefix) => rest.to_string(),
            _ => text,
        };
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("cannot open x.xlsx as a workbook")]
    struct Outer(#[source] Inner);

    #[derive(Debug, thiserror::Error)]
    #[error("x.xlsx: invalid Zip archive")]
    struct Inner;

    #[test]
    fn the_cause_is_said_after_the_error_without_repeating_the_file() {
        assert_eq!(
            with_causes(&Outer(Inner)),
            "cannot open x.xlsx as a workbook: invalid Zip archive"
        );
        assert_eq!(with_causes(&Inner), "x.xlsx: invalid Zip archive");
    }
}

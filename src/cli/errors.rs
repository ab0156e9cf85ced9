//! How an error reaches the user: one message that says what, where and what to do,
//! in one or two lines (no backtrace), and an exit status by class — 2 for input that cannot be
//! used or an output that was refused, 1 for a run that fails physically (never leaves the
//! launcher, no impact within the time bound, diverges). Questionable-but-usable input is not an
//! error: the run prints its warnings and exits 0. The README's error table lists every class.

use skyaero::RunError;

/// Input unusable or output refused.
pub const UNUSABLE: u8 = 2;
/// The deck was usable but the flight failed.
pub const PHYSICAL: u8 = 1;

/// The exit status for an error that reached the command line.
pub fn code(e: &anyhow::Error) -> u8 {
    let physical = e.chain().any(|c| {
        c.downcast_ref::<RunError>()
            .is_some_and(|r| !matches!(r, RunError::Deck(_)))
    });
    if physical {
        PHYSICAL
    } else {
        UNUSABLE
    }
}

/// Whether calamine refused the file as password-protected.
fn password_protected(e: &anyhow::Error) -> bool {
    use calamine::{Error, OdsError, XlsError, XlsxError};
    e.chain().any(|c| {
        matches!(
            c.downcast_ref::<Error>(),
            Some(Error::Xlsx(XlsxError::Password))
                | Some(Error::Xls(XlsError::Password))
                | Some(Error::Ods(OdsError::Password))
        )
    })
}

/// Whether calamine could not open the file at all (damaged, or not a workbook).
fn not_opened(e: &anyhow::Error) -> bool {
    use skyaero::files::OpenError;
    e.chain().any(|c| {
        let open = c
            .downcast_ref::<OpenError>()
            .or_else(|| match c.downcast_ref() {
                Some(skyaero::ReadError::Workbook(o)) => Some(o),
                _ => None,
            });
        matches!(open, Some(OpenError::Open { .. }))
    })
}

/// What to do, for the classes whose message cannot say it where it is made.
fn hint(e: &anyhow::Error, message: &str) -> Option<&'static str> {
    if password_protected(e) || message.contains("password protected") {
        return Some(
            "the workbook is password-protected and skyaero cannot decrypt it: open it in \
             Excel or LibreOffice with its password, save a copy without one (Excel: File > \
             Info > Protect Workbook > Encrypt with Password, clear it; LibreOffice: File > \
             Save As, untick \"Save with password\"), and run the copy",
        );
    }
    // The size limits say what to do themselves; calamine's refusals do not.
    if not_opened(e) || (message.contains("cannot read it:") && !message.contains("may have")) {
        return Some(
            "the file is damaged (truncated?) or not a workbook (a PDF or CSV renamed?): if \
             Excel or LibreOffice opens it, save it again there as .xlsx and run that copy",
        );
    }
    None
}

/// The longest line of a message echoed to the user, in characters: a parser quoting a line of
/// random bytes (a binary file renamed .toml) would otherwise print kilobytes of it.
pub const LINE_LIMIT: usize = 1000;

/// The longest run of characters without a space echoed to the user: no word of ours is near
/// it, and a file's junk (base64, binary) is one long run.
pub const WORD_LIMIT: usize = 160;

/// `text` with each run of characters without a space cut at [`WORD_LIMIT`], each line cut at
/// [`LINE_LIMIT`] characters (each cut saying how much was left out), and control characters
/// shown as `�`, so junk from a file cannot fill or garble the terminal.
pub fn capped(text: &str) -> String {
    let clean = |c: char| {
        if c.is_control() && c != '\t' {
            '\u{FFFD}'
        } else {
            c
        }
    };
    let cut = |s: &str, limit: usize| -> String {
        let total = s.chars().count();
        if total <= limit {
            s.to_string()
        } else {
            let kept: String = s.chars().take(limit).collect();
            format!("{kept}… ({} more characters)", total - limit)
        }
    };
    let lines: Vec<String> = text
        .split('\n')
        .map(|line| {
            let line: String = line.chars().map(clean).collect();
            let words: Vec<String> = line.split(' ').map(|w| cut(w, WORD_LIMIT)).collect();
            cut(&words.join(" "), LINE_LIMIT)
        })
        .collect();
    lines.join("\n")
}

/// The message: the error and its causes, each said once (`skyaero::files::error_with_causes`), and
/// what to do where the causes do not say.
pub fn render(e: &anyhow::Error) -> String {
    let mut out = capped(&skyaero::files::error_with_causes(e.as_ref()));
    if let Some(h) = hint(e, &out) {
        out.push_str("\n  what to do: ");
        out.push_str(h);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("deck.json: the deck has 1 invalid input(s):\n  a: b")]
    struct Inner {
        #[source]
        source: Leaf,
    }

    #[derive(Debug, thiserror::Error)]
    #[error("the deck has 1 invalid input(s):\n  a: b")]
    struct Leaf;

    #[test]
    fn a_long_line_of_junk_is_cut_and_control_characters_hidden() {
        let junk = format!(
            "cannot read j.toml: parse error\n1 | {}\x1b[2J",
            "x".repeat(20_000)
        );
        let shown = capped(&junk);
        assert!(shown.len() < LINE_LIMIT + 200, "{}", shown.len());
        assert!(shown.starts_with("cannot read j.toml: parse error\n1 | xxx"));
        assert!(shown.contains("more characters"), "{shown}");
        let control = capped("a\x1b[2Jb");
        assert_eq!(control, "a\u{FFFD}[2Jb");
        let short = "a short line\n  and another";
        assert_eq!(capped(short), short);
    }

    #[test]
    fn each_cause_is_said_once_and_the_file_named_once() {
        let e = anyhow::Error::new(Inner { source: Leaf }).context("cannot read deck.json");
        assert_eq!(
            render(&e),
            "cannot read deck.json: the deck has 1 invalid input(s):\n  a: b"
        );
    }
}

//! The documentation holds what the code points to: every "model §N" a comment in `src/` or
//! `tests/` cites has its section in docs/model.md, and every relative link of the README and
//! the guides names a file that exists.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The section numbers a text cites: "model §4", and every further "§N" of a list or range
/// right after it ("model §8–§9", "model §2, §5, §6").
fn cited_sections(text: &str) -> BTreeSet<u32> {
    let mut found = BTreeSet::new();
    for (start, _) in text.match_indices("model §") {
        let mut rest = &text[start + "model ".len()..];
        while let Some(after) = rest.strip_prefix('§') {
            let digits: String = after.chars().take_while(char::is_ascii_digit).collect();
            let Ok(n) = digits.parse() else { break };
            found.insert(n);
            rest = &after[digits.len()..];
            // A list or a range goes on: ", §6", "–§9", "-§9", " and §7".
            let next = rest
                .strip_prefix(", ")
                .or_else(|| rest.strip_prefix('–'))
                .or_else(|| rest.strip_prefix('-'))
                .or_else(|| rest.strip_prefix(" and "))
                .unwrap_or(rest);
            if !next.starts_with('§') {
                break;
            }
            rest = next;
        }
    }
    found
}

/// The sections docs/model.md has: its "## §N" headings.
fn model_sections() -> BTreeSet<u32> {
    let model = fs::read_to_string("docs/model.md").expect("docs/model.md exists");
    model
        .lines()
        .filter_map(|l| l.strip_prefix("## §"))
        .filter_map(|l| l.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok())
        .collect()
}

#[test]
fn citations_are_read_as_lists_and_ranges() {
    let cited = cited_sections("(model §8–§9) and model §2, §5, §6; model §12. §3 alone");
    assert_eq!(cited, BTreeSet::from([2, 5, 6, 8, 9, 12]));
}

#[test]
fn every_model_section_the_code_cites_exists() {
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    rust_files(Path::new("tests"), &mut files);
    let sections = model_sections();
    assert!(
        !sections.is_empty(),
        "docs/model.md has no \"## §N\" headings"
    );
    let mut missing = Vec::new();
    let mut cited_anywhere = BTreeSet::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        for n in cited_sections(&text) {
            cited_anywhere.insert(n);
            if !sections.contains(&n) {
                missing.push(format!("{}: model §{n}", file.display()));
            }
        }
    }
    assert!(
        cited_anywhere.len() >= 10,
        "the source cites only {cited_anywhere:?}: is the citation pattern still \"model §N\"?"
    );
    assert!(
        missing.is_empty(),
        "cited but without a \"## §N\" section in docs/model.md:\n{}",
        missing.join("\n")
    );
}

/// The targets of a Markdown text's inline links and images, `[text](target)`.
fn link_targets(text: &str) -> Vec<String> {
    let mut targets = Vec::new();
    for (i, _) in text.match_indices("](") {
        let rest = &text[i + 2..];
        if let Some(end) = rest.find(')') {
            targets.push(rest[..end].trim().to_string());
        }
    }
    targets
}

#[test]
fn markdown_links_are_found() {
    let t = link_targets("see [a](../b.md) and ![pic](x.png \"t\"), [web](https://x.org)");
    assert_eq!(t, ["../b.md", "x.png \"t\"", "https://x.org"]);
}

#[test]
fn every_link_of_the_readme_and_the_guides_resolves() {
    let mut pages = vec![PathBuf::from("README.md")];
    for entry in fs::read_dir("docs/guide").expect("docs/guide exists") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            pages.push(path);
        }
    }
    assert!(
        pages.len() >= 8,
        "README and at least seven guides, found {pages:?}"
    );
    let mut broken = Vec::new();
    for page in &pages {
        let text = fs::read_to_string(page).unwrap();
        let dir = page.parent().unwrap();
        for target in link_targets(&text) {
            let target = target.split_whitespace().next().unwrap_or("");
            let file = target.split('#').next().unwrap_or("");
            if file.is_empty() || file.contains("://") || file.starts_with("mailto:") {
                continue;
            }
            if !dir.join(file).exists() {
                broken.push(format!("{}: {target}", page.display()));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "links to missing files:\n{}",
        broken.join("\n")
    );
}

#[test]
fn the_readme_stays_a_readme() {
    let readme = fs::read_to_string("README.md").unwrap();
    let lines = readme.lines().count();
    assert!(
        lines < 200,
        "README.md has {lines} lines; move detail into docs/"
    );
    for command in [
        "cargo run --release -- run samples/manual-single-stage.xlsx",
        "cargo test --release",
        "cargo install --path .",
    ] {
        assert!(readme.contains(command), "README.md lost `{command}`");
    }
}

/// A Rust code block's lines, trimmed, without rustdoc's hidden `# ` lines or the `fn main`
/// wrapper a page shows in their place.
fn code_lines<'a>(lines: impl Iterator<Item = &'a str>) -> Vec<String> {
    lines
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("# ") && *l != "#")
        .filter(|l| !l.starts_with("fn main()") && *l != "Ok(())" && *l != "}")
        .map(str::to_string)
        .collect()
}

#[test]
fn the_library_guide_shows_the_crate_doc_example() {
    let lib = fs::read_to_string("src/lib.rs").unwrap();
    let doc: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect();
    let start = doc.iter().position(|l| l.starts_with("```")).unwrap() + 1;
    let end = start
        + doc[start..]
            .iter()
            .position(|l| l.starts_with("```"))
            .unwrap();
    let guide = fs::read_to_string("docs/guide/library.md").unwrap();
    let g: Vec<&str> = guide.lines().collect();
    let gs = g.iter().position(|l| *l == "```rust").unwrap() + 1;
    let ge = gs + g[gs..].iter().position(|l| *l == "```").unwrap();
    assert_eq!(
        code_lines(g[gs..ge].iter().copied()),
        code_lines(doc[start..end].iter().copied()),
        "docs/guide/library.md's first example differs from src/lib.rs's"
    );
}

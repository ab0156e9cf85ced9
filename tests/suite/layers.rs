//! The layering rule of docs/architecture.md, checked on the source: each top-level module
//! imports only the modules before it in `LAYERS`, so there are no module circles. Test code
//! (`#[cfg(test)]` modules, `tests.rs` files and `tests/` folders) may use any layer.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

/// The layers, lowest first (docs/architecture.md "Layers").
const LAYERS: [&str; 16] = [
    "label",
    "message",
    "deck",
    "layout",
    "physics",
    "convert",
    "sim",
    "report",
    "workbook",
    "compare",
    "validation",
    "dispersion",
    "outputs",
    "batch",
    "cli",
    "main",
];

/// The module of every item the crate root re-exports (`pub use sim::{run, Flight};`), so that
/// `crate::run` counts as an import of `sim`.
fn root_items() -> BTreeMap<String, String> {
    let lib = fs::read_to_string("src/lib.rs").unwrap();
    let mut items = BTreeMap::new();
    for statement in lib.split(';') {
        let Some(rest) = statement.trim().strip_prefix("pub use ") else {
            continue;
        };
        let Some((module, names)) = rest.split_once("::") else {
            continue;
        };
        for name in names.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            if !name.is_empty() {
                items.insert(name.to_string(), module.to_string());
            }
        }
    }
    items
}

/// The first path segment after each `crate::` (each one inside `crate::{...}`), outside comments.
fn crate_paths(code: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
        for (i, _) in line.match_indices("crate::") {
            let rest = &line[i + "crate::".len()..];
            match rest.strip_prefix('{') {
                Some(group) => {
                    let group = group.split('}').next().unwrap_or("");
                    out.extend(group.split(',').map(ident).filter(|w| !w.is_empty()));
                }
                None => out.push(ident(rest)),
            }
        }
    }
    out
}

fn non_test_code(path: &Path) -> Option<String> {
    let in_tests = path.components().any(|c| c.as_os_str() == "tests");
    if in_tests || path.file_name().is_some_and(|n| n == "tests.rs") {
        return None;
    }
    let text = fs::read_to_string(path).unwrap();
    Some(match text.find("#[cfg(test)]") {
        Some(i) => text[..i].to_string(),
        None => text,
    })
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn each_layer_imports_only_the_layers_below_it() {
    let rank = |m: &str| LAYERS.iter().position(|l| *l == m);
    let items = root_items();
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    let mut upward = Vec::new();
    for file in &files {
        let relative = file.strip_prefix("src").unwrap();
        let first = relative.components().next().unwrap().as_os_str();
        let module = first.to_string_lossy().trim_end_matches(".rs").to_string();
        if module == "lib" {
            continue;
        }
        let own = rank(&module).unwrap_or_else(|| {
            panic!(
                "{}: module `{module}` has no place in LAYERS",
                file.display()
            )
        });
        let Some(code) = non_test_code(file) else {
            continue;
        };
        for word in crate_paths(&code) {
            let target = match rank(&word) {
                Some(_) => word.clone(),
                None => match items.get(&word) {
                    Some(m) => m.clone(),
                    None => continue,
                },
            };
            let Some(to) = rank(&target) else { continue };
            if to > own {
                upward.push(format!(
                    "{} ({module}) uses crate::{word} ({target})",
                    file.display()
                ));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports against the layering:\n{}",
        upward.join("\n")
    );
}

#[test]
fn the_check_sees_an_upward_import() {
    // The scanner itself: a path into a higher layer is found, a comment is not.
    let code = "use crate::sim::Flight;\n// crate::cli\nlet x = crate::{run, Deck};\n";
    assert_eq!(crate_paths(code), ["sim", "run", "Deck"]);
}

#[test]
fn the_architecture_document_lists_the_layers_in_order() {
    let doc = fs::read_to_string("docs/architecture.md").unwrap();
    let table: Vec<&str> = doc
        .lines()
        .skip_while(|l| !l.starts_with("## Layers"))
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .filter_map(|l| l.strip_prefix("| "))
        .filter_map(|l| l.split(" |").next())
        .filter(|l| !matches!(*l, "layer" | "---"))
        .collect();
    let expected: Vec<&str> = LAYERS.iter().copied().filter(|l| *l != "main").collect();
    assert_eq!(
        table, expected,
        "docs/architecture.md's layer table is out of date"
    );
}

//! The layering rule of docs/architecture.md, checked on the source:
//! - each top-level module imports only the modules before it in `LAYERS`, so there are no
//!   module circles between layers;
//! - inside a layer, the files of one module folder import each other without a circle, so each
//!   folder reads in one order too;
//! - code inside the crate imports by module path (`crate::deck::Deck`), never through the
//!   crate root's re-exports (`crate::Deck`), which are the public API, not a way around the
//!   layers.
//!
//! Test code (`#[cfg(test)]` items, `tests.rs` files and `tests/` folders) may use anything.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, lowest first (docs/architecture.md "Layers").
const LAYERS: [&str; 18] = [
    "label",
    "message",
    "deck",
    "layout",
    "geodesy",
    "physics",
    "convert",
    "sim",
    "report",
    "workbook",
    "compare",
    "validation",
    "dispersion",
    "map",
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

/// `code` without its comments and without its `#[cfg(test)]` items (a test module, a
/// test-only function or `mod tests;`), as far as a brace count can tell.
fn strip_tests_and_comments(code: &str) -> String {
    let mut text = String::with_capacity(code.len());
    for line in code.lines() {
        text.push_str(&line[..comment_start(line)]);
        text.push('\n');
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        rest = &rest[at + "#[cfg(test)]".len()..];
        rest = &rest[item_end(rest)..];
    }
    out.push_str(rest);
    out
}

/// Where a `//` comment starts on `line` (its length if none), outside string literals.
fn comment_start(line: &str) -> usize {
    let bytes = line.as_bytes();
    let mut in_string = false;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' if in_string => i += 1,
            b'"' => in_string = !in_string,
            b'/' if !in_string && bytes.get(i + 1) == Some(&b'/') => return i,
            _ => {}
        }
        i += 1;
    }
    bytes.len()
}

/// Where the item at the start of `code` ends: after its `;` or `,`, or after the `}` matching
/// its first `{`. Braces in string and character literals do not count.
fn item_end(code: &str) -> usize {
    let bytes = code.as_bytes();
    let (mut parens, mut braces) = (0i32, 0i32);
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'\'' if bytes.get(i + 2) == Some(&b'\'') => i += 2,
            b'(' | b'[' => parens += 1,
            b')' | b']' => parens -= 1,
            b'{' => braces += 1,
            b'}' => {
                braces -= 1;
                if braces == 0 && parens == 0 {
                    return i + 1;
                }
            }
            b';' | b',' if braces == 0 && parens == 0 => return i + 1,
            _ => {}
        }
        i += 1;
    }
    bytes.len()
}

fn non_test_code(path: &Path) -> Option<String> {
    let in_tests = path.components().any(|c| c.as_os_str() == "tests");
    if in_tests || path.file_name().is_some_and(|n| n == "tests.rs") {
        return None;
    }
    Some(strip_tests_and_comments(&fs::read_to_string(path).unwrap()))
}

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

/// The module a source file holds, from `src`: `compare/history.rs` is `[compare, history]`,
/// `compare/mod.rs` is `[compare]`, `lib.rs` and `main.rs` are the crate roots, `[]`.
fn module_of(relative: &Path) -> Vec<String> {
    let mut path: Vec<String> = relative
        .iter()
        .map(|c| c.to_string_lossy().to_string())
        .collect();
    let last = path.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if !(matches!(stem, "mod") || path.is_empty() && matches!(stem, "lib" | "main")) {
        path.push(stem.to_string());
    }
    path
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The paths of a `use` tree or an expression path starting at `code` (`a::{b, c::d}` gives
/// `[a, b]` and `[a, c, d]`), each as its segments; `self` in a group is the group's prefix, a
/// glob or a rename ends the path.
fn path_tree(code: &str) -> Vec<Vec<String>> {
    fn tree(code: &[char], i: &mut usize) -> Vec<Vec<String>> {
        let skip_ws = |i: &mut usize| {
            while *i < code.len() && code[*i].is_whitespace() {
                *i += 1;
            }
        };
        skip_ws(i);
        if code.get(*i) == Some(&'{') {
            *i += 1;
            let mut out = Vec::new();
            loop {
                out.extend(tree(code, i));
                skip_ws(i);
                match code.get(*i) {
                    Some(',') => *i += 1,
                    Some('}') => {
                        *i += 1;
                        return out;
                    }
                    _ => return out,
                }
                skip_ws(i);
                if code.get(*i) == Some(&'}') {
                    *i += 1;
                    return out;
                }
            }
        }
        let start = *i;
        while *i < code.len() && is_ident(code[*i]) {
            *i += 1;
        }
        let word: String = code[start..*i].iter().collect();
        if word.is_empty() {
            // A glob (`*`) or anything that is not a path segment: the prefix alone.
            if code.get(*i) == Some(&'*') {
                *i += 1;
            }
            return vec![Vec::new()];
        }
        let mut j = *i;
        while j < code.len() && code[j].is_whitespace() {
            j += 1;
        }
        if code.get(j) == Some(&':') && code.get(j + 1) == Some(&':') {
            *i = j + 2;
            let rest = tree(code, i);
            return rest
                .into_iter()
                .map(|mut p| {
                    p.insert(0, word.clone());
                    p
                })
                .collect();
        }
        // A rename (`as x`) and generic arguments follow the path; they are not part of it.
        if word == "self" {
            return vec![Vec::new()];
        }
        vec![vec![word]]
    }
    let chars: Vec<char> = code.chars().collect();
    let mut i = 0;
    tree(&chars, &mut i)
}

/// One file's module and the absolute module paths (from the crate root) its code names:
/// `crate::a::b`, `super::b`, `self::b`, and in a file with child modules, `child::x`.
struct SourceFile {
    path: PathBuf,
    module: Vec<String>,
    /// Each path as its segments and whether it was spelled from the crate root (`crate::X`),
    /// which the through-root rule is about.
    paths: Vec<(Vec<String>, bool)>,
}

fn names_of(
    module: &[String],
    code: &str,
    children: &BTreeSet<String>,
) -> Vec<(Vec<String>, bool)> {
    let chars: Vec<(usize, char)> = code.char_indices().collect();
    let mut out = Vec::new();
    for (k, &(at, c)) in chars.iter().enumerate() {
        if !is_ident(c) {
            continue;
        }
        // The start of a path: not inside a word, not after `::`, not a macro's `$crate`.
        if let Some(&(_, p)) = k.checked_sub(1).and_then(|k| chars.get(k)) {
            if is_ident(p) || p == '$' || p == ':' {
                continue;
            }
        }
        let rest = &code[at..];
        let word: String = rest.chars().take_while(|&c| is_ident(c)).collect();
        let after = rest[word.len()..].trim_start();
        if !after.starts_with("::") {
            continue;
        }
        let relative_child = children.contains(&word);
        if !(matches!(word.as_str(), "crate" | "super" | "self") || relative_child) {
            continue;
        }
        for segments in path_tree(rest) {
            let mut resolved: Vec<String> = Vec::new();
            let mut from_root = false;
            let mut iter = segments.into_iter().peekable();
            match iter.peek().map(String::as_str) {
                Some("crate") => {
                    iter.next();
                    from_root = true;
                }
                Some("self") => {
                    iter.next();
                    resolved = module.to_vec();
                }
                Some("super") => {
                    resolved = module.to_vec();
                    while iter.peek().map(String::as_str) == Some("super") {
                        iter.next();
                        resolved.pop();
                    }
                    from_root = resolved.is_empty();
                }
                _ => resolved = module.to_vec(),
            }
            resolved.extend(iter);
            out.push((resolved, from_root));
        }
    }
    out
}

fn sources() -> Vec<SourceFile> {
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    files.sort();
    let modules: Vec<Vec<String>> = files
        .iter()
        .map(|f| module_of(f.strip_prefix("src").unwrap()))
        .collect();
    files
        .iter()
        .zip(&modules)
        .filter_map(|(file, module)| {
            let code = non_test_code(file)?;
            // The crate roots name their top-level modules (`mod sim;`) and re-export from them.
            if module.is_empty() {
                return None;
            }
            let children: BTreeSet<String> = modules
                .iter()
                .filter(|m| m.len() == module.len() + 1 && m.starts_with(module))
                .map(|m| m.last().unwrap().clone())
                .collect();
            Some(SourceFile {
                path: file.clone(),
                module: module.clone(),
                paths: names_of(module, &code, &children),
            })
        })
        .collect()
}

/// Every module a folder module's own file re-exports or imports from one of its children
/// (`pub use history::{Column, History};` in `compare/mod.rs`): `compare::History` stands for
/// `compare::history`.
fn folder_items(files: &[SourceFile]) -> BTreeMap<Vec<String>, Vec<String>> {
    let mut items = BTreeMap::new();
    for f in files {
        for (path, _) in &f.paths {
            if path.len() == f.module.len() + 2 && path.starts_with(&f.module) {
                let mut alias = f.module.clone();
                alias.push(path.last().unwrap().clone());
                items.insert(alias, path[..path.len() - 1].to_vec());
            }
        }
    }
    items
}

/// The import graph inside every module folder: for each folder (`[sim]`, `[workbook, read]`),
/// an edge from child module `a` to child module `b` when code in `a` (or below it) names `b`
/// (or an item the folder's own file takes from `b`). The folder's own file is not a node: it
/// declares the children and re-exports from them.
fn folder_graphs(
    files: &[SourceFile],
) -> BTreeMap<Vec<String>, BTreeMap<String, BTreeSet<String>>> {
    let items = folder_items(files);
    let known: BTreeSet<&Vec<String>> = files.iter().map(|f| &f.module).collect();
    let mut graphs: BTreeMap<Vec<String>, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for f in files {
        for (path, _) in &f.paths {
            // Each folder above the file, from the top-level module down.
            for depth in 1..f.module.len() {
                let folder = &f.module[..depth];
                if !path.starts_with(folder) || path.len() <= depth {
                    continue;
                }
                let from = &f.module[depth];
                let mut target = path[..=depth].to_vec();
                if !known.contains(&target) {
                    match items.get(&target) {
                        Some(module) if module.len() > depth => target = module.clone(),
                        _ => continue,
                    }
                }
                let to = &target[depth];
                if to != from {
                    graphs
                        .entry(folder.to_vec())
                        .or_default()
                        .entry(from.clone())
                        .or_default()
                        .insert(to.clone());
                }
            }
        }
    }
    graphs
}

/// Every circle in `graph`, each once, as the modules along it (`[engine, fast, engine]`): one
/// circle through each strongly connected set of two or more modules, plus every other circle
/// that closes on an edge of that set, so a report names each link to cut.
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    let nodes: BTreeSet<&String> = graph
        .keys()
        .chain(graph.values().flat_map(|s| s.iter()))
        .collect();
    let mut found = Vec::new();
    let mut seen: BTreeSet<Vec<String>> = BTreeSet::new();
    // Elementary circles by depth-first search from each node, keeping those whose smallest
    // node is the start (each circle found once); the graphs are a dozen modules at most.
    fn walk<'a>(
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        start: &'a String,
        at: &'a String,
        path: &mut Vec<&'a String>,
        found: &mut Vec<Vec<String>>,
        seen: &mut BTreeSet<Vec<String>>,
    ) {
        for next in graph.get(at).into_iter().flatten() {
            if next == start {
                let mut circle: Vec<String> = path.iter().map(|s| s.to_string()).collect();
                circle.push(start.clone());
                if seen.insert(circle.clone()) {
                    found.push(circle);
                }
            } else if next > start && !path.contains(&next) {
                path.push(next);
                walk(graph, start, next, path, found, seen);
                path.pop();
            }
        }
    }
    for start in nodes {
        let mut path = vec![start];
        walk(graph, start, start, &mut path, &mut found, &mut seen);
    }
    found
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
fn no_module_folder_has_an_import_circle() {
    let files = sources();
    let mut report = Vec::new();
    for (folder, graph) in folder_graphs(&files) {
        for circle in circles(&graph) {
            report.push(format!("src/{}: {}", folder.join("/"), circle.join(" → ")));
        }
    }
    assert!(
        report.is_empty(),
        "import circles between the files of one module folder (each arrow is a `use` or a \
         path naming the next module):\n{}",
        report.join("\n")
    );
}

#[test]
fn the_crate_imports_by_module_path_not_through_its_root() {
    let modules: BTreeSet<&str> = LAYERS.into_iter().collect();
    let mut through_root = Vec::new();
    for f in sources() {
        for (path, from_root) in &f.paths {
            let Some(first) = path.first() else { continue };
            if *from_root && !modules.contains(first.as_str()) {
                through_root.push(format!(
                    "{} names crate::{}",
                    f.path.display(),
                    path.join("::")
                ));
            }
        }
    }
    through_root.sort();
    through_root.dedup();
    assert!(
        through_root.is_empty(),
        "imports through the crate root's re-exports (name the module the item lives in):\n{}",
        through_root.join("\n")
    );
}

#[test]
fn the_check_sees_an_upward_import() {
    // The scanner itself: a path into a higher layer is found, a comment is not.
    let code = "use crate::sim::Flight;\n// crate::cli\nlet x = crate::{run, Deck};\n";
    assert_eq!(crate_paths(code), ["sim", "run", "Deck"]);
}

#[test]
fn the_scanner_resolves_use_trees_and_relative_paths() {
    let module = ["sim".to_string(), "engine".to_string()];
    let children = BTreeSet::new();
    let code = strip_tests_and_comments(
        "use super::{fast::{self, Fast}, plan::*};\n\
         use crate::{deck::Deck, Flight};\n\
         // use super::commented;\n\
         let x = super::super::label::squash(y);\n\
         macro_rules! m { () => { $crate::Deck } }\n\
         #[cfg(test)]\nmod tests { use super::hidden; }\n\
         fn after() { super::events::record(); }\n",
    );
    let names: Vec<String> = names_of(&module, &code, &children)
        .into_iter()
        .map(|(p, root)| format!("{}{}", if root { "crate::" } else { "" }, p.join("::")))
        .collect();
    assert_eq!(
        names,
        [
            "sim::fast",
            "sim::fast::Fast",
            "sim::plan",
            "crate::deck::Deck",
            "crate::Flight",
            "crate::label::squash",
            "sim::events::record",
        ]
    );
}

#[test]
fn the_circle_finder_names_each_circle_and_passes_a_chain() {
    let graph = |edges: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            g.entry(a.to_string()).or_default().insert(b.to_string());
        }
        g
    };
    let chain = graph(&[("a", "b"), ("b", "c"), ("a", "c")]);
    assert!(circles(&chain).is_empty());
    let two = graph(&[("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "c")]);
    assert_eq!(
        circles(&two),
        [vec!["a", "b", "c", "a"], vec!["c", "d", "c"]]
    );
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

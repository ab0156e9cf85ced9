//! Every command's `--help` ends with examples: the test walks the command tree from
//! `skyaero --help` down, so a new subcommand without an example fails here.

use crate::support::{skyaero, text};

/// The subcommands a help page lists under "Commands:" (without `help`).
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect()
}

#[test]
fn every_command_in_the_tree_has_an_example() {
    let mut pending: Vec<Vec<String>> = vec![Vec::new()];
    let mut seen = Vec::new();
    let mut missing = Vec::new();
    while let Some(path) = pending.pop() {
        let mut args: Vec<&str> = path.iter().map(String::as_str).collect();
        args.push("--help");
        let out = skyaero(&args);
        let help = text(&out);
        assert!(out.status.success(), "skyaero {}: {help}", args.join(" "));
        if !help.contains("Example") {
            missing.push(format!("skyaero {}", path.join(" ")));
        }
        for sub in subcommands(&help) {
            let mut child = path.clone();
            child.push(sub);
            pending.push(child);
        }
        seen.push(path.join(" "));
    }
    for expected in [
        "run",
        "convert thrust",
        "convert wind",
        "dispersion merge",
        "validate",
    ] {
        assert!(
            seen.iter().any(|s| s == expected),
            "the walk did not reach `skyaero {expected}`: {seen:?}"
        );
    }
    assert!(missing.is_empty(), "--help without an example: {missing:?}");
}

#[test]
fn validate_without_a_folder_works_outside_the_source_tree() {
    // The binary was built from this tree, so outside it the set is found where it was built.
    let elsewhere = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .arg("validate")
        .current_dir(elsewhere.path())
        .output()
        .unwrap();
    let said = text(&out);
    assert!(out.status.success(), "{said}");
    assert!(said.contains("samples/validation"), "{said}");
    assert!(said.contains("Valetudo"), "{said}");
}

//! The integration tests, one binary: each module drives the library or the built `skyaero`
//! binary as a user would. One binary links the crate once, so the suite builds in one link
//! instead of one per test file. Data files are found from `CARGO_MANIFEST_DIR` (or the package
//! root, the working directory `cargo test` runs them in).

mod support;

mod acknowledgements;
mod allocation;
mod angles_sheet;
mod batch;
mod batch_walk;
mod big_tables;
mod checks;
mod cli;
mod cluster;
mod compare;
mod convert;
mod convert_cli;
mod convert_edges;
mod convert_wind;
mod dispersion;
mod docs;
mod error_classes;
mod fail_whole;
mod fast_path;
mod fuzz_regressions;
mod glance;
mod hazard;
mod help;
mod layers;
mod legacy_files;
mod map;
mod model3d;
mod one_run;
mod output_policy;
mod output_policy_studies;
mod prepared;
mod print;
mod properties;
mod range_layers;
mod reader_cli;
mod refusals;
mod robustness;
mod samples;
mod snapshots;
mod trigger_delay;
mod validation;
mod vocabulary;
mod workbook_input;

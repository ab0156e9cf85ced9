//! The `skyaero` binary: see `skyaero --help`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}

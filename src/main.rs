//! The `skyaero` binary: see `skyaero --help`.

fn main() -> std::process::ExitCode {
    skyaero::cli::main()
}

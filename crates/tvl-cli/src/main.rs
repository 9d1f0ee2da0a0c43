//! The `tvl` binary: everything is in the library (`src/lib.rs`).

fn main() -> std::process::ExitCode {
    tvl_cli::main()
}

//! The `granular-gas` binary: a thin wrapper around [`granular_gas::cli`].

fn main() -> std::process::ExitCode {
    granular_gas::cli::main()
}

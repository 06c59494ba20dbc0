//! The `pt` binary: see the library [`pt_cli`] for the commands.

fn main() -> std::process::ExitCode {
    pt_cli::main()
}

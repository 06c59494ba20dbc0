//! What the `pt` command-line tests share.

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `pt` binary with `args` in the directory `dir`.
pub fn pt(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pt"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("pt runs")
}

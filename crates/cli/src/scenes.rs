//! Resolving `--scene` to a built-in scene or a TOML scene file.

use crate::error::{CliError, usage};
use pt_core::Scene;
use pt_core::builtin::{self, BUILTINS};
use pt_core::params::{self, Style};
use pt_core::scene_file::load_scene_file;
use std::path::Path;

/// Prints the built-in scenes with their descriptions.
pub fn print_list() {
    let width = BUILTINS.iter().map(|b| b.name.len()).max().unwrap_or(0);
    for b in BUILTINS {
        println!("{:width$}  {}", b.name, b.summary);
    }
    for b in BUILTINS.iter().filter(|b| !b.params.is_empty()) {
        println!(
            "\nParameters of {} (`--scene {}:key=value,...`):\n{}",
            b.name,
            b.name,
            params::table_markdown(b.params, Style::KeyValue)
        );
    }
    println!(
        "Scene files: --scene FILE.toml (examples in scenes/; format in pt_core::scene_file)."
    );
}

/// The scene named by `arg`: a `.toml` scene file, or a built-in name with optional
/// `:key=value,...` parameters.
pub fn load(arg: &str) -> Result<Scene, CliError> {
    if arg.ends_with(".toml") {
        return load_scene_file(Path::new(arg)).map_err(|e| usage(e.to_string()));
    }
    builtin::load(arg).map_err(|e| usage(e.to_string()))
}

//! Resolving `--scene` to a built-in scene.

use crate::error::{CliError, usage};
use pt_core::Scene;
use pt_core::builtin::{self, SCENES};

/// Prints the built-in scenes with their descriptions.
pub fn print_list() {
    let width = SCENES.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, about) in SCENES {
        println!("{name:width$}  {about}");
    }
    println!("\nParameters: furnace-closed:albedo=A,le=L (defaults 0.5 and 1).");
}

/// The scene named by `arg`: a built-in name, with optional `:key=value,...` parameters.
pub fn load(arg: &str) -> Result<Scene, CliError> {
    builtin::load(arg).map_err(|e| usage(e.to_string()))
}

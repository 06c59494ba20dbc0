//! Resolving `--scene` to a built-in scene or a TOML scene file.

use crate::error::{CliError, usage};
use pt_core::Scene;
use pt_core::builtin::{self, SCENES};
use pt_core::scene_file::load_scene_file;
use std::path::Path;

/// Prints the built-in scenes with their descriptions.
pub fn print_list() {
    let width = SCENES.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, about) in SCENES {
        println!("{name:width$}  {about}");
    }
    println!("\nParameters: furnace-closed:albedo=A,le=L (defaults 0.5 and 1).");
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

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
}

/// The scene named `arg`: a built-in name.
pub fn load(arg: &str) -> Result<Scene, CliError> {
    builtin::load(arg).ok_or_else(|| {
        let names: Vec<&str> = SCENES.iter().map(|(n, _)| *n).collect();
        usage(format!(
            "unknown scene '{arg}'; built-in scenes are: {}",
            names.join(", ")
        ))
    })
}

//! Resolving `--scene` to a built-in scene, a TOML scene file or a Mitsuba 3 XML scene.

use crate::error::{CliError, usage};
use pt_core::Scene;
use pt_core::builtin::{self, BUILTINS};
use pt_core::mitsuba::load_mitsuba_file;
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
        "Every built-in scene also takes (the same image, moved; see pt_core::scene::placement):\n{}",
        params::table_markdown(builtin::PLACEMENT, Style::KeyValue)
    );
    println!(
        "Scene files: --scene FILE.toml (examples in scenes/; format in pt_core::scene_file), \
         or a Mitsuba 3 scene --scene FILE.xml [--param name=value ...] (the subset in pt_core::mitsuba)."
    );
}

/// The scene named by `arg`: a `.toml` scene file, or a built-in name with optional
/// `:key=value,...` parameters.
pub fn load(arg: &str) -> Result<Scene, CliError> {
    load_with(arg, &[])
}

/// The scene named by `arg` (as [`load`], or a Mitsuba `.xml` scene) with the values of its
/// `$name` parameters, each `name=value` (`--param`, only for Mitsuba scenes). What a Mitsuba
/// scene's loader ignored is printed to stderr.
pub fn load_with(arg: &str, params: &[String]) -> Result<Scene, CliError> {
    if arg.ends_with(".xml") {
        let mut given: Vec<(String, String)> = Vec::new();
        for p in params {
            let Some((name, value)) = p.split_once('=').filter(|(n, _)| !n.is_empty()) else {
                return Err(usage(format!("--param {p}: expected name=value")));
            };
            if given.iter().any(|(n, _)| n == name) {
                return Err(usage(format!("--param {name} given twice")));
            }
            given.push((name.to_string(), value.to_string()));
        }
        let loaded = load_mitsuba_file(Path::new(arg), &given).map_err(|e| usage(e.to_string()))?;
        for w in &loaded.warnings {
            eprintln!("{w}");
        }
        return Ok(loaded.scene);
    }
    if let Some(p) = params.first() {
        return Err(usage(format!(
            "--param {p}: --param sets the $parameters of Mitsuba .xml scenes, and {arg} is not one (built-in scenes take NAME:key=value)"
        )));
    }
    if arg.ends_with(".toml") {
        return load_scene_file(Path::new(arg)).map_err(|e| usage(e.to_string()));
    }
    builtin::load(arg).map_err(|e| usage(e.to_string()))
}

//! Shared helpers of the workspace-level tests: the stages they check, and rendering (their
//! statistical comparisons are in `pt_testkit`).

use pt_cli::stages::{Entry, STAGES};
use pt_core::Integrator;
use pt_core::image_io::{Format, RgbImage};
use pt_core::params::split_flags;
use pt_core::render::{Render, RenderSettings, render};
use pt_core::scene::Scene;
use pt_core::technique::{StageError, Technique};
use std::path::Path;

/// The environment variable that limits the shared suites to the stages up to one stage.
pub const CHECK_UP_TO: &str = "PT_CHECK_UP_TO";

/// The stages the shared suites (known answers, agreement, determinism, energy) check, in
/// lecture order: [`stages_up_to`] the one that the environment variable [`CHECK_UP_TO`]
/// names, or all of them when it is unset or empty.
///
/// `just check <stage>` sets it, so that in a student tree where only the exercises of the
/// lectures up to that stage's are done, the suites run nothing that needs a later one.
///
/// # Panics
/// If the variable names no stage (the message lists them).
pub fn checked_stages() -> &'static [Entry] {
    let up_to = std::env::var(CHECK_UP_TO).unwrap_or_default();
    let up_to = (!up_to.is_empty()).then_some(up_to.as_str());
    stages_up_to(up_to).unwrap_or_else(|e| panic!("{CHECK_UP_TO}: {e}"))
}

/// The entries of [`STAGES`] up to and including stage `last` (all of them for `None`), or
/// why there are none.
pub fn stages_up_to(last: Option<&str>) -> Result<&'static [Entry], String> {
    let Some(last) = last else {
        return Ok(STAGES);
    };
    match STAGES.iter().position(|e| e.stage.name == last) {
        Some(i) => Ok(&STAGES[..=i]),
        None => {
            let names: Vec<&str> = STAGES.iter().map(|e| e.stage.name).collect();
            Err(format!(
                "'{last}' names no stage; stages are: {}",
                names.join(", ")
            ))
        }
    }
}

/// Whether stage `name` is among the [`checked_stages`]. A test that needs a stage — to
/// compare with it, or because it runs code that the stage's lecture has the student write
/// — runs only when it is.
///
/// # Panics
/// If no stage is called `name`, or as [`checked_stages`].
pub fn checks(name: &str) -> bool {
    assert!(
        STAGES.iter().any(|e| e.stage.name == name),
        "no stage is called '{name}'"
    );
    checked_stages().iter().any(|e| e.stage.name == name)
}

/// Renders `scene` with the per-sample `integrator` at `width` x `height` with `spp`
/// samples, seed 0, on `threads` threads.
pub fn render_with<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    width: u32,
    height: u32,
    spp: u32,
    threads: usize,
) -> Render {
    let settings = RenderSettings {
        threads,
        ..RenderSettings::new(width, height, spp)
    };
    render(scene, integrator, &settings, &|_| {})
}

/// The technique of stage `stage` (a name `pt stages` lists) with `options`
/// (`--name value` pairs) for `scene`.
///
/// # Panics
/// If the stage does not exist or the options are malformed; a stage that refuses the
/// scene returns its [`StageError`].
pub fn technique(
    stage: &str,
    options: &str,
    scene: &Scene,
) -> Result<Box<dyn Technique>, StageError> {
    let entry = pt_cli::stages::find(stage).unwrap_or_else(|e| panic!("{e}"));
    let given = split_flags(options).unwrap_or_else(|e| panic!("{stage} {options}: {e}"));
    entry.stage.technique(&given, scene).map(|(t, _)| t)
}

/// Renders `scene` with stage `stage` and `options` with `settings`.
///
/// # Panics
/// If the stage does not exist, the options are malformed or the stage refuses the scene.
pub fn render_stage(
    stage: &str,
    options: &str,
    scene: &Scene,
    settings: &RenderSettings,
) -> Render {
    let mut t = technique(stage, options, scene)
        .unwrap_or_else(|e| panic!("{stage} {options} on {}: {e}", scene.name));
    t.render(scene, settings, &|_| {})
}

/// PNG bytes of a render (sRGB, exposure 0), for binary snapshots.
pub fn png_bytes(r: &Render) -> Vec<u8> {
    RgbImage {
        width: r.film.width,
        height: r.film.height,
        data: r.film.to_rgb(),
    }
    .encode(Format::Png, 0.0, Path::new("snapshot.png"))
    .expect("PNG encoding of a finite image succeeds")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_up_to_one_keep_lecture_order() {
        assert_eq!(stages_up_to(None).unwrap().len(), STAGES.len());
        let up_to_whitted: Vec<&str> = stages_up_to(Some("whitted"))
            .unwrap()
            .iter()
            .map(|e| e.stage.name)
            .collect();
        assert_eq!(up_to_whitted, ["debug", "mc-estimator", "whitted"]);
        let err = stages_up_to(Some("nope")).unwrap_err();
        assert!(
            err.contains("whitted"),
            "the message lists the stages: {err}"
        );
    }
}

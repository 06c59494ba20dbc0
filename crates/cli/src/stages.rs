//! The stages `pt` knows, in lecture order: the one list of stage entries, each with the
//! figures of its lecture.
//!
//! A stage is a [`Stage`] exported by its crate (name, lecture, summary, parameter table,
//! constructor); everything here works from the list, so adding a stage is one line.

use crate::error::{CliError, usage};
use crate::figures::{self, MakeFigures};
use pt_core::params::{self, Params, Style, split_flags};
use pt_core::render::{Progress, Render, RenderSettings, TileObserver};
use pt_core::{Scene, Stage};

/// A stage, what makes its lecture's figures, and its pictures in the tour.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    /// The stage, as its crate exports it.
    pub stage: Stage,
    /// Writes its lecture's figures into a directory (quick if asked), if it has any.
    pub figures: Option<MakeFigures>,
    /// Its pictures in `pt tour`.
    pub tour: &'static [Shot],
}

/// One picture of the tour: a scene (`*` for every built-in scene), stage options and
/// samples per pixel.
#[derive(Clone, Copy, Debug)]
pub struct Shot {
    /// A built-in scene name, or `*` for each of them.
    pub scene: &'static str,
    /// Stage options, `--name value` pairs.
    pub options: &'static str,
    /// Samples per pixel.
    pub spp: u32,
}

const fn shot(scene: &'static str, options: &'static str, spp: u32) -> Shot {
    Shot {
        scene,
        options,
        spp,
    }
}

/// Every stage, in lecture order; the last is the default of `pt render`.
pub const STAGES: &[Entry] = &[
    Entry {
        stage: pt_core::integrator::DEBUG_STAGE,
        figures: None,
        tour: &[
            shot("*", "--aov normals", 4),
            shot("*", "--aov albedo", 4),
            shot("*", "--aov distance", 4),
        ],
    },
    Entry {
        stage: mc_estimator::STAGE,
        figures: Some(figures::mc_estimator::run),
        tour: &[shot("*", "--strategy mis", 16)],
    },
    Entry {
        stage: whitted::STAGE,
        figures: Some(figures::whitted::run),
        tour: &[
            shot("mirrors", "--light-samples 4", 8),
            shot("glass", "--light-samples 4", 8),
            shot("whitted", "--light-samples 4", 8),
        ],
    },
    Entry {
        stage: recursive_pt::STAGE,
        figures: Some(figures::recursive_pt::run),
        tour: &[
            shot("cornell", "--integrator kajiya", 16),
            shot("cornell", "--integrator direct-indirect", 16),
        ],
    },
    Entry {
        stage: iterative_pt::STAGE,
        figures: Some(figures::iterative_pt::run),
        tour: &[
            shot("cornell", "--sampling mis", 16),
            shot("glossy-lights", "--sampling mis", 16),
            shot("env-sun", "--sampling mis", 16),
            shot("whitted", "--sampling mis", 16),
        ],
    },
    Entry {
        stage: russian_roulette::STAGE,
        figures: Some(figures::russian_roulette::run),
        tour: &[
            shot("cornell", "--rr throughput", 16),
            shot("cornell-spheres", "--rr throughput", 16),
        ],
    },
    Entry {
        stage: path_guiding::STAGE,
        figures: Some(figures::path_guiding::run),
        tour: &[
            shot("cornell", "", 64),
            shot("two-rooms", "", 64),
            shot("cornell-ceiling", "", 64),
        ],
    },
];

/// The most advanced stage.
pub fn default_stage() -> &'static Stage {
    &STAGES[STAGES.len() - 1].stage
}

/// The entry of stage `name`, or a usage error listing the stages.
pub fn find(name: &str) -> Result<&'static Entry, CliError> {
    STAGES.iter().find(|e| e.stage.name == name).ok_or_else(|| {
        let names: Vec<&str> = STAGES.iter().map(|e| e.stage.name).collect();
        usage(format!(
            "unknown stage '{name}'; stages are: {}",
            names.join(", ")
        ))
    })
}

/// Prints the stages in lecture order, with their parameter tables if `with_params`.
pub fn print_list(with_params: bool) {
    for (i, e) in STAGES.iter().enumerate() {
        let s = &e.stage;
        println!(
            "{i}  {:16} {:28} {}",
            s.name,
            s.lecture.unwrap_or("-"),
            s.summary
        );
        if with_params {
            println!("\n{}", params::table_markdown(s.params, Style::Flags));
        }
    }
}

/// A render with the stage's resolved parameters and its technique's name.
pub struct Rendered {
    /// The image and its statistics.
    pub render: Render,
    /// The technique's name (with the options that matter).
    pub name: String,
    /// Every parameter of the stage with the value used.
    pub params: Params,
}

/// Renders `scene` with stage `stage` and the `given` options (name, value).
pub fn render(
    stage: &str,
    given: &[(String, String)],
    scene: &Scene,
    settings: &RenderSettings,
    progress: &Progress<'_>,
) -> Result<Rendered, CliError> {
    render_observed(stage, given, scene, settings, progress, &|_| {})
}

/// [`render`], showing the tiles as they finish to `on_tile` (a live view).
pub fn render_observed(
    stage: &str,
    given: &[(String, String)],
    scene: &Scene,
    settings: &RenderSettings,
    progress: &Progress<'_>,
    on_tile: &TileObserver<'_>,
) -> Result<Rendered, CliError> {
    let entry = find(stage)?;
    let (mut technique, params) = entry
        .stage
        .technique(given, scene)
        .map_err(|e| usage(e.to_string()))?;
    if settings.sample_range.is_some() && !technique.renders_sample_ranges() {
        return Err(usage(format!(
            "stage '{stage}' cannot render a --sample-range: its samples learn from earlier ones"
        )));
    }
    let render = technique.render_observed(scene, settings, progress, on_tile);
    Ok(Rendered {
        render,
        name: technique.name(),
        params,
    })
}

/// [`render`] with the options written as one string (`"--sampling nee --max-depth 5"`).
pub fn render_with(
    stage: &str,
    options: &str,
    scene: &Scene,
    settings: &RenderSettings,
    progress: &Progress<'_>,
) -> Result<Rendered, CliError> {
    let given = split_flags(options).map_err(|e| usage(format!("stage '{stage}': {e}")))?;
    render(stage, &given, scene, settings, progress)
}

//! `pt figures STAGE`: re-creates one lecture's figures and tables into `OUT/STAGE/`.

pub mod iterative_pt;
pub mod mc_estimator;
pub mod measure;
pub mod path_guiding;
pub mod recursive_pt;
pub mod russian_roulette;
pub mod whitted;

use crate::error::{CliError, usage};
use crate::stages::STAGES;
use clap::Args;
use std::path::{Path, PathBuf};

/// Writes one stage's figures into a directory, at a small budget if asked to.
pub type MakeFigures = fn(&Path, bool) -> Result<(), CliError>;

/// Options of `pt figures`.
#[derive(Args, Debug, Clone)]
pub struct FiguresArgs {
    /// The stage whose lecture figures to make (see `pt stages`).
    pub stage: String,
    /// Directory under which the stage's directory is written.
    #[arg(long, default_value = "out")]
    pub out_dir: PathBuf,
    /// A much smaller budget (tiny images, few samples), for tests and the tour.
    #[arg(long)]
    pub quick: bool,
}

/// Runs `pt figures`.
pub fn run(args: &FiguresArgs) -> Result<(), CliError> {
    run_figures(&args.stage, &args.out_dir, args.quick)
}

/// Writes the figures and tables of `stage`'s lecture into `out_dir/<stage>/`, at a small
/// budget if `quick`. A stage without figures is a usage error that lists those with.
pub fn run_figures(stage: &str, out_dir: &Path, quick: bool) -> Result<(), CliError> {
    let with_figures = || STAGES.iter().filter(|e| e.figures.is_some());
    let Some(make) = with_figures()
        .find(|e| e.stage.name == stage)
        .and_then(|e| e.figures)
    else {
        let names: Vec<&str> = with_figures().map(|e| e.stage.name).collect();
        return Err(usage(format!(
            "stage '{stage}' has no figures; stages with figures: {}",
            names.join(", ")
        )));
    };
    make(&out_dir.join(stage), quick)
}

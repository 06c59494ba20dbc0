//! `pt figures STAGE`: re-creates one lecture's figures and tables into `OUT/STAGE/`.

mod iterative_pt;
mod mc_estimator;
mod measure;
mod recursive_pt;
mod whitted;

use crate::error::{CliError, usage};
use clap::Args;
use std::path::{Path, PathBuf};

/// Writes one stage's figures into a directory, at a small budget if asked to.
type MakeFigures = fn(&Path, bool) -> Result<(), CliError>;

/// The stages that have figures, in lecture order, and what makes them.
const FIGURES: &[(&str, MakeFigures)] = &[
    ("mc-estimator", mc_estimator::run),
    ("whitted", whitted::run),
    ("recursive-pt", recursive_pt::run),
    ("iterative-pt", iterative_pt::run),
];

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
    let Some((_, make)) = FIGURES.iter().find(|(name, _)| *name == stage) else {
        let names: Vec<&str> = FIGURES.iter().map(|(name, _)| *name).collect();
        return Err(usage(format!(
            "stage '{stage}' has no figures; stages with figures: {}",
            names.join(", ")
        )));
    };
    make(&out_dir.join(stage), quick)
}

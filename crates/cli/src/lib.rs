//! `pt`: render, compare, make the lectures' figures and tour every stage of the lecture.
//!
//! The library holds the commands and the one list of stages ([`stages::STAGES`]), so that
//! workspace tests run every stage the command line knows.
//!
//! Exit codes: 0 success, 1 failure while working (e.g. a file could not be written),
//! 2 bad input (unknown scene, stage or option value; malformed scene file).

pub mod bench;
pub mod compare;
pub mod error;
pub mod figures;
pub mod frame;
pub mod limits;
pub mod merge;
pub mod options;
pub mod part;
pub mod plot;
pub mod reference;
pub mod render_cmd;
pub mod report;
pub mod sampling;
pub mod scenes;
pub mod stages;
pub mod tev;
pub mod tour;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use error::CliError;
use std::process::ExitCode;

/// A Monte Carlo path tracer built stage by stage, in the order of the lecture.
#[derive(Parser, Debug)]
#[command(name = "pt", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the stages in lecture order.
    Stages {
        /// Also print each stage's parameter table (name, values, default, meaning).
        #[arg(long)]
        params: bool,
    },
    /// List the built-in scenes.
    Scenes,
    /// Render one image.
    Render(render_cmd::RenderArgs),
    /// Compare two images: MSE, relMSE, mean absolute error and both means.
    Compare(compare::CompareArgs),
    /// Render a high-sample reference once and cache it (EXR with per-pixel variance).
    Reference(reference::ReferenceArgs),
    /// Measure stages and options side by side against one reference: seconds, MSE, relMSE,
    /// efficiency 1 / (MSE x seconds), at equal spp or equal time.
    Bench(bench::BenchArgs),
    /// Combine the parts of a render split over machines (`pt render --sample-range`) into
    /// the image of the full render.
    Merge(merge::MergeArgs),
    /// Re-create one lecture's figures and tables into OUT/STAGE/ (images, a log-log plot
    /// of error against samples, table.md).
    Figures(figures::FiguresArgs),
    /// Render every stage's pictures at a small budget into out/ with an index.html
    /// (the default command).
    Tour(tour::TourArgs),
}

/// Parses the command line, runs the command and returns the process's exit code.
pub fn main() -> ExitCode {
    let command = Cli::command()
        .mut_subcommand("render", options::add_stage_options)
        .mut_subcommand("reference", options::add_stage_options);
    let matches = command.get_matches();
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    let result = match cli
        .command
        .unwrap_or(Command::Tour(tour::TourArgs::default()))
    {
        Command::Stages { params } => {
            stages::print_list(params);
            Ok(())
        }
        Command::Scenes => {
            scenes::print_list();
            Ok(())
        }
        Command::Render(args) => {
            let sub = matches
                .subcommand_matches("render")
                .expect("the render subcommand was parsed");
            render_cmd::run(&args, &options::given_stage_options(sub))
        }
        Command::Compare(args) => compare::run(&args),
        Command::Reference(args) => {
            let sub = matches
                .subcommand_matches("reference")
                .expect("the reference subcommand was parsed");
            reference::run(&args, &options::given_stage_options(sub))
        }
        Command::Bench(args) => bench::run(&args),
        Command::Merge(args) => merge::run(&args),
        Command::Figures(args) => figures::run(&args),
        Command::Tour(args) => tour::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            match e {
                CliError::Usage(_) => ExitCode::from(2),
                CliError::Failed(_) => ExitCode::from(1),
            }
        }
    }
}

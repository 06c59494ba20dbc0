//! `pt`: render, compare, make the lectures' figures and tour every stage of the lecture.
//!
//! Exit codes: 0 success, 1 failure while working (e.g. a file could not be written),
//! 2 bad input (unknown scene, stage or option value; malformed scene file).

mod compare;
mod error;
mod figures;
mod plot;
mod render_cmd;
mod report;
mod scenes;
mod stages;
mod tour;

use clap::{Parser, Subcommand};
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
    Stages,
    /// List the built-in scenes.
    Scenes,
    /// Render one image.
    Render(render_cmd::RenderArgs),
    /// Compare two images: MSE, relMSE, mean absolute error and both means.
    Compare(compare::CompareArgs),
    /// Re-create one lecture's figures and tables into OUT/STAGE/ (images, a log-log plot
    /// of error against samples, table.md).
    Figures(figures::FiguresArgs),
    /// Render every stage's pictures at a small budget into out/ with an index.html
    /// (the default command).
    Tour(tour::TourArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli
        .command
        .unwrap_or(Command::Tour(tour::TourArgs::default()))
    {
        Command::Stages => {
            stages::print_list();
            Ok(())
        }
        Command::Scenes => {
            scenes::print_list();
            Ok(())
        }
        Command::Render(args) => render_cmd::run(&args),
        Command::Compare(args) => compare::run(&args),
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

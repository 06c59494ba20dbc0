//! The stage options on the command line: one flag per parameter name of any stage,
//! generated from the stages' tables, handed to the chosen stage only when given.

use crate::stages::STAGES;
use clap::parser::ValueSource;
use clap::{Arg, ArgMatches, Command};
use pt_core::params::Param;

/// Every parameter name of any stage, in first-appearance order, with the stages that take
/// it and their parameters.
fn parameters() -> Vec<(&'static str, Vec<(&'static str, &'static Param)>)> {
    let mut names: Vec<(&'static str, Vec<(&'static str, &'static Param)>)> = Vec::new();
    for e in STAGES {
        for p in e.stage.params {
            match names.iter_mut().find(|(n, _)| *n == p.name) {
                Some((_, takers)) => takers.push((e.stage.name, p)),
                None => names.push((p.name, vec![(e.stage.name, p)])),
            }
        }
    }
    names
}

/// Adds a `--NAME VALUE` flag for every stage parameter to `command`, with help text from
/// the tables: per group of stages that share its meaning and default, the stages, the
/// meaning, the values and the default.
pub fn add_stage_options(mut command: Command) -> Command {
    for (name, takers) in parameters() {
        let mut groups: Vec<(Vec<&str>, &Param)> = Vec::new();
        for (stage, p) in takers {
            match groups
                .iter_mut()
                .find(|(_, q)| q.help == p.help && q.default == p.default)
            {
                Some((stages, _)) => stages.push(stage),
                None => groups.push((vec![stage], p)),
            }
        }
        let help: Vec<String> = groups
            .iter()
            .map(|(stages, p)| {
                format!(
                    "{}: {} [values: {}] [default: {}]",
                    stages.join(", "),
                    p.help,
                    p.kind.syntax(),
                    p.default
                )
            })
            .collect();
        command = command.arg(
            Arg::new(name)
                .long(name)
                .value_name("VALUE")
                .allow_negative_numbers(true)
                .help_heading("Stage options (see `pt stages --params`)")
                .help(help.join("\n")),
        );
    }
    command
}

/// The stage options given on the command line, as (name, value) pairs.
pub fn given_stage_options(matches: &ArgMatches) -> Vec<(String, String)> {
    parameters()
        .into_iter()
        .filter(|(name, _)| matches.value_source(name) == Some(ValueSource::CommandLine))
        .filter_map(|(name, _)| {
            matches
                .get_one::<String>(name)
                .map(|v| (name.to_string(), v.clone()))
        })
        .collect()
}

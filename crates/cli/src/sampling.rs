//! The sampling options `pt render` and `pt bench` share: the sample generator and adaptive
//! sampling. They are render settings, not stage parameters: every stage takes them.

use crate::error::{CliError, usage};
use clap::Args;
use pt_core::SamplerKind;
use pt_core::render::{Adaptive, RenderSettings};

/// Samples every pixel takes before adaptive sampling first estimates its error.
pub const DEFAULT_MIN_SPP: u32 = 16;

/// `--sampler`, `--target-relerr` and `--min-spp`.
#[derive(Args, Debug, Clone, Default, PartialEq)]
pub struct SamplingArgs {
    /// Sample generator: independent (PCG32), stratified (jittered strata over --spp) or
    /// sobol (Owen-scrambled Sobol points, progressive). Default: sobol.
    #[arg(long, value_parser = parse_sampler)]
    pub sampler: Option<SamplerKind>,
    /// Adaptive sampling: stop sampling a pixel once its estimated relative standard error
    /// is at most this (after --min-spp samples; see docs/sampling.md).
    #[arg(long, value_name = "E")]
    pub target_relerr: Option<f64>,
    /// With --target-relerr: samples every pixel takes before its error is first estimated.
    #[arg(long, value_name = "N", requires = "target_relerr")]
    pub min_spp: Option<u32>,
}

fn parse_sampler(s: &str) -> Result<SamplerKind, String> {
    s.parse()
        .map_err(|e: pt_core::sampler::UnknownSampler| e.to_string())
}

/// The names of the options of [`SamplingArgs`], as a bench variant may give them.
const NAMES: [&str; 3] = ["sampler", "target-relerr", "min-spp"];

impl SamplingArgs {
    /// `settings` with these options applied (unset options keep the settings' values).
    pub fn apply(&self, settings: RenderSettings) -> Result<RenderSettings, CliError> {
        let adaptive = match (self.target_relerr, self.min_spp) {
            (Some(e), n) => Some(
                Adaptive::new(e, n.unwrap_or(DEFAULT_MIN_SPP))
                    .map_err(|err| usage(err.to_string()))?,
            ),
            (None, Some(n)) => {
                return Err(usage(format!("--min-spp {n}: needs --target-relerr")));
            }
            (None, None) => settings.adaptive,
        };
        Ok(RenderSettings {
            sampler: self.sampler.unwrap_or(settings.sampler),
            adaptive,
            ..settings
        })
    }

    /// These options overridden by the sampling options among a bench variant's `given`
    /// options, which are removed from `given`.
    pub fn take_from(&self, given: &mut Vec<(String, String)>) -> Result<SamplingArgs, CliError> {
        let mut out = self.clone();
        for (name, value) in given.iter().filter(|(n, _)| NAMES.contains(&n.as_str())) {
            match name.as_str() {
                "sampler" => out.sampler = Some(parse_sampler(value).map_err(usage)?),
                "target-relerr" => {
                    out.target_relerr = Some(value.parse().map_err(|_| {
                        usage(format!("--target-relerr {value}: expected a number"))
                    })?);
                }
                _ => {
                    out.min_spp = Some(value.parse().map_err(|_| {
                        usage(format!("--min-spp {value}: expected a whole number"))
                    })?);
                }
            }
        }
        given.retain(|(n, _)| !NAMES.contains(&n.as_str()));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variant_options_override_and_leave_the_stage_options() {
        let base = SamplingArgs {
            sampler: Some(SamplerKind::Independent),
            ..SamplingArgs::default()
        };
        let mut given = vec![
            ("rr".to_string(), "throughput".to_string()),
            ("sampler".to_string(), "sobol".to_string()),
            ("target-relerr".to_string(), "0.05".to_string()),
        ];
        let s = base.take_from(&mut given).expect("valid");
        assert_eq!(given, [("rr".to_string(), "throughput".to_string())]);
        assert_eq!(s.sampler, Some(SamplerKind::Sobol));
        let settings = s.apply(RenderSettings::new(4, 4, 64)).expect("valid");
        assert_eq!(
            settings.adaptive,
            Some(Adaptive::new(0.05, DEFAULT_MIN_SPP).unwrap())
        );
    }

    #[test]
    fn bad_values_are_named() {
        let mut given = vec![("sampler".to_string(), "halton".to_string())];
        let err = SamplingArgs::default().take_from(&mut given).unwrap_err();
        assert!(err.to_string().contains("'halton'"), "{err}");
        let bad = SamplingArgs {
            target_relerr: Some(-1.0),
            ..SamplingArgs::default()
        };
        let err = bad.apply(RenderSettings::new(4, 4, 4)).unwrap_err();
        assert!(err.to_string().contains("--target-relerr -1"), "{err}");
        let one = SamplingArgs {
            target_relerr: Some(0.1),
            min_spp: Some(1),
            ..SamplingArgs::default()
        };
        let err = one.apply(RenderSettings::new(4, 4, 4)).unwrap_err();
        assert!(err.to_string().contains("--min-spp 1"), "{err}");
    }
}

//! The termination rules: the probability `q` of ending a path after a bounce.

use iterative_pt::policy::Termination;
use iterative_pt::pt_core::Rgb;

/// How `q` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// No roulette: only `max_depth` ends a path.
    None,
    /// The lecture's first version, a constant `q` (`fixed:0.25` is its pseudo-code,
    /// `fixed:0.9` its "terminate 90%").
    Fixed(f32),
    /// The lecture's second version made correct: `q = max(0, 1 - max(beta eta_scale))`
    /// ([`throughput_q`]).
    Throughput,
    /// The lecture's second version as written, `q = 1 - max(beta)`, with `beta /= 1 - q`
    /// even where `q < 0`: biased wherever `max(beta) > 1` (after leaving glass, whose
    /// `1 / eta^2` factors `beta` carries).
    Lecture,
    /// Mitsuba 3's rule: survive with probability `min(max(beta) eta_scale, 0.95)`.
    Mitsuba,
}

impl Rule {
    /// The syntax of `--rr`, for help texts.
    pub const SYNTAX: &'static str = "none|fixed:Q|throughput|lecture|mitsuba";

    /// The rule `--rr` names, or what is wrong with the text.
    pub fn parse(text: &str) -> Result<Rule, String> {
        Ok(match text {
            "none" => Rule::None,
            "throughput" => Rule::Throughput,
            "lecture" => Rule::Lecture,
            "mitsuba" => Rule::Mitsuba,
            _ => {
                let Some(q) = text.strip_prefix("fixed:") else {
                    return Err(format!("expected {}", Rule::SYNTAX));
                };
                match q.parse::<f32>() {
                    Ok(q) if (0.0..1.0).contains(&q) => Rule::Fixed(q),
                    _ => {
                        return Err(format!(
                            "fixed:Q needs a termination probability 0 <= Q < 1, got `{q}`"
                        ));
                    }
                }
            }
        })
    }

    /// The command-line text of the rule.
    pub fn name(self) -> String {
        match self {
            Rule::None => "none".into(),
            Rule::Fixed(q) => format!("fixed:{q}"),
            Rule::Throughput => "throughput".into(),
            Rule::Lecture => "lecture".into(),
            Rule::Mitsuba => "mitsuba".into(),
        }
    }
}

// ANCHOR: throughput_q
/// The throughput rule: `q = max(0, 1 - max(beta eta_scale))`, or `None` where that is 0.
///
/// `beta` estimates how much a path can still contribute: high throughput, low termination
/// probability. `beta` carries a factor `1 / eta^2` for every boundary crossed into a denser
/// medium (and `eta^2` for every one out of it); `eta_scale` undoes them, so a path inside
/// glass is not ended for a change of radiance it will get back when it leaves. A path whose
/// `max(beta eta_scale)` is at least 1 plays no roulette (no random number is drawn).
pub fn throughput_q(beta: Rgb, eta_scale: f32) -> Option<f32> {
    // EXERCISE: throughput_q
    let survival = (beta * eta_scale).max_component();
    (survival < 1.0).then(|| 1.0 - survival.max(0.0))
    // EXERCISE_END
}
// ANCHOR_END: throughput_q

/// Mitsuba 3's largest survival probability: even a path of high throughput ends with
/// probability 0.05 after each bounce past its `rr_depth`.
const MITSUBA_MAX_SURVIVAL: f32 = 0.95;

/// Russian roulette as a [`Termination`] policy of stage 4's loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roulette {
    /// How `q` is chosen.
    pub rule: Rule,
    /// The first `min_depth` bounces of a path never end by roulette.
    pub min_depth: u32,
}

impl Termination for Roulette {
    // ANCHOR: roulette_q
    #[inline]
    fn q(
        &self,
        depth: u32,
        beta: Rgb,
        eta_scale: f32,
        _: impl FnOnce() -> Option<f32>,
    ) -> Option<f32> {
        if depth <= self.min_depth {
            return None;
        }
        match self.rule {
            Rule::None => None,
            Rule::Fixed(q) => Some(q),
            Rule::Throughput => throughput_q(beta, eta_scale),
            Rule::Lecture => Some(1.0 - beta.max_component()),
            Rule::Mitsuba => {
                let survival = (beta.max_component() * eta_scale).min(MITSUBA_MAX_SURVIVAL);
                Some(1.0 - survival.max(0.0))
            }
        }
    }
    // ANCHOR_END: roulette_q

    fn name(&self) -> String {
        match self.rule {
            Rule::None => String::new(),
            rule => format!("-rr-{}-m{}", rule.name(), self.min_depth),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use pt_testkit::random::uniform;

    /// Beta spread over many magnitudes: from 1e-6 to 1e3 per channel, log-uniform.
    fn beta() -> impl Strategy<Value = Rgb> {
        (uniform(-6.0, 3.0), uniform(-6.0, 3.0), uniform(-6.0, 3.0))
            .prop_map(|(r, g, b)| Rgb::new(10f32.powf(r), 10f32.powf(g), 10f32.powf(b)))
    }

    /// `eta_scale` after a few crossings of glass of index up to 2.5, either way.
    fn eta_scale() -> impl Strategy<Value = f32> {
        uniform(-4.0, 4.0).prop_map(|e| 2.5f32.powf(e))
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

        /// The correct rules keep `q` in `[0, 1]` and the survivors' weight `beta / (1 - q)`
        /// finite (where a path can survive, `q < 1`).
        #[test]
        fn q_is_a_probability_and_survivors_stay_finite(
            beta in beta(),
            eta_scale in eta_scale(),
            depth in 0u32..20,
            fixed in uniform(0.0, 0.999),
        ) {
            for rule in [Rule::Fixed(fixed), Rule::Throughput, Rule::Mitsuba] {
                let r = Roulette { rule, min_depth: 1 };
                if let Some(q) = r.q(depth, beta, eta_scale, || None) {
                    prop_assert!((0.0..=1.0).contains(&q), "{rule:?}: q = {q}");
                    if q < 1.0 {
                        let survivor = beta / (1.0 - q);
                        prop_assert!(survivor.is_finite(), "{rule:?}: {survivor:?}");
                    }
                }
            }
        }
    }

    /// The lecture's literal rule is not a probability where `max(beta) > 1`, and the
    /// throughput rule plays no roulette there.
    #[test]
    fn the_literal_rule_goes_negative_above_one() {
        let beta = Rgb::splat(2.25);
        let lecture = Roulette {
            rule: Rule::Lecture,
            min_depth: 0,
        };
        assert_eq!(lecture.q(1, beta, 1.0, || None), Some(-1.25));
        let throughput = Roulette {
            rule: Rule::Throughput,
            min_depth: 0,
        };
        assert_eq!(throughput.q(1, beta, 1.0, || None), None);
        // Inside glass (beta carries 1 / 2.25, eta_scale 2.25) the throughput rule sees 1.
        assert_eq!(throughput.q(1, Rgb::splat(1.0 / 2.25), 2.25, || None), None);
    }

    /// No roulette in the first `min_depth` bounces; Mitsuba's rule never lets a path
    /// survive with certainty.
    #[test]
    fn minimum_depth_and_mitsuba_cap() {
        let r = Roulette {
            rule: Rule::Fixed(0.5),
            min_depth: 2,
        };
        assert_eq!(r.q(1, Rgb::WHITE, 1.0, || None), None);
        assert_eq!(r.q(2, Rgb::WHITE, 1.0, || None), None);
        assert_eq!(r.q(3, Rgb::WHITE, 1.0, || None), Some(0.5));
        let m = Roulette {
            rule: Rule::Mitsuba,
            min_depth: 0,
        };
        let q = m.q(1, Rgb::splat(10.0), 1.0, || None).expect("played");
        assert!((q - 0.05).abs() < 1e-6, "{q}");
    }

    #[test]
    fn rules_parse_and_refuse() {
        assert_eq!(Rule::parse("fixed:0.25"), Ok(Rule::Fixed(0.25)));
        assert_eq!(Rule::parse("throughput"), Ok(Rule::Throughput));
        for bad in ["fixed:1", "fixed:-0.1", "fixed:x", "fixed:", "always", ""] {
            assert!(Rule::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(Rule::parse(&Rule::Fixed(0.9).name()), Ok(Rule::Fixed(0.9)));
    }
}

//! Choosing the one light that a light sample goes to (pbrt-v4's `LightSampler`).
//!
//! An estimator asks for a light at its shading point and learns the probability of the
//! choice; MIS asks for the probability that a given light would have been chosen. The
//! shading point is part of both questions so that samplers that depend on it (a light BVH,
//! reservoirs) fit the same interface.

use crate::distribution::Distribution1D;
use crate::light::LightSelect;
use crate::sampler::Sampler;
use crate::scene::Scene;
use glam::Vec3;

/// A light chosen for a light sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledLight {
    /// Index into [`Scene::lights`].
    pub light: usize,
    /// Probability with which it was chosen.
    pub pmf: f32,
}

/// How a light is chosen.
#[derive(Clone, Debug)]
pub enum LightSampler {
    /// Every one of `count` lights with probability `1 / count`.
    Uniform {
        /// Number of lights.
        count: usize,
    },
    /// Proportionally to each light's emitted power.
    Power(Distribution1D),
}

impl LightSampler {
    /// The sampler `select` names, for the lights of `scene`.
    pub fn new(scene: &Scene, select: LightSelect) -> Self {
        let count = scene.lights.len();
        match select {
            LightSelect::Uniform => LightSampler::Uniform { count },
            LightSelect::Power if count == 0 => LightSampler::Uniform { count },
            LightSelect::Power => {
                LightSampler::Power(Distribution1D::new(&relative(&powers(scene))))
            }
        }
    }

    /// Proportionally to power, like [`LightSelect::Power`], but never the environment: for
    /// an ambient term that stands in for the environment's light (Whitted's). Chooses no
    /// light if nothing else emits.
    pub fn by_power_without_environment(scene: &Scene) -> Self {
        let mut power = powers(scene);
        if let Some(env) = scene.environment {
            power[env] = 0.0;
        }
        if power.iter().all(|&p| p == 0.0) {
            LightSampler::Uniform { count: 0 }
        } else {
            LightSampler::Power(Distribution1D::new(&relative(&power)))
        }
    }

    /// The uniform number [`LightSampler::sample`] chooses with, from the next dimension of
    /// `sampler`. Where there is at most one light to choose from, every number makes the
    /// same choice: the dimension is opened without computing its number, so that every
    /// later number is the one it would have been.
    #[inline]
    pub fn next_choice(&self, sampler: &mut Sampler) -> f32 {
        let choices = match self {
            LightSampler::Uniform { count } => *count,
            LightSampler::Power(d) => d.len(),
        };
        if choices > 1 {
            sampler.next_1d()
        } else {
            sampler.skip_1d();
            0.0
        }
    }

    /// Chooses a light for a shading point at `p` with the uniform number `u`; `None` if
    /// the scene has no lights.
    #[inline]
    pub fn sample(&self, _p: Vec3, u: f32) -> Option<SampledLight> {
        match self {
            LightSampler::Uniform { count: 0 } => None,
            LightSampler::Uniform { count } => {
                let light = ((u * *count as f32) as usize).min(count - 1);
                Some(SampledLight {
                    light,
                    pmf: 1.0 / *count as f32,
                })
            }
            LightSampler::Power(d) => {
                let (light, pmf, _) = d.sample_discrete(u);
                Some(SampledLight { light, pmf })
            }
        }
    }

    /// The probability that [`LightSampler::sample`] chooses `light` for a shading point at
    /// `p` (meaningless for a sampler that chooses no light).
    #[inline]
    pub fn pmf(&self, _p: Vec3, light: usize) -> f32 {
        match self {
            LightSampler::Uniform { count } => 1.0 / *count as f32,
            LightSampler::Power(d) => d.pmf(light),
        }
    }
}

/// The emitted power of every light of `scene`, for choosing by power. A light whose power
/// is not finite or not positive gets 0: it cannot be chosen.
fn powers(scene: &Scene) -> Vec<f64> {
    (0..scene.lights.len())
        .map(|i| {
            let power = scene.light_power(i);
            if power.is_finite() {
                power.max(0.0)
            } else {
                0.0
            }
        })
        .collect()
}

/// `power` divided by its largest value, so that it fits an f32 whatever the scene's units
/// (choosing by power needs only the ratios).
fn relative(power: &[f64]) -> Vec<f32> {
    let largest = power.iter().copied().fold(0.0f64, f64::max);
    if largest == 0.0 {
        return vec![0.0; power.len()];
    }
    power.iter().map(|&p| (p / largest) as f32).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;

    /// Both samplers' probabilities sum to 1 and agree with what they sample: on
    /// `many-lights` (25 lights, one 200 times brighter), 10^5 stratified choices per
    /// sampler give each light's frequency within 1e-4 of its pmf (stratified numbers make
    /// the frequency exact up to one sample per cell edge).
    #[test]
    fn probabilities_match_choices() {
        let scene = builtin::load("many-lights").expect("built-in");
        for select in [LightSelect::Uniform, LightSelect::Power] {
            let s = LightSampler::new(&scene, select);
            let n = scene.lights.len();
            let total: f32 = (0..n).map(|i| s.pmf(Vec3::ZERO, i)).sum();
            assert!((total - 1.0).abs() < 1e-5, "{select:?}: {total}");
            let draws = 100_000;
            let mut counts = vec![0u32; n];
            for k in 0..draws {
                let u = (k as f32 + 0.5) / draws as f32;
                let c = s.sample(Vec3::ZERO, u).expect("lights exist");
                assert_eq!(c.pmf, s.pmf(Vec3::ZERO, c.light));
                counts[c.light] += 1;
            }
            for (i, &c) in counts.iter().enumerate() {
                let f = c as f32 / draws as f32;
                assert!(
                    (f - s.pmf(Vec3::ZERO, i)).abs() < 1e-4,
                    "{select:?} light {i}"
                );
            }
        }
        let by_power = LightSampler::new(&scene, LightSelect::Power);
        let bright = (0..scene.lights.len())
            .map(|i| by_power.pmf(Vec3::ZERO, i))
            .fold(0.0f32, f32::max);
        assert!(bright > 0.85, "the bright light dominates: {bright}");
    }

    /// Without the environment: on `whitted` (a point light and a sky) the point light is
    /// always chosen; on `furnace` (only a sky) no light is; on `cornell` (no environment)
    /// the choice is that of [`LightSelect::Power`].
    #[test]
    fn without_the_environment_the_sky_is_never_chosen() {
        let whitted = builtin::load("whitted").expect("built-in");
        let env = whitted.environment.expect("whitted has a sky");
        let s = LightSampler::by_power_without_environment(&whitted);
        for k in 0..1000 {
            let u = (k as f32 + 0.5) / 1000.0;
            let c = s.sample(Vec3::ZERO, u).expect("the point light");
            assert!(c.light != env && c.pmf == 1.0, "{c:?}");
        }
        let furnace = builtin::load("furnace").expect("built-in");
        let none = LightSampler::by_power_without_environment(&furnace);
        assert_eq!(none.sample(Vec3::ZERO, 0.5), None);
        let cornell = builtin::load("cornell").expect("built-in");
        let (a, b) = (
            LightSampler::by_power_without_environment(&cornell),
            LightSampler::new(&cornell, LightSelect::Power),
        );
        assert_eq!(a.sample(Vec3::ZERO, 0.3), b.sample(Vec3::ZERO, 0.3));
    }
}

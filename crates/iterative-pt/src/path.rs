//! The path loop.

use crate::policy::{
    BsdfDirections, DirectionSampler, NoRecorder, NoTermination, Recorder, Termination,
};
use recursive_pt::mc_estimator::estimators::light_sample_mis;
use recursive_pt::mc_estimator::shading::Seen;
use recursive_pt::mc_estimator::{Heuristic, ShadingPoint};
use recursive_pt::pt_core::glam::Vec3;
use recursive_pt::pt_core::light::LightSelect;
use recursive_pt::pt_core::light_sampler::LightSampler;
use recursive_pt::pt_core::material::BsdfSample;
use recursive_pt::pt_core::params::depth_name;
use recursive_pt::pt_core::{Integrator, Ray, Rgb, Sampler, Scene};

/// Which estimators the loop combines at each vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Sampling {
    /// Light sampling and direction sampling, weighted by the power heuristic.
    #[default]
    Mis,
    /// Light sampling for direct light, emission counted only by camera rays and after
    /// specular bounces (stage 3's `DirectIndirect`).
    NeeOnly,
    /// Direction sampling only, emission counted at every hit (stage 3's `Kajiya`).
    BsdfOnly,
}

impl Sampling {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Sampling::Mis => "mis",
            Sampling::NeeOnly => "nee",
            Sampling::BsdfOnly => "bsdf",
        }
    }
}

/// The iterative path tracer:
///
/// ```text
/// L ≈ sum over vertices x_k of beta_k (w_e Le(x_k) + w_l Ld(x_k)),
/// beta_0 = 1,  beta_{k+1} = beta_k fr(x_k) |cos(theta_k)| / p(w_k)
/// ```
///
/// with MIS weights `w_e` (emission found by the direction sample) and `w_l` (light sample)
/// chosen by [`Sampling`]. Generic over when to stop (`T`), how to choose directions (`D`) and
/// what to record (`R`); the defaults reproduce stage 3.
#[derive(Clone, Debug)]
pub struct PathTracer<T = NoTermination, D = BsdfDirections, R = NoRecorder> {
    /// Longest path kept, in bounces.
    pub max_depth: u32,
    /// Estimators combined at each vertex.
    pub sampling: Sampling,
    /// How light sampling chooses a light.
    pub lights: LightSampler,
    /// When to stop early.
    pub termination: T,
    /// How to continue.
    pub directions: D,
    /// What to record.
    pub recorder: R,
}

impl PathTracer {
    /// The stage 4 default for `scene`: lights chosen by power, no early termination.
    pub fn new(scene: &Scene, max_depth: u32, sampling: Sampling) -> Self {
        PathTracer {
            max_depth,
            sampling,
            lights: LightSampler::new(scene, LightSelect::Power),
            termination: NoTermination,
            directions: BsdfDirections,
            recorder: NoRecorder,
        }
    }
}

// ANCHOR: bounce
/// The previous vertex of a path as the weight of the emission its direction sample finds
/// needs it; the loop keeps an `Option<Previous>`, `None` for the camera and after a
/// specular bounce (emission found there counts in full). Public, with public fields, so
/// that the student tree, where the functions that make and read it are exercises, has no
/// dead code.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Previous {
    /// Its position.
    pub p: Vec3,
    /// The solid-angle density with which it sampled the direction the path left it in.
    pub pdf: f32,
}

/// The path leaves the vertex at `p` along the direction sample `s`: returns the path
/// throughput `beta_{k+1}` after this bounce (`beta` is `beta_k`), and the vertex as the
/// weight of the next emission needs it (`None` after a specular bounce).
#[inline]
fn bounce(beta: Rgb, p: Vec3, s: &BsdfSample) -> (Rgb, Option<Previous>) {
    // EXERCISE: path_throughput
    let prev = (!s.delta).then_some(Previous { p, pdf: s.pdf });
    (beta * s.weight, prev)
    // EXERCISE_END
}
// ANCHOR_END: bounce

impl<T: Termination, D: DirectionSampler, R: Recorder> PathTracer<T, D, R> {
    // ANCHOR: emission_weight
    /// The weight of emission `seen` along `wi` by a path whose previous vertex was `prev`:
    /// 1 where no light sample could have found it (camera rays, specular bounces, BSDF
    /// sampling only), 0 where NEE alone counts it, the MIS weight of the direction sample
    /// against light sampling otherwise.
    #[inline]
    fn emission_weight(&self, scene: &Scene, prev: Option<Previous>, seen: &Seen, wi: Vec3) -> f32 {
        // EXERCISE: emission_weight
        use recursive_pt::mc_estimator::estimators::emission_mis_weight;
        match (self.sampling, prev) {
            (Sampling::BsdfOnly, _) | (_, None) => 1.0,
            (Sampling::NeeOnly, Some(_)) => 0.0,
            (Sampling::Mis, Some(v)) => {
                emission_mis_weight(scene, &self.lights, v.p, seen, wi, v.pdf, Heuristic::Power)
            }
        }
        // EXERCISE_END
    }
    // ANCHOR_END: emission_weight

    /// Direct light at `sp` from one light sample, weighted against the direction sampler
    /// (whose lookup there is `local`).
    #[inline]
    fn direct(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        local: D::Local,
        sampler: &mut Sampler,
    ) -> Rgb {
        let heuristic = Heuristic::Power;
        match self.sampling {
            Sampling::BsdfOnly => Rgb::BLACK,
            // A zero competing density makes the power heuristic weight 1: plain NEE.
            Sampling::NeeOnly => {
                light_sample_mis(scene, &self.lights, sp, heuristic, |_| 0.0, sampler)
            }
            Sampling::Mis => {
                let directions = &self.directions;
                light_sample_mis(
                    scene,
                    &self.lights,
                    sp,
                    heuristic,
                    |wi| directions.pdf(sp, local, wi),
                    sampler,
                )
            }
        }
    }
}

impl<T: Termination, D: DirectionSampler, R: Recorder> PathTracer<T, D, R> {
    // ANCHOR: path_loop
    /// One path from `camera_ray`: its radiance estimate, and what the recorder recorded
    /// along it. `pixel` is an estimate of the value of the path's pixel from earlier
    /// samples, if there is one, against which roulette may weigh what the path can still
    /// bring ([`Termination::q`]'s `expected`).
    ///
    /// Always inlined: each stage calls it from one place, and path guiding's recorder state
    /// (a fixed array of vertices) is then written where the caller keeps it instead of
    /// being copied out (stage 6: -1.1% instructions; stage 5 unchanged).
    #[inline(always)]
    pub fn trace(
        &self,
        camera_ray: &Ray,
        pixel: Option<f32>,
        scene: &Scene,
        sampler: &mut Sampler,
    ) -> (Rgb, R::Path) {
        let mut l = Rgb::BLACK;
        let mut beta = Rgb::WHITE;
        let mut eta_scale = 1.0;
        let mut ray = *camera_ray;
        let mut prev: Option<Previous> = None;
        let mut path = R::Path::default();
        let mut depth = 0;
        loop {
            // Find the next vertex; an escaping path sees the environment.
            let Some(hit) = scene.intersect(&ray) else {
                let le = scene.env_le(ray.d);
                if !le.is_black() {
                    let w = self.emission_weight(scene, prev, &Seen::Environment { le }, ray.d);
                    let c = beta * le * w;
                    self.recorder.radiance(&mut path, c);
                    l += c;
                }
                break;
            };
            let wo = -ray.d.normalize();

            // Add emission found by the direction sample (or the camera).
            let le = scene.le(&hit, wo);
            if !le.is_black() {
                let w = self.emission_weight(scene, prev, &Seen::Surface { hit, le }, -wo);
                let c = beta * le * w;
                self.recorder.radiance(&mut path, c);
                l += c;
            }
            if depth == self.max_depth {
                break;
            }

            // Add direct light by light sampling: beta * Ld.
            let sp = ShadingPoint::new(scene, hit, wo);
            let local = self.directions.local(&sp);
            let ld = self.direct(scene, &sp, local, sampler);
            if !ld.is_black() {
                let c = beta * ld;
                self.recorder.radiance(&mut path, c);
                l += c;
            }

            // Sample the next direction and update the path throughput.
            let Some(s) = self.directions.sample(&sp, local, sampler) else {
                break;
            };
            self.recorder.vertex(&mut path, &sp, &s, beta);
            (beta, prev) = bounce(beta, hit.p, &s);
            eta_scale *= s.eta * s.eta;
            depth += 1;

            // ANCHOR: roulette
            // Possibly terminate the path with Russian roulette: end it with probability q,
            // else divide beta by the survival probability 1 - q.
            if beta.is_black() {
                break;
            }
            let expected = || {
                let li = self.directions.incident(&sp, local, s.wi)?;
                Some(beta.average() * li / pixel?)
            };
            if let Some(q) = self.termination.q(depth, beta, eta_scale, expected) {
                if sampler.next_1d() < q {
                    break;
                }
                beta /= 1.0 - q;
            }
            // ANCHOR_END: roulette
            ray = hit.spawn_ray(s.wi);
        }
        (l, path)
    }
    // ANCHOR_END: path_loop
}

impl<T: Termination, D: DirectionSampler, R: Recorder> Integrator for PathTracer<T, D, R> {
    fn name(&self) -> String {
        format!(
            "path-{}-d{}{}{}",
            self.sampling.name(),
            depth_name(self.max_depth),
            self.termination.name(),
            self.directions.name()
        )
    }

    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb {
        self.trace(ray, None, scene, sampler).0
    }
}

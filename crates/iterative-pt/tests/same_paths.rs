//! Lecture 4, section 1: with the same random numbers the loop traces the same paths as
//! lecture 3's recursion — BSDF sampling only as Kajiya everywhere, NEE only as direct +
//! indirect only where no vertex is a delta BSDF. At a mirror or glass vertex
//! `light_sample_mis` draws its three numbers before it returns black, while direct +
//! indirect skips its light sample there without drawing, so after the first specular
//! vertex the two use different numbers and follow different paths.

use iterative_pt::pt_core::builtin;
use iterative_pt::pt_core::camera::Camera;
use iterative_pt::pt_core::glam::Vec2;
use iterative_pt::pt_core::{Integrator, Sampler, Scene};
use iterative_pt::recursive_pt::{DirectIndirect, Kajiya};
use iterative_pt::{PathTracer, Sampling};

/// How many of 16 x 16 pixel-centre rays times 4 samples (seed 9) give `a` and `b` values
/// that differ by more than f32 rounding can explain (1e-4 relative to the larger).
fn samples_that_differ(scene: &Scene, a: &dyn Integrator, b: &dyn Integrator) -> usize {
    let (w, h) = (16, 16);
    let camera = Camera::new(&scene.camera, w, h);
    let mut differ = 0;
    for pixel in 0..w * h {
        let film = Vec2::new((pixel % w) as f32 + 0.5, (pixel / w) as f32 + 0.5);
        let ray = camera.ray(film, Vec2::ZERO);
        for i in 0..4 {
            let sampler = || Sampler::new(9, u64::from(pixel), i);
            let (x, y) = (
                a.li(&ray, scene, &mut sampler()),
                b.li(&ray, scene, &mut sampler()),
            );
            let scale = 1.0 + x.max_component().max(y.max_component());
            differ += usize::from((x - y).0.abs().max_element() > 1e-4 * scale);
        }
    }
    differ
}

/// At max depth 5: the loop with BSDF sampling only equals Kajiya sample by sample on
/// `cornell` and on `cornell-spheres`; with NEE only it equals direct + indirect on
/// `cornell`, but not on `cornell-spheres`, whose mirror and glass spheres shift the random
/// numbers (261 of its 1024 samples differ; the assertion asks for more than 1%).
#[test]
fn the_loop_traces_the_recursions_paths_without_delta_bsdfs() {
    let depth = 5;
    for name in ["cornell", "cornell-spheres"] {
        let scene = builtin::load(name).expect("a built-in scene");
        let loop_bsdf = PathTracer::new(&scene, depth, Sampling::BsdfOnly);
        let kajiya = Kajiya { max_depth: depth };
        assert_eq!(
            samples_that_differ(&scene, &loop_bsdf, &kajiya),
            0,
            "{name}: bsdf"
        );

        let loop_nee = PathTracer::new(&scene, depth, Sampling::NeeOnly);
        let direct_indirect = DirectIndirect::new(&scene, depth);
        let differ = samples_that_differ(&scene, &loop_nee, &direct_indirect);
        if scene.features.delta_bsdfs {
            assert!(
                differ > 16 * 16 * 4 / 100,
                "{name}: only {differ} samples differ"
            );
        } else {
            assert_eq!(differ, 0, "{name}: nee");
        }
    }
}

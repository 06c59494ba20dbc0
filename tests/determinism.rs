//! Rendering is deterministic: the same seed gives bit-identical images for any thread count.

use pt_core::builtin;
use pt_core::sampling::square_to_cosine_hemisphere;
use pt_core::{Integrator, Ray, Rgb, Sampler, Scene};
use pt_tests::render_with;

/// Ambient occlusion: a random integrator that draws several numbers per sample, so any
/// dependence of the random streams on scheduling would show.
struct AmbientOcclusion;

impl Integrator for AmbientOcclusion {
    fn name(&self) -> String {
        "ambient-occlusion".into()
    }

    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb {
        let Some(hit) = scene.intersect(ray) else {
            return Rgb::BLACK;
        };
        let bsdf = scene.bsdf(&hit);
        let mut visible = 0.0;
        for _ in 0..4 {
            let w = bsdf
                .frame
                .to_world(square_to_cosine_hemisphere(sampler.next_2d()));
            let mut r = hit.spawn_ray(w);
            r.t_max = 0.5;
            if !scene.occluded(&r) {
                visible += 0.25;
            }
        }
        Rgb::splat(visible)
    }
}

#[test]
fn one_and_two_threads_give_identical_images() {
    let scene = builtin::cornell();
    let one = render_with(&scene, &AmbientOcclusion, 48, 40, 8, 1);
    let two = render_with(&scene, &AmbientOcclusion, 48, 40, 8, 2);
    assert_eq!(one.film, two.film);
    assert_eq!(one.stats.rays, two.stats.rays);
    // The image is not trivially constant: the test could fail.
    let px = &one.film.pixels;
    assert!(px.iter().any(|p| p.mean()[0] != px[0].mean()[0]));
}

#[test]
fn different_seeds_give_different_images() {
    let scene = builtin::cornell();
    let settings = |seed| pt_core::render::RenderSettings {
        width: 16,
        height: 16,
        spp: 4,
        seed,
        threads: 2,
    };
    let a = pt_core::render::render(&scene, &AmbientOcclusion, &settings(1), &|_, _| {});
    let b = pt_core::render::render(&scene, &AmbientOcclusion, &settings(2), &|_, _| {});
    assert_ne!(a.film, b.film);
}

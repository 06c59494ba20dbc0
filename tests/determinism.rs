//! Rendering is deterministic: the same seed gives bit-identical images for any thread count.

use pt_core::builtin;
use pt_core::render::RenderSettings;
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
    let settings = |seed| RenderSettings {
        seed,
        threads: 2,
        ..RenderSettings::new(16, 16, 4)
    };
    let a = pt_core::render::render(&scene, &AmbientOcclusion, &settings(1), &|_| {});
    let b = pt_core::render::render(&scene, &AmbientOcclusion, &settings(2), &|_| {});
    assert_ne!(a.film, b.film);
}

/// Every variant of every checked stage ([`pt_tests::checked_stages`]) renders
/// bit-identical images on one and on two threads (on `cornell-spheres`, which has mirrors,
/// glass and diffuse walls, and on `env-sun` for the environment strategies), with the same
/// ray counts. Sampling glass calls `refract`, lecture 2's exercise: until whitted is
/// checked, `cornell` stands in for `cornell-spheres`.
#[test]
fn every_stage_is_deterministic_across_thread_counts() {
    let with_specular = if pt_tests::checks("whitted") {
        builtin::cornell_spheres()
    } else {
        builtin::cornell()
    };
    let scenes = [with_specular, builtin::env_sun()];
    let stages = pt_tests::checked_stages();
    let mut compared = 0;
    for entry in stages {
        for options in entry.stage.variants {
            for scene in &scenes {
                let settings = |threads| RenderSettings {
                    threads,
                    seed: 3,
                    ..RenderSettings::new(20, 18, 2)
                };
                let Ok(mut one) = pt_tests::technique(entry.stage.name, options, scene) else {
                    continue; // a variant that refuses the scene (e.g. env without one)
                };
                let mut two = pt_tests::technique(entry.stage.name, options, scene)
                    .expect("the same parameters build twice");
                let a = one.render(scene, &settings(1), &|_| {});
                let b = two.render(scene, &settings(2), &|_| {});
                let what = format!("{} {options} on {}", entry.stage.name, scene.name);
                assert_eq!(a.film, b.film, "{what}");
                assert_eq!(a.stats.rays, b.stats.rays, "{what}");
                compared += 1;
            }
        }
    }
    let variants: usize = stages.iter().map(|e| e.stage.variants.len()).sum();
    assert!(compared >= variants, "only {compared} renders compared");
}

/// Every sampler, and adaptive sampling, gives bit-identical images on one and on two
/// threads, with a sample count that is not a power of two (the path tracer on
/// `cornell-spheres`, whose glass and mirrors draw many dimensions per sample). It runs stage
/// 5, so only where that stage is checked (`just check` of an earlier stage in a student tree
/// would reach lecture 4's exercises).
#[test]
fn every_sampler_is_deterministic_across_thread_counts() {
    if !pt_tests::checks("russian-roulette") {
        return;
    }
    use pt_core::SamplerKind;
    use pt_core::render::Adaptive;
    let scene = builtin::cornell_spheres();
    let adaptive = Some(Adaptive::new(0.2, 2).expect("valid"));
    let cases = SamplerKind::ALL
        .map(|sampler| (sampler, None))
        .into_iter()
        .chain([(SamplerKind::Sobol, adaptive)]);
    for (sampler, adaptive) in cases {
        let settings = |threads| RenderSettings {
            threads,
            seed: 5,
            sampler,
            adaptive,
            ..RenderSettings::new(20, 18, 6)
        };
        let render = |threads| {
            pt_tests::render_stage(
                "russian-roulette",
                "--max-depth 8",
                &scene,
                &settings(threads),
            )
        };
        let (a, b) = (render(1), render(2));
        assert_eq!(a.film, b.film, "{sampler} {adaptive:?}");
        assert_eq!(a.stats.rays, b.stats.rays, "{sampler} {adaptive:?}");
    }
}

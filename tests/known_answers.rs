//! The shared known-answer suite: every stage the command line knows (up to the one
//! `PT_CHECK_UP_TO` names, see [`pt_tests::checked_stages`]), in every variant it lists, on
//! scenes whose answer is known in closed form. A stage's [`Transport`] says which answers
//! apply to it, so a later stage keeps passing what earlier ones passed without a line here.
//!
//! Each check renders a small image through the stage's technique (as `pt render` does) and
//! compares the mean of its pixel means with the answer. Tolerance: within 4 standard errors
//! (two-sided p = 6.3e-5 per check for a correct estimator), plus 1e-4 relative for f32
//! rounding where an estimator has zero variance. Seeds are fixed.

use pt_core::Scene;
use pt_core::builtin;
use pt_core::render::RenderSettings;
use pt_core::technique::{StageError, Technique, Transport};
use pt_testkit::known;

/// Runs `check` on the technique of every variant of every checked stage whose transport is
/// in `transports`, with `--max-depth depth` where the stage takes a depth. Variants that
/// refuse the scene (an environment-only strategy without an environment) are skipped; if
/// any checked stage has one of the transports, at least one technique must run.
fn for_every_technique(
    scene: &Scene,
    depth: u32,
    transports: &[Transport],
    mut check: impl FnMut(&str, &mut dyn Technique),
) {
    let stages: Vec<_> = pt_tests::checked_stages()
        .iter()
        .map(|e| &e.stage)
        .filter(|s| transports.contains(&s.transport))
        .collect();
    if stages.is_empty() {
        return; // a later stage's check runs these answers
    }
    let mut ran = 0;
    for stage in stages {
        for options in stage.variants {
            let options = if stage.takes("max-depth") {
                format!("{options} --max-depth {depth}")
            } else {
                options.to_string()
            };
            let what = format!("{} {options} on {}", stage.name, scene.name);
            match pt_tests::technique(stage.name, &options, scene) {
                Ok(mut t) => check(&what, t.as_mut()),
                Err(StageError::Unsuitable(_)) => continue,
                Err(e) => panic!("{what}: {e}"),
            }
            ran += 1;
        }
    }
    assert!(ran > 0, "no technique ran on {}", scene.name);
}

/// Renders `width` x `height` pixels at `spp` with seed `seed` and checks the image mean
/// against `expected`.
fn check_mean(
    technique: &mut dyn Technique,
    scene: &Scene,
    (width, height, spp, seed): (u32, u32, u32, u64),
    expected: f64,
    what: &str,
) {
    let settings = RenderSettings {
        seed,
        ..RenderSettings::new(width, height, spp)
    };
    let r = technique.render(scene, &settings, &|_| {});
    let (mean, se) = r.film.mean_with_standard_error();
    let tolerance = 4.0 * se + 1e-4 * expected.abs();
    assert!(
        (mean - expected).abs() <= tolerance,
        "{what} ({}): {mean} +- {se} vs {expected}",
        technique.name()
    );
}

/// `furnace`: a convex diffuse sphere of albedo 0.8 in a constant environment of radiance 1
/// reflects exactly 0.8, whatever the depth (its reflected rays never meet it again): 40 000
/// samples per technique.
#[test]
fn furnace_sphere_reflects_its_albedo() {
    let scene = known::furnace();
    let all = [Transport::Direct, Transport::Specular, Transport::Full];
    for_every_technique(&scene, 3, &all, |what, t| {
        check_mean(t, &scene, (8, 8, 625, 1), known::FURNACE_ANSWER, what);
    });
}

/// `plane-light`: the floor under the light's centre reflects `albedo E / pi` with the
/// polygon-formula irradiance E; nothing else reflects (the lamp is black), so every depth
/// gives the same answer. A narrow camera looks straight down at that point: 102 400
/// samples per technique.
#[test]
fn plane_light_matches_the_polygon_formula() {
    let scene = known::plane_light_below_the_light();
    let expected = known::plane_light_answer();
    let all = [Transport::Direct, Transport::Specular, Transport::Full];
    for_every_technique(&scene, 4, &all, |what, t| {
        check_mean(t, &scene, (8, 8, 1600, 2), expected, what);
    });
}

/// `furnace-closed`: inside a closed sphere of albedo a emitting Le = 1, a path tracer with
/// at most d bounces must give `(1 - a^(d+1)) / (1 - a)`, for d in {1, 2, 5, 50} and a in
/// {0.5, 0.9}; direct lighting (and Whitted's tracer, which is direct lighting at diffuse
/// surfaces) gives the first two terms, `1 + a`. The image mean of a 4x4 render at 256 spp,
/// and at 1024 spp for d = 50: there paths may run long before roulette, and an estimate whose
/// weights can exceed 1 per bounce (path guiding's mixture weights `fr cos / q`) is heavy
/// tailed, so that 4096 samples' standard error understates its spread (stage 6 at seed 0:
/// 8.53 +- 0.29 against 9.95, and 9.99 at 16384 spp per pixel).
#[test]
fn closed_furnace_sums_the_bounces() {
    for a in [0.5f64, 0.9] {
        let scene = builtin::load(&format!("furnace-closed:albedo={a}")).expect("valid parameters");
        for d in [1u32, 2, 5, 50] {
            let full = known::closed_furnace_answer(a, d);
            let spp = if d == 50 { 1024 } else { 256 };
            for_every_technique(&scene, d, &[Transport::Full], |what, t| {
                check_mean(t, &scene, (4, 4, spp, 0), full, &format!("{what} a {a}"));
            });
            let direct = [Transport::Direct, Transport::Specular];
            for_every_technique(&scene, d, &direct, |what, t| {
                check_mean(t, &scene, (4, 4, 256, 0), 1.0 + a, &format!("{what} a {a}"));
            });
        }
    }
}

/// A convex mirror (reflectance 0.9) or glass sphere (eta 1.5) alone in a constant
/// environment of radiance 1: a ray that hits the mirror sees the environment once
/// reflected, 0.9; one that hits the glass sees it through any number of refractions and
/// internal reflections, all of weight 1, so 1 once the few paths still inside the sphere
/// after 50 bounces are negligible. Both are seen only after specular bounces, where light
/// sampling finds nothing: the emission rule decides, and the `depth == 0` rule
/// (`--emission camera-only`) sees black in the mirror.
#[test]
fn mirror_and_glass_spheres_in_a_furnace_show_the_environment() {
    let mirror = known::mirror_furnace();
    let d = 50;
    let specular = [Transport::Specular, Transport::Full];
    for_every_technique(&mirror, d, &specular, |what, t| {
        check_mean(t, &mirror, (4, 4, 64, 3), known::MIRROR_REFLECTANCE, what);
    });
    if pt_tests::checks("recursive-pt") {
        let mut camera_only = pt_tests::technique(
            "recursive-pt",
            "--integrator direct-indirect --emission camera-only --max-depth 50",
            &mirror,
        )
        .expect("a valid stage 3 variant");
        check_mean(
            camera_only.as_mut(),
            &mirror,
            (4, 4, 64, 3),
            0.0,
            "camera-only",
        );
    }

    let glass = known::glass_furnace();
    for_every_technique(&glass, d, &[Transport::Full], |what, t| {
        check_mean(t, &glass, (4, 4, 1250, 4), 1.0, what);
    });
}

/// `envmap-floor`: a diffuse floor under an environment map reflects `albedo E / pi` with
/// the irradiance of the map's upper half, summed texel by texel; nothing else reflects, so
/// every depth gives it. Direct-lighting stages find the map by environment importance
/// sampling (or MIS), path tracers by their light samples and BSDF rays: 16 384 samples per
/// technique.
#[test]
fn envmap_floor_reflects_the_upper_hemisphere() {
    let scene = known::envmap_floor();
    let expected = known::envmap_floor_answer();
    let all = [Transport::Direct, Transport::Specular, Transport::Full];
    for_every_technique(&scene, 2, &all, |what, t| {
        check_mean(t, &scene, (8, 8, 256, 5), expected, what);
    });
}

/// Every sampler, at a sample count that is not a power of two (the stratified one
/// stratifying over it), gives the known answers of the closed furnace (albedo 0.9, 5
/// bounces: 4x4 pixels at 100 spp) and of the plane light (8x8 at 100 spp) with the last
/// stage's default variant; same tolerance as above.
#[test]
fn every_sampler_gives_the_known_answers() {
    use pt_core::SamplerKind;
    let Some(last) = pt_tests::checked_stages().last() else {
        return;
    };
    let stage = &last.stage;
    if stage.transport != Transport::Full {
        return; // the per-stage suites above run the earlier stages with the default sampler
    }
    let furnace = builtin::load("furnace-closed:albedo=0.9").expect("valid parameters");
    let plane = known::plane_light_below_the_light();
    let cases = [
        (&furnace, 4, known::closed_furnace_answer(0.9, 5)),
        (&plane, 8, known::plane_light_answer()),
    ];
    for sampler in SamplerKind::ALL {
        for (scene, size, expected) in cases {
            let settings = RenderSettings {
                seed: 7,
                sampler,
                ..RenderSettings::new(size, size, 100)
            };
            let mut t = pt_tests::technique(stage.name, "--max-depth 5", scene)
                .unwrap_or_else(|e| panic!("{}: {e}", stage.name));
            let r = t.render(scene, &settings, &|_| {});
            let (mean, se) = r.film.mean_with_standard_error();
            assert!(
                (mean - expected).abs() <= 4.0 * se + 1e-4 * expected,
                "{sampler} on {}: {mean} +- {se} vs {expected}",
                scene.name
            );
        }
    }
}

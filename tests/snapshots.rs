//! Binary PNG snapshots (64x64, 4 spp) of every built-in scene under the albedo integrator.
//!
//! Review changes with `cargo insta review` (or delete the `.snap` files and re-run with
//! `INSTA_UPDATE=always`), then look at the new PNGs before committing them.

use pt_core::builtin::{self, SCENES};
use pt_core::integrator::{Aov, DebugIntegrator};
use pt_tests::{png_bytes, render_with};

#[test]
fn albedo_of_every_builtin_scene() {
    for (name, _) in SCENES {
        let scene = builtin::load(name).expect("listed scenes exist");
        let r = render_with(&scene, &DebugIntegrator { aov: Aov::Albedo }, 64, 64, 4, 0);
        insta::assert_binary_snapshot!(&format!("albedo-{name}.png"), png_bytes(&r));
    }
}

/// Every mc-estimator strategy on `plane-light` (64x64, 16 spp): the noise pattern of each
/// estimator is part of the picture.
#[test]
fn mc_estimator_strategies_on_plane_light() {
    use mc_estimator::{DirectLighting, Heuristic, Strategy};
    use pt_core::light::LightSelect;
    let scene = builtin::plane_light();
    for name in Strategy::NAMES {
        if name == "env" {
            continue; // plane-light has no environment
        }
        let strategy = Strategy::from_name(name, LightSelect::Power, Heuristic::Power)
            .expect("listed names parse");
        let r = render_with(
            &scene,
            &DirectLighting {
                strategy,
                samples: 1,
            },
            64,
            64,
            16,
            0,
        );
        insta::assert_binary_snapshot!(&format!("plane-light-{name}.png"), png_bytes(&r));
    }
}

/// Whitted's depth sequence (64x64, 4 spp): mirrors and glass at depth 1, 2, 3 and 10, and
/// the `whitted` scene at depth 10.
#[test]
fn whitted_depth_sequence() {
    use whitted::{GlassMode, Whitted};
    let runs = [
        ("mirrors", [1, 2, 3, 10].as_slice()),
        ("glass", &[1, 2, 3, 10]),
        ("whitted", &[10]),
    ];
    for (name, depths) in runs {
        let scene = builtin::load(name).expect("listed scenes exist");
        for &max_depth in depths {
            let w = Whitted {
                max_depth,
                light_samples: 1,
                glass: GlassMode::Both,
            };
            let r = render_with(&scene, &w, 64, 64, 4, 0);
            insta::assert_binary_snapshot!(
                &format!("whitted-{name}-d{max_depth}.png"),
                png_bytes(&r)
            );
        }
    }
}

/// Stages 3 and 4 on `cornell` (64x64, 16 spp, max depth 5): Kajiya, direct + indirect, and
/// the path loop with MIS, NEE only and BSDF only.
#[test]
fn path_tracers_on_cornell() {
    use iterative_pt::{PathTracer, Sampling};
    use pt_core::Integrator;
    use recursive_pt::{DirectIndirect, Kajiya};
    let scene = builtin::cornell();
    let integrators: [Box<dyn Integrator>; 5] = [
        Box::new(Kajiya { max_depth: 5 }),
        Box::new(DirectIndirect::new(5)),
        Box::new(PathTracer::new(5, Sampling::Mis)),
        Box::new(PathTracer::new(5, Sampling::NeeOnly)),
        Box::new(PathTracer::new(5, Sampling::BsdfOnly)),
    ];
    for i in integrators {
        let r = render_with(&scene, i.as_ref(), 64, 64, 16, 0);
        insta::assert_binary_snapshot!(&format!("cornell-{}.png", i.name()), png_bytes(&r));
    }
}

//! The bounce figures of lecture 3 (`pt figures recursive-pt`) show the light of paths of
//! exactly k bounces as the difference of two renders with the same seed, at max depth k and
//! k - 1. That is exact only if the estimator at max depth k - 1 follows the same paths as
//! the one at k, cut one bounce earlier: it must draw its random numbers in the same order
//! and draw none where it stops. Then every sample's difference is the light its path
//! gathers at bounce k, which is never negative (but for f32 rounding).

use recursive_pt::pt_core::builtin;
use recursive_pt::pt_core::camera::Camera;
use recursive_pt::pt_core::glam::Vec2;
use recursive_pt::pt_core::{Integrator, Sampler};
use recursive_pt::{DirectIndirect, Kajiya};

type Boxed = Box<dyn Integrator>;

#[test]
fn same_seed_renders_differ_by_the_last_bounce() {
    let (w, h) = (16, 16);
    for name in ["cornell", "cornell-spheres"] {
        let scene = builtin::load(name).expect("a built-in scene");
        let camera = Camera::new(&scene.camera, w, h);
        for k in 1..=5 {
            // Kajiya finds the small light by chance only: it may add nothing at these budgets.
            let pairs: [(Boxed, Boxed, bool); 2] = [
                (
                    Box::new(Kajiya { max_depth: k }),
                    Box::new(Kajiya { max_depth: k - 1 }),
                    false,
                ),
                (
                    Box::new(DirectIndirect::new(&scene, k)),
                    Box::new(DirectIndirect::new(&scene, k - 1)),
                    true,
                ),
            ];
            for (deeper, shallower, adds_light) in &pairs {
                let mut positive = 0;
                for pixel in 0..w * h {
                    let film = Vec2::new((pixel % w) as f32 + 0.5, (pixel / w) as f32 + 0.5);
                    let ray = camera.ray(film, Vec2::ZERO);
                    for i in 0..4 {
                        let sampler = || Sampler::new(7, u64::from(pixel), i);
                        let a = deeper.li(&ray, &scene, &mut sampler());
                        let b = shallower.li(&ray, &scene, &mut sampler());
                        let d = (a - b).0;
                        let bound = -1e-5 * (1.0 + a.max_component());
                        assert!(
                            d.min_element() >= bound,
                            "{name}: {} minus {} is {d:?} at pixel {pixel}, sample {i}",
                            deeper.name(),
                            shallower.name()
                        );
                        positive += usize::from(d.max_element() > 1e-6);
                    }
                }
                assert!(
                    positive > 0 || !adds_light,
                    "{name}: bounce {k} adds no light to {}",
                    deeper.name()
                );
            }
        }
    }
}

//! Energy conservation of every checked stage ([`pt_tests::checked_stages`]) that solves the
//! rendering equation, in every variant:
//! random scenes of spheres and boxes with random
//! materials of albedo <= 1 inside a constant environment of radiance 1 and no other light.
//! Nothing emits more than the environment, so no pixel may exceed 1 — tested as: no pixel
//! mean exceeds 1 by more than 5 of its standard errors (plus 1e-4 for f32 rounding).

use proptest::prelude::*;
use pt_core::camera::CameraDesc;
use pt_core::glam::{Affine3A, Quat, Vec3};
use pt_core::light::Environment;
use pt_core::material::{Material, Texture};
use pt_core::mesh::{transform_shape, unit_cube_faces};
use pt_core::render::RenderSettings;
use pt_core::shape::Shape;
use pt_core::technique::Transport;
use pt_core::{Rgb, SceneBuilder};
use pt_tests::render_stage;

fn material() -> impl Strategy<Value = Material> {
    prop_oneof![
        (0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0, any::<bool>()).prop_map(
            |(r, g, b, two_sided)| {
                Material::Diffuse {
                    albedo: Texture::Constant(Rgb::new(r, g, b)),
                    two_sided,
                }
            }
        ),
        (1e-3f32..1.0).prop_map(Material::aluminium),
        (0.0f32..=1.0).prop_map(|r| Material::Mirror {
            reflectance: Rgb::splat(r)
        }),
        (1.05f32..2.5).prop_map(|eta| Material::Dielectric { eta }),
    ]
}

/// One object per cell of a 2x2 grid (so objects never overlap), a sphere or a rotated box.
fn object() -> impl Strategy<Value = (bool, f32, f32, Material)> {
    (any::<bool>(), 0.2f32..0.45, 0.0f32..6.3, material())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn no_pixel_exceeds_the_environment(objects in prop::collection::vec(object(), 1..=4)) {
        let camera = CameraDesc {
            from: Vec3::new(0.0, 0.5, 4.0),
            to: Vec3::ZERO,
            up: Vec3::Y,
            fov_deg: 40.0,
            lens_radius: 0.0,
            focus_distance: 4.0,
        };
        let mut b = SceneBuilder::new("random-furnace", camera);
        for (k, (is_sphere, size, angle, m)) in objects.iter().enumerate() {
            let centre = Vec3::new(if k % 2 == 0 { -0.5 } else { 0.5 }, if k < 2 { -0.5 } else { 0.5 }, 0.0);
            let id = b.material(*m);
            if *is_sphere {
                b.shape(Shape::Sphere { center: centre, radius: *size }, id, None);
            } else {
                let t = Affine3A::from_scale_rotation_translation(Vec3::splat(*size * 0.7), Quat::from_rotation_y(*angle), centre);
                for f in unit_cube_faces() {
                    b.shape(transform_shape(&f, &t).expect("regular transform"), id, None);
                }
            }
        }
        b.environment(Environment::Constant { le: Rgb::WHITE });
        let scene = b.build();
        for entry in pt_tests::checked_stages().iter().filter(|e| e.stage.transport == Transport::Full) {
            for options in entry.stage.variants {
                let options = format!("{options} --max-depth 8");
                let r = render_stage(entry.stage.name, &options, &scene, &RenderSettings::new(8, 8, 64));
                for (k, p) in r.film.pixels.iter().enumerate() {
                    for c in p.channels {
                        let bound = 1.0 + 5.0 * c.standard_error() + 1e-4;
                        prop_assert!(c.mean <= bound, "{} {options} pixel {k}: {} +- {}", entry.stage.name, c.mean, c.standard_error());
                    }
                }
            }
        }
    }
}

//! Proptest strategies for random geometry: floats, vectors, shapes, and small scenes of such
//! shapes built with [`SceneBuilder`], for the property tests of the BVH and of robust ray
//! origins (and any later test of intersection code).
//!
//! Floats are made from integers on a grid of `2^24` steps ([`uniform`]) rather than taken
//! from proptest's float ranges, which can trip a debug assertion in its sampler. The
//! strategies are plain combinators, so a test with a fixed `rng_seed` draws the same cases
//! from them as from the copies they replace.

use proptest::prelude::*;
use pt_core::camera::CameraDesc;
use pt_core::glam::{Vec2, Vec3};
use pt_core::material::Material;
use pt_core::shape::{Shape, SurfacePoint};
use pt_core::{Hit, Rgb, Scene, SceneBuilder};

/// A uniform float in `[lo, hi)` on a grid of `2^24` steps (proptest's own float ranges can
/// trip a debug assertion in its sampler, so floats are made from integers).
pub fn uniform(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    (0u32..1 << 24).prop_map(move |i| lo + (hi - lo) * (i as f32 / 16_777_216.0))
}

/// A vector with each coordinate [`uniform`] in `[-r, r)`.
pub fn v3(r: f32) -> impl Strategy<Value = Vec3> {
    (uniform(-r, r), uniform(-r, r), uniform(-r, r)).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A point of the unit square `[0, 1)^2`, e.g. the random numbers of an area sample.
pub fn unit2() -> impl Strategy<Value = Vec2> {
    (uniform(0.0, 1.0), uniform(0.0, 1.0)).prop_map(|(x, y)| Vec2::new(x, y))
}

/// Two edge vectors of a triangle or parallelogram: three times in four arbitrary ([`v3`]`(r)`
/// each), else along two different coordinate axes with lengths in `[min_axis, r)`, in either
/// order (flat bounding boxes, as the Cornell box's walls have).
pub fn edges(r: f32, min_axis: f32) -> impl Strategy<Value = (Vec3, Vec3)> {
    prop_oneof![
        3 => (v3(r), v3(r)),
        1 => (0usize..3, 1usize..3, uniform(min_axis, r), uniform(min_axis, r), any::<bool>())
            .prop_map(|(a, da, la, lb, flip)| {
                let (mut e1, mut e2) = (Vec3::ZERO, Vec3::ZERO);
                e1[a] = la;
                e2[(a + da) % 3] = lb;
                if flip { (e2, e1) } else { (e1, e2) }
            }),
    ]
}

/// The ranges [`shape`] draws from.
#[derive(Clone, Copy, Debug)]
pub struct ShapeSizes {
    /// Corners `p0` and sphere centres are [`v3`]`(extent)`: in the cube of half side
    /// `extent` about the origin.
    pub extent: f32,
    /// Edges are [`edges`]`(edge, min_axis_edge)`.
    pub edge: f32,
    /// Shortest axis-aligned edge.
    pub min_axis_edge: f32,
    /// Smallest sphere radius.
    pub min_radius: f32,
    /// Largest sphere radius (exclusive).
    pub max_radius: f32,
}

/// A triangle, a parallelogram or a sphere, with equal probability, of the given sizes.
pub fn shape(sizes: ShapeSizes) -> impl Strategy<Value = Shape> {
    let ShapeSizes {
        extent,
        edge,
        min_axis_edge,
        min_radius,
        max_radius,
    } = sizes;
    prop_oneof![
        (v3(extent), edges(edge, min_axis_edge)).prop_map(|(p0, (e1, e2))| Shape::Triangle {
            p0,
            e1,
            e2
        }),
        (v3(extent), edges(edge, min_axis_edge)).prop_map(|(p0, (e1, e2))| Shape::Parallelogram {
            p0,
            e1,
            e2
        }),
        (v3(extent), uniform(min_radius, max_radius))
            .prop_map(|(center, radius)| Shape::Sphere { center, radius }),
    ]
}

/// `s` scaled by `scale` about the origin, then translated by `offset`, computed exactly as
/// written (`p0 * scale + offset`, `e1 * scale`, ...), so that tests at extreme scales know
/// what rounding the placed shape carries.
pub fn place(s: &Shape, scale: f32, offset: Vec3) -> Shape {
    match *s {
        Shape::Triangle { p0, e1, e2 } => Shape::Triangle {
            p0: p0 * scale + offset,
            e1: e1 * scale,
            e2: e2 * scale,
        },
        Shape::Parallelogram { p0, e1, e2 } => Shape::Parallelogram {
            p0: p0 * scale + offset,
            e1: e1 * scale,
            e2: e2 * scale,
        },
        Shape::Sphere { center, radius } => Shape::Sphere {
            center: center * scale + offset,
            radius: radius * scale,
        },
    }
}

/// A pinhole camera at `+z` looking at the origin (40 degrees), for scenes that tests query
/// with rays of their own rather than render.
pub fn query_camera() -> CameraDesc {
    CameraDesc {
        from: Vec3::Z,
        to: Vec3::ZERO,
        up: Vec3::Y,
        fov_deg: 40.0,
        lens_radius: 0.0,
        focus_distance: 1.0,
    }
}

/// The hit at the surface point `sp` of primitive `k` of `scene` (found by area sampling,
/// not by a ray: `t` is 0), as integrators get one from light sampling.
pub fn hit_at(scene: &Scene, k: usize, sp: &SurfacePoint) -> Hit {
    let prim = &scene.prims[k];
    Hit {
        t: 0.0,
        p: sp.p,
        ng: sp.n,
        ns: sp.n,
        uv: sp.uv,
        error: sp.error,
        prim: k as u32,
        material: prim.material,
        light: prim.light,
    }
}

/// The scene `name` of `shapes` in the given order, all of one grey diffuse material, built
/// with [`SceneBuilder`] (which reorders them into BVH leaf order) and without lights. Its
/// camera looks from `+z` at the origin: such scenes are for ray queries, not for rendering.
pub fn scene_of(name: &str, shapes: &[Shape]) -> Scene {
    let mut b = SceneBuilder::new(name, query_camera());
    let m = b.material(Material::diffuse(Rgb::splat(0.5)));
    for s in shapes {
        b.shape(*s, m, None);
    }
    b.build()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZES: ShapeSizes = ShapeSizes {
        extent: 10.0,
        edge: 3.0,
        min_axis_edge: 0.1,
        min_radius: 0.05,
        max_radius: 2.0,
    };

    proptest! {
        /// Every shape lies in the documented ranges, and a scene keeps all its shapes.
        #[test]
        fn shapes_lie_in_their_ranges(shapes in prop::collection::vec(shape(SIZES), 1..20)) {
            let inside = |p: Vec3, r: f32| p.abs().max_element() <= r;
            for s in &shapes {
                match *s {
                    Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
                        prop_assert!(inside(p0, SIZES.extent));
                        prop_assert!(inside(e1, SIZES.edge) && inside(e2, SIZES.edge));
                    }
                    Shape::Sphere { center, radius } => {
                        prop_assert!(inside(center, SIZES.extent));
                        prop_assert!((SIZES.min_radius..SIZES.max_radius).contains(&radius));
                    }
                }
            }
            prop_assert_eq!(scene_of("ranges", &shapes).prims.len(), shapes.len());
        }

        /// Axis-aligned edge pairs lie along two different axes, each at least `min_axis` long.
        #[test]
        fn axis_edges_span_two_axes((e1, e2) in edges(1.0, 0.05)) {
            let axes = |e: Vec3| e.to_array().iter().filter(|&&c| c != 0.0).count();
            if axes(e1) == 1 && axes(e2) == 1 {
                prop_assert_eq!(e1.dot(e2), 0.0);
                prop_assert!(e1.length() >= 0.05 && e2.length() >= 0.05);
            }
        }
    }
}

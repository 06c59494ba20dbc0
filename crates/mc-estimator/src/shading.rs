//! The point where the reflection equation is evaluated, and what a ray from it sees.

use pt_core::glam::Vec3;
use pt_core::material::Bsdf;
use pt_core::{Hit, Rgb, Scene};

/// A surface point seen from direction `wo`, with its BSDF.
#[derive(Clone, Copy, Debug)]
pub struct ShadingPoint {
    /// The surface hit.
    pub hit: Hit,
    /// The BSDF there.
    pub bsdf: Bsdf,
    /// Unit direction towards the viewer (`-ray.d`).
    pub wo: Vec3,
}

impl ShadingPoint {
    /// The shading point of `hit`, viewed from unit direction `wo`.
    pub fn new(scene: &Scene, hit: Hit, wo: Vec3) -> Self {
        ShadingPoint {
            hit,
            bsdf: scene.bsdf(&hit),
            wo,
        }
    }

    /// `|cos(theta)|` between the shading normal and `w`.
    pub fn abs_cos(&self, w: Vec3) -> f32 {
        self.hit.ns.dot(w).abs()
    }
}

/// What a ray from a shading point sees of the light sources.
#[derive(Clone, Copy, Debug)]
pub enum Seen {
    /// A surface; `le` is what it emits back along the ray (black if it does not emit).
    Surface {
        /// The surface hit.
        hit: Hit,
        /// Emitted radiance towards the shading point.
        le: Rgb,
    },
    /// Nothing: the ray escapes to the environment, which contributes `le`.
    Environment {
        /// Environment radiance along the ray.
        le: Rgb,
    },
}

impl Seen {
    /// The emitted radiance `Le` arriving at the shading point.
    pub fn le(&self) -> Rgb {
        match *self {
            Seen::Surface { le, .. } | Seen::Environment { le } => le,
        }
    }
}

/// Traces a ray from the shading point in unit direction `wi` and reports the emitted
/// radiance arriving back along it.
pub fn trace_emission(scene: &Scene, sp: &ShadingPoint, wi: Vec3) -> Seen {
    match scene.intersect(&sp.hit.spawn_ray(wi)) {
        Some(hit) => Seen::Surface {
            hit,
            le: scene.le(&hit, -wi),
        },
        None => Seen::Environment {
            le: scene.env_le(wi),
        },
    }
}

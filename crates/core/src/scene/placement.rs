//! Moving a whole scene: a uniform scale about the origin, then a translation, applied to
//! every shape, light and the camera, so that the image stays the same. This is the one
//! mechanism behind the built-in scenes' `scale`, `dx`, `dy` and `dz` parameters
//! (`cornell:scale=1e3,dx=1e4`), and the scale- and translation-invariance tests.
//!
//! Radiance is invariant under the move; a point or spot light's intensity is multiplied
//! by `scale^2`, so that the irradiance it gives at the moved distances is unchanged. The
//! environment and the materials are unchanged; a thin lens scales its radius and focus
//! distance.
//!
//! f32 holds a coordinate of magnitude `M` to within `M * 2^-24`. A scene moved far from the
//! origin compared with its size loses its small features to that rounding: the loader
//! refuses a placed scene whose largest coordinate (camera included) exceeds
//! [`MAX_OFFSET_RATIO`] times its size, where coordinates round by more than `2^-10` (about
//! a thousandth) of the scene — more than a pixel of a 1024-pixel-wide image of it, enough
//! to move edges and to open or close thin gaps.

use super::builder::{Emission, MaterialId, SceneBuilder};
use super::{NONE, Scene};
use crate::light::Light;
use crate::mesh::{TransformError, transform_shape};
use glam::{Affine3A, Vec3};

/// The largest ratio of a placed scene's largest coordinate to its size that is accepted:
/// `2^14`, where f32's rounding reaches `2^-10` of the scene.
pub const MAX_OFFSET_RATIO: f32 = 16384.0;

/// The smallest and largest scale accepted: within them, products of three lengths (ray
/// intersection) stay normal f32 numbers for scenes of size 1e-6 to 1e6 times the scale.
pub const SCALE_RANGE: (f32, f32) = (1e-6, 1e6);

/// A uniform scale about the origin followed by a translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// The factor every length is multiplied by (in [`SCALE_RANGE`]).
    pub scale: f32,
    /// The translation, applied after the scale.
    pub offset: Vec3,
}

impl Placement {
    /// Leaves the scene where it is.
    pub const IDENTITY: Placement = Placement {
        scale: 1.0,
        offset: Vec3::ZERO,
    };

    /// Where the placement moves point `p`.
    pub fn point(&self, p: Vec3) -> Vec3 {
        p * self.scale + self.offset
    }

    fn affine(&self) -> Affine3A {
        Affine3A::from_translation(self.offset) * Affine3A::from_scale(Vec3::splat(self.scale))
    }
}

/// Why a scene could not be placed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlacementError {
    /// The scale or the offset is not finite, or the scale is outside [`SCALE_RANGE`].
    #[error("scale {scale} and offset {offset}: the scale must lie in [{}, {}] and the offset be finite", SCALE_RANGE.0, SCALE_RANGE.1)]
    Invalid {
        /// The scale given.
        scale: f32,
        /// The offset given.
        offset: Vec3,
    },
    /// The placed scene lies too far from the origin for f32 to hold its features.
    #[error(
        "scene '{scene}' placed {max_coordinate:e} from the origin is {:.0} times its size {size:e}; f32 holds coordinates to 2^-24 of their magnitude, so beyond {MAX_OFFSET_RATIO} sizes its features would move by more than 2^-10 of the scene: move it closer to the origin",
        max_coordinate / size
    )]
    TooFar {
        /// The scene.
        scene: String,
        /// The largest coordinate magnitude of the placed scene or its camera.
        max_coordinate: f32,
        /// The diagonal of its bounding box, camera included.
        size: f32,
    },
    /// A shape could not be transformed.
    #[error("scene '{scene}': {source}")]
    Shape {
        /// The scene.
        scene: String,
        /// Why.
        source: TransformError,
    },
}

impl Scene {
    /// This scene moved by `placement` (see the [module](self) documentation): the same
    /// image, or an error if the placement is invalid or puts the scene too far from the
    /// origin for f32.
    pub fn placed(&self, placement: Placement) -> Result<Scene, PlacementError> {
        let Placement { scale, offset } = placement;
        if !(scale.is_finite()
            && (SCALE_RANGE.0..=SCALE_RANGE.1).contains(&scale)
            && offset.is_finite())
        {
            return Err(PlacementError::Invalid { scale, offset });
        }
        let affine = placement.affine();
        let camera = {
            let mut c = self.camera;
            c.from = placement.point(c.from);
            c.to = placement.point(c.to);
            c.lens_radius *= scale;
            c.focus_distance *= scale;
            c
        };
        let mut b = SceneBuilder::new(self.name.clone(), camera);
        b.defaults(self.defaults);
        b.filter(self.filter);
        for m in &self.materials {
            b.material(*m);
        }
        for prim in &self.prims {
            let shape =
                transform_shape(&prim.shape, &affine).map_err(|source| PlacementError::Shape {
                    scene: self.name.clone(),
                    source,
                })?;
            let emission = match self.lights.get(prim.light as usize) {
                Some(&Light::Area { le, two_sided, .. }) if prim.light != NONE => {
                    Some(Emission { le, two_sided })
                }
                _ => None,
            };
            let normals =
                (prim.normals != NONE).then(|| self.vertex_normals[prim.normals as usize]);
            let uvs = (prim.uvs != NONE).then(|| self.vertex_uvs[prim.uvs as usize]);
            b.push(shape, MaterialId(prim.material), emission, normals, uvs);
        }
        for light in &self.lights {
            match light {
                Light::Area { .. } => {}
                &Light::Point {
                    position,
                    intensity,
                } => {
                    b.point_light(placement.point(position), intensity * (scale * scale));
                }
                Light::Spot(spot) => {
                    let mut s = *spot;
                    s.position = placement.point(s.position);
                    s.intensity *= scale * scale;
                    b.spot_light(s);
                }
                Light::Environment(env) => {
                    b.environment(env.clone());
                }
            }
        }
        let placed = b.build();
        placed.check_far_from_origin()?;
        Ok(placed)
    }

    /// Refuses a scene whose largest coordinate (camera included) is more than
    /// [`MAX_OFFSET_RATIO`] times its size.
    fn check_far_from_origin(&self) -> Result<(), PlacementError> {
        let bounds = self.bounds.grow(self.camera.from);
        let size = bounds.extent().length();
        let max_coordinate = bounds.max_abs();
        if max_coordinate > MAX_OFFSET_RATIO * size {
            Err(PlacementError::TooFar {
                scene: self.name.clone(),
                max_coordinate,
                size,
            })
        } else {
            Ok(())
        }
    }
}

//! Materials and the BSDFs they produce at a surface point.
//!
//! A [`Material`] is what a scene stores (possibly textured); a [`Bsdf`] is the material
//! resolved at one hit, with its shading frame. `eval`, `pdf` and `sample` of every lobe live
//! together in [`Bsdf`], so the three can never disagree.

use crate::color::Rgb;
use crate::frame::Frame;
use crate::microfacet::{Ggx, half_vector};
use crate::optics::{fresnel_conductor, fresnel_dielectric};
use crate::sampler::Sampler;
use crate::sampling;
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// A colour that may vary over a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Texture {
    /// The same colour everywhere.
    Constant(Rgb),
    /// A checkerboard in surface coordinates: `scale` squares along each of `u` and `v`.
    Checker {
        /// Colour of the squares with an even index sum.
        a: Rgb,
        /// Colour of the others.
        b: Rgb,
        /// Squares per unit of `u` and `v`.
        scale: f32,
    },
}

impl Texture {
    /// The colour at surface coordinates `uv`.
    pub fn eval(&self, uv: Vec2) -> Rgb {
        match *self {
            Texture::Constant(c) => c,
            Texture::Checker { a, b, scale } => {
                let i = (uv.x * scale).floor() as i64 + (uv.y * scale).floor() as i64;
                if i.rem_euclid(2) == 0 { a } else { b }
            }
        }
    }
}

/// A surface material as stored in a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Material {
    /// Lambertian reflection `fr = albedo / pi`. One-sided materials are black from behind
    /// (as Mitsuba 3's `diffuse`); two-sided ones reflect on both sides.
    Diffuse {
        /// Reflectance in `[0, 1]` per channel.
        albedo: Texture,
        /// Reflect on the back side too.
        two_sided: bool,
    },
    /// A perfect mirror (a delta BSDF).
    Mirror {
        /// Reflectance per channel.
        reflectance: Rgb,
    },
    /// A smooth dielectric boundary (glass): Fresnel reflection and refraction, both delta.
    Dielectric {
        /// Interior over exterior refractive index (1.5 for glass in air).
        eta: f32,
    },
    /// A rough conductor: GGX microfacets with Smith shadowing and conductor Fresnel.
    Conductor {
        /// Real part of the complex refractive index, per channel.
        eta: Rgb,
        /// Imaginary part (absorption), per channel.
        k: Rgb,
        /// GGX roughness in `[1e-4, 1]` (scene files accept `[1e-3, 1]`); down to 1e-4
        /// `eval`, `pdf` and `sample` stay finite at every angle (`tests/stress_bsdf.rs`).
        alpha: f32,
    },
}

impl Material {
    /// A one-sided Lambertian material with constant albedo.
    pub fn diffuse(albedo: Rgb) -> Self {
        Material::Diffuse {
            albedo: Texture::Constant(albedo),
            two_sided: false,
        }
    }

    /// Aluminium-like conductor (`eta`, `k` at 650/550/450 nm) with roughness `alpha`.
    pub fn aluminium(alpha: f32) -> Self {
        Material::Conductor {
            eta: Rgb::new(1.66, 0.88, 0.52),
            k: Rgb::new(8.06, 6.42, 5.23),
            alpha,
        }
    }

    /// True if every lobe is a Dirac delta (mirror, glass): light sampling cannot help.
    pub fn is_delta(&self) -> bool {
        matches!(self, Material::Mirror { .. } | Material::Dielectric { .. })
    }

    /// True if its BSDF depends on the surface coordinates (a textured albedo).
    pub fn is_textured(&self) -> bool {
        matches!(
            self,
            Material::Diffuse {
                albedo: Texture::Checker { .. },
                ..
            }
        )
    }

    /// True if light can pass through.
    pub fn has_transmission(&self) -> bool {
        matches!(self, Material::Dielectric { .. })
    }

    /// The BSDF at a surface point with shading normal `ns` and coordinates `uv`.
    pub fn bsdf(&self, ns: Vec3, uv: Vec2) -> Bsdf {
        let lobe = match *self {
            Material::Diffuse { albedo, two_sided } => Lobe::Diffuse {
                albedo: albedo.eval(uv),
                two_sided,
            },
            Material::Mirror { reflectance } => Lobe::Mirror { reflectance },
            Material::Dielectric { eta } => Lobe::Dielectric { eta },
            Material::Conductor { eta, k, alpha } => Lobe::Conductor {
                eta,
                k,
                ggx: Ggx { alpha },
            },
        };
        Bsdf {
            frame: Frame::from_normal(ns),
            lobe,
        }
    }
}

/// A material resolved at one surface point (textures evaluated).
#[derive(Clone, Copy, Debug)]
pub enum Lobe {
    /// See [`Material::Diffuse`].
    Diffuse {
        /// Reflectance here.
        albedo: Rgb,
        /// Reflect on the back side too.
        two_sided: bool,
    },
    /// See [`Material::Mirror`].
    Mirror {
        /// Reflectance.
        reflectance: Rgb,
    },
    /// See [`Material::Dielectric`].
    Dielectric {
        /// Interior over exterior index.
        eta: f32,
    },
    /// See [`Material::Conductor`].
    Conductor {
        /// Real index.
        eta: Rgb,
        /// Absorption.
        k: Rgb,
        /// Microfacet distribution.
        ggx: Ggx,
    },
}

/// Whether a diffuse lobe reflects from `cos_o` to `cos_i` (local `z`): both on the same
/// side, and that side the front unless the material is two-sided.
///
/// Compared by sign, not by `cos_o * cos_i > 0`: that product of two cosines at the horizon
/// underflows to 0, which made `eval` black for a pair that `sample` returns.
fn diffuse_reflects(cos_o: f32, cos_i: f32, two_sided: bool) -> bool {
    let front = cos_o > 0.0 && cos_i > 0.0;
    let back = cos_o < 0.0 && cos_i < 0.0;
    front || (two_sided && back)
}

/// A direction sampled from a BSDF.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// The sampled incident direction (world space, unit length).
    pub wi: Vec3,
    /// The estimator weight `fr(wo, wi) |cos(theta_i)| / pdf(wi)`.
    pub weight: Rgb,
    /// Density of `wi` in solid angle; for delta lobes the discrete probability of the
    /// chosen lobe.
    pub pdf: f32,
    /// True when `wi` came from a Dirac delta lobe (no density exists: skip MIS and NEE).
    pub delta: bool,
    /// Relative index of refraction `eta_t / eta_i` crossed by a transmitted `wi` (1 for
    /// reflection); `weight` includes its `1 / eta^2` radiance factor, which Russian roulette
    /// divides out.
    pub eta: f32,
}

/// A BSDF at one surface point: a lobe in a local shading frame.
#[derive(Clone, Copy, Debug)]
pub struct Bsdf {
    /// Shading frame; local `z` is the shading normal.
    pub frame: Frame,
    /// The scattering model.
    pub lobe: Lobe,
}

impl Bsdf {
    /// True for mirror and glass.
    pub fn is_delta(&self) -> bool {
        matches!(self.lobe, Lobe::Mirror { .. } | Lobe::Dielectric { .. })
    }

    /// The colour the debug albedo integrator shows: reflectance at normal incidence.
    pub fn albedo(&self) -> Rgb {
        match self.lobe {
            Lobe::Diffuse { albedo, .. } => albedo,
            Lobe::Mirror { reflectance } => reflectance,
            Lobe::Dielectric { .. } => Rgb::WHITE,
            Lobe::Conductor { eta, k, .. } => fresnel_conductor(1.0, eta, k),
        }
    }

    // ANCHOR: bsdf_eval
    /// The BSDF value `fr(wo, wi)` (without the cosine), world directions; zero for delta
    /// lobes.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi) = (self.frame.to_local(wo), self.frame.to_local(wi));
        match self.lobe {
            Lobe::Diffuse { albedo, two_sided } => {
                if diffuse_reflects(wo.z, wi.z, two_sided) {
                    albedo * FRAC_1_PI
                } else {
                    Rgb::BLACK
                }
            }
            Lobe::Mirror { .. } | Lobe::Dielectric { .. } => Rgb::BLACK,
            Lobe::Conductor { eta, k, ggx } => {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    return Rgb::BLACK;
                }
                let Some(wm) = half_vector(wo, wi) else {
                    return Rgb::BLACK;
                };
                let g2 = ggx.g2(wo, wi);
                if g2 == 0.0 {
                    // Masked entirely: a cosine so small that its square underflowed. The
                    // product of the cosines below can then underflow too, and 0 / 0 was NaN.
                    // (When `G2 > 0` both squares are at least the smallest subnormal, so
                    // the product is not 0.)
                    return Rgb::BLACK;
                }
                let f = fresnel_conductor(wo.dot(wm), eta, k);
                f * (ggx.d(wm) * g2 / (4.0 * wo.z * wi.z))
            }
        }
    }
    // ANCHOR_END: bsdf_eval

    /// Density in solid angle with which [`Bsdf::sample`] returns `wi` for `wo`; zero for
    /// delta lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi) = (self.frame.to_local(wo), self.frame.to_local(wi));
        match self.lobe {
            Lobe::Diffuse { two_sided, .. } => {
                if diffuse_reflects(wo.z, wi.z, two_sided) {
                    wi.z.abs() * FRAC_1_PI
                } else {
                    0.0
                }
            }
            Lobe::Mirror { .. } | Lobe::Dielectric { .. } => 0.0,
            Lobe::Conductor { ggx, .. } => {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    return 0.0;
                }
                let Some(wm) = half_vector(wo, wi) else {
                    return 0.0;
                };
                // The visible-normal density times the reflection Jacobian,
                // `visible_pdf(wo, wm) / (4 wo.wm)`, with `wo.wm` cancelled: computed as a
                // quotient it was 0 / 0 = NaN where `wo.wm` underflowed.
                ggx.d(wm) * (ggx.g1(wo) / (4.0 * wo.z))
            }
        }
    }

    /// The number `u_lobe` that [`Bsdf::sample`] chooses a lobe with, from the next dimension
    /// of `sampler`. Only glass chooses (reflection or transmission); elsewhere the dimension
    /// is opened without computing its number, which `sample` ignores there, so that every
    /// later number is the one it would have been.
    #[inline]
    pub fn next_lobe_choice(&self, sampler: &mut Sampler) -> f32 {
        if matches!(self.lobe, Lobe::Dielectric { .. }) {
            sampler.next_1d()
        } else {
            sampler.skip_1d();
            0.0
        }
    }

    /// Samples an incident direction `wi` for the outgoing direction `wo` (world space).
    ///
    /// `u_lobe` chooses between reflection and transmission for glass (the one lobe that
    /// reads it: [`Bsdf::next_lobe_choice`] must know every lobe that does); `u` drives the
    /// direction. Returns `None` when the BSDF is black for `wo`.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let wo_l = self.frame.to_local(wo);
        if wo_l.z == 0.0 {
            return None;
        }
        let to_world = |wi_l: Vec3| self.frame.to_world(wi_l).normalize();
        match self.lobe {
            Lobe::Diffuse { albedo, two_sided } => {
                if !(two_sided || wo_l.z > 0.0) {
                    return None;
                }
                let mut wi_l = sampling::square_to_cosine_hemisphere(u);
                if wo_l.z < 0.0 {
                    wi_l.z = -wi_l.z;
                }
                // The density of the direction returned, in world space: the round trip
                // through the frame rounds the cosine (and can move a direction at the
                // horizon to the other side, where the density is 0).
                let wi = to_world(wi_l);
                // `self.pdf(wo, wi)`, with `wo`'s local cosine already at hand.
                let cos_i = wi.dot(self.frame.n);
                let pdf = if diffuse_reflects(wo_l.z, cos_i, two_sided) {
                    cos_i.abs() * FRAC_1_PI
                } else {
                    0.0
                };
                if pdf <= 0.0 {
                    return None;
                }
                Some(BsdfSample {
                    wi,
                    weight: albedo,
                    pdf,
                    delta: false,
                    eta: 1.0,
                })
            }
            Lobe::Mirror { reflectance } => Some(BsdfSample {
                wi: to_world(Vec3::new(-wo_l.x, -wo_l.y, wo_l.z)),
                weight: reflectance,
                pdf: 1.0,
                delta: true,
                eta: 1.0,
            }),
            Lobe::Dielectric { eta } => {
                let f = fresnel_dielectric(wo_l.z, eta);
                if u_lobe < f {
                    Some(BsdfSample {
                        wi: to_world(Vec3::new(-wo_l.x, -wo_l.y, wo_l.z)),
                        weight: Rgb::WHITE,
                        pdf: f,
                        delta: true,
                        eta: 1.0,
                    })
                } else {
                    // Relative index across the boundary in the direction light travels to wo.
                    let (n, eta_rel) = if wo_l.z > 0.0 {
                        (Vec3::Z, eta)
                    } else {
                        (-Vec3::Z, 1.0 / eta)
                    };
                    let wi_l = crate::optics::refract(wo_l, n, eta_rel)?;
                    Some(BsdfSample {
                        wi: to_world(wi_l),
                        // Radiance is compressed by eta^2 when it crosses into a denser medium.
                        weight: Rgb::splat(1.0 / (eta_rel * eta_rel)),
                        pdf: 1.0 - f,
                        delta: true,
                        eta: eta_rel,
                    })
                }
            }
            Lobe::Conductor { ggx, .. } => {
                if wo_l.z <= 0.0 {
                    return None;
                }
                let wm = ggx.sample_visible(wo_l, u);
                let wi_l = crate::optics::reflect(wo_l, wm);
                if wi_l.z <= 0.0 {
                    return None;
                }
                let wi = to_world(wi_l);
                let pdf = self.pdf(wo, wi);
                if pdf <= 0.0 {
                    // Fully masked, or moved below the horizon by the frame's rounding.
                    return None;
                }
                let weight = self.eval(wo, wi) * (self.frame.to_local(wi).z / pdf);
                Some(BsdfSample {
                    wi,
                    weight,
                    pdf,
                    delta: false,
                    eta: 1.0,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Sampler;

    /// Directional albedo of the GGX conductor `integral fr cos dwi`, estimated by 4096 BSDF
    /// samples, never exceeds 1.01 (energy is not created), for roughness from smooth to
    /// rough and `wo` from normal to grazing incidence.
    #[test]
    fn ggx_conductor_albedo_at_most_one() {
        let white = Material::Conductor {
            eta: Rgb::splat(0.0),
            k: Rgb::splat(1e4),
            alpha: 1.0,
        };
        for alpha in [1e-3, 0.05, 0.2, 0.5, 1.0] {
            let m = match white {
                Material::Conductor { eta, k, .. } => Material::Conductor { eta, k, alpha },
                _ => unreachable!(),
            };
            let bsdf = m.bsdf(Vec3::Z, Vec2::ZERO);
            for cos_o in [1.0f32, 0.7, 0.3, 0.05] {
                let wo = Vec3::new((1.0 - cos_o * cos_o).sqrt(), 0.0, cos_o);
                let mut s = Sampler::new(9, 0, 0);
                let n = 4096;
                let albedo: f32 = (0..n)
                    .filter_map(|_| bsdf.sample(wo, 0.5, s.next_2d()))
                    .map(|x| x.weight.average())
                    .sum::<f32>()
                    / n as f32;
                assert!(
                    albedo <= 1.01,
                    "alpha {alpha}, cos_o {cos_o}: albedo {albedo}"
                );
                assert!(
                    albedo > 0.3,
                    "alpha {alpha}, cos_o {cos_o}: implausibly dark {albedo}"
                );
            }
        }
    }
}

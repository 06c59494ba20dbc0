//! Geometric primitives: ray intersection, surface points, area and area sampling.

use crate::aabb::Aabb;
use crate::ray::{Ray, gamma};
use crate::sampling::{self, Sample};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// One primitive shape, in world space.
///
/// Rectangles, boxes and meshes are made of [`Shape::Parallelogram`]s and
/// [`Shape::Triangle`]s; transforms are applied when a scene is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// The triangle `p0, p0 + e1, p0 + e2`; front side along `e1 x e2`.
    Triangle {
        /// First vertex.
        p0: Vec3,
        /// Second vertex minus the first.
        e1: Vec3,
        /// Third vertex minus the first.
        e2: Vec3,
    },
    /// The parallelogram `p0 + a e1 + b e2`, `a, b` in `[0, 1]`; front side along `e1 x e2`.
    Parallelogram {
        /// A corner.
        p0: Vec3,
        /// First edge from the corner.
        e1: Vec3,
        /// Second edge from the corner.
        e2: Vec3,
    },
    /// A sphere; front side outwards.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius (positive).
        radius: f32,
    },
}

/// Where a ray meets a shape, before the surface details are computed.
#[derive(Clone, Copy, Debug)]
pub struct ShapeHit {
    /// Ray parameter.
    pub t: f32,
    /// Surface coordinates: barycentrics `(b1, b2)` for triangles, edge fractions for
    /// parallelograms; unused for spheres.
    pub uv: Vec2,
}

/// A point on a surface with what shading needs of it.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// Position.
    pub p: Vec3,
    /// Unit geometric normal on the front side.
    pub n: Vec3,
    /// Surface parameterisation in `[0, 1]^2`.
    pub uv: Vec2,
    /// Bound on the absolute error of `p` (see `ray::offset_origin`); for triangles and
    /// parallelograms it also covers the error of the ray-plane side test near `p`.
    pub error: f32,
}

/// What a shape's surface points and area density need that depends on the shape alone,
/// from [`Shape::constants`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeConstants {
    /// Unit normal of a planar shape (unused for spheres).
    pub n: Vec3,
    /// The part of a planar shape's point error bound that depends on its edges only.
    pub edge_error: f32,
    /// `1 / area`, infinite for a shape of zero area.
    pub inv_area: f32,
}

impl Shape {
    /// An axis-aligned box around the shape: the smallest one through its rounded corners,
    /// grown by one ulp so that it contains the exact shape.
    ///
    /// Without the ulp, a sphere smaller than half an ulp of its centre had a box of zero
    /// width that the exact sphere stuck out of, and the BVH culled rays that the sphere test
    /// hits (`tests/stress_geometry.rs`).
    pub fn bounds(&self) -> Aabb {
        let b = match *self {
            Shape::Triangle { p0, e1, e2 } => Aabb::from_point(p0).grow(p0 + e1).grow(p0 + e2),
            Shape::Parallelogram { p0, e1, e2 } => Aabb::from_point(p0)
                .grow(p0 + e1)
                .grow(p0 + e2)
                .grow(p0 + e1 + e2),
            Shape::Sphere { center, radius } => Aabb {
                min: center - Vec3::splat(radius),
                max: center + Vec3::splat(radius),
            },
        };
        b.rounded_out()
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        match *self {
            Shape::Triangle { e1, e2, .. } => 0.5 * length(e1.cross(e2)),
            Shape::Parallelogram { e1, e2, .. } => length(e1.cross(e2)),
            Shape::Sphere { radius, .. } => 4.0 * PI * radius * radius,
        }
    }

    /// The nearest intersection with `0 < t < ray.t_max`, if any.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<ShapeHit> {
        match *self {
            Shape::Triangle { p0, e1, e2 } => intersect_planar(p0, e1, e2, true, ray),
            Shape::Parallelogram { p0, e1, e2 } => intersect_planar(p0, e1, e2, false, ray),
            Shape::Sphere { center, radius } => intersect_sphere(center, radius, ray),
        }
    }

    /// What surface points and densities on the shape need of it alone, for
    /// [`Shape::surface_point_with`] and [`Shape::sample_area_with`]; a scene computes it once
    /// per primitive.
    pub fn constants(&self) -> ShapeConstants {
        let inv_area = 1.0 / self.area();
        match *self {
            Shape::Triangle { e1, e2, .. } | Shape::Parallelogram { e1, e2, .. } => {
                let (n, edge_error) = planar_constants(e1, e2);
                ShapeConstants {
                    n,
                    edge_error,
                    inv_area,
                }
            }
            Shape::Sphere { .. } => ShapeConstants {
                n: Vec3::Z,
                edge_error: 0.0,
                inv_area,
            },
        }
    }

    /// The surface point of a [`ShapeHit`] of `ray`.
    pub fn surface_point(&self, ray: &Ray, hit: &ShapeHit) -> SurfacePoint {
        self.surface_point_with(&self.constants(), ray, hit)
    }

    /// [`Shape::surface_point`] with the shape's [`constants`](Shape::constants) given:
    /// the same point, bit for bit.
    #[inline]
    pub fn surface_point_with(
        &self,
        c: &ShapeConstants,
        ray: &Ray,
        hit: &ShapeHit,
    ) -> SurfacePoint {
        match *self {
            Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
                planar_point(p0, e1, e2, c, hit.uv)
            }
            Shape::Sphere { center, radius } => sphere_point(center, radius, ray.at(hit.t)),
        }
    }

    /// [`Shape::surface_point_with`] for a surface whose coordinates nothing reads (its
    /// material has no texture): the same point, normal and error bound, bit for bit, but a
    /// sphere's `uv` is left zero. A sphere's coordinates cost an `atan2` and an `acos`, a
    /// twentieth of the instructions of a `whitted` frame, whose spheres are mirror and glass.
    #[inline]
    pub fn surface_point_untextured(
        &self,
        c: &ShapeConstants,
        ray: &Ray,
        hit: &ShapeHit,
    ) -> SurfacePoint {
        match *self {
            Shape::Sphere { center, radius } => {
                sphere_point_without_uv(center, radius, ray.at(hit.t))
            }
            _ => self.surface_point_with(c, ray, hit),
        }
    }

    /// A point uniformly distributed over the surface; `pdf` is `1 / area` (0 where that is not
    /// a finite float: a shape of zero or subnormal area).
    pub fn sample_area(&self, u: Vec2) -> Sample<SurfacePoint> {
        self.sample_area_with(&self.constants(), u)
    }

    /// [`Shape::sample_area`] with the shape's [`constants`](Shape::constants) given: the same
    /// sample, bit for bit.
    // Always inlined: left a call, its `Sample<SurfacePoint>` went through memory and a light
    // sample cost 248 instructions instead of 223 (callgrind, `cornell`).
    #[inline(always)]
    pub fn sample_area_with(&self, c: &ShapeConstants, u: Vec2) -> Sample<SurfacePoint> {
        let value = match *self {
            Shape::Triangle { p0, e1, e2 } => {
                planar_point(p0, e1, e2, c, sampling::square_to_uniform_triangle(u))
            }
            Shape::Parallelogram { p0, e1, e2 } => planar_point(p0, e1, e2, c, u),
            Shape::Sphere { center, radius } => sphere_point(
                center,
                radius,
                center + radius * sampling::square_to_uniform_sphere(u),
            ),
        };
        // A shape of zero area, or one so small that `1 / area` overflows (a sliver of size
        // 1e-16), has no density f32 can hold: pdf 0, no usable sample. (The infinite pdf it
        // had became NaN once multiplied by a distance of 0.)
        let pdf = c.inv_area;
        Sample {
            value,
            pdf: if pdf.is_finite() { pdf } else { 0.0 },
        }
    }
}

/// Moeller-Trumbore for triangles (`triangle`) and parallelograms (`!triangle`); degenerate
/// shapes ([`is_degenerate`]) are never hit.
///
/// In f32 the test is defined where its products of three lengths (`det` and the numerators
/// of `u`, `v` and `t`, the ray's `|d|` among the lengths: shadow rays are not unit length)
/// are normal floats: shapes from ~3e-13 to ~1e12 (and, for unit rays, to ~1e19). Beyond
/// that it reports a miss instead of what the lost digits leave: at scale 1e13 a numerator
/// overflowed to `inf - inf = NaN` and a hit with NaN surface coordinates was reported, at
/// 3e-14 a subnormal `t` numerator put the hit 500 times its error bound off the plane
/// (`tests/stress_geometry.rs`). Inside, the arithmetic is the usual one, bit for bit.
/// (Rescuing the extreme scales by an exact rearrangement of the computation on a cold path
/// cost 40% of the Cornell box's ray throughput in `benches/rays.rs`.)
#[inline(always)]
fn intersect_planar(p0: Vec3, e1: Vec3, e2: Vec3, triangle: bool, ray: &Ray) -> Option<ShapeHit> {
    let pvec = ray.d.cross(e2);
    let det = e1.dot(pvec);
    if !normal_float(det.abs()) {
        return None;
    }
    let inv_det = 1.0 / det;
    let tvec = ray.o - p0;
    let u = tvec.dot(pvec) * inv_det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qvec = tvec.cross(e1);
    let v = ray.d.dot(qvec) * inv_det;
    // `contains` rejects a NaN `v` too (an overflowed numerator), which `v < 0 || v > 1` let
    // through.
    if !(0.0..=1.0).contains(&v) || (triangle && u + v > 1.0) {
        return None;
    }
    let t_num = e2.dot(qvec);
    if t_num.abs() < T_NUM_MIN {
        // Subnormal: its digits are lost (or the origin is within 1e-37 of the plane).
        return None;
    }
    let t = t_num * inv_det;
    if t > 0.0 && t < ray.t_max && !is_degenerate(e1, e2) {
        Some(ShapeHit {
            t,
            uv: Vec2::new(u, v),
        })
    } else {
        None
    }
}

/// The smallest `|t numerator|` used: `2^-125`, twice the smallest normal float, so that the
/// terms it sums, where they matter, are normal floats with their full precision.
pub(crate) const T_NUM_MIN: f32 = f32::from_bits(2 << 23);

/// Planar shapes whose edges make an angle with `sin` below this are degenerate: never hit.
///
/// Each component of `e1 x e2` computed in f32 is off by up to about `2 u |e1| |e2|`
/// (`u = 2^-24`), so below `sin = gamma(6)` the computed normal, and with it Moeller-Trumbore's
/// `det`, is rounding noise.
const MIN_SIN_ANGLE: f32 = gamma(6);

/// Whether the planar shape with edges `e1`, `e2` is degenerate: zero area (collinear or
/// coincident vertices, a zero edge) or a sliver whose edge angle has `sin` below
/// [`MIN_SIN_ANGLE`]. Decided in f64, where the cross product of f32 edges is exact to
/// `2^-53` and nothing overflows, so that it is a property of the shape at any scale.
///
/// `det = e1 . (d x e2)` cannot tell: its rounding leaves it nonzero for exactly parallel
/// edges, and such a parallelogram was hit (at a point whose normal was NaN); a sliver with
/// `sin = 4e-9` was hit by a ray passing 1e8 of its size away (`tests/stress_geometry.rs`).
// Not inlined: it runs only for a candidate hit, and inlined into the BVH's loop its f64
// code slowed the Cornell box's rays by 40% (benches/rays.rs).
#[inline(never)]
pub(crate) fn is_degenerate(e1: Vec3, e2: Vec3) -> bool {
    let (a, b) = (e1.as_dvec3(), e2.as_dvec3());
    let min_sin = MIN_SIN_ANGLE as f64;
    a.cross(b).length_squared() <= min_sin * min_sin * a.length_squared() * b.length_squared()
}

/// The point `p0 + u e1 + v e2`, computed from the surface coordinates (not from the ray) so
/// that its error depends only on the shape's own size and position.
///
/// `error` bounds the rounding of `p` itself (`gamma(7)` of its terms) plus the error with
/// which [`intersect_planar`] decides on which side of the plane a ray origin near `p` lies:
/// its `t` numerator `e2 . ((o - p0) x e1)` is off by about `gamma(8) |o - p0| |e1| |e2|`,
/// which in distance from the plane is `gamma(8) |o - p0| / sin(angle between e1, e2)`, with
/// `|o - p0| <= |e1| + |e2|`. Without that term a ray spawned from a thin triangle (0.4
/// degrees) in a near-grazing direction re-hit it (found by `tests/robust_origins.rs`).
///
/// Lengths and the normal are computed from vectors scaled by their largest component
/// ([`length`], [`direction`]): at scale 1e10 the squared length of `e1 x e2` overflowed, and
/// `normalize` returned the zero vector as the normal. A zero-area shape (which
/// [`intersect_planar`] never reports) still gets a finite unit normal.
///
/// The parts that depend on the shape alone, the normal and the edge term of `error`, come
/// from [`planar_constants`] through `c`.
#[inline]
fn planar_point(p0: Vec3, e1: Vec3, e2: Vec3, c: &ShapeConstants, uv: Vec2) -> SurfacePoint {
    let a = uv.x * e1;
    let b = uv.y * e2;
    let p = p0 + a + b;
    let error = gamma(7) * (p0.abs() + a.abs() + b.abs()).max_element() + c.edge_error;
    SurfacePoint {
        p,
        n: c.n,
        uv,
        error,
    }
}

/// The unit normal of the planar shape with edges `e1`, `e2` and the edge term
/// `gamma(8) (|e1| + |e2|) / sin` of its points' error bound (see [`planar_point`]).
fn planar_constants(e1: Vec3, e2: Vec3) -> (Vec3, f32) {
    let cross = e1.cross(e2);
    let (l1, l2, lc) = (length(e1), length(e2), length(cross));
    // Capped where the shape becomes degenerate (never hit), so that the bound stays finite.
    let inv_sin = if lc > 0.0 {
        (l1 * l2 / lc).min(1.0 / MIN_SIN_ANGLE)
    } else {
        1.0
    };
    let edge_error = gamma(8) * (l1 + l2) * inv_sin;
    let n = direction(cross)
        .or_else(|| {
            direction(e1)
                .or(direction(e2))
                .map(|e| e.any_orthonormal_vector())
        })
        .unwrap_or(Vec3::Z);
    (n, edge_error)
}

/// The Euclidean length of `v`; where `|v|^2` is not a normal float (components above ~1e19
/// or below ~1e-19) computed after dividing `v` by its largest component, so that it neither
/// overflows nor underflows (in the normal range it is `length`, bit for bit).
fn length(v: Vec3) -> f32 {
    let len_sq = v.length_squared();
    if normal_float(len_sq) {
        return len_sq.sqrt();
    }
    let m = v.abs().max_element();
    if m > 0.0 && m.is_finite() {
        m * (v / m).length()
    } else {
        m
    }
}

/// `v / |v|` without the overflow and underflow of `normalize`: where `|v|^2` is not a normal
/// float, `v` is divided by its largest component first (in the normal range it is
/// `normalize`, bit for bit). `None` for the zero vector and for non-finite ones.
fn direction(v: Vec3) -> Option<Vec3> {
    if normal_float(v.length_squared()) {
        return Some(v.normalize());
    }
    let m = v.abs().max_element();
    (m > 0.0 && m.is_finite()).then(|| (v / m).normalize())
}

/// Whether `x` is a finite float at least `f32::MIN_POSITIVE`: a squared length that lost no
/// precision to underflow or overflow.
#[inline(always)]
fn normal_float(x: f32) -> bool {
    (f32::MIN_POSITIVE..f32::INFINITY).contains(&x)
}

/// Ray-sphere intersection with the discriminant computed as in pbrt-v4 (`r^2 - |f - (f.d) d|^2`
/// instead of `b^2 - 4ac`), which stays accurate for rays starting near the surface.
///
/// The quadratic is solved for `o - c` and `r` scaled by `2^-floor(log2 r)` and `d` by
/// `2^-floor(log2 max |d_i|)`, so that its terms are near 1 at any scale; `t` is scaled back.
/// Scaling by powers of two is exact, so in the ordinary range the result is bit-identical to
/// the unscaled one, but the products of four lengths (`|d|^2 r^2` under the square root) no
/// longer underflow: a sphere of radius 5e-11 hit by a ray with `|d| = 8e-11` got `t` wrong
/// by 2e-5 relative, and spheres below ~1e-19 (whose `r^2` is 0) were hit at their centre.
/// A sphere of radius 0 is never hit.
#[inline(always)]
fn intersect_sphere(center: Vec3, radius: f32, ray: &Ray) -> Option<ShapeHit> {
    if radius.is_nan() || radius <= 0.0 {
        return None;
    }
    let d_max = ray.d.abs().max_element();
    // With r and |d| within 2^+-20 no product leaves the normal range: no scaling (whose
    // result would be the same).
    const LO: f32 = f32::from_bits((127 - 20) << 23);
    const HI: f32 = f32::from_bits((127 + 20) << 23);
    let (f, d, radius, back) = if (LO..=HI).contains(&radius) && (LO..=HI).contains(&d_max) {
        (ray.o - center, ray.d, radius, 0)
    } else {
        let s_exp = -floor_log2(radius);
        let d_exp = -floor_log2(d_max);
        let (s, sd) = (pow2(s_exp), pow2(d_exp));
        ((ray.o - center) * s, ray.d * sd, radius * s, d_exp - s_exp)
    };
    solve_sphere(f, d, radius, ray.t_max, back)
}

/// The nearest `t` in `(0, t_max)` with `|f + t' d| = radius` and `t = t' 2^back`.
#[inline(always)]
fn solve_sphere(f: Vec3, d: Vec3, radius: f32, t_max: f32, back: i32) -> Option<ShapeHit> {
    let a = d.length_squared();
    let half_b = f.dot(d);
    let c = f.length_squared() - radius * radius;
    if c > 0.0 && half_b >= 0.0 {
        // Outside and not moving towards the centre: both roots `(-half_b -+ root) / a`
        // and `c / q` are at most 0, so what follows would find no hit either.
        return None;
    }
    let l = f - (half_b / a) * d;
    let disc_over_a = radius * radius - l.length_squared();
    if disc_over_a < 0.0 {
        return None;
    }
    let root = (a * disc_over_a).sqrt();
    let q = if half_b < 0.0 {
        -half_b + root
    } else {
        -half_b - root
    };
    if q == 0.0 {
        return None;
    }
    let (t0, t1) = {
        let (x, y) = (q / a, c / q);
        if x < y { (x, y) } else { (y, x) }
    };
    let t = if t0 > 0.0 { t0 } else { t1 };
    // Back to the ray's own parameter.
    let t = if back == 0 {
        t
    } else {
        t * pow2(back / 2) * pow2(back - back / 2)
    };
    if t > 0.0 && t < t_max {
        Some(ShapeHit { t, uv: Vec2::ZERO })
    } else {
        None
    }
}

/// `floor(log2 x)` for positive finite `x`, clamped to `[-126, 127]` (subnormals give -126
/// or -127, which is enough to bring them near 1 in the scaling above).
#[inline(always)]
fn floor_log2(x: f32) -> i32 {
    (((x.to_bits() >> 23) & 0xff) as i32 - 127).max(-126)
}

/// `2^k` for `k` clamped to `[-126, 126]` (normal floats).
#[inline(always)]
fn pow2(k: i32) -> f32 {
    f32::from_bits(((k.clamp(-126, 126) + 127) as u32) << 23)
}

/// The sphere point nearest `p_approx`: re-projecting onto the sphere removes the error the
/// ray parameter carried.
fn sphere_point(center: Vec3, radius: f32, p_approx: Vec3) -> SurfacePoint {
    let point = sphere_point_without_uv(center, radius, p_approx);
    let n = point.n;
    let phi = n.y.atan2(n.x);
    let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
    let theta = n.z.clamp(-1.0, 1.0).acos();
    SurfacePoint {
        uv: Vec2::new(phi / (2.0 * PI), theta / PI),
        ..point
    }
}

/// [`sphere_point`] with `uv` left zero.
#[inline]
fn sphere_point_without_uv(center: Vec3, radius: f32, p_approx: Vec3) -> SurfacePoint {
    // Below radii of ~1e-19 the squared length underflowed and every normal was +z: scale
    // before normalising there (and only there, so that other normals keep their bits).
    let d = p_approx - center;
    let len_sq = d.length_squared();
    let n = if normal_float(len_sq) {
        d / len_sq.sqrt()
    } else {
        direction(d).unwrap_or(Vec3::Z)
    };
    let p = center + radius * n;
    SurfacePoint {
        p,
        n,
        uv: Vec2::ZERO,
        error: gamma(8) * (center.abs() + Vec3::splat(radius)).max_element(),
    }
}

/// The cone that a sphere subtends from `p`: its axis (unit, towards the centre), the
/// distance to the centre and `1 - cos(theta_max)`; `None` when `p` is inside the sphere or
/// on it (within a relative 1e-4 of the squared radius: then area sampling must be used).
///
/// `1 - cos(theta_max)` is computed as `sin^2 / (1 + cos)`, `sin = r / dist`, not by
/// subtracting the cosine from 1: for spheres smaller than ~1.7e-4 of their distance
/// (`sin^2` below half an ulp of 1) the cosine rounded to 1, and the density
/// `1 / (2 pi (1 - cos))` was infinite (a sphere light of radius 0.01 seen from 100 could not
/// be sampled); above that it was quantised, off by up to 8% at 1e-3 and 1% at 3e-3 (a
/// sphere of radius 0.03 seen from 10), and the cone sampled was not the one the sphere
/// subtends, which biased light sampling.
fn sphere_cone(center: Vec3, radius: f32, p: Vec3) -> Option<(Vec3, f32, f32)> {
    let to_center = center - p;
    let dist = length(to_center);
    let sin_max = radius / dist;
    let sin2_max = sin_max * sin_max;
    if sin2_max.is_nan() || sin2_max >= 1.0 / (1.0 + 1e-4) {
        return None;
    }
    let cos_max = (1.0 - sin2_max).sqrt();
    let axis = direction(to_center)?;
    Some((axis, dist, sin2_max / (1.0 + cos_max)))
}

/// The density of a cone with `1 - cos(theta_max) = one_minus_cos`, or 0 if it is too narrow
/// for f32 to express (solid angle below ~1e-39 sr, a sphere below ~1e-19 of its distance):
/// its density is infinite, which no estimator can divide by, so no sample of it can be used.
/// 0 is then the density of the samples that are actually used, which keeps MIS consistent:
/// BSDF sampling, the only strategy that can still find such a sphere, gets its full weight.
fn cone_pdf(one_minus_cos: f32) -> f32 {
    let pdf = sampling::square_to_uniform_cone_narrow_pdf(one_minus_cos);
    if pdf.is_finite() { pdf } else { 0.0 }
}

/// Samples a direction from `p` towards the sphere, uniformly within the cone it subtends
/// (more efficient than area sampling for small or distant spheres).
///
/// Returns the sphere point hit and the density in solid angle, or `None` when `p` is inside
/// the sphere (then area sampling must be used). The density is 0 (no usable sample) for a
/// cone too narrow for f32, see [`cone_pdf`].
pub fn sample_sphere_cone(
    center: Vec3,
    radius: f32,
    p: Vec3,
    u: Vec2,
) -> Option<Sample<SurfacePoint>> {
    let (axis, dist, one_minus_cos) = sphere_cone(center, radius, p)?;
    let local = sampling::square_to_uniform_cone_narrow(u, one_minus_cos);
    let frame = crate::frame::Frame::from_normal(axis);
    let wi = frame.to_world(local).normalize();
    let ray = Ray::new(p, wi);
    // Distance to the near intersection; at the cone's rim fall back to the tangent distance.
    let t = intersect_sphere(center, radius, &ray)
        .map(|h| h.t)
        .unwrap_or_else(|| dist * local.z);
    let point = sphere_point(center, radius, p + t * wi);
    Some(Sample {
        value: point,
        pdf: cone_pdf(one_minus_cos),
    })
}

/// Density in solid angle of [`sample_sphere_cone`] for a direction that hits the sphere, or
/// `None` if `p` is inside the sphere.
pub fn sphere_cone_pdf(center: Vec3, radius: f32, p: Vec3) -> Option<f32> {
    let (_, _, one_minus_cos) = sphere_cone(center, radius, p)?;
    Some(cone_pdf(one_minus_cos))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = Vec3> {
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn shape() -> impl Strategy<Value = Shape> {
        prop_oneof![
            (v3(), v3(), v3()).prop_map(|(p0, e1, e2)| Shape::Triangle { p0, e1, e2 }),
            (v3(), v3(), v3()).prop_map(|(p0, e1, e2)| Shape::Parallelogram { p0, e1, e2 }),
            (v3(), 0.05f32..1.0).prop_map(|(center, radius)| Shape::Sphere { center, radius }),
        ]
    }

    fn on_surface(s: &Shape, p: Vec3) -> f32 {
        match *s {
            Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
                (p - p0).dot(e1.cross(e2).normalize()).abs()
            }
            Shape::Sphere { center, radius } => ((p - center).length() - radius).abs(),
        }
    }

    proptest! {
        /// Hits lie on the surface (relative 1e-4 of the shape's scale), t > 0, normals unit.
        #[test]
        fn hits_lie_on_the_surface(s in shape(), scale_exp in -3i32..5, o in v3(), d in v3()) {
            let scale = 10f32.powi(scale_exp);
            let s = match s {
                Shape::Triangle { p0, e1, e2 } => Shape::Triangle { p0: p0 * scale, e1: e1 * scale, e2: e2 * scale },
                Shape::Parallelogram { p0, e1, e2 } => Shape::Parallelogram { p0: p0 * scale, e1: e1 * scale, e2: e2 * scale },
                Shape::Sphere { center, radius } => Shape::Sphere { center: center * scale, radius: radius * scale },
            };
            prop_assume!(s.area() > 1e-3 * scale * scale);
            prop_assume!(d.length() > 1e-2);
            let ray = Ray::new(o * 3.0 * scale, d.normalize());
            if let Some(h) = s.intersect(&ray) {
                prop_assert!(h.t > 0.0);
                let sp = s.surface_point(&ray, &h);
                prop_assert!(on_surface(&s, sp.p) <= 1e-4 * scale, "off surface by {}", on_surface(&s, sp.p));
                prop_assert!((sp.p - ray.at(h.t)).length() <= 1e-4 * scale);
                prop_assert!((sp.n.length() - 1.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn area_samples_have_inverse_area_pdf() {
        let s = Shape::Parallelogram {
            p0: Vec3::ZERO,
            e1: Vec3::X * 2.0,
            e2: Vec3::Y * 3.0,
        };
        let smp = s.sample_area(Vec2::new(0.5, 0.5));
        assert!((smp.pdf - 1.0 / 6.0).abs() < 1e-6);
        assert!((smp.value.p - Vec3::new(1.0, 1.5, 0.0)).length() < 1e-6);
    }
}

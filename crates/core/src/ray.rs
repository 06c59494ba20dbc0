//! Rays and robust ray origins.

use glam::Vec3;

/// A ray `o + t d` for `0 < t < t_max`.
///
/// `d` need not be unit length: shadow rays towards a point use `d = target - o` and
/// `t_max < 1`.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction.
    pub d: Vec3,
    /// Largest parameter that counts as a hit.
    pub t_max: f32,
}

impl Ray {
    /// A ray with unbounded extent.
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray {
            o,
            d,
            t_max: f32::INFINITY,
        }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + t * self.d
    }
}

/// How far (in units of the point's error bound) a spawned origin is pushed off its surface.
const OFFSET_SCALE: f32 = 4.0;

/// Moves the surface point `p` off its surface, to the side of the geometric normal `ng`
/// that `w` points into, far enough that a ray leaving in direction `w` cannot hit the same
/// surface again.
///
/// `error` bounds the absolute floating-point error of `p` (see `Hit::error`); the offset is a
/// fixed multiple of it, so the rule holds at any scene scale.
pub fn offset_origin(p: Vec3, ng: Vec3, error: f32, w: Vec3) -> Vec3 {
    let offset = ng * (OFFSET_SCALE * error);
    let moved = if w.dot(ng) < 0.0 {
        p - offset
    } else {
        p + offset
    };
    // Round every component away from `p` by one more ulp so the offset survives rounding.
    Vec3::new(
        next_float_away(moved.x, moved.x - p.x),
        next_float_away(moved.y, moved.y - p.y),
        next_float_away(moved.z, moved.z - p.z),
    )
}

/// The neighbour of `x` one ulp further in the direction of `sign` (unchanged if `sign == 0`).
fn next_float_away(x: f32, sign: f32) -> f32 {
    if sign > 0.0 {
        x.next_up()
    } else if sign < 0.0 {
        x.next_down()
    } else {
        x
    }
}

/// Relative floating-point rounding unit, `2^-24`.
pub const GAMMA_UNIT: f32 = f32::EPSILON * 0.5;

/// The conservative error bound `gamma(n) = n u / (1 - n u)` of pbrt for `n` roundings.
pub const fn gamma(n: i32) -> f32 {
    (n as f32 * GAMMA_UNIT) / (1.0 - n as f32 * GAMMA_UNIT)
}

//! Orthonormal frames: the local shading coordinate system in which BSDFs are written.

use glam::Vec3;

/// An orthonormal basis `(s, t, n)`; `n` is the local `z` axis.
///
/// BSDFs work in local coordinates, where `cos(theta) = w.z`.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// First tangent (local x).
    pub s: Vec3,
    /// Second tangent (local y).
    pub t: Vec3,
    /// Normal (local z).
    pub n: Vec3,
}

impl Frame {
    /// A frame around the unit normal `n` with arbitrary (but deterministic) tangents.
    ///
    /// # Preconditions
    /// `n` is unit length.
    pub fn from_normal(n: Vec3) -> Self {
        let (s, t) = n.any_orthonormal_pair();
        Frame { s, t, n }
    }

    /// World direction to local coordinates.
    #[inline]
    pub fn to_local(&self, w: Vec3) -> Vec3 {
        Vec3::new(w.dot(self.s), w.dot(self.t), w.dot(self.n))
    }

    /// Local direction to world coordinates.
    #[inline]
    pub fn to_world(&self, w: Vec3) -> Vec3 {
        self.s * w.x + self.t * w.y + self.n * w.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn round_trip(x in -1.0f32..1.0, y in -1.0f32..1.0, z in -1.0f32..1.0, wx in -1.0f32..1.0, wy in -1.0f32..1.0, wz in -1.0f32..1.0) {
            let n = Vec3::new(x, y, z);
            prop_assume!(n.length() > 1e-3);
            let f = Frame::from_normal(n.normalize());
            let w = Vec3::new(wx, wy, wz);
            let back = f.to_world(f.to_local(w));
            prop_assert!((back - w).length() < 1e-5);
            prop_assert!((f.s.cross(f.t) - f.n).length() < 1e-5);
        }
    }
}

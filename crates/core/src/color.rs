//! Linear RGB colour: radiance, reflectance and path throughput.

use glam::Vec3;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Sub};

/// A linear (not gamma-encoded) RGB triple.
///
/// Used for radiance (`Le`, `Li`), reflectance (albedo) and path throughput (`beta`).
/// Arithmetic is component-wise.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rgb(pub Vec3);

impl Rgb {
    /// Black: no light, or an absorbing surface.
    pub const BLACK: Rgb = Rgb(Vec3::ZERO);
    /// White: unit radiance, or a perfect reflector.
    pub const WHITE: Rgb = Rgb(Vec3::ONE);

    /// A colour from its three channels.
    pub const fn new(r: f32, g: f32, b: f32) -> Self {
        Rgb(Vec3::new(r, g, b))
    }

    /// A grey with all three channels equal to `v`.
    pub const fn splat(v: f32) -> Self {
        Rgb(Vec3::splat(v))
    }

    /// The channels as an array `[r, g, b]`.
    pub fn to_array(self) -> [f32; 3] {
        self.0.to_array()
    }

    /// The largest channel (used for Russian roulette and power estimates).
    pub fn max_component(self) -> f32 {
        self.0.max_element()
    }

    /// The mean of the three channels.
    pub fn average(self) -> f32 {
        (self.0.x + self.0.y + self.0.z) / 3.0
    }

    /// Rec. 709 luminance.
    pub fn luminance(self) -> f32 {
        self.0.dot(Vec3::new(0.2126, 0.7152, 0.0722))
    }

    /// True when every channel is exactly zero.
    pub fn is_black(self) -> bool {
        self.0 == Vec3::ZERO
    }

    /// True when no channel is NaN or infinite.
    pub fn is_finite(self) -> bool {
        self.0.is_finite()
    }
}

impl From<[f32; 3]> for Rgb {
    fn from(a: [f32; 3]) -> Self {
        Rgb(Vec3::from_array(a))
    }
}

impl Add for Rgb {
    type Output = Rgb;
    fn add(self, o: Rgb) -> Rgb {
        Rgb(self.0 + o.0)
    }
}

impl AddAssign for Rgb {
    fn add_assign(&mut self, o: Rgb) {
        self.0 += o.0;
    }
}

impl Sub for Rgb {
    type Output = Rgb;
    fn sub(self, o: Rgb) -> Rgb {
        Rgb(self.0 - o.0)
    }
}

impl Mul for Rgb {
    type Output = Rgb;
    fn mul(self, o: Rgb) -> Rgb {
        Rgb(self.0 * o.0)
    }
}

impl MulAssign for Rgb {
    fn mul_assign(&mut self, o: Rgb) {
        self.0 *= o.0;
    }
}

impl Mul<f32> for Rgb {
    type Output = Rgb;
    fn mul(self, s: f32) -> Rgb {
        Rgb(self.0 * s)
    }
}

impl Mul<Rgb> for f32 {
    type Output = Rgb;
    fn mul(self, c: Rgb) -> Rgb {
        Rgb(c.0 * self)
    }
}

impl MulAssign<f32> for Rgb {
    fn mul_assign(&mut self, s: f32) {
        self.0 *= s;
    }
}

impl Div<f32> for Rgb {
    type Output = Rgb;
    fn div(self, s: f32) -> Rgb {
        Rgb(self.0 / s)
    }
}

impl DivAssign<f32> for Rgb {
    fn div_assign(&mut self, s: f32) {
        self.0 /= s;
    }
}

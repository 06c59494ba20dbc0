//! Mitsuba's named materials: conductors' complex indices of refraction in RGB, and the
//! indices of refraction of dielectrics.
//!
//! The conductor values are what Mitsuba 3's RGB variants use: its spectral data files
//! (`data/ior/<name>.{eta,k}.spd`) integrated against the CIE 1931 colour matching functions
//! (1000 steps over 360..830 nm, `MI_CIE_Y_NORMALIZATION = 1 / 106.7502593994140625`) and
//! turned into linear sRGB (`spectrum_list_to_srgb` without the D65 illuminant), computed
//! once from those files and written here.

use crate::color::Rgb;

/// A named conductor: `(name, eta, k)`.
pub(super) const CONDUCTORS: &[(&str, [f32; 3], [f32; 3])] = &[
    (
        "Ag",
        [0.155276, 0.116728, 0.138388],
        [4.828355, 3.122222, 2.146901],
    ),
    (
        "Al",
        [1.657501, 0.880405, 0.521244],
        [9.223811, 6.269502, 4.837004],
    ),
    (
        "Au",
        [0.143036, 0.375307, 1.442045],
        [3.982997, 2.385556, 1.603359],
    ),
    (
        "Cu",
        [0.201006, 0.923749, 1.102215],
        [3.913262, 2.453045, 2.14209],
    ),
];

/// The complex index of refraction `(eta, k)` of the conductor `name`.
pub(super) fn conductor(name: &str) -> Option<(Rgb, Rgb)> {
    CONDUCTORS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, eta, k)| (Rgb::from(*eta), Rgb::from(*k)))
}

/// Mitsuba's named indices of refraction (at about 589 nm, after Hecht's Optics).
pub(super) const IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The index of refraction named `name` (case-insensitive).
pub(super) fn ior(name: &str) -> Option<f32> {
    let lower = name.to_lowercase();
    IORS.iter().find(|(n, _)| *n == lower).map(|(_, v)| *v)
}

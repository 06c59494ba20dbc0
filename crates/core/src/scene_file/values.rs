//! Values: [`Triple`]s and [`NumberOrTriple`]s as read from the file, the checks that turn
//! them into numbers, vectors and colours, and the keys of typed tables ([`Kind`]).

use super::error::{Check, Located, fail};
use crate::color::Rgb;
use glam::Vec3;
use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use std::fmt;
use std::ops::Range;
use toml::Spanned;

/// Largest magnitude of any number in a scene file, and of any coordinate of a placed shape:
/// larger values are typos, and products of them (areas, light powers) would overflow `f32`.
pub(super) const MAX_MAGNITUDE: f32 = 1e9;

/// Three numbers `[x, y, z]`: a point, a direction or a colour.
#[derive(Clone, Copy)]
pub(super) struct Triple([f32; 3]);

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(TripleVisitor).map(Triple)
    }
}

/// Reads an array of exactly three numbers (`toml` itself ignores extra elements).
struct TripleVisitor;

impl<'de> Visitor<'de> for TripleVisitor {
    type Value = [f32; 3];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of 3 numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<[f32; 3], A::Error> {
        three(seq)
    }
}

/// The elements of an array that must have exactly three.
pub(super) fn three<'de, T: Deserialize<'de>, A: SeqAccess<'de>>(
    mut seq: A,
) -> Result<[T; 3], A::Error> {
    let mut values = Vec::with_capacity(3);
    while let Some(v) = seq.next_element()? {
        values.push(v);
    }
    let n = values.len();
    values
        .try_into()
        .map_err(|_| de::Error::invalid_length(n, &"an array of 3 numbers"))
}

/// A number, or an array of three numbers (`scale`, a conductor's `eta`).
#[derive(Clone, Copy)]
pub(super) enum NumberOrTriple {
    Number(f32),
    Triple([f32; 3]),
}

impl NumberOrTriple {
    /// The three values, repeating a single number.
    pub(super) fn to_vec3(self) -> Vec3 {
        match self {
            NumberOrTriple::Number(x) => Vec3::splat(x),
            NumberOrTriple::Triple(t) => Vec3::from(t),
        }
    }
}

impl<'de> Deserialize<'de> for NumberOrTriple {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NumberOrTripleVisitor)
    }
}

/// Reads a [`NumberOrTriple`].
struct NumberOrTripleVisitor;

impl<'de> Visitor<'de> for NumberOrTripleVisitor {
    type Value = NumberOrTriple;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number or an array of 3 numbers")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumberOrTriple, E> {
        Ok(NumberOrTriple::Number(v as f32))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumberOrTriple, E> {
        Ok(NumberOrTriple::Number(v as f32))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumberOrTriple, E> {
        Ok(NumberOrTriple::Number(v as f32))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<NumberOrTriple, A::Error> {
        TripleVisitor.visit_seq(seq).map(NumberOrTriple::Triple)
    }
}

/// `x` if it is finite and at most [`MAX_MAGNITUDE`] in magnitude.
pub(super) fn number(v: &Spanned<f32>, key: &str) -> Check<f32> {
    let x = *v.get_ref();
    if x.is_finite() && x.abs() <= MAX_MAGNITUDE {
        Ok(x)
    } else {
        fail(
            v,
            format!("`{key}` must be a finite number of magnitude at most 1e9, got {x}"),
        )
    }
}

/// A [`number`] greater than zero.
pub(super) fn positive(v: &Spanned<f32>, key: &str) -> Check<f32> {
    let x = number(v, key)?;
    if x > 0.0 {
        Ok(x)
    } else {
        fail(v, format!("`{key}` must be positive, got {x}"))
    }
}

/// A [`number`] that is not negative.
pub(super) fn non_negative(v: &Spanned<f32>, key: &str) -> Check<f32> {
    let x = number(v, key)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        fail(v, format!("`{key}` must not be negative, got {x}"))
    }
}

/// Three [`number`]s.
pub(super) fn vector(v: &Spanned<Triple>, key: &str) -> Check<Vec3> {
    let t = v.get_ref().0;
    if t.iter().all(|x| x.is_finite() && x.abs() <= MAX_MAGNITUDE) {
        Ok(Vec3::from(t))
    } else {
        fail(
            v,
            format!("`{key}` must hold finite numbers of magnitude at most 1e9, got {t:?}"),
        )
    }
}

/// A [`vector`] of unit length after normalisation; it must not be zero.
pub(super) fn direction(v: &Spanned<Triple>, key: &str) -> Check<Vec3> {
    let d = vector(v, key)?.normalize_or_zero();
    if d == Vec3::ZERO {
        fail(v, format!("`{key}` must not be the zero vector"))
    } else {
        Ok(d)
    }
}

/// A colour with no negative component (radiance, intensity).
pub(super) fn radiance(v: &Spanned<Triple>, key: &str) -> Check<Rgb> {
    let c = vector(v, key)?;
    if c.min_element() >= 0.0 {
        Ok(Rgb(c))
    } else {
        fail(
            v,
            format!("`{key}` must not be negative, got {:?}", v.get_ref().0),
        )
    }
}

/// A colour with every component in `[0, 1]` (a reflectance).
pub(super) fn reflectance(v: &Spanned<Triple>, key: &str) -> Check<Rgb> {
    let c = vector(v, key)?;
    if c.min_element() >= 0.0 && c.max_element() <= 1.0 {
        Ok(Rgb(c))
    } else {
        fail(
            v,
            format!(
                "`{key}` components must lie in [0, 1], got {:?}",
                v.get_ref().0
            ),
        )
    }
}

/// `"`a`, `b`"`, for messages.
pub(super) fn list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    names
        .into_iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

// ---------------------------------------------------------------------------------------
// Typed tables

/// The `type` of a material, shape or light: how messages call it, and its own keys.
pub(super) trait Kind: Copy {
    /// Its name with an article, e.g. "a sphere".
    fn describe(self) -> &'static str;
    /// The keys only this type takes.
    fn keys(self) -> &'static [&'static str];
}

/// An optional type-specific key of a table, with its span if present.
pub(super) type PresentKey = Option<(&'static str, Range<usize>)>;

/// `name` and the span of `value`, if it is present.
pub(super) fn present<T>(name: &'static str, value: &Option<Spanned<T>>) -> PresentKey {
    value.as_ref().map(|v| (name, v.span()))
}

/// Rejects a present key that belongs to another type than `kind`.
pub(super) fn only_own_keys(kind: impl Kind, present: &[PresentKey]) -> Check<()> {
    match present
        .iter()
        .flatten()
        .find(|(name, _)| !kind.keys().contains(name))
    {
        Some((name, span)) => Err(Located {
            span: span.clone(),
            message: format!(
                "`{name}` does not apply to {}, whose own keys are {}",
                kind.describe(),
                list(kind.keys().iter().copied())
            ),
        }),
        None => Ok(()),
    }
}

/// The key `name` that `kind` requires, or an error at the `type`.
pub(super) fn required<'a, T, K: Kind>(
    value: &'a Option<Spanned<T>>,
    name: &str,
    kind: &Spanned<K>,
) -> Check<&'a Spanned<T>> {
    match value {
        Some(v) => Ok(v),
        None => fail(
            kind,
            format!("{} needs `{name}`", kind.get_ref().describe()),
        ),
    }
}

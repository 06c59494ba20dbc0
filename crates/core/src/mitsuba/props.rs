//! The properties of one object element (`<bsdf>`, `<shape>`, ...): its typed values
//! (`<float>`, `<rgb>`, `<transform>`, ...) and nested objects, queried by name. Every query
//! marks what it read; [`Props::finish`] then makes anything left unread an error naming it
//! and what the object takes (or, for names known to be harmless, a warning), so nothing is
//! skipped silently.

use super::error::{Check, Loc, Warning, list};
use super::transform::transform;
use super::tree::Element;
use crate::color::Rgb;
use glam::{DMat4, Vec3};
use std::cell::Cell;

/// Largest magnitude of any number (larger values are typos, and products of them would
/// overflow `f32`), as in TOML scene files.
pub(super) const MAX_MAGNITUDE: f64 = 1e9;

/// Tags of the objects Mitsuba knows, nested or at the top level.
pub(super) const OBJECT_TAGS: &[&str] = &[
    "bsdf",
    "emitter",
    "film",
    "integrator",
    "medium",
    "phase",
    "rfilter",
    "sampler",
    "sensor",
    "shape",
    "texture",
    "volume",
];

/// A property value.
#[derive(Clone, Debug)]
pub(super) enum Value {
    Float(f64),
    Integer(i64),
    Boolean(bool),
    Str(String),
    Vector([f64; 3]),
    Rgb([f64; 3]),
    /// A `<spectrum>` of one value for every wavelength.
    Uniform(f64),
    Transform(DMat4),
}

impl Value {
    /// What the value is, for messages.
    fn describe(&self) -> &'static str {
        match self {
            Value::Float(_) => "a <float>",
            Value::Integer(_) => "an <integer>",
            Value::Boolean(_) => "a <boolean>",
            Value::Str(_) => "a <string>",
            Value::Vector(_) => "a <point> or <vector>",
            Value::Rgb(_) => "an <rgb>",
            Value::Uniform(_) => "a <spectrum>",
            Value::Transform(_) => "a <transform>",
        }
    }
}

/// A property: its name, value and element.
struct Prop<'a> {
    name: &'a str,
    value: Value,
    el: &'a Element,
    used: Cell<bool>,
}

/// A nested object or a reference to one.
#[derive(Clone, Copy, Debug)]
pub(super) enum Nested<'a> {
    /// An object element written inside.
    Object(&'a Element),
    /// `<ref id="..."/>`: the element of the reference.
    Ref(&'a Element),
}

impl<'a> Nested<'a> {
    /// The element written here (the object, or the `<ref>`).
    pub(super) fn element(&self) -> &'a Element {
        match self {
            Nested::Object(e) | Nested::Ref(e) => e,
        }
    }
}

/// The properties and nested objects of one object element.
pub(super) struct Props<'a> {
    /// The object's element.
    pub(super) el: &'a Element,
    /// Its `type` (plugin name).
    pub(super) plugin: &'a str,
    props: Vec<Prop<'a>>,
    nested: Vec<(Option<&'a str>, Nested<'a>, Cell<bool>)>,
}

impl<'a> Props<'a> {
    /// Reads the property children of `el`, an object element with a `type`.
    pub(super) fn of(el: &'a Element) -> Check<Props<'a>> {
        el.check_attrs(&["type", "id", "name"], &["type"])?;
        let plugin = el.value("type").expect("checked");
        let mut props: Vec<Prop<'a>> = Vec::new();
        let mut nested = Vec::new();
        for child in &el.children {
            let tag = child.tag.as_str();
            if tag == "ref" {
                child.check_attrs(&["id", "name"], &["id"])?;
                nested.push((child.value("name"), Nested::Ref(child), Cell::new(false)));
                continue;
            }
            if OBJECT_TAGS.contains(&tag) || (tag == "spectrum" && child.attr("type").is_some()) {
                nested.push((child.value("name"), Nested::Object(child), Cell::new(false)));
                continue;
            }
            let value = property(child)?;
            let name = child.value("name").expect("properties have names");
            if let Some(p) = props.iter().find(|p| p.name == name) {
                return Err(child.at.error(format!(
                    "property `{name}` given twice (first at line {})",
                    p.el.at.line
                )));
            }
            props.push(Prop {
                name,
                value,
                el: child,
                used: Cell::new(false),
            });
        }
        Ok(Props {
            el,
            plugin,
            props,
            nested,
        })
    }

    /// `<tag type="plugin">`, for messages.
    pub(super) fn what(&self) -> String {
        format!("<{} type=\"{}\">", self.el.tag, self.plugin)
    }

    /// The property `name`, marked as read.
    fn get(&self, name: &str) -> Option<&Prop<'a>> {
        let p = self.props.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    /// Where property `name` is written (the object if it is absent).
    pub(super) fn at(&self, name: &str) -> &'a Loc {
        self.props
            .iter()
            .find(|p| p.name == name)
            .map_or(&self.el.at, |p| &p.el.at)
    }

    /// An error about property `p`: it should be `wanted`.
    fn wrong_type<T>(&self, p: &Prop<'a>, wanted: &str) -> Check<T> {
        Err(p.el.at.error(format!(
            "`{}` of {} must be {wanted}, got {}",
            p.name,
            self.what(),
            p.value.describe()
        )))
    }

    /// A number (`<float>` or `<integer>`).
    pub(super) fn float(&self, name: &str) -> Check<Option<f64>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Float(x) => Ok(Some(x)),
                Value::Integer(i) => Ok(Some(i as f64)),
                _ => self.wrong_type(p, "a <float>"),
            },
        }
    }

    /// An `<integer>`.
    pub(super) fn integer(&self, name: &str) -> Check<Option<i64>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Integer(i) => Ok(Some(i)),
                _ => self.wrong_type(p, "an <integer>"),
            },
        }
    }

    /// A `<boolean>`.
    pub(super) fn boolean(&self, name: &str) -> Check<Option<bool>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Boolean(b) => Ok(Some(b)),
                _ => self.wrong_type(p, "a <boolean>"),
            },
        }
    }

    /// A `<string>`.
    pub(super) fn string(&self, name: &str) -> Check<Option<&str>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Str(s) => Ok(Some(s)),
                _ => self.wrong_type(p, "a <string>"),
            },
        }
    }

    /// A `<float>` or a `<string>` (an index of refraction by value or by name).
    pub(super) fn float_or_name(&self, name: &str) -> Check<Option<Result<f64, &str>>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Float(x) => Ok(Some(Ok(*x))),
                Value::Integer(i) => Ok(Some(Ok(*i as f64))),
                Value::Str(s) => Ok(Some(Err(s))),
                _ => self.wrong_type(p, "a <float> or a <string>"),
            },
        }
    }

    /// A `<point>` or `<vector>`.
    pub(super) fn vector(&self, name: &str) -> Check<Option<Vec3>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Vector(v) => Ok(Some(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))),
                _ => self.wrong_type(p, "a <point> or <vector>"),
            },
        }
    }

    /// A colour: `<rgb>`, a uniform `<spectrum>` or a number. A texture (or a spectrum
    /// plugin) of that name is an error: textures are outside the subset.
    pub(super) fn color(&self, name: &str) -> Check<Option<Rgb>> {
        if let Some((_, n, used)) = self.nested.iter().find(|(n, _, _)| *n == Some(name)) {
            used.set(true);
            let e = n.element();
            return Err(e.at.error(format!(
                "`{name}` of {} is a <{}>: textures are not supported; give an <rgb>, a uniform <spectrum> or a <float>",
                self.what(),
                e.tag
            )));
        }
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Rgb(c) => Ok(Some(Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32))),
                Value::Uniform(x) | Value::Float(x) => Ok(Some(Rgb::splat(x as f32))),
                Value::Integer(i) => Ok(Some(Rgb::splat(i as f32))),
                _ => self.wrong_type(p, "an <rgb>, a <spectrum> or a <float>"),
            },
        }
    }

    /// A `<transform>`.
    pub(super) fn transform(&self, name: &str) -> Check<Option<DMat4>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Transform(m) => Ok(Some(m)),
                _ => self.wrong_type(p, "a <transform>"),
            },
        }
    }

    /// The nested objects (and references) with tag `tag` (references are included whatever
    /// they name; the caller resolves them), marked as read.
    pub(super) fn nested(&self, tag: &str) -> Vec<Nested<'a>> {
        self.nested
            .iter()
            .filter(|(_, n, _)| match n {
                Nested::Object(e) => e.tag == tag,
                Nested::Ref(_) => true,
            })
            .map(|(_, n, used)| {
                used.set(true);
                *n
            })
            .collect()
    }

    /// The nested objects with tag `tag` only (no references), marked as read.
    pub(super) fn nested_objects(&self, tag: &str) -> Vec<&'a Element> {
        self.nested
            .iter()
            .filter_map(|(_, n, used)| match n {
                Nested::Object(e) if e.tag == tag => {
                    used.set(true);
                    Some(*e)
                }
                _ => None,
            })
            .collect()
    }

    /// Ends the reading of the object: a property not read is a warning if its name is in
    /// `harmless` (it does not change the image), else an error naming what the object
    /// takes (`takes`); a nested object not read is an error.
    pub(super) fn finish(
        &self,
        takes: &[&str],
        harmless: &[(&str, &str)],
        warnings: &mut Vec<Warning>,
    ) -> Check<()> {
        for p in self.props.iter().filter(|p| !p.used.get()) {
            match harmless.iter().find(|(n, _)| *n == p.name) {
                Some((_, why)) => warnings.push(p.el.at.warning(format!(
                    "`{}` of {} is ignored: {why}",
                    p.name,
                    self.what()
                ))),
                None => {
                    return Err(p.el.at.error(format!(
                        "{} does not take `{}` (supported: {})",
                        self.what(),
                        p.name,
                        list(takes.iter().copied())
                    )));
                }
            }
        }
        if let Some((_, n, _)) = self.nested.iter().find(|(_, _, used)| !used.get()) {
            let e = n.element();
            let what = match n {
                Nested::Object(_) => format!("a nested <{}>", e.tag),
                Nested::Ref(_) => format!("<ref id=\"{}\">", e.value("id").unwrap_or_default()),
            };
            return Err(e
                .at
                .error(format!("{} does not take {what} here", self.what())));
        }
        Ok(())
    }
}

/// The value of a property element.
fn property(el: &Element) -> Check<Value> {
    let tag = el.tag.as_str();
    let value = || el.value("value").unwrap_or_default();
    let value_at = || el.attr("value").map_or(&el.at, |a| &a.at);
    match tag {
        "float" | "integer" | "boolean" | "string" | "rgb" => {
            el.check_attrs(&["name", "value"], &["name", "value"])?;
        }
        "point" | "vector" => el.check_attrs(&["name", "value", "x", "y", "z"], &["name"])?,
        "spectrum" => el.check_attrs(&["name", "value", "filename"], &["name"])?,
        "transform" => el.check_attrs(&["name"], &["name"])?,
        "alias" | "path" => {
            return Err(el
                .at
                .error(format!("<{tag}> is not supported inside an object")));
        }
        "translate" | "rotate" | "scale" | "matrix" | "lookat" => {
            return Err(el
                .at
                .error(format!("<{tag}> can only appear inside a <transform>")));
        }
        _ => {
            return Err(el.at.error(format!(
                "unknown element <{tag}>; properties are <float>, <integer>, <boolean>, <string>, <point>, <vector>, <rgb>, <spectrum> and <transform>, objects {}",
                list(OBJECT_TAGS.iter().copied())
            )));
        }
    }
    Ok(match tag {
        "float" => Value::Float(number(value(), value_at())?),
        "integer" => Value::Integer(
            value()
                .trim()
                .parse()
                .map_err(|_| value_at().error(format!("`{}` is not an integer", value())))?,
        ),
        "boolean" => match value().trim().to_ascii_lowercase().as_str() {
            "true" => Value::Boolean(true),
            "false" => Value::Boolean(false),
            _ => {
                return Err(value_at().error(format!(
                    "`{}` is not a boolean: write true or false",
                    value()
                )));
            }
        },
        "string" => Value::Str(value().to_string()),
        "point" | "vector" => Value::Vector(xyz(el, 0.0)?),
        "rgb" => Value::Rgb(one_or_three(value(), value_at(), "<rgb>")?),
        "spectrum" => spectrum(el)?,
        _ => Value::Transform(transform(el)?),
    })
}

/// A `<spectrum>`: one value for every wavelength. Spectra given by wavelength, or read from
/// a file, are outside the subset.
fn spectrum(el: &Element) -> Check<Value> {
    if let Some(f) = el.attr("filename") {
        return Err(f.at.error(
            "spectra read from files are not supported: give an <rgb> or a uniform <spectrum value=\"x\"/>",
        ));
    }
    let Some(v) = el.attr("value") else {
        return Err(el.at.error("<spectrum> needs `value`"));
    };
    if v.value.contains(':') {
        return Err(v.at.error(
            "spectra given by wavelength (`nm:value` pairs) are not supported: give an <rgb> or a uniform <spectrum value=\"x\"/>",
        ));
    }
    Ok(Value::Uniform(number(&v.value, &v.at)?))
}

/// The numbers of a list separated by commas and/or white space.
pub(super) fn numbers(text: &str, at: &Loc) -> Check<Vec<f64>> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| number(t, at))
        .collect()
}

/// One finite number of magnitude at most [`MAX_MAGNITUDE`].
pub(super) fn number(text: &str, at: &Loc) -> Check<f64> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x.abs() <= MAX_MAGNITUDE => Ok(x),
        Ok(x) => Err(at.error(format!(
            "{x} is not a finite number of magnitude at most 1e9"
        ))),
        Err(_) => Err(at.error(format!("`{}` is not a number", text.trim()))),
    }
}

/// One number repeated, or three.
pub(super) fn one_or_three(text: &str, at: &Loc, what: &str) -> Check<[f64; 3]> {
    match numbers(text, at)?[..] {
        [x] => Ok([x; 3]),
        [x, y, z] => Ok([x, y, z]),
        ref v => Err(at.error(format!(
            "{what} takes one or three numbers, got {}",
            v.len()
        ))),
    }
}

/// Three components from `value` (one or three numbers) or from `x`, `y`, `z` attributes
/// (missing ones `default`), not both.
pub(super) fn xyz(el: &Element, default: f64) -> Check<[f64; 3]> {
    let components = ["x", "y", "z"].map(|k| el.attr(k));
    if let Some(v) = el.attr("value") {
        if let Some(c) = components.iter().flatten().next() {
            return Err(c.at.error("give either `value` or `x`, `y`, `z`, not both"));
        }
        return one_or_three(&v.value, &v.at, &format!("<{}>", el.tag));
    }
    let mut out = [default; 3];
    for (o, c) in out.iter_mut().zip(components) {
        if let Some(c) = c {
            *o = number(&c.value, &c.at)?;
        }
    }
    Ok(out)
}

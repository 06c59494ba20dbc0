//! From the element tree to a [`Scene`]: the objects with `id`s, the sensor and integrator
//! first, then every shape and emitter in file order.

use super::bsdf::{Ids, material};
use super::emitters::emitter;
use super::error::{Check, Warning};
use super::props::OBJECT_TAGS;
use super::sensor::{integrator, sensor};
use super::shapes::shape;
use super::tree::Element;
use crate::material::Material;
use crate::scene::{MaterialId, RenderDefaults, Scene, SceneBuilder};
use std::collections::HashMap;

/// The scene being built.
pub(super) struct Build<'a> {
    pub(super) b: SceneBuilder,
    pub(super) ids: Ids<'a>,
    pub(super) warnings: Vec<Warning>,
    pub(super) has_environment: bool,
    /// Materials of referenced BSDFs, by `id`, added once.
    by_id: HashMap<String, MaterialId>,
    /// Mitsuba's default BSDF for shapes without one, once added.
    default: Option<MaterialId>,
}

impl Build<'_> {
    /// The material of `<bsdf>` element `el` (added once if it has an `id`).
    pub(super) fn material(&mut self, el: &Element) -> Check<MaterialId> {
        let id = el.value("id").map(str::to_owned);
        if let Some(m) = id.as_ref().and_then(|id| self.by_id.get(id)) {
            return Ok(*m);
        }
        let m = material(el, &self.ids, &mut self.warnings)?;
        let m = self.b.material(m);
        if let Some(id) = id {
            self.by_id.insert(id, m);
        }
        Ok(m)
    }

    /// Mitsuba's default material: diffuse of reflectance 0.5.
    pub(super) fn default_material(&mut self) -> MaterialId {
        *self.default.get_or_insert_with(|| {
            self.b
                .material(Material::diffuse(crate::color::Rgb::splat(0.5)))
        })
    }
}

/// Builds the scene `name` of the `<scene>` element `root`.
pub(super) fn build(
    root: &Element,
    name: &str,
    warnings: Vec<Warning>,
) -> Check<(Scene, Vec<Warning>)> {
    root.check_attrs(&["version", "type", "id", "name"], &["version"])?;
    let ids = collect_ids(root)?;
    let of = |tag: &'static str| -> Vec<&Element> {
        root.children.iter().filter(|c| c.tag == tag).collect()
    };
    let sensor_el = match of("sensor")[..] {
        [s] => s,
        [] => return Err(root.at.error("the scene needs a <sensor>")),
        [_, second, ..] => {
            return Err(second
                .at
                .error("more than one <sensor>: pt renders the scene from one camera"));
        }
    };
    let integrator_el = match of("integrator")[..] {
        [] => None,
        [i] => Some(i),
        [_, second, ..] => return Err(second.at.error("more than one <integrator>")),
    };
    let mut warnings = warnings;
    let view = sensor(sensor_el, &mut warnings)?;
    let (max_depth, rr_min_depth) = integrator(integrator_el, &mut warnings)?;
    let mut b = SceneBuilder::new(name, view.camera);
    b.filter(view.filter).defaults(RenderDefaults {
        width: view.width,
        height: view.height,
        spp: view.spp,
        max_depth: Some(max_depth),
        rr_min_depth,
        params: &[],
    });
    let mut ctx = Build {
        b,
        ids,
        warnings,
        has_environment: false,
        by_id: HashMap::new(),
        default: None,
    };
    for child in &root.children {
        match child.tag.as_str() {
            "sensor" | "integrator" | "alias" => {}
            "bsdf" => {
                // Checked here so that errors in unused BSDFs show too; added (and its
                // warnings kept) when a shape uses it.
                material(child, &ctx.ids, &mut Vec::new())?;
            }
            "shape" => shape(child, &mut ctx)?,
            "emitter" => emitter(child, &mut ctx)?,
            tag if OBJECT_TAGS.contains(&tag) => {
                return Err(child.at.error(format!(
                    "<{tag}> is not supported; a scene holds <sensor>, <integrator>, <bsdf>, <shape>, <emitter>, <default>, <include> and <alias>"
                )));
            }
            tag => {
                return Err(child.at.error(format!(
                    "unexpected <{tag}> in <scene>; a scene holds <sensor>, <integrator>, <bsdf>, <shape>, <emitter>, <default>, <include> and <alias>"
                )));
            }
        }
    }
    Ok((ctx.b.build(), ctx.warnings))
}

/// Every object with an `id`, anywhere in the scene, and the `<alias>`es of the top level.
fn collect_ids(root: &Element) -> Check<Ids<'_>> {
    fn walk<'a>(el: &'a Element, ids: &mut Ids<'a>) -> Check<()> {
        for child in &el.children {
            if !OBJECT_TAGS.contains(&child.tag.as_str()) {
                continue;
            }
            if let Some(id) = child.attr("id")
                && let Some(first) = ids.insert(id.value.clone(), child)
            {
                return Err(id.at.error(format!(
                    "duplicate id `{}` (first at line {})",
                    id.value, first.at.line
                )));
            }
            walk(child, ids)?;
        }
        Ok(())
    }
    let mut ids = Ids::new();
    walk(root, &mut ids)?;
    for alias in root.children.iter().filter(|c| c.tag == "alias") {
        alias.check_attrs(&["id", "as"], &["id", "as"])?;
        let (id, to) = (
            alias.attr("id").expect("checked"),
            alias.attr("as").expect("checked"),
        );
        let Some(&target) = ids.get(&id.value) else {
            return Err(id.at.error(format!("alias of unknown id `{}`", id.value)));
        };
        if ids.insert(to.value.clone(), target).is_some() {
            return Err(to.at.error(format!("id `{}` already exists", to.value)));
        }
    }
    Ok(ids)
}

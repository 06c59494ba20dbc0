//! Reading the XML: files parsed by `roxmltree` into an owned tree of elements with their
//! places, after Mitsuba's text-level steps: `$name` parameters substituted in every
//! attribute (given ones first, then `<default>`s, in document order), `<include>`d scenes
//! spliced in, and the camelCase property names of scenes older than version 2 renamed to
//! snake_case, a diffuse BSDF's `diffuseReflectance` to `reflectance` (as Mitsuba 3 upgrades
//! them).

use super::error::{Check, Loc, Located, MitsubaError, Warning};
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Deepest nesting of `<include>`s (more is taken for a cycle).
const MAX_INCLUDE_DEPTH: usize = 16;

/// Deepest nesting of elements (scenes nest a handful; this bounds the recursion).
const MAX_NESTING: usize = 64;

/// One XML element with its attributes, children and place.
#[derive(Debug)]
pub(super) struct Element {
    /// The tag name.
    pub(super) tag: String,
    /// Attributes after parameter substitution.
    pub(super) attrs: Vec<Attr>,
    /// Child elements (includes spliced in).
    pub(super) children: Vec<Element>,
    /// Where the element starts.
    pub(super) at: Loc,
    /// The directory of its file, against which its relative file names resolve.
    pub(super) dir: Rc<Path>,
}

/// One attribute.
#[derive(Debug)]
pub(super) struct Attr {
    pub(super) name: String,
    pub(super) value: String,
    /// Where its value starts.
    pub(super) at: Loc,
}

impl Element {
    /// The attribute `name`, if present.
    pub(super) fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// The value of attribute `name`, if present.
    pub(super) fn value(&self, name: &str) -> Option<&str> {
        self.attr(name).map(|a| a.value.as_str())
    }

    /// Rejects attributes outside `allowed` and requires those in `required`.
    pub(super) fn check_attrs(&self, allowed: &[&str], required: &[&str]) -> Check<()> {
        if let Some(a) = self
            .attrs
            .iter()
            .find(|a| !allowed.contains(&a.name.as_str()))
        {
            return Err(a.at.error(format!(
                "unexpected attribute `{}` in <{}>; it takes {}",
                a.name,
                self.tag,
                super::error::list(allowed.iter().copied())
            )));
        }
        match required.iter().find(|r| self.attr(r).is_none()) {
            Some(r) => Err(self
                .at
                .error(format!("<{}> needs the attribute `{r}`", self.tag))),
            None => Ok(()),
        }
    }
}

/// A parameter: `$key` in attributes is replaced by `value`.
struct Param {
    key: String,
    value: String,
    /// Given on the command line (else a `<default>`).
    given: bool,
    used: bool,
}

/// Reads a scene file and everything it includes.
pub(super) struct Reader<'w> {
    params: Vec<Param>,
    warnings: &'w mut Vec<Warning>,
}

impl<'w> Reader<'w> {
    /// A reader with the parameters `given` (name, value).
    pub(super) fn new(given: &[(String, String)], warnings: &'w mut Vec<Warning>) -> Self {
        Reader {
            params: given
                .iter()
                .map(|(k, v)| Param {
                    key: k.clone(),
                    value: v.clone(),
                    given: true,
                    used: false,
                })
                .collect(),
            warnings,
        }
    }

    /// The names of given parameters that no attribute used.
    pub(super) fn unused_given(&self) -> Vec<&str> {
        self.params
            .iter()
            .filter(|p| p.given && !p.used)
            .map(|p| p.key.as_str())
            .collect()
    }

    /// Parses `source` (the text of `file`, in directory `dir`): its root `<scene>` element.
    pub(super) fn read(
        &mut self,
        source: &str,
        file: &str,
        dir: &Path,
        depth: usize,
    ) -> Result<Element, MitsubaError> {
        let file: Rc<str> = Rc::from(file);
        let doc = roxmltree::Document::parse(source).map_err(|e| {
            let pos = e.pos();
            let message = e.to_string().replace(&format!(" at {pos}"), "");
            MitsubaError::from(Located {
                at: Loc {
                    file: file.clone(),
                    line: pos.row as usize,
                    column: pos.col as usize,
                },
                message: format!("malformed XML: {message}"),
            })
        })?;
        let ctx = FileContext {
            doc: &doc,
            file,
            dir: Rc::from(dir),
            depth,
        };
        let root = doc.root_element();
        let at = ctx.loc(root.range().start);
        if root.tag_name().name() != "scene" {
            return Err(at
                .error(format!(
                    "the root element is <{}>; a Mitsuba scene file's is <scene>",
                    root.tag_name().name()
                ))
                .into());
        }
        let Some(version) = root.attribute("version") else {
            return Err(at
                .error("<scene> needs the attribute `version` (for example version=\"3.0.0\")")
                .into());
        };
        let major = version
            .split('.')
            .next()
            .and_then(|m| m.trim().parse::<u32>().ok())
            .ok_or_else(|| at.error(format!("invalid version number `{version}`")))?;
        let upgrade = major < 2;
        let mut root = self.element(&ctx, root, upgrade, 0)?;
        Ok(root.pop().expect("a <scene> converts to one element"))
    }

    /// Converts `node` and its descendants; `<default>` yields nothing and `<include>` the
    /// included scene's children.
    fn element(
        &mut self,
        ctx: &FileContext<'_, '_>,
        node: roxmltree::Node<'_, '_>,
        upgrade: bool,
        level: usize,
    ) -> Result<Vec<Element>, MitsubaError> {
        if level > MAX_NESTING {
            return Err(ctx
                .loc(node.range().start)
                .error(format!("elements nested deeper than {MAX_NESTING}"))
                .into());
        }
        let mut attrs = Vec::new();
        for a in node.attributes() {
            let at = ctx.loc(a.range_value().start);
            let mut value = self.substitute(a.value(), &at)?;
            if upgrade && a.name() == "name" {
                value = camel_to_snake(&value);
                let in_diffuse = node
                    .parent_element()
                    .is_some_and(|p| p.attribute("type") == Some("diffuse"));
                if in_diffuse && value == "diffuse_reflectance" {
                    value = "reflectance".into();
                }
            }
            attrs.push(Attr {
                name: a.name().to_string(),
                value,
                at,
            });
        }
        let el = Element {
            tag: node.tag_name().name().to_string(),
            attrs,
            children: Vec::new(),
            at: ctx.loc(node.range().start),
            dir: ctx.dir.clone(),
        };
        match el.tag.as_str() {
            "default" => {
                el.check_attrs(&["name", "value"], &["name", "value"])?;
                let name = el.value("name").unwrap_or_default();
                if name.is_empty() {
                    return Err(el.at.error("<default>: the name must not be empty").into());
                }
                if !self.params.iter().any(|p| p.key == name) {
                    self.params.push(Param {
                        key: name.to_string(),
                        value: el.value("value").unwrap_or_default().to_string(),
                        given: false,
                        used: false,
                    });
                }
                return Ok(Vec::new());
            }
            "include" => return self.include(ctx, &el),
            _ => {}
        }
        let mut el = el;
        for child in node.children() {
            if child.is_element() {
                el.children
                    .extend(self.element(ctx, child, upgrade, level + 1)?);
            } else if child.is_text() && child.text().is_some_and(|t| !t.trim().is_empty()) {
                self.warnings.push(
                    ctx.loc(child.range().start)
                        .warning(format!("text inside <{}> is ignored", el.tag)),
                );
            }
        }
        Ok(vec![el])
    }

    /// The children of the scene `<include filename="..."/>` names.
    fn include(
        &mut self,
        ctx: &FileContext<'_, '_>,
        el: &Element,
    ) -> Result<Vec<Element>, MitsubaError> {
        el.check_attrs(&["filename", "name"], &["filename"])?;
        let attr = el.attr("filename").expect("checked");
        if ctx.depth + 1 >= MAX_INCLUDE_DEPTH {
            return Err(attr
                .at
                .error(format!(
                    "includes nested deeper than {MAX_INCLUDE_DEPTH} (does a file include itself?)"
                ))
                .into());
        }
        let path: PathBuf = ctx.dir.join(&attr.value);
        let source = std::fs::read_to_string(&path).map_err(|e| {
            MitsubaError::from(
                attr.at
                    .error(format!("cannot read included file {}: {e}", path.display())),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let root = self.read(&source, &path.display().to_string(), &dir, ctx.depth + 1)?;
        Ok(root.children)
    }

    /// `value` with every `$name` replaced (longest names first); `\$` stays a `$`.
    fn substitute(&mut self, value: &str, at: &Loc) -> Check<String> {
        if !value.contains('$') {
            return Ok(value.to_string());
        }
        let mut order: Vec<usize> = (0..self.params.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(self.params[i].key.len()));
        let mut out = String::new();
        let mut rest = value;
        while let Some(pos) = rest.find('$') {
            if rest[..pos].ends_with('\\') {
                out.push_str(&rest[..pos - 1]);
                out.push('$');
                rest = &rest[pos + 1..];
                continue;
            }
            out.push_str(&rest[..pos]);
            let after = &rest[pos + 1..];
            match order.iter().find(|&&i| {
                !self.params[i].key.is_empty() && after.starts_with(&self.params[i].key)
            }) {
                Some(&i) => {
                    self.params[i].used = true;
                    out.push_str(&self.params[i].value);
                    rest = &after[self.params[i].key.len()..];
                }
                None => {
                    let name: String = after
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    return Err(at.error(format!(
                        "undefined parameter `${name}`: give it with --param {name}=VALUE or a <default name=\"{name}\" value=\"...\"/> before its use"
                    )));
                }
            }
        }
        out.push_str(rest);
        Ok(out)
    }
}

/// The file being read.
struct FileContext<'a, 'input> {
    doc: &'a roxmltree::Document<'input>,
    file: Rc<str>,
    dir: Rc<Path>,
    depth: usize,
}

impl FileContext<'_, '_> {
    /// The place of byte `offset`.
    fn loc(&self, offset: usize) -> Loc {
        let pos = self.doc.text_pos_at(offset);
        Loc {
            file: self.file.clone(),
            line: pos.row as usize,
            column: pos.col as usize,
        }
    }
}

/// Mitsuba 3's upgrade of version 0.x property names: `maxDepth` to `max_depth`, a run of
/// capitals after a lower-case letter as one word (`toWorld` to `to_world`, `intIOR` to
/// `int_ior`).
pub(super) fn camel_to_snake(name: &str) -> String {
    let chars: Vec<char> = name.chars().collect();
    let mut out = String::with_capacity(name.len() + 4);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if i > 0 && chars[i - 1].is_lowercase() && c.is_uppercase() {
            out.push('_');
            out.extend(c.to_lowercase());
            while i + 1 < chars.len() && chars[i + 1].is_uppercase() {
                i += 1;
                out.extend(chars[i].to_lowercase());
            }
        } else {
            out.push(c);
        }
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::camel_to_snake;

    #[test]
    fn camel_case_names_become_snake_case() {
        for (old, new) in [
            ("maxDepth", "max_depth"),
            ("toWorld", "to_world"),
            ("intIOR", "int_ior"),
            ("fov", "fov"),
            ("sampleCount", "sample_count"),
        ] {
            assert_eq!(camel_to_snake(old), new);
        }
    }
}

//! The two kinds of marked region in source files.
//!
//! - Anchors, `// ANCHOR: name` ... `// ANCHOR_END: name`: a region the lectures include.
//! - Exercises, `// EXERCISE: name` ... `// EXERCISE_END`: lines inside a function body that
//!   the student tree replaces by `todo!`.
//!
//! Marker lines are never part of an included region, so an exercise may sit inside an anchor.

use std::fmt;

const ANCHOR: &str = "// ANCHOR:";
const ANCHOR_END: &str = "// ANCHOR_END:";
const EXERCISE: &str = "// EXERCISE:";
const EXERCISE_END: &str = "// EXERCISE_END";

/// A malformed or missing marker.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MarkerError {
    /// 1-based line of the problem (0 when it concerns the whole file).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for MarkerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for MarkerError {}

fn error(line: usize, message: impl Into<String>) -> MarkerError {
    MarkerError {
        line,
        message: message.into(),
    }
}

/// Whether a line is a marker of either kind.
fn is_marker(line: &str) -> bool {
    let t = line.trim_start();
    [ANCHOR, ANCHOR_END, EXERCISE, EXERCISE_END]
        .iter()
        .any(|m| t.starts_with(m))
}

/// The name after `prefix` on a marker line, if the line is that marker.
fn marker_name<'a>(line: &'a str, prefix: &str) -> Option<&'a str> {
    line.trim_start().strip_prefix(prefix).map(str::trim)
}

/// The text of anchor `name` in `source`: the lines between `// ANCHOR: name` and
/// `// ANCHOR_END: name` without any marker line, less their common indentation, each
/// ending in a newline.
pub fn anchor(source: &str, name: &str) -> Result<String, MarkerError> {
    let lines: Vec<&str> = source.lines().collect();
    let starts: Vec<usize> = (0..lines.len())
        .filter(|&i| marker_name(lines[i], ANCHOR) == Some(name))
        .collect();
    let start = match starts.as_slice() {
        [] => return Err(error(0, format!("no '{ANCHOR} {name}'"))),
        [s] => *s,
        [_, second, ..] => return Err(error(second + 1, format!("anchor '{name}' twice"))),
    };
    let end = (start + 1..lines.len())
        .find(|&i| marker_name(lines[i], ANCHOR_END) == Some(name))
        .ok_or_else(|| error(start + 1, format!("anchor '{name}' is never closed")))?;
    let body: Vec<&str> = lines[start + 1..end]
        .iter()
        .copied()
        .filter(|l| !is_marker(l))
        .collect();
    let indent = body
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    Ok(body
        .iter()
        .map(|l| format!("{}\n", l.get(indent..).unwrap_or("").trim_end()))
        .collect())
}

/// The names of every anchor opened in `source`.
pub fn anchor_names(source: &str) -> Vec<String> {
    source
        .lines()
        .filter_map(|l| marker_name(l, ANCHOR))
        .map(str::to_string)
        .collect()
}

/// One exercise region.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exercise {
    /// Its name, e.g. `cosine_hemisphere`.
    pub name: String,
    /// 0-based line of `// EXERCISE: name`.
    pub start: usize,
    /// 0-based line of `// EXERCISE_END`.
    pub end: usize,
}

/// Every exercise region of `source`, in order, checked for well-formedness: each is
/// named by an identifier, closed before the next one opens, not closed without being
/// opened, and inside a function.
pub fn exercises(source: &str) -> Result<Vec<Exercise>, MarkerError> {
    let lines: Vec<&str> = source.lines().collect();
    let mut found = Vec::new();
    let mut open: Option<(String, usize)> = None;
    for (i, line) in lines.iter().enumerate() {
        if let Some(name) = marker_name(line, EXERCISE) {
            if let Some((other, _)) = &open {
                return Err(error(
                    i + 1,
                    format!("exercise '{name}' opens inside '{other}'"),
                ));
            }
            let ident =
                !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ident {
                return Err(error(
                    i + 1,
                    format!("exercise name '{name}' is not an identifier"),
                ));
            }
            open = Some((name.to_string(), i));
        } else if line.trim_start().starts_with(EXERCISE_END) {
            let Some((name, start)) = open.take() else {
                return Err(error(i + 1, "EXERCISE_END without an open exercise"));
            };
            enclosing_parameters(&lines, start)?;
            found.push(Exercise {
                name,
                start,
                end: i,
            });
        }
    }
    if let Some((name, start)) = open {
        return Err(error(
            start + 1,
            format!("exercise '{name}' is never closed"),
        ));
    }
    Ok(found)
}

/// The parameter names of the function whose body holds line `at`: the last `fn` line
/// above it that is indented less, up to the body's opening brace.
fn enclosing_parameters(lines: &[&str], at: usize) -> Result<Vec<String>, MarkerError> {
    let indent = |l: &str| l.len() - l.trim_start().len();
    let marker_indent = indent(lines[at]);
    let fn_line = (0..at)
        .rev()
        .find(|&i| {
            let t = lines[i].trim_start();
            indent(lines[i]) < marker_indent && (t.starts_with("fn ") || t.contains(" fn "))
        })
        .ok_or_else(|| error(at + 1, "exercise is not inside a function"))?;
    // `->` is no closing bracket.
    let signature = lines[fn_line..at].join("\n").replace("->", "  ");
    let open = signature
        .find('(')
        .ok_or_else(|| error(fn_line + 1, "function without a parameter list"))?;
    let (mut depth, mut close) = (0i32, None);
    for (k, c) in signature[open..].char_indices() {
        match c {
            '(' | '<' | '[' => depth += 1,
            ')' | '>' | ']' => depth -= 1,
            _ => {}
        }
        if depth == 0 {
            close = Some(open + k);
            break;
        }
    }
    let close = close.ok_or_else(|| error(fn_line + 1, "unclosed parameter list"))?;
    let (mut names, mut depth, mut current) = (Vec::new(), 0i32, String::new());
    for c in signature[open + 1..close].chars().chain([',']) {
        match c {
            '(' | '<' | '[' => depth += 1,
            ')' | '>' | ']' => depth -= 1,
            ',' if depth == 0 => {
                let pattern = current.split(':').next().unwrap_or("").trim();
                let name = pattern.strip_prefix("mut ").unwrap_or(pattern).trim();
                let ident = name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                if ident && !name.is_empty() && !name.starts_with('_') && name != "self" {
                    names.push(name.to_string());
                }
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    Ok(names)
}

/// `source` with the lines of every exercise replaced by a `todo!` that points to the
/// exercise's lecture (`lecture(name)`), except those `keep(name)` keeps as they are,
/// keeping the markers (so the result is a fixed point). A `let _ = (params);` line keeps
/// the unfinished function free of unused-variable warnings.
pub fn strip_exercises(
    source: &str,
    lecture: impl Fn(&str) -> Option<String>,
    keep: impl Fn(&str) -> bool,
) -> Result<String, MarkerError> {
    let lines: Vec<&str> = source.lines().collect();
    let mut out = String::with_capacity(source.len());
    let mut next = 0;
    for ex in exercises(source)? {
        let lecture = lecture(&ex.name).ok_or_else(|| {
            error(
                ex.start + 1,
                format!("no lecture sets exercise '{}'", ex.name),
            )
        })?;
        if keep(&ex.name) {
            continue;
        }
        for l in &lines[next..=ex.start] {
            out.push_str(l);
            out.push('\n');
        }
        let marker = lines[ex.start];
        let indent = &marker[..marker.len() - marker.trim_start().len()];
        let params = enclosing_parameters(&lines, ex.start)?;
        match params.as_slice() {
            [] => {}
            [one] => out.push_str(&format!("{indent}let _ = {one};\n")),
            many => out.push_str(&format!("{indent}let _ = ({});\n", many.join(", "))),
        }
        out.push_str(&format!(
            "{indent}todo!(\"exercise {}: see {lecture}\")\n",
            ex.name
        ));
        next = ex.end;
    }
    for l in &lines[next..] {
        out.push_str(l);
        out.push('\n');
    }
    if !source.ends_with('\n') {
        out.pop();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixture, written with `%%` for `//` so that the workspace test that scans every
    /// source for exercise markers does not take it for real ones.
    const TEMPLATE: &str = "\
%% ANCHOR: warp
/// Doc.
pub fn warp(u: Vec2, mut k: f32, _unused: u8) -> Vec3 {
    %% EXERCISE: warp
    let z = u.x * k;
    Vec3::new(0.0, 0.0, z)
    %% EXERCISE_END
}
%% ANCHOR_END: warp

impl Thing {
    %% ANCHOR: method
    fn method(&self) -> f32 {
        %% EXERCISE: method
        self.x
        %% EXERCISE_END
    }
    %% ANCHOR_END: method
}
";

    fn source() -> String {
        TEMPLATE.replace("%%", "//")
    }

    #[test]
    fn anchors_leave_out_markers_and_common_indentation() {
        assert_eq!(
            anchor(&source(), "warp").unwrap(),
            "/// Doc.\npub fn warp(u: Vec2, mut k: f32, _unused: u8) -> Vec3 {\n    let z = u.x * k;\n    Vec3::new(0.0, 0.0, z)\n}\n"
        );
        assert_eq!(
            anchor(&source(), "method").unwrap(),
            "fn method(&self) -> f32 {\n    self.x\n}\n"
        );
        assert!(anchor(&source(), "nope").is_err());
        assert!(anchor("// ANCHOR: a\nx\n", "a").is_err(), "unclosed");
        assert_eq!(anchor_names(&source()), ["warp", "method"]);
    }

    #[test]
    fn exercises_become_todos_that_name_their_lecture() {
        let lecture = |name: &str| Some(format!("lectures/{name}.md"));
        let student = strip_exercises(&source(), lecture, |_| false).unwrap();
        assert!(student.contains(
            "    // EXERCISE: warp\n    let _ = (u, k);\n    todo!(\"exercise warp: see lectures/warp.md\")\n    // EXERCISE_END\n}"
        ));
        assert!(student.contains(
            "        // EXERCISE: method\n        todo!(\"exercise method: see lectures/method.md\")\n"
        ));
        assert!(!student.contains("u.x * k") && !student.contains("self.x"));
        assert_eq!(
            strip_exercises(&student, lecture, |_| false).unwrap(),
            student,
            "a fixed point"
        );
        assert!(anchor(&student, "warp").unwrap().contains("todo!"));
        assert!(
            strip_exercises(&source(), |_| None, |_| true).is_err(),
            "every exercise has a lecture, kept or not"
        );
        let solved = strip_exercises(&source(), lecture, |name| name == "method").unwrap();
        assert!(solved.contains("todo!(\"exercise warp") && solved.contains("        self.x\n"));
        assert_eq!(
            strip_exercises(&source(), lecture, |_| true).unwrap(),
            source(),
            "keeping every exercise gives the source back"
        );
    }

    #[test]
    fn malformed_exercises_are_reported_with_their_line() {
        let cases = [
            (
                "fn f() {\n    // EXERCISE: a\n    1\n}\n",
                2,
                "never closed",
            ),
            ("fn f() {\n    // EXERCISE_END\n}\n", 2, "without"),
            (
                "fn f() {\n    // EXERCISE: a\n    // EXERCISE: b\n    // EXERCISE_END\n}\n",
                3,
                "inside",
            ),
            (
                "fn f() {\n    // EXERCISE: a b\n    // EXERCISE_END\n}\n",
                2,
                "identifier",
            ),
            (
                "    // EXERCISE: a\n    // EXERCISE_END\n",
                1,
                "not inside a function",
            ),
        ];
        for (source, line, message) in cases {
            let e = exercises(source).unwrap_err();
            assert_eq!(e.line, line, "{source:?}: {e}");
            assert!(e.message.contains(message), "{source:?}: {e}");
        }
    }
}

//! The lectures' source includes and exercise declarations.
//!
//! A line `<!-- include: crates/core/src/sampling.rs#cosine_hemisphere -->` is followed by a
//! ```` ```rust ```` fenced block whose text equals that anchor's region
//! ([`crate::markers::anchor`]); `cargo run -p xtask -- lectures` rewrites the blocks, and
//! the workspace test `tests/lectures.rs` fails when one differs. A line
//! `<!-- exercise: name -->` declares that the lecture sets exercise `name`.

const INCLUDE: &str = "<!-- include:";
const EXERCISE: &str = "<!-- exercise:";
const END: &str = "-->";
const FENCE: &str = "```rust";
const FENCE_END: &str = "```";

/// One include of a lecture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Include {
    /// 1-based line of the include comment.
    pub line: usize,
    /// Source file, relative to the workspace root.
    pub path: String,
    /// Anchor name in that file.
    pub anchor: String,
    /// The text of the fenced block that follows, if one does.
    pub block: Option<String>,
    /// Lines after the include comment that the block spans, fences included (0 if none).
    block_lines: usize,
}

/// The text between `prefix` and `-->` if `line` is such a comment.
fn comment<'a>(line: &'a str, prefix: &str) -> Option<&'a str> {
    line.trim()
        .strip_prefix(prefix)?
        .strip_suffix(END)
        .map(str::trim)
}

/// Every include of `markdown`, in order.
pub fn includes(markdown: &str) -> Result<Vec<Include>, String> {
    let lines: Vec<&str> = markdown.lines().collect();
    let mut found = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(target) = comment(line, INCLUDE) else {
            continue;
        };
        let (path, anchor) = target
            .split_once('#')
            .filter(|(p, a)| !p.is_empty() && !a.is_empty())
            .ok_or_else(|| format!("line {}: expected '{INCLUDE} PATH#ANCHOR {END}'", i + 1))?;
        let (block, block_lines) = if lines.get(i + 1).map(|l| l.trim_end()) == Some(FENCE) {
            let close = (i + 2..lines.len())
                .find(|&k| lines[k].trim_end() == FENCE_END)
                .ok_or_else(|| format!("line {}: the code block is never closed", i + 2))?;
            let text: String = lines[i + 2..close]
                .iter()
                .map(|l| format!("{l}\n"))
                .collect();
            (Some(text), close - i)
        } else {
            (None, 0)
        };
        if let Some(prev) = found
            .last()
            .filter(|p: &&Include| p.line + p.block_lines > i)
        {
            return Err(format!(
                "line {}: this include lies inside the code block of the include on line {}",
                i + 1,
                prev.line
            ));
        }
        found.push(Include {
            line: i + 1,
            path: path.to_string(),
            anchor: anchor.to_string(),
            block,
            block_lines,
        });
    }
    Ok(found)
}

/// `markdown` with the block after every include set to `text(path, anchor)`, inserting
/// a block where there is none.
pub fn regenerate(
    markdown: &str,
    mut text: impl FnMut(&str, &str) -> Result<String, String>,
) -> Result<String, String> {
    let lines: Vec<&str> = markdown.lines().collect();
    let mut out = String::with_capacity(markdown.len());
    let mut next = 0;
    for inc in includes(markdown)? {
        let body = text(&inc.path, &inc.anchor)
            .map_err(|e| format!("line {}: {}#{}: {e}", inc.line, inc.path, inc.anchor))?;
        for l in &lines[next..inc.line] {
            out.push_str(l);
            out.push('\n');
        }
        out.push_str(FENCE);
        out.push('\n');
        out.push_str(&body);
        out.push_str(FENCE_END);
        out.push('\n');
        next = inc.line + inc.block_lines;
    }
    for l in &lines[next..] {
        out.push_str(l);
        out.push('\n');
    }
    Ok(out)
}

/// The exercises `markdown` declares with `<!-- exercise: name -->`.
pub fn exercises(markdown: &str) -> Vec<String> {
    markdown
        .lines()
        .filter_map(|l| comment(l, EXERCISE))
        .map(str::to_string)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const LECTURE: &str = "# L\n\n<!-- include: a.rs#x -->\n```rust\nold\n```\n\ntext\n<!-- include: b.rs#y -->\nmore\n<!-- exercise: warp -->\n";

    #[test]
    fn includes_are_found_with_their_blocks() {
        let found = includes(LECTURE).unwrap();
        assert_eq!(found.len(), 2);
        assert_eq!(
            (found[0].path.as_str(), found[0].anchor.as_str()),
            ("a.rs", "x")
        );
        assert_eq!(found[0].block.as_deref(), Some("old\n"));
        assert_eq!(found[1].block, None);
        assert!(includes("<!-- include: nohash -->\n").is_err());
        assert!(includes("<!-- include: a#b -->\n```rust\nnever closed\n").is_err());
        assert_eq!(exercises(LECTURE), ["warp"]);
    }

    #[test]
    fn regenerating_replaces_and_inserts_blocks() {
        let new = regenerate(LECTURE, |p, a| Ok(format!("{p} {a}\n"))).unwrap();
        assert_eq!(
            new,
            "# L\n\n<!-- include: a.rs#x -->\n```rust\na.rs x\n```\n\ntext\n<!-- include: b.rs#y -->\n```rust\nb.rs y\n```\nmore\n<!-- exercise: warp -->\n"
        );
        let again = regenerate(&new, |p, a| Ok(format!("{p} {a}\n"))).unwrap();
        assert_eq!(again, new, "a fixed point");
        assert!(regenerate(LECTURE, |_, _| Err("gone".into())).is_err());
    }

    #[test]
    fn an_include_inside_another_block_is_an_error_not_a_panic() {
        let md = "<!-- include: a.rs#x -->\n```rust\n<!-- include: b.rs#y -->\n```\n";
        let err = includes(md).expect_err("nested includes are refused");
        assert!(err.contains("line 3"), "{err}");
        assert!(regenerate(md, |_, _| Ok(String::new())).is_err());
    }
}

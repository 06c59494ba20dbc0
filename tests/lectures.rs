//! The code in the lectures is the code in the crates: every `<!-- include: PATH#ANCHOR -->`
//! block of `lectures/*.md` equals that anchor's region exactly, so prose and code cannot
//! drift apart. To fix a failure after changing the code: `cargo run -p xtask -- lectures`.
//! Also: the book's table of contents lists every lecture, and the lectures' TeX equations
//! reach MathJax as written (no test needs mdbook).

use std::path::Path;
use xtask::{lectures, markers, student};

#[test]
fn every_include_block_equals_its_anchor() {
    let root = student::workspace_root();
    let files = student::tree_files(&root).expect("the workspace can be listed");
    let lecture_files: Vec<_> = files.iter().filter(|p| student::is_lecture(p)).collect();
    assert!(!lecture_files.is_empty(), "no lectures/*.md found");
    let mut checked = 0;
    let mut problems = Vec::new();
    for path in lecture_files {
        let text = std::fs::read_to_string(root.join(path)).expect("lecture is readable");
        let includes =
            lectures::includes(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for inc in includes {
            let at = format!(
                "{}:{} ({}#{})",
                path.display(),
                inc.line,
                inc.path,
                inc.anchor
            );
            let source = match std::fs::read_to_string(root.join(Path::new(&inc.path))) {
                Ok(s) => s,
                Err(e) => {
                    problems.push(format!("{at}: {e}"));
                    continue;
                }
            };
            match (markers::anchor(&source, &inc.anchor), inc.block) {
                (Err(e), _) => problems.push(format!("{at}: {e}")),
                (Ok(_), None) => problems.push(format!("{at}: no ```rust block follows")),
                (Ok(region), Some(block)) if region != block => {
                    problems.push(format!("{at}: the block differs from the source"))
                }
                (Ok(_), Some(_)) => checked += 1,
            }
        }
    }
    assert!(
        problems.is_empty(),
        "lectures out of date (run `cargo run -p xtask -- lectures`):\n{}",
        problems.join("\n")
    );
    assert!(checked > 0, "no include was checked");
}

/// The book (`just book`, mdBook) lists every lecture in its table of contents, in lecture
/// order, and links nothing that is not a lecture; MathJax is on.
#[test]
fn the_book_lists_every_lecture() {
    let root = student::workspace_root();
    let summary = std::fs::read_to_string(root.join("lectures/SUMMARY.md"))
        .expect("lectures/SUMMARY.md is the book's table of contents");
    let linked: Vec<&str> = summary
        .split("](")
        .skip(1)
        .filter_map(|rest| rest.split_once(')').map(|(target, _)| target))
        .collect();
    let mut lectures: Vec<String> = student::tree_files(&root)
        .expect("the workspace can be listed")
        .iter()
        .filter(|p| student::is_lecture(p) && !p.ends_with("SUMMARY.md"))
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    lectures.sort();
    assert_eq!(
        linked, lectures,
        "lectures/SUMMARY.md against lectures/*.md"
    );
    let book = std::fs::read_to_string(root.join("book.toml")).expect("book.toml");
    assert!(book.contains("mathjax-support = true"), "MathJax is on");
    assert!(
        book.contains("build-dir = \"out/book\""),
        "the book goes to out/book"
    );
}

/// The lectures' TeX, between `\\[` and `\\]` (display) or `\\(` and `\\)` (inline), reaches
/// MathJax as written: markdown (mdBook's and any viewer's) would take a backslash before
/// punctuation as an escape, `*` or `}_` pairs as emphasis and a blank line as the end of the
/// paragraph, so an equation writes `\\\\` for a line break, `\\{` for a brace and `}\_` for a
/// subscript after a brace (README.md, "Lectures and exercises").
#[test]
fn the_equations_survive_markdown() {
    let root = student::workspace_root();
    let files = student::tree_files(&root).expect("the workspace can be listed");
    let mut problems = Vec::new();
    let mut equations = 0;
    for path in files.iter().filter(|p| student::is_lecture(p)) {
        let text = std::fs::read_to_string(root.join(path)).expect("lecture is readable");
        // Fenced code blocks are code, not TeX.
        let mut fenced = false;
        let prose: String = text
            .lines()
            .map(|line| {
                if line.trim_start().starts_with("```") {
                    fenced = !fenced;
                    return "";
                }
                if fenced { "" } else { line }
            })
            .collect::<Vec<_>>()
            .join("\n");
        for (open, close) in [("\\\\[", "\\\\]"), ("\\\\(", "\\\\)")] {
            let mut rest = prose.as_str();
            while let Some(start) = rest.find(open) {
                let after = &rest[start + open.len()..];
                let line = prose[..prose.len() - rest.len() + start].lines().count();
                let at = format!("{}:{line}", path.display());
                let Some(end) = after.find(close) else {
                    problems.push(format!("{at}: {open} is never closed by {close}"));
                    break;
                };
                problems.extend(
                    tex_problems(&after[..end])
                        .into_iter()
                        .map(|p| format!("{at}: {p}")),
                );
                equations += 1;
                rest = &after[end + close.len()..];
            }
        }
    }
    assert!(
        problems.is_empty(),
        "equations that markdown would change:\n{}",
        problems.join("\n")
    );
    assert!(equations > 20, "only {equations} equations found");
}

/// What markdown would change in the TeX `tex` (the text between the delimiters).
fn tex_problems(tex: &str) -> Vec<String> {
    let mut found = Vec::new();
    if tex.contains("\n\n") {
        found.push("a blank line ends the paragraph, and the equation with it".to_string());
    }
    if tex.contains('*') {
        found.push("`*` may become emphasis: write \\ast or \\times".to_string());
    }
    if tex.contains("}_") {
        found.push("`}_` may open emphasis: write `}\\_`".to_string());
    }
    let mut chars = tex.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '\\' {
            continue;
        }
        match chars.next() {
            // `\\` is one backslash after markdown, `\_` a plain underscore.
            Some('\\') | Some('_') => {}
            Some(p) if p.is_ascii_punctuation() => {
                found.push(format!("markdown reads `\\{p}` as `{p}`: write `\\\\{p}`"))
            }
            _ => {}
        }
    }
    found
}

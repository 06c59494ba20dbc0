//! The student tree: a copy of the workspace with every exercise body replaced by `todo!`
//! (or only those of the lectures after a given one) and the lectures' includes regenerated
//! from the stripped sources (so they do not give the answers away).

use crate::{lectures, markers};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Directories never copied when the tree is walked without git.
const SKIPPED: &[&str] = &["target", "out", ".git"];

/// The workspace root this tool was built in.
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// The files of the tree at `root`, relative to it and sorted: what `git ls-files` lists
/// (tracked, and untracked but not ignored) where `root` is a git work tree, otherwise
/// every file outside `target/`, `out/` and `.git/`.
pub fn tree_files(root: &Path) -> Result<Vec<PathBuf>, String> {
    let git = Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(root)
        .output();
    let mut files = match git {
        Ok(out) if out.status.success() => String::from_utf8_lossy(&out.stdout)
            .split('\0')
            .filter(|f| !f.is_empty())
            .map(PathBuf::from)
            .filter(|f| root.join(f).is_file())
            .collect(),
        _ => {
            let mut files = Vec::new();
            walk(root, Path::new(""), &mut files)?;
            files
        }
    };
    files.sort();
    files.dedup();
    Ok(files)
}

fn walk(root: &Path, rel: &Path, files: &mut Vec<PathBuf>) -> Result<(), String> {
    let dir = root.join(rel);
    let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries {
        let entry = entry.map_err(|e| format!("{}: {e}", dir.display()))?;
        let rel = rel.join(entry.file_name());
        let kind = entry
            .file_type()
            .map_err(|e| format!("{}: {e}", rel.display()))?;
        if kind.is_dir() {
            if !SKIPPED.iter().any(|s| entry.file_name() == *s) {
                walk(root, &rel, files)?;
            }
        } else if kind.is_file() {
            files.push(rel);
        }
    }
    Ok(())
}

/// Which lecture sets each exercise (`<!-- exercise: name -->` in `lectures/*.md`), by
/// name; an exercise declared by two lectures is an error.
pub fn exercise_lectures(
    files: &BTreeMap<PathBuf, String>,
) -> Result<BTreeMap<String, String>, String> {
    let mut map = BTreeMap::new();
    for (path, text) in files.iter().filter(|(p, _)| is_lecture(p)) {
        let lecture = slash_path(path);
        for name in lectures::exercises(text) {
            if let Some(other) = map.insert(name.clone(), lecture.clone()) {
                return Err(format!("exercise '{name}' is set by {other} and {lecture}"));
            }
        }
    }
    Ok(map)
}

/// Whether `path` (relative to the root) is a lecture.
pub fn is_lecture(path: &Path) -> bool {
    path.parent() == Some(Path::new("lectures")) && path.extension().is_some_and(|e| e == "md")
}

/// A relative path with `/` separators, as lectures and messages write it.
fn slash_path(path: &Path) -> String {
    path.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}

/// The number of a lecture, `NN` in `lectures/NN-<stage>.md`.
pub fn lecture_number(lecture: &str) -> Result<u32, String> {
    let name = lecture.rsplit('/').next().unwrap_or(lecture);
    let digits: String = name.chars().take_while(char::is_ascii_digit).collect();
    digits
        .parse()
        .map_err(|_| format!("{lecture}: a lecture's file name starts with its number, NN-"))
}

/// The student versions of the text files `files` (path relative to the root -> text):
/// sources with the exercises stripped, but for those set by lectures 1 to `solved_up_to`
/// (0 strips every one), and lectures with includes regenerated from them. Files that
/// change are returned; the others are copied as they are.
pub fn transform(
    files: &BTreeMap<PathBuf, String>,
    solved_up_to: u32,
) -> Result<BTreeMap<PathBuf, String>, String> {
    let lecture_of = exercise_lectures(files)?;
    let mut solved = BTreeMap::new();
    for (name, lecture) in &lecture_of {
        solved.insert(name.as_str(), lecture_number(lecture)? <= solved_up_to);
    }
    let mut changed = BTreeMap::new();
    for (path, text) in files {
        let is_source = path.extension().is_some_and(|e| e == "rs");
        if is_source
            && !markers::exercises(text)
                .map_err(|e| at(path, e))?
                .is_empty()
        {
            let student = markers::strip_exercises(
                text,
                |name| lecture_of.get(name).cloned(),
                |name| solved.get(name).copied().unwrap_or(false),
            )
            .map_err(|e| at(path, e))?;
            if student != *text {
                changed.insert(path.clone(), student);
            }
        }
    }
    for (path, text) in files.iter().filter(|(p, _)| is_lecture(p)) {
        let student = lectures::regenerate(text, |file, anchor| {
            let key = PathBuf::from(file);
            let source = changed
                .get(&key)
                .or_else(|| files.get(&key))
                .ok_or_else(|| format!("no file {file}"))?;
            markers::anchor(source, anchor).map_err(|e| e.to_string())
        })
        .map_err(|e| format!("{}: {e}", path.display()))?;
        if student != *text {
            changed.insert(path.clone(), student);
        }
    }
    Ok(changed)
}

fn at(path: &Path, e: markers::MarkerError) -> String {
    format!("{}: {e}", path.display())
}

/// The text files of `files` under `root` (those that are UTF-8), by relative path.
pub fn read_texts(root: &Path, files: &[PathBuf]) -> Result<BTreeMap<PathBuf, String>, String> {
    let mut texts = BTreeMap::new();
    for f in files {
        let bytes = std::fs::read(root.join(f)).map_err(|e| format!("{}: {e}", f.display()))?;
        if let Ok(text) = String::from_utf8(bytes) {
            texts.insert(f.clone(), text);
        }
    }
    Ok(texts)
}

/// Writes the student tree of `root` into `dest`, which must be empty or absent and lie
/// outside `root`, with the exercises of lectures 1 to `solved_up_to` left solved (see
/// [`transform`]). Returns the number of files written and of files changed.
pub fn write_student_tree(
    root: &Path,
    dest: &Path,
    solved_up_to: u32,
) -> Result<(usize, usize), String> {
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    if dest.exists() {
        let mut entries = std::fs::read_dir(dest).map_err(|e| io(dest, e))?;
        if entries.next().is_some() {
            return Err(format!("{} is not empty: remove it first", dest.display()));
        }
    }
    std::fs::create_dir_all(dest).map_err(|e| io(dest, e))?;
    let canonical = |p: &Path| p.canonicalize().map_err(|e| io(p, e));
    if canonical(dest)?.starts_with(canonical(root)?) {
        std::fs::remove_dir(dest).map_err(|e| io(dest, e))?;
        return Err(format!("{} lies inside the workspace", dest.display()));
    }
    let files = tree_files(root)?;
    let changed = transform(&read_texts(root, &files)?, solved_up_to)?;
    for f in &files {
        let target = dest.join(f);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
        }
        match changed.get(f) {
            Some(text) => std::fs::write(&target, text).map_err(|e| io(&target, e))?,
            None => std::fs::copy(root.join(f), &target)
                .map(drop)
                .map_err(|e| io(&target, e))?,
        }
    }
    Ok((files.len(), changed.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree() -> BTreeMap<PathBuf, String> {
        BTreeMap::from([
            (
                PathBuf::from("src/a.rs"),
                "// ANCHOR: f\nfn f(x: f32) -> f32 {\n    // EXERCISE: f\n    x * 2.0\n    // EXERCISE_END\n}\n// ANCHOR_END: f\n".to_string(),
            ),
            (
                PathBuf::from("lectures/01-a.md"),
                "<!-- include: src/a.rs#f -->\n```rust\nfn f(x: f32) -> f32 {\n    x * 2.0\n}\n```\n<!-- exercise: f -->\n".to_string(),
            ),
            (PathBuf::from("README.md"), "x * 2.0\n".to_string()),
        ])
    }

    #[test]
    fn sources_and_lectures_lose_the_answers() {
        let changed = transform(&tree(), 0).unwrap();
        assert_eq!(changed.len(), 2);
        let todo = "todo!(\"exercise f: see lectures/01-a.md\")";
        assert!(changed[Path::new("src/a.rs")].contains(todo));
        let lecture = &changed[Path::new("lectures/01-a.md")];
        assert!(lecture.contains(todo) && !lecture.contains("x * 2.0"));
    }

    #[test]
    fn solved_lectures_keep_their_answers() {
        let mut t = tree();
        t.insert(
            PathBuf::from("src/b.rs"),
            "fn g() -> u8 {\n    // EXERCISE: g\n    7\n    // EXERCISE_END\n}\n".into(),
        );
        t.insert(
            PathBuf::from("lectures/02-b.md"),
            "<!-- exercise: g -->\n".into(),
        );
        let first = transform(&t, 1).unwrap();
        assert!(
            !first.contains_key(Path::new("src/a.rs")),
            "lecture 1 is solved"
        );
        assert!(
            first[Path::new("src/b.rs")].contains("todo!(\"exercise g: see lectures/02-b.md\")")
        );
        assert!(
            transform(&t, 2).unwrap().is_empty(),
            "every lecture is solved"
        );
        assert_eq!(lecture_number("lectures/02-b.md"), Ok(2));
        assert!(lecture_number("lectures/b.md").is_err());
    }

    #[test]
    fn an_exercise_without_a_lecture_or_with_two_is_an_error() {
        let mut t = tree();
        t.remove(Path::new("lectures/01-a.md"));
        assert!(transform(&t, 0).unwrap_err().contains("no lecture"));
        let mut t = tree();
        t.insert(
            PathBuf::from("lectures/02-b.md"),
            "<!-- exercise: f -->\n".into(),
        );
        assert!(transform(&t, 0).unwrap_err().contains("set by"));
    }
}

//! The code in the lectures is the code in the crates: every `<!-- include: PATH#ANCHOR -->`
//! block of `lectures/*.md` equals that anchor's region exactly, so prose and code cannot
//! drift apart. To fix a failure after changing the code: `cargo run -p xtask -- lectures`.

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

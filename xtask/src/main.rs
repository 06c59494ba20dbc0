//! `cargo run -p xtask -- student DIR`: writes the student tree (exercise bodies replaced by
//! `todo!`) into DIR.
//! `cargo run -p xtask -- lectures`: rewrites the include blocks of `lectures/*.md` from
//! the anchored source regions.
//!
//! Exit codes: 0 success, 1 failure, 2 bad arguments.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use xtask::{lectures, markers, student};

const USAGE: &str = "usage: cargo run -p xtask -- student DIR | lectures";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = student::workspace_root();
    let result = match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["student", dir] => student::write_student_tree(&root, Path::new(dir)).map(|(n, c)| {
            println!("wrote {n} files into {dir} ({c} with exercises or includes changed)");
            println!("build it in its own target directory: with a CARGO_TARGET_DIR shared with");
            println!("this tree, cargo takes one tree's build of a crate for the other's");
        }),
        ["lectures"] => rewrite_lectures(&root),
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Rewrites every lecture's include blocks from the sources under `root`.
fn rewrite_lectures(root: &Path) -> Result<(), String> {
    let files = student::tree_files(root)?;
    for path in files.iter().filter(|p| student::is_lecture(p)) {
        let full = root.join(path);
        let text =
            std::fs::read_to_string(&full).map_err(|e| format!("{}: {e}", path.display()))?;
        let new = lectures::regenerate(&text, |file, anchor| {
            let source = std::fs::read_to_string(root.join(PathBuf::from(file)))
                .map_err(|e| e.to_string())?;
            markers::anchor(&source, anchor).map_err(|e| e.to_string())
        })
        .map_err(|e| format!("{}: {e}", path.display()))?;
        if new != text {
            std::fs::write(&full, new).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("rewrote {}", path.display());
        }
    }
    Ok(())
}

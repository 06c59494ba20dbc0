//! `cargo run -p xtask -- student DIR [--solved-up-to N]`: writes the student tree
//! (exercise bodies replaced by `todo!`, but for those of lectures 1 to N) into DIR.
//! `cargo run -p xtask -- lectures`: rewrites the include blocks of `lectures/*.md` from
//! the anchored source regions.
//!
//! Exit codes: 0 success, 1 failure, 2 bad arguments.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use xtask::{lectures, markers, student};

const USAGE: &str = "usage: cargo run -p xtask -- student DIR [--solved-up-to N] | lectures";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = student::workspace_root();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match args.as_slice() {
        ["student", dir] => write_student_tree(&root, dir, 0),
        ["student", dir, "--solved-up-to", n] => match n.parse() {
            Ok(n) => write_student_tree(&root, dir, n),
            Err(_) => {
                eprintln!("--solved-up-to takes a lecture number, got '{n}'\n{USAGE}");
                return ExitCode::from(2);
            }
        },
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

/// Writes the student tree into `dir` with the exercises of lectures 1 to `solved_up_to`
/// left solved.
fn write_student_tree(root: &Path, dir: &str, solved_up_to: u32) -> Result<(), String> {
    let (n, c) = student::write_student_tree(root, Path::new(dir), solved_up_to)?;
    println!("wrote {n} files into {dir} ({c} with exercises or includes changed)");
    if solved_up_to > 0 {
        println!("the exercises of lectures 1 to {solved_up_to} are left solved");
    }
    println!("build it in its own target directory: with a CARGO_TARGET_DIR shared with");
    println!("this tree, cargo takes one tree's build of a crate for the other's");
    Ok(())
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

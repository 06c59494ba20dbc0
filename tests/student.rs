//! The student tree (`cargo run -p xtask -- student DIR [--solved-up-to N]`): made in
//! memory, every exercise marker pair in the sources is well formed, each exercise is set by
//! exactly one lecture, the stripped sources hold a `todo!` for each exercise while their
//! anchors still resolve, no line of an answer is left in the student's file or lecture, and
//! solving every lecture gives the workspace back. That the tree written to disk builds
//! without a warning is checked by `.ci/student-check`, a step of `.ci/run` (a test cannot run
//! cargo in the target directory `cargo test` holds locked).

use std::collections::BTreeSet;
use std::path::PathBuf;
use xtask::{lectures, markers, student};

#[test]
fn every_exercise_becomes_a_todo_that_points_to_its_lecture() {
    let root = student::workspace_root();
    let files = student::tree_files(&root).expect("the workspace can be listed");
    let texts = student::read_texts(&root, &files).expect("the files are readable");
    let lecture_of = student::exercise_lectures(&texts).expect("no exercise is set twice");

    let mut in_sources = BTreeSet::new();
    for (path, text) in texts
        .iter()
        .filter(|(p, _)| p.extension().is_some_and(|e| e == "rs"))
    {
        let found = markers::exercises(text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        in_sources.extend(found.into_iter().map(|e| e.name));
    }
    assert!(
        in_sources.len() >= 2,
        "expected at least two exercises, found {in_sources:?}"
    );
    let declared: BTreeSet<String> = lecture_of.keys().cloned().collect();
    assert_eq!(
        in_sources, declared,
        "the exercises marked in the sources and those the lectures set differ"
    );

    let changed = student::transform(&texts, 0).expect("the student tree can be made");
    let last_lecture = lecture_of
        .values()
        .map(|l| student::lecture_number(l).expect("lectures are numbered"))
        .max()
        .expect("some lecture sets an exercise");
    let solved = student::transform(&texts, last_lecture).expect("the solved tree can be made");
    assert!(
        solved.is_empty(),
        "solving lectures 1 to {last_lecture} changes {:?}",
        solved.keys().collect::<Vec<_>>()
    );
    for name in &in_sources {
        let todo = format!("todo!(\"exercise {name}: see {}\")", lecture_of[name]);
        let holders: Vec<_> = changed.values().filter(|t| t.contains(&todo)).collect();
        assert!(!holders.is_empty(), "no source holds {todo}");
    }
    for (path, text) in &changed {
        if path.extension().is_some_and(|e| e == "rs") {
            let before = &texts[path];
            for anchor in markers::anchor_names(before) {
                markers::anchor(text, &anchor)
                    .unwrap_or_else(|e| panic!("{}: anchor {anchor}: {e}", path.display()));
            }
            let again =
                markers::strip_exercises(text, |n| lecture_of.get(n).cloned(), |_| false).unwrap();
            assert_eq!(
                &again,
                text,
                "{}: stripping twice changes it",
                path.display()
            );
        } else {
            // A student lecture shows the `todo!`, not the answer.
            for inc in lectures::includes(text).unwrap() {
                let source = changed.get(std::path::Path::new(&inc.path));
                if let Some(source) = source {
                    let region = markers::anchor(source, &inc.anchor).unwrap();
                    assert_eq!(inc.block.as_deref(), Some(region.as_str()));
                }
            }
        }
    }
}

/// A line of an exercise's answer that is long enough to give it away (20 characters or
/// more once trimmed: `}` and `return None;` may recur anywhere).
fn telling(line: &str) -> Option<&str> {
    let line = line.trim();
    (line.len() >= 20).then_some(line)
}

/// No telling line of an exercise's body survives in the student's copy of its file (in a
/// doc comment, say) or of the lecture that sets it: the student tree keeps the contract,
/// not the code.
#[test]
fn no_answer_is_left_next_to_its_todo() {
    let root = student::workspace_root();
    let files = student::tree_files(&root).expect("the workspace can be listed");
    let texts = student::read_texts(&root, &files).expect("the files are readable");
    let lecture_of = student::exercise_lectures(&texts).expect("no exercise is set twice");
    let changed = student::transform(&texts, 0).expect("the student tree can be made");
    let mut checked = 0;
    for (path, text) in texts
        .iter()
        .filter(|(p, _)| p.extension().is_some_and(|e| e == "rs"))
    {
        let lines: Vec<&str> = text.lines().collect();
        for ex in markers::exercises(text).expect("well-formed markers") {
            let lecture = PathBuf::from(&lecture_of[&ex.name]);
            let student_file = &changed[path];
            let student_lecture = changed.get(&lecture).unwrap_or(&texts[&lecture]);
            for line in lines[ex.start + 1..ex.end]
                .iter()
                .filter_map(|l| telling(l))
            {
                for (place, student_text) in [(path, student_file), (&lecture, student_lecture)] {
                    assert!(
                        !student_text.contains(line),
                        "exercise {}: the student's {} still holds `{line}`",
                        ex.name,
                        place.display()
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 20, "only {checked} lines checked");
}

//! Chores of the pt workspace, as a library so that the workspace tests check exactly what
//! the `xtask` tool does:
//!
//! - [`markers`]: anchor regions (`// ANCHOR: name` ... `// ANCHOR_END: name`) and exercise
//!   regions (`// EXERCISE: name` ... `// EXERCISE_END`) in source files;
//! - [`lectures`]: the `<!-- include: PATH#ANCHOR -->` code blocks and the
//!   `<!-- exercise: name -->` declarations of `lectures/*.md`;
//! - [`student`]: the student tree, with exercise bodies replaced by `todo!`.

pub mod lectures;
pub mod markers;
pub mod student;

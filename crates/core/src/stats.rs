//! Ray counters: every closest-hit and any-hit query is counted in thread-local counters
//! that the renderer harvests per tile, so counting costs no synchronisation.

use std::cell::Cell;

thread_local! {
    static CLOSEST: Cell<u64> = const { Cell::new(0) };
    static SHADOW: Cell<u64> = const { Cell::new(0) };
}

/// Rays traced, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Closest-hit queries (camera rays and path continuations).
    pub closest: u64,
    /// Any-hit queries (shadow rays).
    pub shadow: u64,
}

impl RayCounts {
    /// All rays.
    pub fn total(&self) -> u64 {
        self.closest + self.shadow
    }
}

impl std::ops::AddAssign for RayCounts {
    fn add_assign(&mut self, o: RayCounts) {
        self.closest += o.closest;
        self.shadow += o.shadow;
    }
}

#[inline]
pub(crate) fn count_closest() {
    CLOSEST.with(|c| c.set(c.get() + 1));
}

#[inline]
pub(crate) fn count_shadow() {
    SHADOW.with(|c| c.set(c.get() + 1));
}

/// Returns this thread's counts since the last call and resets them.
pub fn take_thread_counts() -> RayCounts {
    RayCounts {
        closest: CLOSEST.with(|c| c.replace(0)),
        shadow: SHADOW.with(|c| c.replace(0)),
    }
}

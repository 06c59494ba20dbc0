//! `--width`, `--height` and `--threads`: the options of every command that renders.

use clap::Args;
use pt_core::scene::RenderDefaults;

/// The image's size and the worker threads, as given on the command line.
#[derive(Args, Debug, Clone, Default)]
pub struct FrameArgs {
    /// Image width in pixels (default: the scene's).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the scene's).
    #[arg(long)]
    pub height: Option<u32>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

impl FrameArgs {
    /// Width and height: those given, the scene's `defaults` for the others.
    pub fn size(&self, defaults: &RenderDefaults) -> (u32, u32) {
        (
            self.width.unwrap_or(defaults.width),
            self.height.unwrap_or(defaults.height),
        )
    }

    /// Whether the size is entirely the scene's (neither `--width` nor `--height` given).
    pub fn size_from_scene(&self) -> bool {
        self.width.is_none() && self.height.is_none()
    }
}

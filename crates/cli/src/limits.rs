//! Checks of a render request before any work: an image size the film can hold, and an
//! output path that can be written. A request that fails them is a usage error (exit code
//! 2) naming the option, and leaves no file behind; one that passes cannot fail for these
//! reasons after minutes of rendering.

use crate::error::{CliError, usage};
use std::path::Path;

/// The largest image side in pixels, as scene files cap theirs.
pub const MAX_SIDE: u32 = 16384;

/// The most pixels in one image, 8192 x 8192: the film keeps a running mean and variance
/// per channel (72 bytes a pixel), so this is a film of 4.5 GiB. Any larger request is
/// refused rather than let grow until the machine runs out of memory.
pub const MAX_PIXELS: u64 = 1 << 26;

/// Bytes the film keeps per pixel (three channels of a count, a mean and a sum of squares).
const FILM_BYTES_PER_PIXEL: u64 = 72;

/// Checks an image of `width` x `height` pixels at `spp` samples per pixel: each at least 1,
/// each side at most [`MAX_SIDE`], at most [`MAX_PIXELS`] in all. `from_scene` says that the
/// size is the scene's suggestion rather than `--width` and `--height`, for the message.
pub fn check_image(width: u32, height: u32, spp: u32, from_scene: bool) -> Result<(), CliError> {
    let size = if from_scene {
        format!("the scene's image size {width}x{height}")
    } else {
        format!("--width {width} --height {height}")
    };
    if width == 0 || height == 0 || spp == 0 {
        return Err(usage(format!(
            "--width, --height and --spp must be at least 1 (got {size}, --spp {spp})"
        )));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(usage(format!(
            "{size}: each side is at most {MAX_SIDE} pixels"
        )));
    }
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        return Err(usage(format!(
            "{size}: {pixels} pixels would need a film of {:.1} GiB; at most {MAX_PIXELS} pixels (8192x8192) are rendered at once",
            (pixels * FILM_BYTES_PER_PIXEL) as f64 / (1u64 << 30) as f64
        )));
    }
    Ok(())
}

/// The most worker threads a render may ask for (0 means one per core): more cannot help
/// on any machine this renders on, and creating a million of them fails.
pub const MAX_THREADS: usize = 1024;

/// Checks `--threads`: at most [`MAX_THREADS`].
pub fn check_threads(threads: usize) -> Result<(), CliError> {
    if threads > MAX_THREADS {
        Err(usage(format!(
            "--threads {threads}: at most {MAX_THREADS} (0 is one per core)"
        )))
    } else {
        Ok(())
    }
}

/// Checks that a file can be written at `path` (given as `option`, e.g. `--out`): it is not
/// a directory, and its directory — or, if that does not exist yet, the nearest ancestor that
/// does, in which the missing ones will be created — is a directory that accepts a new file.
/// The check creates and removes a probe file; it creates no directory.
pub fn check_writable(path: &Path, option: &str) -> Result<(), CliError> {
    let refuse = |why: String| usage(format!("{option} {}: {why}", path.display()));
    if path.is_dir() {
        return Err(refuse("is a directory".into()));
    }
    let mut dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    while !dir.exists() {
        dir = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
    if !dir.is_dir() {
        return Err(refuse(format!("{} is not a directory", dir.display())));
    }
    let probe = dir.join(format!(".pt-write-probe-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => std::fs::remove_file(&probe)
            .map_err(|e| refuse(format!("cannot remove probe file: {e}"))),
        Err(e) => Err(refuse(format!(
            "cannot create a file in {}: {e}",
            dir.display()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_sizes_are_capped() {
        assert!(check_image(16384, 4096, 1, false).is_ok());
        assert!(check_image(8192, 8192, u32::MAX, false).is_ok());
        for (w, h, spp, needle) in [
            (0, 8, 1, "at least 1"),
            (8, 8, 0, "--spp 0"),
            (100_000, 100_000, 1, "at most 16384"),
            (16384, 16384, 1, "at most 67108864 pixels"),
        ] {
            let e = check_image(w, h, spp, false).unwrap_err().to_string();
            assert!(e.contains(needle), "{w}x{h}: {e}");
        }
        let e = check_image(16384, 16384, 1, true).unwrap_err().to_string();
        assert!(e.contains("the scene's image size 16384x16384"), "{e}");
    }

    #[test]
    fn thread_counts_are_capped() {
        assert!(check_threads(0).is_ok() && check_threads(MAX_THREADS).is_ok());
        let e = check_threads(1_000_000).unwrap_err().to_string();
        assert!(e.contains("--threads 1000000"), "{e}");
    }

    #[test]
    fn unwritable_paths_are_refused_and_nothing_is_left() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("file");
        std::fs::write(&file, "x").unwrap();
        assert!(check_writable(&dir.path().join("a/b/c.png"), "--out").is_ok());
        assert!(!dir.path().join("a").exists(), "no directory is created");
        let e = check_writable(&file.join("c.png"), "--out").unwrap_err();
        assert!(e.to_string().contains("is not a directory"), "{e}");
        let e = check_writable(dir.path(), "--stats").unwrap_err();
        assert!(e.to_string().starts_with("--stats"), "{e}");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "only the test's own file remains");
    }
}

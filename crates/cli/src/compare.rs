//! `pt compare`: error of one image against another.

use crate::error::{CliError, usage};
use clap::Args;
use pt_core::image_io::{Format, RgbImage, write_atomically};
use pt_core::metrics;
use std::path::PathBuf;

/// Options of `pt compare`.
#[derive(Args, Debug, Clone)]
pub struct CompareArgs {
    /// The image to measure.
    pub a: PathBuf,
    /// The reference image.
    pub b: PathBuf,
    /// Write the metrics as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write |A - B| (scaled so the largest difference is white) to this PNG.
    #[arg(long)]
    pub diff: Option<PathBuf>,
}

/// Runs `pt compare`.
pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    if let Some(d) = &args.diff {
        Format::from_path(d).map_err(|e| usage(e.to_string()))?;
    }
    let read = |p: &PathBuf| RgbImage::read(p).map_err(|e| usage(e.to_string()));
    let (a, b) = (read(&args.a)?, read(&args.b)?);
    if (a.width, a.height) != (b.width, b.height) {
        return Err(usage(format!(
            "images differ in size: {} is {}x{}, {} is {}x{}",
            args.a.display(),
            a.width,
            a.height,
            args.b.display(),
            b.width,
            b.height
        )));
    }
    let m = metrics::compare(&a.data, &b.data);
    println!(
        "mse {:.6e}  rmse {:.6e}  relmse {:.6e}  mae {:.6e}  mean_a {:.6}  mean_b {:.6}",
        m.mse, m.rmse, m.relmse, m.mae, m.mean_a, m.mean_b
    );
    if let Some(path) = &args.json {
        write_atomically(path, serde_json::to_string_pretty(&m)?.as_bytes())?;
    }
    if let Some(path) = &args.diff {
        let diff: Vec<f32> = a
            .data
            .iter()
            .zip(&b.data)
            .map(|(x, y)| (x - y).abs())
            .collect();
        let max = diff
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0f32, f32::max);
        let exposure = if max > 0.0 { -max.log2() } else { 0.0 };
        RgbImage {
            width: a.width,
            height: a.height,
            data: diff,
        }
        .write(path, exposure)?;
    }
    Ok(())
}

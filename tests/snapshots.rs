//! Binary PNG snapshots (64x64, 4 spp) of every built-in scene under the albedo integrator.
//!
//! Review changes with `cargo insta review` (or delete the `.snap` files and re-run with
//! `INSTA_UPDATE=always`), then look at the new PNGs before committing them.

use pt_core::builtin::{self, SCENES};
use pt_core::integrator::{Aov, DebugIntegrator};
use pt_tests::{png_bytes, render_with};

#[test]
fn albedo_of_every_builtin_scene() {
    for (name, _) in SCENES {
        let scene = builtin::load(name).expect("listed scenes exist");
        let r = render_with(&scene, &DebugIntegrator { aov: Aov::Albedo }, 64, 64, 4, 0);
        insta::assert_binary_snapshot!(&format!("albedo-{name}.png"), png_bytes(&r));
    }
}

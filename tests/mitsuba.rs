//! `scenes/cornell.xml` renders the image the built-in `cornell` renders: both with the same
//! stage, depth and (Mitsuba's gaussian) pixel filter on independent seeds, compared pixel by
//! pixel.
//!
//! Z-test per pixel channel at the family-wise level alpha = 0.01 with Šidák's correction over
//! the 32 x 32 x 3 channels (critical |z| = 4.62); pass when at least 99% of channels accept
//! and the image means agree within 4 combined standard errors, as in `agreement.rs`. A
//! negative control shows the test's power: a light 10% brighter is rejected (its image
//! means differ by about 10 standard errors).

use pt_core::Scene;
use pt_core::builtin;
use pt_core::filter::Filter;
use pt_core::mitsuba::parse_mitsuba;
use pt_core::render::RenderSettings;
use pt_testkit::ztest::{Agreement, agreement_at, sidak_critical_z};
use pt_tests::render_stage;
use std::path::Path;

const CORNELL: &str = include_str!("../scenes/cornell.xml");

/// The repository's `scenes/` directory.
fn scenes_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes"))
}

/// The Mitsuba scene in `source`.
fn xml(source: &str) -> Scene {
    parse_mitsuba(source, "cornell.xml", scenes_dir(), &[])
        .unwrap_or_else(|e| panic!("{e}"))
        .scene
}

/// Agreement of `a` (seed 1) and `b` (seed 2), rendered at 32 x 32 with 256 spp by the path
/// tracer with the depth the XML asks for (Mitsuba's max_depth 8: 7 bounces).
fn agreement(a: &Scene, b: &Scene) -> Agreement {
    let options = "--sampling mis --max-depth 7";
    let render = |s: &Scene, seed| {
        let settings = RenderSettings {
            seed,
            ..RenderSettings::new(32, 32, 256)
        };
        render_stage("iterative-pt", options, s, &settings)
    };
    let (ra, rb) = (render(a, 1), render(b, 2));
    agreement_at(&ra.film, &rb.film, sidak_critical_z(0.01, 32 * 32 * 3))
}

#[test]
fn cornell_xml_renders_the_builtin_image() {
    let mut builtin = builtin::cornell();
    builtin.filter = Filter::MITSUBA_DEFAULT;
    let ag = agreement(&xml(CORNELL), &builtin);
    println!("cornell.xml against the built-in: {ag:?}");
    assert!(ag.accepted >= 0.99 && ag.mean_z < 4.0, "{ag:?}");
}

#[test]
fn negative_control_a_brighter_light_is_rejected() {
    let brighter = CORNELL.replace("18.387, 13.9873, 6.75357", "20.2257, 15.386, 7.42893");
    assert_ne!(brighter, CORNELL);
    let mut builtin = builtin::cornell();
    builtin.filter = Filter::MITSUBA_DEFAULT;
    let ag = agreement(&xml(&brighter), &builtin);
    println!("brighter light: {ag:?}");
    assert!(!(ag.accepted >= 0.99 && ag.mean_z < 4.0), "{ag:?}");
}

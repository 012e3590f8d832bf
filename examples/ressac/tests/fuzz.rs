//! The short run of the scene fuzz harness (`ressac fuzz` runs the long one): a few thousand
//! mutated shipped scenes through parsing, validation and a few steps, with no panic, hang,
//! non-finite output, poor message or exceeded size estimate.

mod common;

use ressac_examples::fuzz::{base_scenes, fuzz, generate, plugin_names, FuzzOptions};

#[test]
fn two_thousand_mutated_scenes_are_refused_well_or_run_cleanly() {
    let dir = common::temp_dir("fuzz");
    let options = FuzzOptions::new(2000, 7, &dir);
    let report = fuzz(&options, &mut |_, _| {}).expect("the campaign runs");
    assert!(report.failures.is_empty(), "{}", report.text());
    assert_eq!(report.cases, 2000);
    // The campaign reaches both sides: refusals and runs.
    assert!(report.refused > 1000, "{}", report.text());
    assert!(report.ran > 50, "{}", report.text());
}

#[test]
fn cases_are_reproducible_from_their_seed_and_index() {
    ressac_examples::link_plugins();
    let (bases, names) = (base_scenes(), plugin_names());
    assert!(names.iter().any(|n| n == "ModifiedDynamicBoundary"));
    assert_eq!(
        generate(5, 42, &bases, &names),
        generate(5, 42, &bases, &names)
    );
    assert_ne!(
        generate(5, 42, &bases, &names),
        generate(5, 43, &bases, &names)
    );
}

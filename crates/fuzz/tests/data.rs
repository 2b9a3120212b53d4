//! A fixed-seed sample of the scene and manifest fuzzer (`shadelab-fuzz --target data`; the
//! full run is 100 000 cases): no case may panic, and every refusal names its file and the
//! field that was broken.

mod common;

#[test]
fn a_fixed_sample_of_broken_scenes_and_manifests_is_refused_with_its_place() {
    let report = common::fuzz("data", &["--target", "data", "--cases", "2000", "--seed", "7"]);
    assert_eq!(report["cases"], 2000);
    assert_eq!((report["panics"].as_u64(), report["unplaced"].as_u64()), (Some(0), Some(0)), "{report}");
    // Every kind of breakage was tried and refused at least once, and some broken files still
    // load (an optional field removed, a number that is extreme but valid): the loaders are
    // exercised on both sides.
    for (mutation, row) in report["by_mutation"].as_object().unwrap() {
        assert!(row["refused"].as_u64().unwrap() > 0, "{mutation}: {row}");
    }
    assert_eq!(report["by_mutation"].as_object().unwrap().len(), 8);
    assert!(report["loaded"].as_u64().unwrap() > 0);
}

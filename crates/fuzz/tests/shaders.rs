//! A fixed-seed sample of the shader fuzzer (`shadelab-fuzz`; the full run is 10 000 cases):
//! no case may panic, abort its process or be refused without a position in a file.

mod common;

#[test]
fn a_fixed_sample_of_mutated_shaders_is_handled() {
    let report = common::fuzz("shaders", &["--cases", "300", "--seed", "11", "--timeout-ms", "30000"]);
    assert_eq!(report["cases"], 300);
    assert_eq!(report["rejected"], report["rejected_with_position"]);
    let outcomes = &report["outcomes"];
    assert!(outcomes.get("panic").is_none() && outcomes.get("abort").is_none(), "{outcomes}");
    // The sample reaches every step, so it exercises the whole path.
    for step in ["accepted", "rejected-load", "rejected-parse", "rejected-validation", "rejected-interface"] {
        assert!(outcomes[step].as_u64().unwrap_or(0) > 0, "no case {step}: {outcomes}");
    }
}

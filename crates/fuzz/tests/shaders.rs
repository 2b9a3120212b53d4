//! A fixed-seed sample of the shader fuzzer (`shadelab-fuzz`; the full run is 10 000 cases):
//! no case may panic, abort its process or be refused without a position in a file.

use std::process::Command;

#[test]
fn a_fixed_sample_of_mutated_shaders_is_handled() {
    let json = std::env::temp_dir().join(format!("shadelab-fuzz-{}.json", std::process::id()));
    let output = Command::new(env!("CARGO_BIN_EXE_shadelab-fuzz"))
        .args(["--cases", "300", "--seed", "11", "--timeout-ms", "30000", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&output.stdout);
    println!("{table}");
    assert!(output.status.success(), "{table}\n{}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let _ = std::fs::remove_file(&json);
    assert_eq!(report["cases"], 300);
    assert_eq!(report["rejected"], report["rejected_with_position"]);
    let outcomes = &report["outcomes"];
    assert!(outcomes.get("panic").is_none() && outcomes.get("abort").is_none(), "{outcomes}");
    // The sample reaches every step, so it exercises the whole path.
    for step in ["accepted", "rejected-load", "rejected-parse", "rejected-validation", "rejected-interface"] {
        assert!(outcomes[step].as_u64().unwrap_or(0) > 0, "no case {step}: {outcomes}");
    }
}

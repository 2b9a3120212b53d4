//! Runs the fuzz command as a user would and reads the JSON it writes.

use std::process::Command;

/// `shadelab-fuzz ARGS --json FILE`: must succeed; returns the JSON, the table printed.
pub fn fuzz(name: &str, args: &[&str]) -> serde_json::Value {
    let scratch = tempfile::tempdir().unwrap();
    let json = scratch.path().join(format!("{name}.json"));
    let output =
        Command::new(env!("CARGO_BIN_EXE_shadelab-fuzz")).args(args).arg("--json").arg(&json).output().unwrap();
    let table = String::from_utf8_lossy(&output.stdout);
    println!("{table}");
    assert!(output.status.success(), "{table}\n{}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap()
}

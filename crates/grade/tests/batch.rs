//! Batch mode over a small class: every submission gets a row, a hang becomes a timeout, the
//! reports and the HTML pages (with working image links) are written.

mod common;

use common::copy_dir;

use shadelab_render::workspace_root;
use std::path::PathBuf;
use std::process::Command;

#[test]
fn a_class_is_graded_with_one_row_per_student_and_hangs_time_out() {
    let base = std::env::temp_dir().join(format!("shadelab-batch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (class, out) = (base.join("class"), base.join("out"));
    let root = workspace_root();
    copy_dir(&root.join("solutions"), &class.join("ada"));
    copy_dir(&root.join("shaders"), &class.join("Grace Hopper"));
    copy_dir(&root.join("solutions"), &class.join("loops-forever"));
    let hang = class.join("loops-forever/shadow/shadow.wgsl");
    let text = std::fs::read_to_string(&hang).unwrap().replace(
        "    return ambient + shadow_coeff * (diffuse + specular) + emission;",
        "    var i = 0u;\n    loop {\n        i = i + shadow.pcf_enabled;\n        if i == 0xffffffu { break; }\n    }\n    return ambient + shadow_coeff * (diffuse + specular) + emission + vec3<f32>(f32(i) * 1e-30);",
    );
    std::fs::write(&hang, text).unwrap();
    std::fs::create_dir_all(class.join("mallory/shadow")).unwrap();
    std::os::unix::fs::symlink("/etc/passwd", class.join("mallory/shadow/light.wgsl")).unwrap();
    std::fs::write(class.join("not-a-folder.txt"), "ignored").unwrap();

    let status = Command::new(env!("CARGO_BIN_EXE_shadelab-grade"))
        .args(["--batch", class.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(["--tasks", "shadow-2.5,envmap-3.3", "--public", "--timeout", "20", "--jobs", "2"])
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(1), "some students fail");

    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "student,status,tasks_passed,score,max_score,seconds,envmap-3.3,shadow-2.5");
    assert_eq!(rows.len(), 5, "{csv}");
    assert!(rows[1].starts_with("Grace Hopper,graded,0,"), "{csv}");
    assert!(rows[2].starts_with("ada,graded,2,2.000,2,") && rows[2].ends_with(",pass,pass"), "{csv}");
    assert!(rows[3].starts_with("loops-forever,timeout,0,"), "{csv}");
    assert!(rows[4].starts_with("mallory,graded,0,") && rows[4].ends_with(",error,error"), "{csv}");

    // Gradescope's format, one test per task.
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ada/results.json")).unwrap()).unwrap();
    assert_eq!(results["score"], 2.0);
    assert_eq!(results["max_score"], 2);
    assert_eq!(results["tests"].as_array().unwrap().len(), 2);
    let grace: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("grace-hopper/results.json")).unwrap()).unwrap();
    // The handout's black lookup: the picture is described, the placeholder named among the
    // mistakes that give it.
    let output = grace["tests"][0]["output"].as_str().unwrap();
    assert!(output.contains("looks the environment up in the same direction"), "{grace}");
    assert!(output.contains("still the handout's black placeholder"), "{grace}");

    // Every image a page shows exists next to it.
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    for folder in ["ada", "grace-hopper", "loops-forever", "mallory"] {
        assert!(index.contains(&format!("href=\"{folder}/index.html\"")), "{folder} missing from the index");
        let page_path: PathBuf = out.join(folder).join("index.html");
        let page = std::fs::read_to_string(&page_path).unwrap();
        for src in page.split("<img src=\"").skip(1).map(|s| &s[..s.find('"').unwrap()]) {
            assert!(out.join(folder).join(src).is_file(), "{folder}: broken image {src}");
        }
        if folder == "ada" || folder == "grace-hopper" {
            assert!(page.matches("<img").count() >= 3 * 2, "{folder}: student, reference and diff for each view");
        }
    }
    let _ = std::fs::remove_dir_all(&base);
}

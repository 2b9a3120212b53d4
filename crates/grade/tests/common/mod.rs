//! Helpers shared by the grader's tests.

use shadelab_grade::manifest::LoadedTask;
use shadelab_grade::mutation::Mutation;
use shadelab_render::shader::splice;
use shadelab_render::workspace_root;
use std::path::{Path, PathBuf};

/// Copies a folder tree (a submission) file by file.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// A submission under `scratch`: the reference with `mutation` swapped in for `task`'s
/// functions. Made once; later calls find it.
#[allow(dead_code, reason = "not every test binary grades mutations")]
pub fn mutation_submission(scratch: &Path, task: &LoadedTask, mutation: &Mutation) -> PathBuf {
    let t = &task.task;
    let dir = scratch.join(&t.id).join(&mutation.name);
    if !dir.exists() {
        copy_dir(&workspace_root().join("solutions"), &dir);
        let file = dir.join(task.lab().name()).join(&t.file);
        let functions: Vec<&str> = t.functions.iter().map(String::as_str).collect();
        let spliced = splice(&std::fs::read_to_string(&file).unwrap(), &mutation.text, &functions).unwrap();
        std::fs::write(&file, spliced).unwrap();
    }
    dir
}

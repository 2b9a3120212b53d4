//! The renderer's modules import each other without a loop: the renderer uses the plan, the
//! plan the lab descriptions and the scene, and none of them uses what is above it. Read from
//! the sources' `crate::` paths, so a new import that closes a loop fails here, named.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path (`passes::shadow_map`) → the source text, comments removed.
fn modules(src: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let relative = path.strip_prefix(src).unwrap().to_string_lossy().replace('\\', "/");
            if path.is_dir() {
                if relative != "bin" {
                    stack.push(path);
                }
                continue;
            }
            let Some(stem) = relative.strip_suffix(".rs") else { continue };
            if stem == "lib" {
                continue;
            }
            let name = stem.strip_suffix("/mod").unwrap_or(stem).replace('/', "::");
            let text = std::fs::read_to_string(&path).unwrap();
            let code: Vec<&str> = text.lines().map(|l| l.split("//").next().unwrap_or_default()).collect();
            out.insert(name, code.join("\n"));
        }
    }
    out
}

/// The modules `text` names through `crate::…` paths, each resolved to the longest module
/// the path starts with.
fn imports(text: &str, known: &BTreeMap<String, String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (at, _) in text.match_indices("crate::") {
        let rest = &text[at + "crate::".len()..];
        let path: String = rest.chars().take_while(|c| c.is_ascii_lowercase() || *c == '_' || *c == ':').collect();
        let mut parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
        while !parts.is_empty() {
            let name = parts.join("::");
            if known.contains_key(&name) {
                out.insert(name);
                break;
            }
            parts.pop();
        }
    }
    out
}

#[test]
fn the_render_modules_have_no_import_cycle() {
    let modules = modules(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(modules.contains_key("scene") && modules.contains_key("passes::shadow_map"), "{:?}", modules.keys());
    let graph: BTreeMap<&str, BTreeSet<String>> = modules
        .iter()
        .map(|(name, text)| {
            // A module's own submodules and its parents are not imports between layers.
            let deps = imports(text, &modules)
                .into_iter()
                .filter(|d| d != name && !name.starts_with(&format!("{d}::")) && !d.starts_with(&format!("{name}::")))
                .collect();
            (name.as_str(), deps)
        })
        .collect();
    // Depth-first search for a path back to where it started.
    fn back<'a>(
        graph: &'a BTreeMap<&str, BTreeSet<String>>,
        at: &'a str,
        path: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| *p == at) {
            return Some(path[i..].iter().chain([&at]).map(|s| s.to_string()).collect());
        }
        if !done.insert(at) {
            return None;
        }
        path.push(at);
        for next in &graph[at] {
            if let Some(cycle) = back(graph, next, path, done) {
                return Some(cycle);
            }
        }
        path.pop();
        None
    }
    let mut done = BTreeSet::new();
    for start in graph.keys() {
        if let Some(cycle) = back(&graph, start, &mut Vec::new(), &mut done) {
            panic!("an import cycle: {}", cycle.join(" → "));
        }
    }
    println!("{} modules, no import cycle", graph.len());
}

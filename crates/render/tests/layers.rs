//! The library crates' modules import each other without a loop: in the renderer the renderer
//! uses the plan, the plan the lab descriptions and the scene, and none of them uses what is
//! above it; the grader's, the variant generator's and the others' modules are layered the same
//! way. Read from the sources: every `use` tree (brace groups, `self`, `super::`, aliases, globs)
//! and every path in the code, each followed through the re-exports (`pub use`) to the module
//! that defines what it names, so a new import that closes a loop fails here, named.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A module (`passes::shadow_map`, `""` for the crate root) and its source, comments, strings
/// and test modules removed.
struct Module {
    code: String,
    /// Names this module brings into scope by `use` → the path they stand for. (A glob
    /// import's module is an edge of its own; the names it brings are not followed.)
    imports: BTreeMap<String, Vec<String>>,
    /// What its `pub use` items re-export: name → absolute path; and its `pub use …::*`.
    exports: BTreeMap<String, Vec<String>>,
    export_globs: Vec<Vec<String>>,
    /// Every path its `use` trees name, absolute, before resolution.
    used: Vec<Vec<String>>,
}

/// One `use` tree's leaf: the path and the name it binds (`None` for a glob).
struct UseLeaf {
    path: Vec<String>,
    name: Option<String>,
}

fn sources(src: &Path) -> BTreeMap<String, String> {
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
            if stem == "main" {
                continue;
            }
            let name = if stem == "lib" {
                String::new()
            } else {
                stem.strip_suffix("/mod").unwrap_or(stem).replace('/', "::")
            };
            out.insert(name, strip(&std::fs::read_to_string(&path).unwrap()));
        }
    }
    out
}

/// The code without comments, string and character literals (each left as `""`), and without
/// `#[cfg(test)]` modules, whose imports are not the crate's layering.
fn strip(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c == 'r' && (next == Some('"') || next == Some('#')) && !ident_char(chars.get(i.wrapping_sub(1))) {
            // A raw string: r"…", r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= chars.len() {
                    break;
                }
                if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // A character literal ('a', '\n', '\u{..}'), not a lifetime ('a).
            let close = if next == Some('\\') {
                (i + 2..chars.len().min(i + 12)).find(|&j| chars[j] == '\'')
            } else {
                (chars.get(i + 2) == Some(&'\'')).then_some(i + 2)
            };
            match close {
                Some(j) => {
                    out.push_str("' '");
                    i = j + 1;
                }
                None => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    without_test_modules(&out)
}

fn ident_char(c: Option<&char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || *c == '_')
}

fn without_test_modules(code: &str) -> String {
    let mut code = code.to_owned();
    while let Some(at) = code.find("#[cfg(test)]") {
        let rest = &code[at + "#[cfg(test)]".len()..];
        let item = rest.trim_start();
        if !item.starts_with("mod ") {
            // Some other test-only item: drop only the attribute's effect on the scan.
            code.replace_range(at..at + "#[cfg(test)]".len(), "");
            continue;
        }
        let open = at + "#[cfg(test)]".len() + rest.find(['{', ';']).unwrap();
        let end = if code.as_bytes()[open] == b';' {
            open + 1
        } else {
            let mut depth = 0;
            let mut end = code.len();
            for (i, b) in code.bytes().enumerate().skip(open) {
                match b {
                    b'{' => depth += 1,
                    b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = i + 1;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            end
        };
        code.replace_range(at..end, "");
    }
    code
}

/// The `use` declarations of `code`: each as (public, its leaves).
fn use_trees(code: &str) -> Vec<(bool, Vec<UseLeaf>)> {
    let mut out = Vec::new();
    for (at, _) in code.match_indices("use ") {
        if at > 0 && ident_char(code[..at].chars().last().as_ref()) {
            continue;
        }
        // `use` starts an item: after `;`, `{`, `}`, a line's start, an attribute or `pub(…)`.
        let before = code[..at].trim_end();
        let restricted =
            before.ends_with(')') && before.rfind('(').is_some_and(|i| before[..i].trim_end().ends_with("pub"));
        let public = before.ends_with("pub") || restricted;
        let starts_item = before.is_empty() || before.ends_with([';', '{', '}', ']']) || public;
        if !starts_item {
            continue;
        }
        let Some(len) = code[at..].find(';') else { continue };
        let tree = normalise(&code[at + 4..at + len]);
        let mut leaves = Vec::new();
        parse_tree(&tree, Vec::new(), &mut leaves);
        out.push((public, leaves));
    }
    out
}

/// A use tree with no whitespace but the single spaces around `as`.
fn normalise(tree: &str) -> String {
    let words: Vec<&str> = tree.split_whitespace().collect();
    let mut out = String::new();
    for (i, word) in words.iter().enumerate() {
        if i > 0 && (*word == "as" || words[i - 1] == "as") {
            out.push(' ');
        }
        out.push_str(word);
    }
    out
}

/// Parses a normalised use tree (`crate::a::{b,c::{self,D as E},f::*}`).
fn parse_tree(tree: &str, prefix: Vec<String>, out: &mut Vec<UseLeaf>) {
    let tree = tree.trim_start_matches("::");
    if let Some(open) = tree.find('{') {
        let mut path = prefix;
        path.extend(segments(&tree[..open]));
        let inner = &tree[open + 1..tree.rfind('}').unwrap()];
        let mut depth = 0;
        let mut start = 0;
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    parse_tree(&inner[start..i], path.clone(), out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        if start < inner.len() {
            parse_tree(&inner[start..], path, out);
        }
        return;
    }
    if tree.is_empty() {
        return;
    }
    // `path as name`: the name is what the module uses; `as _` binds nothing.
    let (tree, alias) = match tree.split_once(" as ") {
        Some((path, alias)) => (path, Some(alias.to_owned()).filter(|a| a != "_")),
        None => (tree, None),
    };
    let mut path = prefix;
    path.extend(segments(tree));
    match path.last().map(String::as_str) {
        Some("*") => {
            path.pop();
            out.push(UseLeaf { path, name: None });
        }
        Some("self") => {
            path.pop();
            let name = alias.or_else(|| path.last().cloned());
            out.push(UseLeaf { path, name });
        }
        _ => {
            let name = alias.or_else(|| path.last().cloned());
            out.push(UseLeaf { path, name });
        }
    }
}

fn segments(path: &str) -> Vec<String> {
    path.split("::").filter(|s| !s.is_empty()).map(str::to_owned).collect()
}

fn parent(module: &str) -> String {
    module.rsplit_once("::").map(|(p, _)| p.to_owned()).unwrap_or_default()
}

fn join(module: &str, name: &str) -> String {
    if module.is_empty() { name.to_owned() } else { format!("{module}::{name}") }
}

/// An absolute path (segments after `crate`) for a path as written in `module`: `crate::`,
/// `super::`, `self::`, a child module or a name the module imported. `None`: another crate's.
fn absolute(modules: &BTreeMap<String, Module>, module: &str, path: &[String]) -> Option<Vec<String>> {
    let first = path.first()?;
    let mut at = module.to_owned();
    let mut rest = path;
    match first.as_str() {
        "crate" => {
            at = String::new();
            rest = &path[1..];
        }
        "self" => rest = &path[1..],
        "super" => {
            while rest.first().map(String::as_str) == Some("super") {
                at = parent(&at);
                rest = &rest[1..];
            }
        }
        name => {
            if modules.contains_key(&join(module, name)) {
                // A child module, named as the first segment.
            } else if let Some(imported) = modules[module].imports.get(name) {
                let mut full = imported.clone();
                full.extend(path[1..].iter().cloned());
                return Some(full);
            } else {
                return None;
            }
        }
    }
    let mut full = segments(&at);
    full.extend(rest.iter().cloned());
    Some(full)
}

/// The module that defines what an absolute path names: walks down the modules, and through
/// each module's re-exports to where the item really is.
fn defining(modules: &BTreeMap<String, Module>, path: &[String], depth: usize) -> Option<String> {
    if depth > 16 {
        return None;
    }
    let mut at = String::new();
    for (i, segment) in path.iter().enumerate() {
        let child = join(&at, segment);
        if modules.contains_key(&child) {
            at = child;
            continue;
        }
        let module = &modules[&at];
        if let Some(target) = module.exports.get(segment) {
            let mut full = absolute(modules, &at, target).unwrap_or_default();
            if full.is_empty() {
                return Some(at);
            }
            full.extend(path[i + 1..].iter().cloned());
            return defining(modules, &full, depth + 1).or(Some(at));
        }
        for glob in &module.export_globs {
            if let Some(mut full) = absolute(modules, &at, glob) {
                full.push(segment.clone());
                if let Some(found) = defining(modules, &full, depth + 1)
                    && found != at
                {
                    return Some(found);
                }
            }
        }
        return Some(at);
    }
    Some(at)
}

/// Every module of the crate at `src` → the modules it imports from, its own ancestors and
/// descendants left out (a parent declaring its children is not an import between layers).
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut modules: BTreeMap<String, Module> = sources(src)
        .into_iter()
        .map(|(name, code)| {
            let module = Module {
                code,
                imports: BTreeMap::new(),
                exports: BTreeMap::new(),
                export_globs: Vec::new(),
                used: Vec::new(),
            };
            (name, module)
        })
        .collect();
    let names: Vec<String> = modules.keys().cloned().collect();
    for name in &names {
        let trees = use_trees(&modules[name].code);
        let module = modules.get_mut(name).unwrap();
        for (public, leaves) in trees {
            for UseLeaf { path, name: bound } in leaves {
                module.used.push(path.clone());
                match bound {
                    Some(bound) => {
                        module.imports.insert(bound.clone(), path.clone());
                        if public {
                            module.exports.insert(bound, path);
                        }
                    }
                    None if public => module.export_globs.push(path),
                    None => {}
                }
            }
        }
    }
    let mut out = BTreeMap::new();
    for name in names.iter().filter(|n| !n.is_empty()) {
        let module = &modules[name];
        let mut written: Vec<Vec<String>> = module.used.clone();
        written.extend(paths_in_code(&module.code));
        let mut deps = BTreeSet::new();
        for path in written {
            let Some(full) = absolute(&modules, name, &path) else { continue };
            let Some(dep) = defining(&modules, &full, 0) else { continue };
            let related = dep == *name
                || dep.is_empty()
                || name.starts_with(&format!("{dep}::"))
                || dep.starts_with(&format!("{name}::"));
            if !related {
                deps.insert(dep);
            }
        }
        out.insert(name.clone(), deps);
    }
    out
}

/// Paths written in the code outside `use` items: `a::b::c` with at least one `::`.
fn paths_in_code(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let chars: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if ident_char(Some(&chars[i]))
            && !ident_char(i.checked_sub(1).and_then(|j| chars.get(j)))
            && !chars[i].is_ascii_digit()
        {
            let start = i;
            let mut path = Vec::new();
            loop {
                let s = i;
                while i < chars.len() && ident_char(Some(&chars[i])) {
                    i += 1;
                }
                path.push(chars[s..i].iter().collect::<String>());
                if chars.get(i) == Some(&':') && chars.get(i + 1) == Some(&':') && ident_char(chars.get(i + 2)) {
                    i += 2;
                } else {
                    break;
                }
            }
            let preceded_by_colons = start >= 2 && chars[start - 1] == ':' && chars[start - 2] == ':';
            if path.len() > 1 && !preceded_by_colons && path[0] != "use" {
                out.push(path);
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The import cycles of a graph: each strongly connected component of more than one module,
/// shown as one loop through it.
fn cycles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    // Tarjan's algorithm, iterative enough for a crate's few dozen modules.
    struct State<'a> {
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        components: Vec<Vec<&'a str>>,
    }
    fn visit<'a>(s: &mut State<'a>, at: &'a str) {
        let i = s.index.len();
        s.index.insert(at, i);
        s.low.insert(at, i);
        s.stack.push(at);
        s.on_stack.insert(at);
        for next in &s.graph[at] {
            let next = next.as_str();
            if !s.graph.contains_key(next) {
                continue;
            }
            if !s.index.contains_key(next) {
                visit(s, next);
                let low = s.low[at].min(s.low[next]);
                s.low.insert(at, low);
            } else if s.on_stack.contains(next) {
                let low = s.low[at].min(s.index[next]);
                s.low.insert(at, low);
            }
        }
        if s.low[at] == s.index[at] {
            let mut component = Vec::new();
            while let Some(top) = s.stack.pop() {
                s.on_stack.remove(top);
                component.push(top);
                if top == at {
                    break;
                }
            }
            if component.len() > 1 {
                s.components.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        components: Vec::new(),
    };
    for name in graph.keys() {
        if !s.index.contains_key(name.as_str()) {
            visit(&mut s, name);
        }
    }
    // One loop through each component: a shortest way back from its first module.
    s.components
        .iter()
        .map(|component| {
            let inside: BTreeSet<&str> = component.iter().copied().collect();
            let start = *inside.iter().next().unwrap();
            let mut previous: BTreeMap<&str, &str> = BTreeMap::new();
            let mut queue = std::collections::VecDeque::from([start]);
            let mut end = start;
            'search: while let Some(at) = queue.pop_front() {
                for next in graph[at].iter().map(String::as_str).filter(|n| inside.contains(n)) {
                    if next == start {
                        end = at;
                        break 'search;
                    }
                    if !previous.contains_key(next) {
                        previous.insert(next, at);
                        queue.push_back(next);
                    }
                }
            }
            let mut path = vec![start.to_owned()];
            let mut at = end;
            let mut back = Vec::new();
            while at != start {
                back.push(at.to_owned());
                at = previous[at];
            }
            path.extend(back.into_iter().rev());
            path.push(start.to_owned());
            path
        })
        .collect()
}

/// The crates checked: every library of the workspace with modules of its own.
fn crates() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut out: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path().join("src"))
        .filter(|src| src.join("lib.rs").is_file())
        .collect();
    out.sort();
    out
}

#[test]
fn no_crate_has_an_import_cycle() {
    let mut found = Vec::new();
    for src in crates() {
        let graph = graph(&src);
        let name = src.parent().unwrap().file_name().unwrap().to_string_lossy().into_owned();
        let edges: usize = graph.values().map(BTreeSet::len).sum();
        println!("{name}: {} modules, {edges} imports between them", graph.len());
        for cycle in cycles(&graph) {
            found.push(format!("{name}: {}", cycle.join(" → ")));
        }
    }
    assert!(found.is_empty(), "import cycles:\n{}", found.join("\n"));
}

/// The reading of the sources itself: each way of naming another module gives its edge.
#[test]
fn every_way_of_naming_a_module_is_an_import() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    let write = |path: &str, text: &str| {
        let path = src.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write("lib.rs", "mod a; mod b; mod c; mod d; mod e; mod f; mod g; pub use f::Exported;\n");
    // A brace group, through the root's re-export.
    write("a.rs", "use crate::{Exported, b::Thing};\n");
    // `super::` from a file module is the root; `b` reaches c by a path in the code.
    write("b.rs", "pub struct Thing;\nfn f() { let _ = super::c::value(); }\n");
    write("c.rs", "// use crate::d::X; (a comment)\nconst S: &str = \"crate::e::Y\";\npub fn value() {}\n");
    // An alias, then a path through it; a glob.
    write("d.rs", "use crate::e as other;\nfn f() { other::go(); }\nuse crate::g::*;\n");
    write("e.rs", "pub fn go() {}\n#[cfg(test)]\nmod tests { use crate::a::*; }\n");
    write("f/mod.rs", "mod inner;\npub(crate) use inner::Exported;\n");
    write("f/inner.rs", "pub struct Exported;\n");
    write("g.rs", "pub fn h() {}\n");
    let read = graph(src);
    let deps = |m: &str| read[m].iter().cloned().collect::<Vec<_>>();
    assert_eq!(deps("a"), ["b", "f::inner"], "a brace group and a re-export");
    assert_eq!(deps("b"), ["c"], "super:: in the code");
    assert!(deps("c").is_empty(), "comments and strings name nothing");
    assert_eq!(deps("d"), ["e", "g"], "an alias and a glob");
    assert!(deps("e").is_empty(), "a test module's imports are not the crate's layering");
    assert!(cycles(&read).is_empty());
    // Closing a loop through the re-export shows.
    write("f/inner.rs", "pub struct Exported;\nfn f() { crate::a::g(); }\n");
    let cycles = cycles(&graph(src));
    assert_eq!(cycles, [vec!["a", "f::inner", "a"]], "{cycles:?}");
}

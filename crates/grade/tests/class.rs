//! The class at a glance on a generated class of 65 whose make-up is known: the reference many
//! times (once lightly edited), the mutation suite's valid alternatives, each known mistake of
//! the environment lab once (and one again, written differently), two mistakes the catalogue
//! does not know (each made by several students, each student in their own words), compile
//! errors, and a distinctive answer copied three times with light edits, as is a mistake once.
//! Graded in batch; the statistics must give that make-up exactly.

mod common;

use common::copy_dir;
use indicatif::ProgressBar;
use shadelab_grade::batch::{self, BatchOptions, Scoring};
use shadelab_grade::class::Class;
use shadelab_grade::manifest::{LoadedTask, load_tasks};
use shadelab_grade::mutation::{self, Expect};
use shadelab_render::shader::splice;
use shadelab_render::workspace_root;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Duration;

const TASKS: [&str; 3] = ["envmap-3.1", "envmap-3.2", "envmap-3.3"];

/// A distinctive correct answer to Task 3.1, and three light edits of it: other names, other
/// layout and comments, literals and commutative operands written otherwise, Windows line
/// endings.
const DISTINCTIVE: &str = "fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    // the rotation's columns, weighted by the eye-space coordinates
    let x_axis = inv_view[0].xyz;
    let y_axis = inv_view[1].xyz;
    let z_axis = inv_view[2].xyz;
    return eye_position.x * x_axis + eye_position.y * y_axis + 1.0 * eye_position.z * z_axis;
}";
const COPIES: [&str; 3] = [
    "fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    let a = inv_view[0].xyz;
    let b = inv_view[1].xyz;
    let c = inv_view[2].xyz;
    return eye_position.z * c * 1. + eye_position.x * a + eye_position.y * b;
}",
    "fn camera_ray_world(e: vec3<f32>, m: mat4x4<f32>) -> vec3<f32>
{
    /* my own work */
    let right = m[0].xyz;   let up = m[1].xyz;
    let back = m[2].xyz;
    return right * e.x + up * e.y + back * e.z * 1.0f;
}",
    "fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {\r\n\tlet x_axis = inv_view[0].xyz;\r\n\tlet y_axis = inv_view[1].xyz;\r\n\tlet z_axis = inv_view[2].xyz;\r\n\treturn (eye_position.x * x_axis + eye_position.y * y_axis) + 1e0 * eye_position.z * z_axis;\r\n}",
];

/// A known mistake of Task 3.3 (the sky upside down) copied with a light edit.
const UPSIDE_DOWN_COPY: &str = "fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    // flip it
    return textureSample(environment, environment_sampler, vec3<f32>(1., -1., 1.) * direction);
}";

/// The reference's Task 3.2, lightly edited: still the reference's form.
const REFERENCE_EDITED: &str =
    "fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let r = normalize(camera_ray);
    if !reflective { return r; }
    let l2 = dot(world_normal, world_normal);
    if !(1e-12 < l2) { return r; }
    return reflect(r, inverseSqrt(l2) * world_normal);
}";

/// A one-line known mistake written again in other words: too short to count as copied.
const NO_REFLECTION_AGAIN: &str = "fn lookup_direction(ray: vec3<f32>, n: vec3<f32>, shiny: bool) -> vec3<f32> {
    return normalize(ray); // TODO reflect
}";

/// A mistake the catalogue does not know (Task 3.2: the reflection's y flipped), in three
/// students' words.
const FLIPPED_REFLECTION: [&str; 3] = [
    "fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    if !reflective { return ray; }
    let r = reflect(ray, normalize(world_normal));
    return vec3<f32>(r.x, -r.y, r.z);
}",
    "fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    if reflective {
        var d = reflect(ray, normalize(world_normal));
        d.y = -d.y;
        return d;
    }
    return ray;
}",
    "fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let v = normalize(camera_ray);
    if !reflective {
        return v;
    }
    return reflect(v, normalize(world_normal)) * vec3(1.0, -1.0, 1.0);
}",
];

/// Another unknown mistake (Task 3.3: a gamma applied to the environment), in two students'
/// words.
const GAMMA: [&str; 2] = [
    "fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return pow(textureSample(environment, environment_sampler, direction), vec4<f32>(2.2));
}",
    "fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    let colour = textureSample(environment, environment_sampler, direction);
    return pow(colour, vec4(2.2, 2.2, 2.2, 2.2));
}",
];

/// Compile errors: a stray `=` in Task 3.2 (four students), a name never declared in Task 3.3
/// (two).
const STRAY_EQUALS: &str =
    "fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    return = reflect(ray, normalize(world_normal));
}";
const UNDECLARED: &str = "fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, dir);
}";

/// A submission of the environment lab: the reference with `code` put in for its tasks.
fn student(class: &Path, name: &str, tasks: &[LoadedTask], code: &[(&str, &str)]) {
    let dir = class.join(name).join("envmap");
    copy_dir(&workspace_root().join("solutions/envmap"), &dir);
    for (id, text) in code {
        let t = &tasks.iter().find(|t| t.task.id == *id).unwrap().task;
        let file = dir.join(&t.file);
        let functions: Vec<&str> = t.functions.iter().map(String::as_str).collect();
        let spliced = splice(&std::fs::read_to_string(&file).unwrap(), text, &functions).unwrap();
        std::fs::write(&file, spliced).unwrap();
    }
}

#[test]
fn the_class_statistics_give_the_class_as_it_was_made() {
    let base = common::scratch("class");
    let (class, out) = (base.path().join("class"), base.path().join("out"));
    let root = workspace_root();
    let tasks: Vec<LoadedTask> =
        load_tasks(&root.join("tasks")).unwrap().into_iter().filter(|t| TASKS.contains(&t.task.id.as_str())).collect();

    // Who made which known mistake, and who wrote what.
    let mut planted: BTreeMap<String, (String, String)> = BTreeMap::new(); // folder -> (task, hint)
    for i in 0..24 {
        student(&class, &format!("reference-{i:02}"), &tasks, &[]);
    }
    student(&class, "reference-edited", &tasks, &[("envmap-3.2", REFERENCE_EDITED)]);
    let mut valid = Vec::new();
    for t in &tasks {
        for m in mutation::load(&root.join("tasks"), &t.task.id).unwrap() {
            // Names that are their own output folder's.
            let name = format!("{}-{}", t.task.id.replace('.', "-"), m.name);
            student(&class, &name, &tasks, &[(&t.task.id, &m.text)]);
            match m.expect {
                Expect::Valid { .. } => valid.push(name),
                Expect::Wrong { hint } => {
                    planted.insert(name, (t.task.id.clone(), hint));
                }
            }
        }
    }
    let hint_of = |task: &str, file: &str| {
        mutation::load(&root.join("tasks"), task)
            .unwrap()
            .into_iter()
            .find(|m| m.name == file)
            .map(|m| match m.expect {
                Expect::Wrong { hint } => hint,
                Expect::Valid { .. } => panic!("{file} is valid"),
            })
            .unwrap()
    };
    student(&class, "no-reflection-again", &tasks, &[("envmap-3.2", NO_REFLECTION_AGAIN)]);
    planted.insert("no-reflection-again".into(), ("envmap-3.2".into(), hint_of("envmap-3.2", "wrong-no-reflection")));
    student(&class, "upside-down-copy", &tasks, &[("envmap-3.3", UPSIDE_DOWN_COPY)]);
    planted.insert("upside-down-copy".into(), ("envmap-3.3".into(), hint_of("envmap-3.3", "wrong-upside-down")));
    student(&class, "distinctive", &tasks, &[("envmap-3.1", DISTINCTIVE)]);
    for (i, copy) in COPIES.iter().enumerate() {
        student(&class, &format!("distinctive-copy-{i}"), &tasks, &[("envmap-3.1", copy)]);
    }
    for (i, code) in FLIPPED_REFLECTION.iter().enumerate() {
        student(&class, &format!("flipped-{i}"), &tasks, &[("envmap-3.2", code)]);
    }
    for (i, code) in GAMMA.iter().enumerate() {
        student(&class, &format!("gamma-{i}"), &tasks, &[("envmap-3.3", code)]);
    }
    for i in 0..4 {
        student(&class, &format!("stray-equals-{i}"), &tasks, &[("envmap-3.2", STRAY_EQUALS)]);
    }
    for i in 0..2 {
        student(&class, &format!("undeclared-{i}"), &tasks, &[("envmap-3.3", UNDECLARED)]);
    }
    let size = std::fs::read_dir(&class).unwrap().count();
    assert!(size >= 60, "a class of {size}");

    let options = BatchOptions {
        root: class.clone(),
        out: out.clone(),
        jobs: 2,
        timeout: Duration::from_secs(600),
        // Every view, the hidden ones too: some known mistakes show only in those.
        child_args: ["--tasks", &TASKS.join(",")].map(String::from).to_vec(),
        tasks: tasks.iter().map(|t| Scoring::of(t, true)).collect(),
        shard: None,
    };
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_shadelab-grade"));
    let results = batch::run(&exe, &options, &ProgressBar::hidden()).unwrap();
    assert_eq!(results.len(), size);
    let stats: Class = serde_json::from_str(&std::fs::read_to_string(out.join("class.json")).unwrap()).unwrap();
    assert_eq!(stats, Class::of(&results, &options.tasks), "class.json is the statistics of the results");
    assert_eq!(stats.students, size);

    let names = |prefix: &str| -> BTreeSet<String> {
        results.iter().map(|r| r.folder.clone()).filter(|f| f.starts_with(prefix)).collect()
    };
    let set = |names: &[String]| names.iter().cloned().collect::<BTreeSet<_>>();
    for t in &stats.tasks {
        // Who fails this task, by the class's make-up.
        let mut known: BTreeSet<String> =
            planted.iter().filter(|(_, (task, _))| *task == t.id).map(|(f, _)| f.clone()).collect();
        let (unknown, not_compiling) = match t.id.as_str() {
            "envmap-3.1" => (BTreeSet::new(), BTreeSet::new()),
            "envmap-3.2" => (names("flipped-"), names("stray-equals-")),
            _ => (names("gamma-"), names("undeclared-")),
        };
        let failing = known.len() + unknown.len();
        assert_eq!(
            (t.passed, t.failed, t.not_compiled, t.timed_out, t.not_graded),
            (size - failing - not_compiling.len(), failing, not_compiling.len(), 0, 0),
            "{}",
            t.id
        );
        assert_eq!(t.scores.iter().sum::<usize>(), size, "{}: every student in the histogram", t.id);
        assert_eq!(*t.scores.last().unwrap(), t.passed, "{}: who passes has every view passing", t.id);

        // Every planted known mistake is counted under its hint, or, where several known
        // mistakes give its pictures, among the failures with its hint as a candidate.
        for k in &t.known {
            for s in &k.students {
                assert!(known.remove(s), "{}: {s} counted under `{}` but made no known mistake", t.id, k.hint);
                assert_eq!(planted[s].1, k.hint, "{}: {s} counted under another mistake's hint", t.id);
            }
            let example = k.example.as_ref().expect("an example picture");
            assert!(out.join(&example.picture).is_file() && out.join(&example.reference).is_file(), "{example:?}");
        }
        // The unknown mistakes: one group each, holding exactly their students.
        let mut groups_of_unknown = 0;
        for g in &t.unexplained {
            let students = set(&g.students);
            if students == unknown {
                groups_of_unknown += 1;
                assert!(g.candidates.is_empty(), "{}: no known mistake gives {:?}", t.id, g.signature);
                assert!(!g.signature.is_empty());
                continue;
            }
            for s in &g.students {
                assert!(known.remove(s), "{}: {s} in an unexplained group {:?}", t.id, g.signature);
                let hint = &planted[s].1;
                let observed = g.signature.first().is_some_and(|l| !l.contains("of pixels differ"));
                assert!(g.candidates.contains(hint) || observed, "{}: {s}'s mistake `{hint}` is not among {g:?}", t.id);
            }
        }
        assert_eq!(groups_of_unknown, usize::from(!unknown.is_empty()), "{}: {:?}", t.id, t.unexplained);
        assert!(known.is_empty(), "{}: planted mistakes not counted: {known:?}", t.id);
    }

    // The compile errors, by function, each student once.
    let errors: Vec<(Option<&str>, Option<&str>, BTreeSet<String>)> =
        stats.compile_errors.iter().map(|e| (e.task.as_deref(), e.function.as_deref(), set(&e.students))).collect();
    assert_eq!(
        errors,
        [
            (Some("envmap-3.2"), Some("lookup_direction"), names("stray-equals-")),
            (Some("envmap-3.3"), Some("environment_colour"), names("undeclared-")),
        ],
        "{:?}",
        stats.compile_errors
    );
    assert!(stats.compile_errors[1].message.contains("dir"), "{:?}", stats.compile_errors[1]);

    // The planted copies are found, and nothing else: not the reference's form (written by 25),
    // not the valid alternatives, not the one-line answer written twice.
    let similar: Vec<(&str, BTreeSet<String>)> =
        stats.similar.iter().map(|g| (g.task.as_str(), g.students.iter().map(|(s, _)| s.clone()).collect())).collect();
    assert_eq!(
        similar,
        [
            ("envmap-3.1", names("distinctive")),
            ("envmap-3.3", set(&["envmap-3-3-wrong-upside-down".into(), "upside-down-copy".into()])),
        ],
        "{:#?}",
        stats.similar
    );
    for v in &valid {
        assert!(stats.similar.iter().all(|g| g.students.iter().all(|(s, _)| s != v)), "{v} flagged");
    }

    // The page shows it all, with the wording of a report and working pictures.
    let page = std::fs::read_to_string(out.join("class.html")).unwrap();
    assert!(page.contains("not a finding"), "the similar submissions are not called copying");
    assert!(page.contains("<svg"), "a histogram per task");
    for src in page.split("<img src=\"").skip(1).map(|s| &s[..s.find('"').unwrap()]) {
        assert!(out.join(src).is_file(), "broken image {src}");
    }
    assert!(std::fs::read_to_string(out.join("index.html")).unwrap().contains("href=\"class.html\""));
    let csv = std::fs::read_to_string(out.join("class.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + TASKS.len(), "{csv}");
    let mistakes = std::fs::read_to_string(out.join("mistakes.csv")).unwrap();
    let stray = mistakes.lines().find(|l| l.starts_with("envmap-3.2,compile,")).unwrap_or_default();
    assert!(stray.contains("in fn lookup_direction: ") && stray.contains(",4,stray-equals-0 "), "{mistakes}");
}

//! The class at a glance: what a class as a whole did, for an instructor deciding what to
//! teach again. Computed from the students' results alone (so shards merged give what one
//! batch gives), written by the batch next to `summary.csv` as `class.json`, `class.csv` and
//! `mistakes.csv`, and shown on `class.html`.
//!
//! - Per task: how many passed, failed, did not compile, timed out; how the scores spread.
//! - The known mistakes the hints named ([`Diagnosis::Cause`]), each with its students and an
//!   example picture beside the reference's.
//! - Failures no known mistake explains, grouped by what their pictures show: the views that
//!   fail, the share of pixels that differ in each (to the nearest tenth) and what the
//!   pictures show when they carry no information. One mistake gives the same pictures to
//!   every student who makes it, so a group is a mistake worth adding to the catalogue.
//! - The most frequent compile errors, by message and the function they are in.
//! - Similar submissions: students whose task functions have the same normal form
//!   ([`shadelab_wgsl::normal_form`]); see [`Similar`] for which are left out and why.

use crate::manifest::LoadedTask;
use crate::report::{CompileError, Diagnosis, TaskCode, Verdict};
use crate::results::{Outcome, Scoring, StudentResult, picture_in_folder};
use serde::{Deserialize, Serialize};
use shadelab_render::shader::{Diagnostic, ItemKind, ShaderSet, items, line_column};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The student's `task` functions, from the task's file first, then the lab's other files;
/// `None` when one is missing (the report says why elsewhere).
pub fn task_code(task: &LoadedTask, student: &ShaderSet, reference: &ShaderSet) -> Option<TaskCode> {
    let functions = |set: &ShaderSet| -> Option<Vec<String>> {
        let mut files: Vec<_> = set.files().iter().collect();
        files.sort_by_key(|f| f.path.file_name().is_none_or(|n| *n != *task.task.file));
        task.task
            .functions
            .iter()
            .map(|name| {
                files.iter().find_map(|f| {
                    let item = items(&f.text).into_iter().find(|i| i.kind == ItemKind::Function && i.name == *name)?;
                    Some(f.text[item.range].to_owned())
                })
            })
            .collect()
    };
    let written = functions(student)?;
    let as_reference = functions(reference).is_some_and(|ours| normal(&ours) == normal(&written));
    Some(TaskCode { functions: written, as_reference })
}

/// The compiler's `errors` in `student`'s files, each placed in the function it lies in and
/// the task of `tasks` that function is part of.
pub fn compile_errors(student: &ShaderSet, errors: &[Diagnostic], tasks: &[LoadedTask]) -> Vec<CompileError> {
    errors
        .iter()
        .map(|e| {
            let text = student.files().iter().find(|f| f.path == e.path).map(|f| f.text.as_str());
            let function = text.and_then(|text| function_at(text, e.line));
            let task = function
                .as_ref()
                .and_then(|f| tasks.iter().find(|t| t.task.functions.contains(f)).map(|t| t.task.id.clone()));
            CompileError {
                file: e.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
                line: e.line,
                message: e.message.clone(),
                function,
                task,
            }
        })
        .collect()
}

/// The function of `text` whose lines hold `line` (from 1).
pub fn function_at(text: &str, line: u32) -> Option<String> {
    items(text).into_iter().filter(|i| i.kind == ItemKind::Function).find_map(|i| {
        let lines = line_column(text, i.range.start).0..=line_column(text, i.range.end).0;
        lines.contains(&line).then_some(i.name)
    })
}

/// The normal form of a task's functions together, `None` when one does not parse.
fn normal(functions: &[String]) -> Option<(String, usize)> {
    let forms: Vec<_> = functions.iter().map(|f| shadelab_wgsl::normal_form(f).ok()).collect::<Option<_>>()?;
    Some((forms.iter().map(|f| f.text.as_str()).collect(), forms.iter().map(|f| f.size).sum()))
}

/// What the class did, task by task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Class {
    pub students: usize,
    pub tasks: Vec<TaskStatistics>,
    /// The compile errors by how many students' files have them, most first.
    pub compile_errors: Vec<CompileErrorCount>,
    pub similar: Vec<Similar>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskStatistics {
    pub id: String,
    pub title: String,
    pub passed: usize,
    pub failed: usize,
    /// Not judged: the task's functions do not compile, or the files cannot be read.
    pub not_compiled: usize,
    /// The whole submission ran out of time.
    pub timed_out: usize,
    /// Grading crashed without a report.
    pub not_graded: usize,
    /// `scores[k]`: the students with `k` of the task's views passing (timeouts and crashes
    /// at 0).
    pub scores: Vec<usize>,
    /// The known mistakes the hints named, most frequent first.
    pub known: Vec<KnownMistake>,
    /// Failures no known mistake alone explains, by what their pictures show, largest first.
    pub unexplained: Vec<FailureGroup>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnownMistake {
    /// The catalogue's explanation: the hint students got.
    pub hint: String,
    /// Output folders of the students.
    pub students: Vec<String>,
    pub example: Option<Example>,
}

/// One student's picture of a failing view beside the reference's, as paths relative to the
/// batch's output folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Example {
    pub student: String,
    pub view: String,
    pub output: String,
    pub picture: String,
    pub reference: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailureGroup {
    /// What the pictures show, a line per failing view (`from above (direction, hidden):
    /// about 30% of pixels differ`), after what the grader says of pictures without
    /// information.
    pub signature: Vec<String>,
    /// Known mistakes that give the same pictures, when several do (no hint could choose).
    pub candidates: Vec<String>,
    pub students: Vec<String>,
    pub example: Option<Example>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompileErrorCount {
    pub message: String,
    pub function: Option<String>,
    /// The task whose functions include `function`.
    pub task: Option<String>,
    pub students: Vec<String>,
}

/// Students whose code for a task has one normal form. Left out: the reference's own form
/// (the answer the lab leads to), forms of fewer than [`Similar::MIN_SIZE`] statements and
/// expressions (a one-line answer is written alike by students who never met), and forms
/// more than [`Similar::COMMON_SHARE`] of the class wrote (an answer many find). Sorted by
/// how much code is shared, then by how few share it: the more code and the fewer students,
/// the less likely the same code was written twice by chance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Similar {
    pub task: String,
    /// The shared form's statements and expressions.
    pub size: usize,
    /// Per student (output folder), the task's functions as written.
    pub students: Vec<(String, Vec<String>)>,
}

impl Similar {
    pub const MIN_SIZE: usize = 8;
    pub const COMMON_SHARE: f64 = 0.25;
}

impl Class {
    pub fn of(results: &[StudentResult], tasks: &[Scoring]) -> Self {
        fn graded(r: &StudentResult) -> Option<&crate::report::Report> {
            match &r.outcome {
                Outcome::Graded(report) => Some(report),
                _ => None,
            }
        }
        let mut task_statistics = Vec::new();
        let mut similar = Vec::new();
        for s in tasks {
            let mut t = TaskStatistics {
                id: s.id.clone(),
                title: s.title.clone(),
                passed: 0,
                failed: 0,
                not_compiled: 0,
                timed_out: 0,
                not_graded: 0,
                scores: vec![0; s.public + s.hidden + 1],
                known: Vec::new(),
                unexplained: Vec::new(),
            };
            let mut known: BTreeMap<String, KnownMistake> = BTreeMap::new();
            let mut unexplained: BTreeMap<Vec<String>, FailureGroup> = BTreeMap::new();
            let mut forms: BTreeMap<String, Similar> = BTreeMap::new();
            let mut with_code = 0;
            for r in results {
                let task = graded(r).and_then(|report| report.tasks.iter().find(|t| t.id == s.id));
                let Some(task) = task else {
                    match r.outcome {
                        Outcome::Timeout => t.timed_out += 1,
                        _ => t.not_graded += 1,
                    }
                    t.scores[0] += 1;
                    continue;
                };
                let (passing, views) = task.views_passing(None);
                let most = t.scores.len() - 1;
                let bin = (passing * most).checked_div(views).unwrap_or(0);
                t.scores[bin.min(most)] += 1;
                match task.verdict() {
                    Verdict::Pass => t.passed += 1,
                    Verdict::Error => t.not_compiled += 1,
                    Verdict::Fail => {
                        t.failed += 1;
                        // Only a group's first student's picture is kept.
                        let example = || example(&r.folder, task);
                        match &task.diagnosis {
                            Some(Diagnosis::Cause { hint }) => {
                                let entry = known.entry(hint.clone()).or_insert_with(|| KnownMistake {
                                    hint: hint.clone(),
                                    students: Vec::new(),
                                    example: example(),
                                });
                                entry.students.push(r.folder.clone());
                            }
                            diagnosis => {
                                let (observation, candidates) = match diagnosis {
                                    Some(Diagnosis::Observation { observation, candidates }) => {
                                        (Some(observation.clone()), candidates.clone())
                                    }
                                    _ => (None, Vec::new()),
                                };
                                let signature: Vec<String> = observation.into_iter().chain(signature(task)).collect();
                                let entry = unexplained.entry(signature.clone()).or_insert_with(|| FailureGroup {
                                    signature,
                                    candidates,
                                    students: Vec::new(),
                                    example: example(),
                                });
                                entry.students.push(r.folder.clone());
                            }
                        }
                    }
                }
                if let Some(code) = &task.code {
                    with_code += 1;
                    if !code.as_reference
                        && let Some((form, size)) = normal(&code.functions)
                    {
                        let entry =
                            forms.entry(form).or_insert(Similar { task: s.id.clone(), size, students: Vec::new() });
                        entry.students.push((r.folder.clone(), code.functions.clone()));
                    }
                }
            }
            t.known = known.into_values().collect();
            t.known.sort_by_key(|k| std::cmp::Reverse(k.students.len()));
            t.unexplained = unexplained.into_values().collect();
            t.unexplained.sort_by_key(|g| std::cmp::Reverse(g.students.len()));
            let common = (with_code as f64 * Similar::COMMON_SHARE).floor() as usize;
            similar.extend(
                forms.into_values().filter(|g| {
                    g.students.len() > 1 && g.size >= Similar::MIN_SIZE && g.students.len() <= common.max(2)
                }),
            );
            task_statistics.push(t);
        }
        similar.sort_by_key(|g| (std::cmp::Reverse(g.size), g.students.len()));
        Self { students: results.len(), tasks: task_statistics, compile_errors: compile_error_counts(results), similar }
    }

    /// A row per task: the counts and the score distribution.
    pub fn tasks_csv(&self) -> String {
        let bins = self.tasks.iter().map(|t| t.scores.len()).max().unwrap_or(1);
        let mut csv = String::from("task,passed,failed,not_compiled,timed_out,not_graded,known_mistakes,unexplained");
        for k in 0..bins {
            write!(csv, ",views_passing_{k}").unwrap();
        }
        csv.push('\n');
        for t in &self.tasks {
            let known: usize = t.known.iter().map(|k| k.students.len()).sum();
            let unexplained: usize = t.unexplained.iter().map(|g| g.students.len()).sum();
            write!(
                csv,
                "{},{},{},{},{},{},{known},{unexplained}",
                t.id, t.passed, t.failed, t.not_compiled, t.timed_out, t.not_graded
            )
            .unwrap();
            for k in 0..bins {
                match t.scores.get(k) {
                    Some(n) => write!(csv, ",{n}").unwrap(),
                    None => csv.push(','),
                }
            }
            csv.push('\n');
        }
        csv
    }

    /// A row per mistake: known ones, unexplained groups, compile errors, with their students.
    pub fn mistakes_csv(&self) -> String {
        let mut csv = String::from("task,kind,what,students,names\n");
        let mut row = |task: &str, kind: &str, what: &str, students: &[String]| {
            writeln!(
                csv,
                "{},{kind},{},{},{}",
                crate::format::csv_field(task),
                crate::format::csv_field(what),
                students.len(),
                crate::format::csv_field(&students.join(" "))
            )
            .unwrap();
        };
        for t in &self.tasks {
            for k in &t.known {
                row(&t.id, "known", &k.hint, &k.students);
            }
            for g in &t.unexplained {
                row(&t.id, "unexplained", &g.signature.join("; "), &g.students);
            }
        }
        for e in &self.compile_errors {
            let what = match &e.function {
                Some(f) => format!("in fn {f}: {}", e.message),
                None => e.message.clone(),
            };
            row(e.task.as_deref().unwrap_or(""), "compile", &what, &e.students);
        }
        csv
    }
}

/// What a failing task's pictures show, view by view: each failing view (and output) with
/// the share of its pixels that differ, to the nearest tenth, so that one mistake's pictures
/// give one signature and different mistakes rarely share one.
fn signature(task: &crate::report::TaskReport) -> Vec<String> {
    task.views
        .iter()
        .filter(|v| !v.isolated.passed)
        .map(|v| {
            let tenth = (v.isolated.differing_fraction * 10.0).round() as u32 * 10;
            let share = if tenth == 0 { "under 5%".to_owned() } else { format!("about {tenth}%") };
            format!("{} ({}{}): {share} of pixels differ", v.view, v.output, if v.hidden { ", hidden" } else { "" })
        })
        .collect()
}

/// The first failing view of `task` with pictures, as an [`Example`] of `folder`'s.
fn example(folder: &str, task: &crate::report::TaskReport) -> Option<Example> {
    let view = task.views.iter().find(|v| !v.isolated.passed && v.images.is_some())?;
    let [picture, reference, _] = view.images.as_ref()?;
    let relative = |path: &str| format!("{folder}/{}", picture_in_folder(path));
    Some(Example {
        student: folder.to_owned(),
        view: view.view.clone(),
        output: view.output.clone(),
        picture: relative(picture),
        reference: relative(reference),
    })
}

/// The compile errors by message and function, each student counted once.
fn compile_error_counts(results: &[StudentResult]) -> Vec<CompileErrorCount> {
    let mut counts: BTreeMap<(String, Option<String>), CompileErrorCount> = BTreeMap::new();
    for r in results {
        let Outcome::Graded(report) = &r.outcome else { continue };
        let mut seen = std::collections::BTreeSet::new();
        for task in &report.tasks {
            for e in &task.compile_errors {
                let key = (e.message.clone(), e.function.clone());
                if !seen.insert(key.clone()) {
                    continue;
                }
                let entry = counts.entry(key).or_insert_with(|| CompileErrorCount {
                    message: e.message.clone(),
                    function: e.function.clone(),
                    task: e.task.clone(),
                    students: Vec::new(),
                });
                entry.students.push(r.folder.clone());
            }
        }
    }
    let mut counts: Vec<CompileErrorCount> = counts.into_values().collect();
    counts.sort_by_key(|c| std::cmp::Reverse(c.students.len()));
    counts
}

impl Class {
    /// `class.html`: the statistics as a page beside the batch's `index.html`.
    pub fn page(&self) -> String {
        use crate::format::{STYLE, escape};
        let mut html = format!(
            "<!doctype html><meta charset=utf-8><title>shadelab: the class at a glance</title><style>{STYLE}\
             .bars rect{{fill:#68c}}.bars text{{font-size:10px}}pre{{margin:0}}td{{vertical-align:top}}\
             .example{{white-space:nowrap}}.example img{{width:160px}}</style>\
             <p><a href=\"index.html\">every student</a></p><h1>The class at a glance</h1><p>{} submissions.</p>\
             <table><tr><th>task</th><th>passed</th><th>failed</th><th>did not compile</th><th>timed out</th>\
             <th>not graded</th><th>students by views passing</th></tr>",
            self.students
        );
        for t in &self.tasks {
            write!(
                html,
                "<tr><td><a href=\"#{0}\">{0}</a> {1}</td><td>{2}</td><td>{3}</td><td>{4}</td><td>{5}</td><td>{6}</td><td>{7}</td></tr>",
                escape(&t.id),
                escape(&t.title),
                t.passed,
                t.failed,
                t.not_compiled,
                t.timed_out,
                t.not_graded,
                histogram(&t.scores)
            )
            .unwrap();
        }
        html.push_str("</table>");
        let students = |names: &[String]| -> String {
            names
                .iter()
                .map(|n| format!("<a href=\"{0}/index.html\">{0}</a>", escape(n)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let figure = |e: &Option<Example>| -> String {
            e.as_ref().map_or(String::new(), |e| {
                format!(
                    "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{} ({}, {})</figcaption></figure>\
                     <figure><img src=\"{}\" alt=reference><figcaption>reference</figcaption></figure>",
                    escape(&e.picture),
                    escape(&e.student),
                    escape(&e.student),
                    escape(&e.view),
                    escape(&e.output),
                    escape(&e.reference)
                )
            })
        };
        for t in &self.tasks {
            write!(html, "<h2 id=\"{0}\">{0}: {1}</h2>", escape(&t.id), escape(&t.title)).unwrap();
            if t.known.is_empty() && t.unexplained.is_empty() {
                html.push_str("<p>No failures.</p>");
            }
            if !t.known.is_empty() {
                html.push_str("<h3>Known mistakes the hints named</h3><table><tr><th>students</th><th>mistake</th><th>example</th></tr>");
                for k in &t.known {
                    write!(
                        html,
                        "<tr><td>{}: {}</td><td>{}</td><td class=example>{}</td></tr>",
                        k.students.len(),
                        students(&k.students),
                        escape(&k.hint),
                        figure(&k.example)
                    )
                    .unwrap();
                }
                html.push_str("</table>");
            }
            if !t.unexplained.is_empty() {
                html.push_str(
                    "<h3>Failures no known mistake explains, by what their pictures show</h3><p>One mistake \
                     gives every student who makes it the same pictures: a group of several may be a mistake \
                     worth adding to the catalogue (tasks/mutations).</p><table><tr><th>students</th>\
                     <th>what the pictures show</th><th>example</th></tr>",
                );
                for g in &t.unexplained {
                    let mut what: String = g.signature.iter().map(|l| format!("{}<br>", escape(l))).collect();
                    if !g.candidates.is_empty() {
                        write!(
                            what,
                            "several known mistakes give these pictures: {}",
                            escape(&g.candidates.join("; "))
                        )
                        .unwrap();
                    }
                    write!(
                        html,
                        "<tr><td>{}: {}</td><td>{what}</td><td class=example>{}</td></tr>",
                        g.students.len(),
                        students(&g.students),
                        figure(&g.example)
                    )
                    .unwrap();
                }
                html.push_str("</table>");
            }
        }
        html.push_str("<h2>Compile errors</h2>");
        if self.compile_errors.is_empty() {
            html.push_str("<p>Every submission compiles.</p>");
        } else {
            html.push_str("<table><tr><th>students</th><th>task</th><th>function</th><th>message</th></tr>");
            for e in &self.compile_errors {
                write!(
                    html,
                    "<tr><td>{}: {}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    e.students.len(),
                    students(&e.students),
                    escape(e.task.as_deref().unwrap_or("")),
                    escape(e.function.as_deref().unwrap_or("(outside any function)")),
                    escape(&e.message)
                )
                .unwrap();
            }
            html.push_str("</table>");
        }
        write!(
            html,
            "<h2>Similar submissions</h2><p>Students whose code for a task is the same once layout, comments, \
             local names, the spelling of literals and the order of commutative operands are set aside. This \
             is a list to read, not a finding: students who learnt from the same slides or worked together as \
             a course allows write alike, so read the code side by side before drawing any conclusion. Left \
             out: code in the reference's own form, code of fewer than {} statements and expressions, and \
             code more than {:.0}% of the class wrote. The groups with the most shared code come first.</p>",
            Similar::MIN_SIZE,
            Similar::COMMON_SHARE * 100.0
        )
        .unwrap();
        if self.similar.is_empty() {
            html.push_str("<p>None.</p>");
        }
        for g in &self.similar {
            write!(
                html,
                "<h3>{}: {} students, {} statements and expressions in common</h3><table><tr>",
                escape(&g.task),
                g.students.len(),
                g.size
            )
            .unwrap();
            for (name, _) in &g.students {
                write!(html, "<th><a href=\"{0}/index.html\">{0}</a></th>", escape(name)).unwrap();
            }
            html.push_str("</tr><tr>");
            for (_, code) in &g.students {
                write!(html, "<td><pre>{}</pre></td>", escape(&code.join("\n\n"))).unwrap();
            }
            html.push_str("</tr></table>");
        }
        html
    }
}

/// The students per number of views passing, as bars (an inline SVG picture).
fn histogram(scores: &[usize]) -> String {
    let (bar, height) = (24, 60);
    let most = scores.iter().copied().max().unwrap_or(0).max(1);
    let mut svg = format!(
        "<svg class=bars width={} height={} role=img aria-label=\"students by views passing\">",
        bar * scores.len(),
        height + 24
    );
    for (k, &n) in scores.iter().enumerate() {
        let h = n * height / most;
        let x = k * bar;
        write!(
            svg,
            "<rect x={} y={} width={} height={h}><title>{n} with {k} views passing</title></rect>\
             <text x={} y={}>{n}</text><text x={} y={}>{k}</text>",
            x + 2,
            height - h + 12,
            bar - 4,
            x + 4,
            height - h + 10,
            x + 8,
            height + 22
        )
        .unwrap();
    }
    svg.push_str("</svg>");
    svg
}

//! What grading produces: per task a verdict, a score, per-view figures, feedback and hints;
//! as a table for the terminal and as JSON for tools.

use crate::metric::Scores;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Report {
    /// [`Report::SCHEMA_VERSION`] when written: tools that read report.json check it.
    #[serde(default)]
    pub schema_version: u32,
    pub submission: String,
    pub adapter: String,
    pub tasks: Vec<TaskReport>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TaskReport {
    pub id: String,
    pub title: String,
    /// What the task is worth, and whether beyond the assignment's maximum.
    #[serde(default = "crate::manifest::one_point")]
    pub points: f64,
    #[serde(default)]
    pub extra_credit: bool,
    /// Whether a share of the points is earned when only some views pass.
    #[serde(default = "crate::manifest::yes")]
    pub partial_credit: bool,
    /// Every view of the task's isolated render matches the reference.
    pub passed: bool,
    /// Share of the task's views that pass (in every output they are judged in), 0 to 1.
    pub score: f64,
    pub views: Vec<ViewReport>,
    /// Why the task could not be graded (unreadable file, compile error), if so.
    pub error: Option<String>,
    /// Shader diagnostics, `path:line:col: error: message`.
    pub diagnostics: Vec<String>,
    /// What the failing renders say about the mistake, when they say something.
    pub diagnosis: Option<Diagnosis>,
    /// The task's functions as the student wrote them, when the files have them.
    #[serde(default)]
    pub code: Option<TaskCode>,
    /// The compiler's errors in the student's files for the task's lab, each in its function.
    #[serde(default)]
    pub compile_errors: Vec<CompileError>,
}

/// A task's functions as the student wrote them, kept in the report so that the class's
/// code can be compared after grading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskCode {
    /// Each of the task's functions as written, in the manifest's order.
    pub functions: Vec<String>,
    /// Whether they have the reference's normal form: the answer the lab leads to, which many
    /// students write and which says nothing about copying.
    pub as_reference: bool,
}

/// One error the compiler gives for the student's files, with the function it lies in.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CompileError {
    /// The file's name in the lab folder.
    pub file: String,
    pub line: u32,
    pub message: String,
    /// The function whose text holds the error, if one does.
    pub function: Option<String>,
    /// The task whose functions include `function`.
    pub task: Option<String>,
}

/// What a failing task's renders tell about the mistake.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Diagnosis {
    /// Exactly one known mistake gives the student's renders in every view, and the renders
    /// are not ones that many mistakes give: its hint names the cause.
    Cause { hint: String },
    /// The renders do not single out one cause: what they show, and the known mistakes that
    /// give them (perhaps none, perhaps several).
    Observation { observation: String, candidates: Vec<String> },
}

impl Diagnosis {
    /// As a student reads it, a line each.
    pub fn lines(&self) -> Vec<String> {
        match self {
            Diagnosis::Cause { hint } => vec![format!("hint: {hint}")],
            Diagnosis::Observation { observation, candidates } => {
                let mut lines = vec![format!("what the pictures show: {observation}")];
                if !candidates.is_empty() {
                    lines.push("known mistakes that give these pictures:".into());
                    lines.extend(candidates.iter().map(|c| format!("  - {c}")));
                }
                lines
            }
        }
    }
}

/// What became of a task, in the three words every report (terminal, CSV, HTML, the
/// workbench's task list) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every view matches the reference within the task's tolerance.
    Pass,
    /// The task's code ran and some view is outside the tolerance.
    Fail,
    /// The task could not be judged: a file could not be read or its functions do not compile
    /// (compile errors elsewhere in the lab leave the task judged on its own functions).
    Error,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Error => "error",
        }
    }
}

impl TaskReport {
    /// The report of `task` before anything is judged: failed, with no views.
    pub fn new(task: &crate::manifest::Task) -> Self {
        Self {
            id: task.id.clone(),
            title: task.title.clone(),
            points: task.points,
            extra_credit: task.extra_credit,
            partial_credit: task.partial_credit,
            passed: false,
            score: 0.0,
            views: Vec::new(),
            error: None,
            diagnostics: Vec::new(),
            diagnosis: None,
            code: None,
            compile_errors: Vec::new(),
        }
    }

    /// Sets the score and the verdict from the views: the share of views that pass, and
    /// whether all do.
    pub fn tally(&mut self) {
        let (passed, views) = self.views_passing(None);
        self.score = passed as f64 / views.max(1) as f64;
        self.passed = passed == views;
    }

    /// The points earned: the task's points times the share of its views that pass, or all or
    /// nothing without partial credit.
    pub fn earned(&self) -> f64 {
        if self.partial_credit { self.points * self.score } else { self.points * f64::from(u8::from(self.passed)) }
    }

    /// Views that pass in every output they are judged in, and views, of the public or the
    /// hidden ones (`Some(hidden)`) or of all (`None`).
    pub fn views_passing(&self, hidden: Option<bool>) -> (usize, usize) {
        let mut views: Vec<(&str, bool, bool)> = Vec::new();
        for v in self.views.iter().filter(|v| hidden.is_none_or(|h| v.hidden == h)) {
            match views.iter_mut().find(|(name, h, _)| *name == v.view && *h == v.hidden) {
                Some((_, _, passed)) => *passed &= v.isolated.passed,
                None => views.push((&v.view, v.hidden, v.isolated.passed)),
            }
        }
        (views.iter().filter(|(.., passed)| *passed).count(), views.len())
    }

    pub fn verdict(&self) -> Verdict {
        if self.passed {
            Verdict::Pass
        } else if self.error.is_some() {
            Verdict::Error
        } else {
            Verdict::Fail
        }
    }

    /// The diagnosis as lines, none when there is none.
    pub fn hint_lines(&self) -> Vec<String> {
        self.diagnosis.as_ref().map(Diagnosis::lines).unwrap_or_default()
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ViewReport {
    pub view: String,
    pub hidden: bool,
    pub output: String,
    /// The task's functions alone in the reference: the verdict.
    #[serde(flatten)]
    pub isolated: Scores,
    /// All of the student's code together, when it compiles.
    pub combined: Option<Scores>,
    pub student_ms: f64,
    pub reference_ms: f64,
    /// Where the difference is, for a failing view.
    pub feedback: Option<String>,
    /// Written with `--out`: paths of the student, reference and difference images.
    pub images: Option<[String; 3]>,
}

impl Report {
    /// Raised when a field changes meaning or goes away; added fields keep it.
    pub const SCHEMA_VERSION: u32 = 1;

    pub fn all_passed(&self) -> bool {
        self.tasks.iter().all(|t| t.passed)
    }

    /// The terminal table, then failures explained.
    pub fn table(&self) -> String {
        let mut out = String::new();
        writeln!(out, "{}  ({})", self.submission, self.adapter).unwrap();
        writeln!(out, "{:<14} {:<6} {:>6} {:>24}  title", "task", "result", "score", "worst view").unwrap();
        for t in &self.tasks {
            // The view furthest from passing: the largest share of differing pixels.
            let worst =
                t.views.iter().max_by(|a, b| a.isolated.differing_fraction.total_cmp(&b.isolated.differing_fraction));
            let figure = worst.map_or(String::from("-"), |v| {
                format!("{:.2}% differ ({})", v.isolated.differing_fraction * 100.0, v.output)
            });
            let result = match t.verdict() {
                Verdict::Fail => "FAIL",
                v => v.as_str(),
            };
            writeln!(out, "{:<14} {:<6} {:>6.2} {:>24}  {}", t.id, result, t.score, figure, t.title).unwrap();
        }
        for t in self.tasks.iter().filter(|t| !t.passed) {
            writeln!(out, "\n{} — {}", t.id, t.title).unwrap();
            if let Some(e) = &t.error {
                writeln!(out, "  {e}").unwrap();
            }
            for d in &t.diagnostics {
                writeln!(out, "  {d}").unwrap();
            }
            for v in t.views.iter().filter(|v| !v.isolated.passed) {
                let which = if v.hidden { "hidden view" } else { "view" };
                let feedback = v.feedback.as_deref().unwrap_or("differs from the reference");
                writeln!(out, "  {which} `{}` ({}): {feedback}", v.view, v.output).unwrap();
            }
            for line in t.hint_lines() {
                writeln!(out, "  {line}").unwrap();
            }
        }
        // What the compiler refuses in the files, where it did not stop a task that passed.
        let mut refused: Vec<&String> = self.tasks.iter().filter(|t| t.passed).flat_map(|t| &t.diagnostics).collect();
        refused.sort();
        refused.dedup();
        if !refused.is_empty() {
            writeln!(
                out,
                "\nthe files do not compile as they are (the tasks above were judged without what is refused):"
            )
            .unwrap();
            for d in refused {
                writeln!(out, "  {d}").unwrap();
            }
        }
        let passed = self.tasks.iter().filter(|t| t.passed).count();
        writeln!(out, "\n{passed} of {} tasks passed", self.tasks.len()).unwrap();
        out
    }
}

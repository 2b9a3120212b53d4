//! What grading produces: per task a verdict, a score, per-view figures, feedback and hints;
//! as a table for the terminal and as JSON for tools.

use crate::metric::Scores;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Report {
    pub submission: String,
    pub adapter: String,
    pub tasks: Vec<TaskReport>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TaskReport {
    pub id: String,
    pub title: String,
    /// Every view of the task's isolated render matches the reference.
    pub passed: bool,
    /// Share of the task's comparisons that pass, 0 to 1.
    pub score: f64,
    pub views: Vec<ViewReport>,
    /// Why the task could not be graded (unreadable file, compile error), if so.
    pub error: Option<String>,
    /// Shader diagnostics, `path:line:col: error: message`.
    pub diagnostics: Vec<String>,
    /// Known mistakes the student's renders match.
    pub hints: Vec<String>,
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
    pub fn all_passed(&self) -> bool {
        self.tasks.iter().all(|t| t.passed)
    }

    /// The terminal table, then failures explained.
    pub fn table(&self) -> String {
        let mut out = String::new();
        writeln!(out, "{}  ({})", self.submission, self.adapter).unwrap();
        writeln!(
            out,
            "{:<14} {:<6} {:>6} {:>10} {:>10} {:>10}  title",
            "task", "result", "score", "FLIP mean", "FLIP p95", "differing"
        )
        .unwrap();
        for t in &self.tasks {
            let worst = t.views.iter().max_by(|a, b| a.isolated.flip_mean.total_cmp(&b.isolated.flip_mean));
            let (mean, p95, diff) = worst.map_or((String::from("-"), String::from("-"), String::from("-")), |v| {
                (
                    format!("{:.4}", v.isolated.flip_mean),
                    format!("{:.3}", v.isolated.flip_p95),
                    format!("{:.2}%", v.isolated.differing_fraction * 100.0),
                )
            });
            let result = if t.passed {
                "pass"
            } else if t.error.is_some() {
                "error"
            } else {
                "FAIL"
            };
            writeln!(
                out,
                "{:<14} {:<6} {:>6.2} {:>10} {:>10} {:>10}  {}",
                t.id, result, t.score, mean, p95, diff, t.title
            )
            .unwrap();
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
            for h in &t.hints {
                writeln!(out, "  hint: {h}").unwrap();
            }
        }
        let passed = self.tasks.iter().filter(|t| t.passed).count();
        writeln!(out, "\n{passed} of {} tasks passed", self.tasks.len()).unwrap();
        out
    }
}

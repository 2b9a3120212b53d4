//! The session's state as plain data, for what reads the workbench from outside its window: a
//! script driving the page (the browser test reads it as JSON), a test of either app. It is
//! derived from the [`Session`] alone, so it says what the student sees in both apps.

use crate::session::{Check, Session, ShaderStatus, TaskStatus};
use serde::Serialize;

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// The open lab's name.
    pub lab: String,
    /// The open task's id.
    pub task: String,
    /// The student's compile errors, while their code does not compile.
    pub diagnostics: Vec<Mark>,
    /// The open lab's live verdicts ("pass", "fail", "error"), by task id, in the lab's order:
    /// each task on its public views, judged after every compile. A task being judged, or
    /// too slow to judge, has none.
    pub reports: Vec<(String, String)>,
    /// The live verdicts are being judged, or Check is under way.
    pub checking: bool,
    /// Check of the open task (its verdict, then its hint) is under way.
    pub diagnosing: bool,
    /// The hint lines of Check's report of the open task, once it has come.
    pub hints: Vec<String>,
    /// The pixel inspector's summary, once it has read the pinned pixel (empty while it reads).
    pub inspection: Option<String>,
    /// The open lab's parameters and the values both pictures are drawn with, by name.
    pub parameters: Vec<(String, f64)>,
    /// The names of the open lab's saved views.
    pub saved_views: Vec<String>,
    /// While measuring, the last measurement that came, or why there is none.
    pub measurement: Option<MeasuredSummary>,
}

/// A measurement as [`Summary::measurement`] gives it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeasuredSummary {
    /// The frame it is of, and whether that is the picture on screen.
    pub frame: u64,
    pub current: bool,
    /// Yours and the reference's RMSE against the truth, or why the pictures were not measured.
    pub rmse: Result<[f64; 2], String>,
    /// Yours and the reference's frame time in milliseconds, where they were timed.
    pub frame_ms: Option<[f64; 2]>,
}

/// A compile error at its line of the student's file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mark {
    pub path: String,
    pub line: u32,
    pub message: String,
}

impl Session {
    pub fn summary(&self) -> Summary {
        let diagnostics = match self.shaders() {
            ShaderStatus::Broken(diagnostics) => diagnostics
                .iter()
                .map(|d| Mark { path: d.path.display().to_string(), line: d.line, message: d.message.clone() })
                .collect(),
            _ => Vec::new(),
        };
        let live: Vec<_> = self
            .tasks()
            .iter()
            .filter(|t| t.lab() == self.lab())
            .map(|t| (t.task.id.clone(), self.live(&t.task.id)))
            .collect();
        let reports = live
            .iter()
            .filter_map(|(id, status)| {
                let verdict = match status.as_ref()? {
                    TaskStatus::Passing => "pass",
                    TaskStatus::Failing => "fail",
                    TaskStatus::CompileError => "error",
                    TaskStatus::Checking | TaskStatus::TooSlow => return None,
                };
                Some((id.clone(), verdict.to_owned()))
            })
            .collect();
        let check_running = matches!(self.check(), Check::Running { .. });
        Summary {
            lab: self.lab().name().to_owned(),
            task: self.task().task.id.clone(),
            diagnostics,
            reports,
            checking: check_running || live.iter().any(|(_, s)| *s == Some(TaskStatus::Checking)),
            diagnosing: check_running,
            hints: match self.report() {
                Some(Ok(report)) => report.hint_lines(),
                _ => Vec::new(),
            },
            inspection: self.inspector().map(|i| match &i.comparison {
                Some(Ok(comparison)) => comparison.summary(),
                Some(Err(e)) => e.clone(),
                None => String::new(),
            }),
            parameters: (self.lab().parameters().iter())
                .filter_map(|&p| Some((p.name().to_owned(), self.parameter(p)?)))
                .collect(),
            saved_views: self.saved_views().map(|v| v.name.clone()).collect(),
            measurement: self.measurement().filter(|_| self.measuring()).map(|(frame, result, current)| {
                let rmse = result.as_ref().map(|m| m.rmse()).map_err(Clone::clone);
                MeasuredSummary { frame, current, rmse, frame_ms: result.as_ref().ok().and_then(|m| m.frame_ms) }
            }),
        }
    }
}

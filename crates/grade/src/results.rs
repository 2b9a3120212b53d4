//! A class's results as every report reads them: how each student's grading ended, and what
//! each task is worth. The batch writes them, merge reads them back from the shards, and the
//! Gradescope results and the class statistics are made from them.

use crate::manifest::LoadedTask;
use crate::report::Report;
use shadelab_render::Lab;
use std::path::Path;

/// How one student's grading ended.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Graded(Box<Report>),
    /// The child ran out of time and was killed.
    Timeout,
    /// The child failed without a report (crash, setup error): its last words.
    Failed(String),
}

/// One student's row, also kept as `<folder>/student.json` so that shards can be merged.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct StudentResult {
    pub name: String,
    pub folder: String,
    pub outcome: Outcome,
    pub seconds: f64,
}

/// What a task is worth and how many views decide it: known before grading, so that a
/// submission that timed out is scored against the same tests as one that finished.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scoring {
    pub id: String,
    pub title: String,
    /// Its number in the labs' order ("2.4"), which Gradescope sorts the tests by.
    #[serde(default)]
    pub number: String,
    /// Its lab's name, the tests' tag.
    #[serde(default)]
    pub lab: String,
    pub points: f64,
    pub extra_credit: bool,
    pub partial_credit: bool,
    pub public: usize,
    /// None when the hidden views are not graded (`--public`).
    pub hidden: usize,
}

impl Scoring {
    /// The scoring of `task`, numbered as its title says ("Task 2.4: ..."), else by its id.
    pub fn of(task: &LoadedTask, hidden: bool) -> Self {
        let t = &task.task;
        let titled = t.title.strip_prefix("Task ").and_then(|rest| rest.split_once(':')).map(|(n, _)| n.trim());
        let number = titled.filter(|n| numbered(n).is_some()).unwrap_or(&t.id).to_owned();
        Self {
            id: t.id.clone(),
            title: t.title.clone(),
            number,
            lab: task.lab().name().to_owned(),
            points: t.points,
            extra_credit: t.extra_credit,
            partial_credit: t.partial_credit,
            public: t.views.public.len(),
            hidden: if hidden { t.views.hidden.len() } else { 0 },
        }
    }

    /// The scorings of `tasks`, in the labs' order by number; a task whose title gives it no
    /// number (an extra task) is numbered after the last of its lab ("2.6" after "2.5").
    pub fn all(tasks: &[LoadedTask], hidden: bool) -> Vec<Self> {
        let mut all: Vec<Self> = tasks.iter().map(|t| Self::of(t, hidden)).collect();
        let unnumbered: Vec<usize> = (0..all.len()).filter(|&i| numbered(&all[i].number).is_none()).collect();
        for i in unnumbered {
            let last = all
                .iter()
                .filter(|s| s.lab == all[i].lab)
                .filter_map(|s| numbered(&s.number))
                .max()
                .unwrap_or((Lab::ALL.iter().position(|l| l.name() == all[i].lab).unwrap_or(0) as u32 + 1, 0));
            all[i].number = format!("{}.{}", last.0, last.1 + 1);
        }
        all.sort_by_key(|s| numbered(&s.number));
        all
    }

    /// The assignment's maximum: every task's points but the extra credit.
    pub fn maximum(tasks: &[Scoring]) -> f64 {
        tasks.iter().filter(|t| !t.extra_credit).map(|t| t.points).sum()
    }
}

/// The major and minor of a test number such as "2.4".
fn numbered(number: &str) -> Option<(u32, u32)> {
    let (major, minor) = number.split_once('.')?;
    Some((major.parse().ok()?, minor.parse().ok()?))
}

/// Where a picture of a student's report lies within the student's output folder: the grader
/// writes them to `<folder>/images/<task>/<file>`, so the last three parts of its path
/// (`images/<task>/<file>`), whichever folder the batch or its shards wrote them under.
pub fn picture_in_folder(path: &str) -> String {
    let file = Path::new(path);
    let relative = file.strip_prefix(file.ancestors().nth(3).unwrap_or(Path::new(""))).unwrap_or(file);
    relative.display().to_string()
}

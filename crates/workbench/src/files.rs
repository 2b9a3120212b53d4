//! The student's files of the open lab, held in memory by a workbench that edits them itself
//! (the page; natively they stay on disk, edited in the student's own editor, and a save is
//! the [`Event::FilesChanged`](crate::Event::FilesChanged)).
//!
//! An edit is compiled at once when the student had paused (the text had settled: a paste,
//! an undo, a digit changed) or when the pictures of the code before are on screen; a key that
//! comes while they are still being drawn waits until they are shown or the text has rested
//! for [`REST`], so that the keys of a run do not queue pipelines behind each other. Code that
//! compiles is drawn at once; a failure's errors are held until the text has settled for
//! [`SETTLE`], the student's pause, so that half-typed code does not flash errors at every
//! key.

use shadelab_grade::manifest::Task;
use shadelab_render::Lab;
use shadelab_render::shader::{Diagnostic, ShaderSet};
use std::path::Path;
use std::time::Duration;

/// How long the text must rest after a keystroke that came while the pictures of the code
/// before were still being drawn, before it is compiled anyway: a fast typist's gap between
/// keys (about 0.12 s; an average one's is about 0.24 s). Such a key is compiled as soon as
/// those pictures are shown, or after this rest where they take longer (SwiftShader's new
/// pipelines): a run of keys that make valid code (the digits of a number, a comment) builds
/// pipelines once per picture shown rather than at every key, and the key's own echo does
/// not wait behind them. Code typed half-way mostly fails to compile, which costs the check
/// alone (naga's, milliseconds) and draws nothing, so the key behind it is compiled at once:
/// the last key of a word is drawn as soon as the page can, as one change after a pause is.
pub const REST: Duration = Duration::from_millis(150);

/// How long the text must rest before a failed compile's errors are shown: the student has
/// paused (longer than nearly every gap between keys within a word), so the errors are of
/// what they meant to type, not of the word they are typing.
pub const SETTLE: Duration = Duration::from_millis(600);

/// An edit since the last keystroke, until the text settles.
#[derive(Clone, Copy, Debug)]
struct Typing {
    /// Time since the keystroke.
    since: Duration,
    /// When it is compiled at the latest: at once after a pause, or once the text has
    /// rested (sooner when the pictures before it are shown).
    due: Duration,
    /// It was told (compiled).
    told: bool,
}

/// One lab's files by name, which one is open, and whether an edit is resting.
#[derive(Clone, Debug)]
pub struct Files {
    lab: Lab,
    files: Vec<(String, String)>,
    open: usize,
    /// The task whose file was opened last: opening another task opens its file.
    followed: Option<String>,
    /// From the last keystroke until the text has settled.
    typing: Option<Typing>,
    /// A failed compile's errors, held until the text settles.
    held: Option<Vec<Diagnostic>>,
    /// A 1-based line of the open file to bring into view.
    scroll_to: Option<usize>,
}

impl Files {
    /// `lab`'s files as the student has them (in the order of [`Lab::files`]), the first open.
    pub fn new(lab: Lab, files: Vec<(String, String)>) -> Self {
        Self { lab, files, open: 0, followed: None, typing: None, held: None, scroll_to: None }
    }

    pub fn lab(&self) -> Lab {
        self.lab
    }

    /// Each file's name and text.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &str)> {
        self.files.iter().map(|(name, text)| (name.as_str(), text.as_str()))
    }

    /// The text of the file `name`, if the lab has it.
    pub fn text(&self, name: &str) -> Option<&str> {
        self.iter().find(|(n, _)| *n == name).map(|(_, text)| text)
    }

    /// The open file's index in [`Files::iter`].
    pub fn open(&self) -> usize {
        self.open
    }

    /// Opens the file at `index` (a tab clicked); an index past the files is ignored.
    pub fn open_at(&mut self, index: usize) {
        if index < self.files.len() {
            self.open = index;
        }
    }

    /// The open file's name and its text, for the editor to change; a change is
    /// [`Files::edited`].
    pub fn open_file(&mut self) -> (&str, &mut String) {
        let (name, text) = &mut self.files[self.open];
        (name, text)
    }

    /// The path the compiler's diagnostics name the open file by (`shaders/<lab>/<file>`).
    pub fn open_path(&self) -> std::path::PathBuf {
        Path::new("shaders").join(self.lab.name()).join(&self.files[self.open].0)
    }

    /// Opens `task`'s file when the task is not the one followed last, so that choosing a
    /// task shows its code while a tab chosen since stays open.
    pub fn follow(&mut self, task: &Task) {
        if self.followed.as_deref() == Some(task.id.as_str()) {
            return;
        }
        self.followed = Some(task.id.clone());
        if let Some(i) = self.files.iter().position(|(name, _)| *name == task.file) {
            self.open = i;
        }
    }

    /// The text was changed by a keystroke: it is compiled at once when the text had settled
    /// before it (the student paused) or the pictures before it are shown (see
    /// [`Files::rest`]), or else once it has rested. The pause is the settle, not the rest: the
    /// time between two keys is counted from frame to frame, and a frame busy with the first
    /// key's pipelines must not make each key behind it look rested. Errors held are of the
    /// text before it.
    pub fn edited(&mut self) {
        let due = if self.settled() { Duration::ZERO } else { REST };
        self.typing = Some(Typing { since: Duration::ZERO, due, told: false });
        self.held = None;
    }

    /// `passed` has passed, and the pictures drawn last are `shown` on screen or not: true
    /// once, when an edit is due (the session is then told the files changed): at once after
    /// a pause or while nothing is being drawn, or once the text has rested for [`REST`].
    pub fn rest(&mut self, passed: Duration, shown: bool) -> bool {
        let Some(typing) = &mut self.typing else { return false };
        typing.since += passed;
        let due = !typing.told && (shown || typing.since >= typing.due);
        typing.told |= due;
        if typing.since >= SETTLE {
            self.typing = None;
        }
        due
    }

    /// How long until the next moment of a resting edit (it is due, or it settles), for the
    /// driver to wake then (the word that the pictures are shown wakes it sooner).
    pub fn rests_in(&self) -> Option<Duration> {
        self.typing.map(|t| if t.told { SETTLE } else { t.due }.saturating_sub(t.since))
    }

    /// A compile's result of these files, as the session is to have it now: a failure is held
    /// while the text has not settled (see [`Files::settled_failure`]); a success is given at
    /// once, and drops the errors held.
    pub fn answer<T>(&mut self, result: Result<T, Vec<Diagnostic>>) -> Option<Result<T, Vec<Diagnostic>>> {
        match result {
            Err(diagnostics) if self.typing.is_some() => {
                self.held = Some(diagnostics);
                None
            }
            result => {
                self.held = None;
                Some(result)
            }
        }
    }

    /// The errors held, once the text has settled: the session's news of the failed compile.
    pub fn settled_failure(&mut self) -> Option<Vec<Diagnostic>> {
        if self.typing.is_some() { None } else { self.held.take() }
    }

    /// Whether the student has paused: no keystroke for [`SETTLE`].
    pub fn settled(&self) -> bool {
        self.typing.is_none()
    }

    /// Replaces the file `name` with `text` (an upload): false when the lab has no such file.
    pub fn replace(&mut self, name: &str, text: &str) -> bool {
        let Some((_, kept)) = self.files.iter_mut().find(|(n, _)| n == name) else { return false };
        text.clone_into(kept);
        true
    }

    /// Brings the 1-based `line` of the open file into view (a task function's link).
    pub fn scroll_to(&mut self, line: usize) {
        self.scroll_to = Some(line);
    }

    /// The line to bring into view this frame, once.
    pub fn take_scroll(&mut self) -> Option<usize> {
        self.scroll_to.take()
    }

    /// The files as a shader set, named as the handout's files are.
    pub fn shader_set(&self) -> Result<ShaderSet, Vec<Diagnostic>> {
        let root = Path::new("shaders");
        let folder = root.join(self.lab.name());
        let files = self.files.iter().map(|(name, text)| (folder.join(name), text.as_bytes().to_vec()));
        ShaderSet::from_bytes(root, self.lab.name(), files)
    }

    /// The files as the checks read them.
    pub fn student(&self) -> Result<ShaderSet, String> {
        self.shader_set().map_err(|d| format!("your files cannot be read: {}", Diagnostic::one_line(&d)))
    }

    /// What names the files as they are now: the lab and a hash of the names and texts, the
    /// same from one run to the next (a build's hasher has fixed keys), so a note kept under
    /// it recognises the same code after a reload.
    pub fn key(&self) -> String {
        use std::hash::{Hash, Hasher};
        let mut h = std::hash::DefaultHasher::new();
        self.files.hash(&mut h);
        format!("{}:{:016x}", self.lab.name(), h.finish())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pictures of the code before are still being drawn: an edit waits for the rest.
    const DRAWING: bool = false;
    /// They are on screen: nothing is being drawn.
    const SHOWN: bool = true;

    fn shadow() -> Files {
        let lab = Lab::from_name("shadow").unwrap();
        let files = lab.files().iter().map(|name| ((*name).to_owned(), format!("// {name}\n"))).collect();
        Files::new(lab, files)
    }

    #[test]
    fn an_edit_after_a_pause_is_told_at_once_and_keys_close_behind_it_once_they_rest() {
        let mut files = shadow();
        let ms = Duration::from_millis;
        let short = REST / 2;
        assert!(!files.rest(ms(1000), DRAWING), "nothing was edited");
        assert!(files.settled());
        files.edited();
        assert_eq!(files.rests_in(), Some(Duration::ZERO), "the text had settled: due at once");
        assert!(files.rest(Duration::ZERO, DRAWING));
        assert!(!files.rest(short, DRAWING), "told once");
        files.edited();
        assert!(!files.rest(Duration::ZERO, DRAWING), "a key close behind waits for the rest");
        assert_eq!(files.rests_in(), Some(REST));
        assert!(!files.rest(short, DRAWING));
        files.edited();
        assert!(!files.rest(short, DRAWING), "a keystroke starts the rest again");
        assert!(files.rest(REST - short, DRAWING));
        assert!(!files.settled(), "rested, not settled");
        assert_eq!(files.rests_in(), Some(SETTLE - REST), "the driver wakes when it settles");
        // A key after the rest but before the text settled waits for the rest again.
        assert!(!files.rest(short, DRAWING));
        files.edited();
        assert!(!files.rest(Duration::ZERO, DRAWING));
        assert!(files.rest(REST, DRAWING));
        assert!(!files.rest(ms(1000), DRAWING), "told once");
        assert!(files.settled());
        assert_eq!(files.rests_in(), None);
        // A long wait between frames still tells a key that came close behind another.
        files.edited();
        assert!(files.rest(Duration::ZERO, DRAWING));
        files.edited();
        assert!(files.rest(ms(5000), DRAWING));
        assert!(files.settled());
    }

    #[test]
    fn a_key_is_told_once_the_pictures_before_it_are_shown() {
        let mut files = shadow();
        files.edited();
        assert!(files.rest(Duration::ZERO, DRAWING), "after a pause");
        files.edited();
        assert!(!files.rest(REST / 2, DRAWING), "the first key's pictures are being drawn");
        assert!(files.rest(Duration::ZERO, SHOWN), "they are shown: told before the rest");
        assert!(!files.rest(Duration::ZERO, SHOWN), "told once");
        files.edited();
        assert!(files.rest(Duration::ZERO, SHOWN), "a key while nothing is drawn is told at once");
        assert!(!files.settled(), "told, not settled");
    }

    #[test]
    fn a_failure_is_held_until_the_text_settles_and_a_success_is_not() {
        let mut files = shadow();
        let error =
            || vec![Diagnostic::whole_file(Path::new("light.wgsl"), shadelab_render::shader::Stage::Load, "x".into())];
        files.edited();
        assert!(files.rest(REST, DRAWING));
        assert_eq!(files.answer::<()>(Err(error())), None, "held while the student may type on");
        assert_eq!(files.settled_failure(), None);
        assert!(!files.rest(SETTLE - REST, DRAWING));
        assert_eq!(files.settled_failure(), Some(error()), "given once the text settles");
        assert_eq!(files.settled_failure(), None, "once");

        // A keystroke drops the errors of the text before it; a success drops them too.
        files.edited();
        files.rest(REST, DRAWING);
        assert_eq!(files.answer::<()>(Err(error())), None);
        files.edited();
        files.rest(SETTLE, DRAWING);
        assert_eq!(files.settled_failure(), None, "of the text before the keystroke");
        files.edited();
        files.rest(REST, DRAWING);
        assert_eq!(files.answer::<()>(Err(error())), None);
        assert_eq!(files.answer(Ok(7)), Some(Ok(7)), "a success is given at once");
        files.rest(SETTLE, DRAWING);
        assert_eq!(files.settled_failure(), None);

        // Once settled (an upload, a lab opened), a failure is given at once.
        assert_eq!(files.answer::<()>(Err(error())), Some(Err(error())));
    }

    #[test]
    fn choosing_a_task_opens_its_file_and_a_tab_chosen_since_stays_open() {
        let mut files = shadow();
        let root = shadelab_render::workspace_root().join("tasks");
        let tasks = shadelab_grade::manifest::load_tasks(&root).expect("the repository's tasks load");
        let second = files.iter().nth(1).unwrap().0.to_owned();
        let on =
            |file: &str| tasks.iter().find(|t| t.lab() == files.lab() && t.task.file == file).map(|t| t.task.clone());
        let mut task = on(&second).expect("a shadow task in the lab's second file");
        files.follow(&task);
        assert_eq!(files.open(), 1);
        files.open_at(0);
        files.follow(&task);
        assert_eq!(files.open(), 0, "the same task again leaves the tab");
        task.id = "u".into();
        files.follow(&task);
        assert_eq!(files.open(), 1);
        files.open_at(99);
        assert_eq!(files.open(), 1, "no such tab");
    }

    #[test]
    fn the_key_follows_the_text_and_an_upload_replaces_a_file() {
        let mut files = shadow();
        let before = files.key();
        let name = files.iter().next().unwrap().0.to_owned();
        assert!(files.replace(&name, "// new\n"));
        assert_eq!(files.text(&name), Some("// new\n"));
        assert_ne!(files.key(), before);
        assert!(!files.replace("missing.wgsl", ""), "not a file of the lab");
        let set = files.shader_set().unwrap();
        assert_eq!(set.lab, "shadow");
        assert!(files.open_path().starts_with("shaders/shadow"));
    }
}

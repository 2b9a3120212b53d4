//! How the student's picture is set against the reference's: the compare modes the native
//! workbench and the page both offer, and which pictures each needs drawn.

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CompareMode {
    Student,
    Reference,
    #[default]
    SideBySide,
    /// The student's picture left of a draggable line, the reference's right of it.
    Wipe,
    /// FLIP heat map of the two.
    Difference,
}

/// Which of the two pictures a compare mode puts on screen: only those are drawn while the
/// camera moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    Student,
    Reference,
    Both,
}

impl CompareMode {
    pub const ALL: [CompareMode; 5] = [
        CompareMode::Student,
        CompareMode::Reference,
        CompareMode::SideBySide,
        CompareMode::Wipe,
        CompareMode::Difference,
    ];

    /// The pictures this mode puts on screen.
    pub fn shown(self) -> Shown {
        match self {
            CompareMode::Student => Shown::Student,
            CompareMode::Reference => Shown::Reference,
            CompareMode::SideBySide | CompareMode::Wipe | CompareMode::Difference => Shown::Both,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            CompareMode::Student => "Yours",
            CompareMode::Reference => "Reference",
            CompareMode::SideBySide => "Side by side",
            CompareMode::Wipe => "Wipe",
            CompareMode::Difference => "Difference",
        }
    }
}

impl Shown {
    /// Whether the student's picture is among them.
    pub fn student(self) -> bool {
        self != Shown::Reference
    }

    /// Whether the reference's picture is among them.
    pub fn reference(self) -> bool {
        self != Shown::Student
    }
}

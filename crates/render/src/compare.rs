//! How the student's picture is set against the reference's: the compare modes the native
//! workbench and the page both offer, and which pictures each needs drawn.

use crate::request::Crop;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CompareMode {
    Student,
    Reference,
    #[default]
    SideBySide,
    /// The student's picture left of a draggable line, the reference's right of it.
    Wipe,
    /// FLIP heat map of the two (the native workbench shows their colour difference while the
    /// camera moves, see [`Shown::Difference`]).
    Difference,
}

/// Which of the two pictures a compare mode puts on screen: only those are drawn while the
/// camera moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    Student,
    Reference,
    Both,
    /// Both pictures, on screen as their difference: while the camera moves, the cheap colour
    /// difference of each pair, since FLIP takes as long as a render; FLIP once it rests.
    Difference,
    /// The student's picture left of column `at` (the wipe's line, rounded up), the
    /// reference's right of it: of each, only that part is on screen.
    Split {
        at: u32,
    },
}

impl CompareMode {
    pub const ALL: [CompareMode; 5] = [
        CompareMode::Student,
        CompareMode::Reference,
        CompareMode::SideBySide,
        CompareMode::Wipe,
        CompareMode::Difference,
    ];

    /// The pictures this mode puts on screen, `width` pixels wide each, with the wipe's line
    /// at `wipe` (0 left, 1 right).
    pub fn shown(self, wipe: f32, width: u32) -> Shown {
        match self {
            CompareMode::Student => Shown::Student,
            CompareMode::Reference => Shown::Reference,
            CompareMode::SideBySide => Shown::Both,
            CompareMode::Difference => Shown::Difference,
            CompareMode::Wipe => Shown::Split { at: ((wipe.clamp(0.0, 1.0) * width as f32).ceil() as u32).min(width) },
        }
    }

    /// How many pictures the mode sets side by side across the viewport.
    pub fn pictures_across(self) -> u32 {
        if self == CompareMode::SideBySide { 2 } else { 1 }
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

    /// The part of each `width` x `height` picture that is on screen, the student's first:
    /// `None` for a picture not shown, the whole picture unless split. The reference's part
    /// of a split starts at the even column at or before the line (a [`Crop`] starts at even
    /// pixels), so the two parts meet without a gap.
    pub fn parts(self, width: u32, height: u32) -> [Option<Crop>; 2] {
        let whole = Crop { x: 0, y: 0, width, height };
        match self {
            Shown::Student => [Some(whole), None],
            Shown::Reference => [None, Some(whole)],
            Shown::Both | Shown::Difference => [Some(whole), Some(whole)],
            Shown::Split { at } => {
                let at = at.min(width);
                let from = at.saturating_sub(1) & !1;
                [
                    (at > 0).then_some(Crop { width: at, ..whole }),
                    (from < width).then_some(Crop { x: from, width: width - from, ..whole }),
                ]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wipes_parts_cover_its_columns_each_side_of_the_line() {
        let (width, height) = (101, 40);
        for step in 0..=200 {
            let wipe = step as f32 / 200.0;
            let line = wipe * width as f32;
            let [student, reference] = CompareMode::Wipe.shown(wipe, width).parts(width, height);
            // The student's part holds every column the line leaves of it on screen, the
            // reference's every column right of the line, each from an even column.
            let shows = |part: Option<Crop>, column: u32| part.is_some_and(|c| (c.x..c.x + c.width).contains(&column));
            for column in 0..width {
                let (left, right) = (column as f32, column as f32 + 1.0);
                if left < line {
                    assert!(shows(student, column), "wipe {wipe}: the student's column {column}");
                }
                if right > line {
                    assert!(shows(reference, column), "wipe {wipe}: the reference's column {column}");
                }
            }
            for part in [student, reference].into_iter().flatten() {
                assert!(part.fits(width, height), "wipe {wipe}: {part:?}");
            }
        }
        let whole = Crop { x: 0, y: 0, width, height };
        assert_eq!(CompareMode::SideBySide.shown(0.3, width).parts(width, height), [Some(whole), Some(whole)]);
        assert_eq!(CompareMode::Student.shown(0.3, width).parts(width, height), [Some(whole), None]);
    }
}

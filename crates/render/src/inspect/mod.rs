//! The pixel inspector's values: what each lab's inspector writes at a pixel
//! ([`Renderer::inspect`](crate::Renderer::inspect)), and how the student's values are compared
//! with the reference's, each in its own unit, to name the first that differs in task order.

use crate::labs::Lab;
use std::fmt::Write as _;

pub mod value;

pub use value::{DIRECTION_DEGREES, Quantity, Value};

use value::alike;

/// What the inspector read at one pixel with one side's shaders.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    pub lab: Lab,
    pub pixel: [u32; 2],
    /// One entry per [`Value`] of the lab; `None` where no surface covers the pixel.
    pub values: Option<Vec<[f32; 4]>>,
}

/// One value of both sides.
#[derive(Clone, Debug)]
pub struct Row {
    pub value: &'static Value,
    pub student: [f32; 4],
    pub reference: [f32; 4],
    pub differs: bool,
}

impl Row {
    /// The value of one side as text, its components separated by commas.
    pub fn show(&self, v: [f32; 4]) -> String {
        let n = self.value.components.len();
        v[..n].iter().map(|&c| self.value.quantity.format(c)).collect::<Vec<_>>().join(", ")
    }

    /// What differs, component by component, with the relation a common mistake leaves
    /// between the two where exactly one holds: "v is flipped (1 - the reference's)".
    pub fn explain(&self) -> String {
        let q = self.value.quantity;
        let n = self.value.components.len();
        let names = self.value.components;
        if q == Quantity::Clip && (self.student[3] > 0.0) != (self.reference[3] > 0.0) {
            return "w has the other sign: the point is behind the light in one of them".into();
        }
        if q == Quantity::Direction && n > 1 {
            let dot: f32 = (0..n).map(|i| self.student[i] * self.reference[i]).sum();
            let length = |v: [f32; 4]| v[..n].iter().map(|c| c * c).sum::<f32>().sqrt();
            let cos = (dot / (length(self.student) * length(self.reference))).clamp(-1.0, 1.0);
            if cos.is_nan() {
                return "one of them has no direction (zero length or not a number)".into();
            }
            let angle = cos.acos().to_degrees();
            if angle > 179.9 {
                return "it points the opposite way".into();
            }
            return format!("{angle:.1}° apart");
        }
        let (s, r) = (q.compared(self.student, n), q.compared(self.reference, n));
        let differing = q.components_differing(self.student, self.reference, n);
        let mut parts = Vec::new();
        for &i in &differing {
            let tolerance = q.component_tolerance(r[i]);
            let swapped =
                differing.iter().find(|&&j| j != i && alike(s[i], r[j], tolerance) && alike(s[j], r[i], tolerance));
            let relations = [
                (
                    q == Quantity::Coords && alike(s[i], 1.0 - r[i], tolerance),
                    "is flipped (1 - the reference's)".to_owned(),
                ),
                (r[i].abs() > tolerance && alike(s[i], -r[i], tolerance), "has the other sign".to_owned()),
                (swapped.is_some(), format!("is the reference's {}", swapped.map_or("", |&j| names[j]))),
            ];
            let holding: Vec<&String> = relations.iter().filter(|(holds, _)| *holds).map(|(_, text)| text).collect();
            let name = if q == Quantity::Clip { format!("{}/w", names[i]) } else { names[i].to_owned() };
            match holding.as_slice() {
                [only] => parts.push(format!("{name} {only}")),
                _ => parts.push(format!("{name} differs ({} against {})", q.format(s[i]), q.format(r[i]))),
            }
        }
        if parts.is_empty() { "differs".into() } else { parts.join(", ") }
    }
}

/// Both sides' values at one pixel, row by row in task order.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub pixel: [u32; 2],
    /// Empty where neither side has a surface at the pixel.
    pub rows: Vec<Row>,
    /// Whether only one side has a surface there (a vertex stage that moved it).
    pub coverage_differs: bool,
}

impl Comparison {
    pub fn new(student: &Reading, reference: &Reading) -> Self {
        let values = reference.lab.inspector_values();
        let rows = match (&student.values, &reference.values) {
            (Some(s), Some(r)) => values
                .iter()
                .zip(s.iter().zip(r))
                .map(|(value, (&s, &r))| Row {
                    value,
                    student: s,
                    reference: r,
                    differs: value.quantity.differs(s, r, value.components.len()),
                })
                .collect(),
            _ => Vec::new(),
        };
        Self { pixel: reference.pixel, rows, coverage_differs: student.values.is_some() != reference.values.is_some() }
    }

    /// The first row that differs, in task order.
    pub fn first_difference(&self) -> Option<&Row> {
        self.rows.iter().find(|r| r.differs)
    }

    /// One sentence for the panel: the first difference and what it is, or that all agree.
    pub fn summary(&self) -> String {
        let mut text = String::new();
        if self.coverage_differs {
            let _ = write!(text, "Only one side draws a surface at this pixel: the vertex stage places it elsewhere.");
            return text;
        }
        if self.rows.is_empty() {
            return "No surface at this pixel (the background).".into();
        }
        match self.first_difference() {
            None => text.push_str("Every value agrees with the reference's here."),
            Some(row) => {
                let task = row.value.task.map(|t| format!(" ({t})")).unwrap_or_default();
                let _ = write!(text, "The first value that differs: your {}{task}: {}.", row.value.name, row.explain());
            }
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(values: Vec<[f32; 4]>) -> Reading {
        Reading { lab: Lab::from_name("shadow").unwrap(), pixel: [3, 4], values: Some(values) }
    }

    /// The shadow lab's values with `change` applied to the student's copy.
    fn compare(change: impl Fn(&mut Vec<[f32; 4]>)) -> Comparison {
        let n = Lab::from_name("shadow").unwrap().inspector_values().len();
        let reference: Vec<[f32; 4]> = (0..n).map(|i| [0.25 + i as f32, 0.5, 0.125, 1.0]).collect();
        let mut student = reference.clone();
        change(&mut student);
        Comparison::new(&reading(student), &reading(reference))
    }

    #[test]
    fn the_first_difference_is_named_with_what_relates_the_two() {
        assert_eq!(compare(|_| {}).summary(), "Every value agrees with the reference's here.");
        // Coordinates (u, v, depth) with v flipped: named as such, and before what follows.
        let flipped = compare(|v| {
            v[5][1] = 1.0 - v[5][1] + 0.25;
            v[9][0] = 0.0;
        });
        assert_eq!(flipped.first_difference().unwrap().value.task, Some("shadow-2.3"));
        assert!(flipped.summary().contains("v differs"), "{}", flipped.summary());
        let flipped = compare(|v| v[5][0] = 1.0 - v[5][0]);
        assert!(flipped.summary().contains("u is flipped"), "{}", flipped.summary());
        // Clip coordinates that project to the same point agree; the other sign of w does not.
        assert!(compare(|v| v[3] = v[3].map(|c| c * 2.0)).first_difference().is_none());
        let behind = compare(|v| v[3] = v[3].map(|c| -c));
        assert!(behind.summary().contains("w has the other sign"), "{}", behind.summary());
        // Within a tolerance in the value's unit: 1e-4 for coordinates.
        assert!(compare(|v| v[5][0] += 5e-5).first_difference().is_none());
        assert!(compare(|v| v[5][0] += 5e-4).first_difference().is_some());
        // A NaN differs from a number.
        assert!(compare(|v| v[9][0] = f32::NAN).summary().contains("NaN"));
    }

    #[test]
    fn directions_are_compared_by_angle() {
        let q = Quantity::Direction;
        assert!(!q.differs([1.0, 0.0, 0.0, 0.0], [3.0, 0.0, 0.0, 0.0], 3), "the length does not count");
        assert!(q.differs([1.0, 0.01, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], 3), "0.57° apart");
        assert!(q.differs([0.0; 4], [1.0, 0.0, 0.0, 0.0], 3), "no direction");
        assert!(!Quantity::UnitVector.differs([1.0, 0.0, 0.0, 0.0], [1.0005, 0.0, 0.0, 0.0], 3));
        assert!(Quantity::UnitVector.differs([2.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], 3), "the length counts");
    }

    /// Each lab's inspector file writes every value its list names, once, and no other.
    #[test]
    fn every_inspector_writes_the_values_its_lab_lists() {
        for lab in Lab::ALL {
            let Some(inspector) = &lab.spec().inspector else { continue };
            let crate::shader::Source::Framework { text, .. } = inspector.source else {
                panic!("{lab}: the inspector is the renderer's own file")
            };
            assert!(inspector.values.len() <= crate::passes::uniforms::MAX_PROBE_VALUES, "{lab}: too many values");
            for i in 0..crate::passes::uniforms::MAX_PROBE_VALUES {
                let writes = text.matches(&format!("probe.values[{i}] =")).count();
                let expected = usize::from(i < inspector.values.len());
                assert_eq!(writes, expected, "{lab}: probe.values[{i}] is written {writes} times");
            }
            assert!(inspector.values.iter().all(|v| (1..=4).contains(&v.components.len())));
        }
    }
}

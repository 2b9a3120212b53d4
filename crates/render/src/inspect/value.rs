//! What a lab's inspector shows, value by value, and how two values of one kind are compared:
//! below the lab descriptions, which list their values.

/// One value a lab's inspector shows, in the order its `fs_inspect` writes them (the lab's
/// task order).
#[derive(Debug)]
pub struct Value {
    pub name: &'static str,
    /// The task whose code computes it (`"shadow-2.3"`), or `None` for the lab's own code.
    pub task: Option<&'static str>,
    pub quantity: Quantity,
    /// The names of its components, as many as it has (at most four).
    pub components: &'static [&'static str],
}

/// What a value is, which says how two of them are compared and shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A point in scene units (eye or light space).
    Position,
    /// Homogeneous clip coordinates: the same when they project to the same point.
    Clip,
    /// A direction: compared by angle, whatever its length.
    Direction,
    /// A vector the task makes unit length (a column of an orthonormal frame): compared
    /// component by component, so a length that is off shows too.
    UnitVector,
    /// Texture coordinates or a depth in [0, 1].
    Coords,
    /// A depth as a depth map stores it.
    Depth,
    /// Whole numbers: a texel, a cube face.
    Index,
    /// A shadow coefficient or compare result, 0 (shadowed) to 1 (lit).
    Coefficient,
    /// Linear RGB.
    Colour,
    /// A mip level, fractional.
    Level,
    /// A setting of the lab (the bias, whether an object reflects).
    Setting,
}

/// How far apart two directions may be.
pub const DIRECTION_DEGREES: f32 = 0.1;

impl Quantity {
    /// The tolerance, in the quantity's unit, as the inspector's panel states it.
    pub fn tolerance(self) -> &'static str {
        match self {
            Quantity::Position => "1e-3 units + 1e-4 of the distance",
            Quantity::Clip => "1e-4 after dividing by w",
            Quantity::Direction => "0.1°",
            Quantity::UnitVector => "1e-3 per component",
            Quantity::Coords => "1e-4",
            Quantity::Depth => "1e-5",
            Quantity::Index => "exact",
            Quantity::Coefficient => "1e-3",
            Quantity::Colour => "2/255",
            Quantity::Level => "0.25 levels",
            Quantity::Setting => "1e-6",
        }
    }

    /// What is compared component by component: the values themselves, normalised for a
    /// direction, divided by w for clip coordinates.
    pub(crate) fn compared(self, v: [f32; 4], n: usize) -> Vec<f32> {
        match self {
            Quantity::Direction => {
                let length = v[..n].iter().map(|c| c * c).sum::<f32>().sqrt();
                v[..n].iter().map(|c| c / length).collect()
            }
            Quantity::Clip => v[..3].iter().map(|c| c / v[3]).collect(),
            _ => v[..n].to_vec(),
        }
    }

    pub(crate) fn component_tolerance(self, reference: f32) -> f32 {
        match self {
            Quantity::Position => 1e-3 + 1e-4 * reference.abs(),
            Quantity::Clip | Quantity::Coords => 1e-4,
            Quantity::UnitVector => 1e-3,
            Quantity::Direction => DIRECTION_DEGREES.to_radians().sin(),
            Quantity::Depth => 1e-5,
            Quantity::Index => 0.5,
            Quantity::Coefficient => 1e-3,
            Quantity::Colour => 2.0 / 255.0,
            Quantity::Level => 0.25,
            Quantity::Setting => 1e-6 * reference.abs().max(1.0),
        }
    }

    /// Whether `student` differs from `reference`, each of `n` components.
    pub fn differs(self, student: [f32; 4], reference: [f32; 4], n: usize) -> bool {
        if self == Quantity::Direction {
            let dot: f32 = (0..n).map(|i| student[i] * reference[i]).sum();
            let length = |v: [f32; 4]| v[..n].iter().map(|c| c * c).sum::<f32>().sqrt();
            let cos = dot / (length(student) * length(reference));
            // Two zero vectors are alike; a zero against a direction is not.
            if length(student) == 0.0 || length(reference) == 0.0 {
                return length(student) != length(reference);
            }
            return cos.is_nan() || cos < DIRECTION_DEGREES.to_radians().cos();
        }
        if self == Quantity::Clip && (student[3] > 0.0) != (reference[3] > 0.0) {
            return true;
        }
        !self.components_differing(student, reference, n).is_empty()
    }

    /// The components that differ, compared as [`Quantity::compared`] says.
    pub(crate) fn components_differing(self, student: [f32; 4], reference: [f32; 4], n: usize) -> Vec<usize> {
        let (s, r) = (self.compared(student, n), self.compared(reference, n));
        (0..s.len()).filter(|&i| !alike(s[i], r[i], self.component_tolerance(r[i]))).collect()
    }

    pub(crate) fn format(self, v: f32) -> String {
        if !v.is_finite() {
            return format!("{v}");
        }
        match self {
            Quantity::Index => format!("{v:.0}"),
            Quantity::Depth | Quantity::Coords => format!("{v:.5}"),
            Quantity::Clip | Quantity::Direction | Quantity::UnitVector | Quantity::Setting => format!("{v:.4}"),
            Quantity::Position | Quantity::Coefficient | Quantity::Colour => format!("{v:.3}"),
            Quantity::Level => format!("{v:.2}"),
        }
    }
}

/// Equal within `tolerance`; NaN is like NaN only.
pub(crate) fn alike(a: f32, b: f32, tolerance: f32) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= tolerance
}

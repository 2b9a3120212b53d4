//! Enough of WGSL's types to rewrite code without breaking it: which operands commute (not
//! matrices), which terms can be dropped (those of the expression's own type), which
//! components a vector has.

use shadelab_wgsl::{BinOp, Declarations, Expr, Function, Stmt, UnOp};
use std::collections::HashMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    F32,
    I32,
    U32,
    Bool,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Ty {
    Scalar(Scalar),
    Vector(u8, Scalar),
    /// columns, rows
    Matrix(u8, u8),
    Named(String),
    Unknown,
}

impl Ty {
    /// Parses a type as written.
    pub fn parse(text: &str) -> Ty {
        let scalar = |s: &str| match s {
            "f32" | "f16" => Some(Scalar::F32),
            "i32" => Some(Scalar::I32),
            "u32" => Some(Scalar::U32),
            "bool" => Some(Scalar::Bool),
            _ => None,
        };
        if let Some(s) = scalar(text) {
            return Ty::Scalar(s);
        }
        if let Some(rest) = text.strip_prefix("vec")
            && let Some(n) = rest.chars().next().and_then(|c| c.to_digit(10))
        {
            let inner = rest[1..].trim_start_matches('<').trim_end_matches('>');
            let s = scalar(inner).unwrap_or(match rest.chars().nth(1) {
                Some('i') => Scalar::I32,
                Some('u') => Scalar::U32,
                _ => Scalar::F32,
            });
            return Ty::Vector(n as u8, s);
        }
        if let Some(rest) = text.strip_prefix("mat") {
            let digits: Vec<u8> = rest.chars().filter_map(|c| c.to_digit(10)).map(|d| d as u8).collect();
            if digits.len() >= 2 {
                return Ty::Matrix(digits[0], digits[1]);
            }
        }
        Ty::Named(text.to_owned())
    }

    pub fn is_float(&self) -> bool {
        matches!(self, Ty::Scalar(Scalar::F32) | Ty::Vector(_, Scalar::F32))
    }

    pub fn width(&self) -> Option<u8> {
        match self {
            Ty::Vector(n, _) => Some(*n),
            _ => None,
        }
    }

    /// The WGSL spelling, where there is one.
    pub fn spelled(&self) -> Option<String> {
        let s = |s: &Scalar| match s {
            Scalar::F32 => "f32",
            Scalar::I32 => "i32",
            Scalar::U32 => "u32",
            Scalar::Bool => "bool",
        };
        Some(match self {
            Ty::Scalar(x) => s(x).to_owned(),
            Ty::Vector(n, x) => format!("vec{n}<{}>", s(x)),
            Ty::Matrix(c, r) => format!("mat{c}x{r}<f32>"),
            Ty::Named(n) => n.clone(),
            Ty::Unknown => return None,
        })
    }
}

/// The types in scope in one function: its parameters and locals (in one flat map, which is
/// what the reference code needs), the module's globals, structs and functions.
#[derive(Clone, Debug)]
pub struct Env {
    names: HashMap<String, Ty>,
    structs: HashMap<String, Vec<(String, Ty)>>,
    functions: HashMap<String, Ty>,
}

impl Env {
    pub fn new(decls: &Declarations, f: &Function) -> Self {
        let mut env = Env {
            names: decls.globals.iter().map(|(n, t)| (n.clone(), Ty::parse(t))).collect(),
            structs: decls
                .structs
                .iter()
                .map(|(n, fields)| (n.clone(), fields.iter().map(|(f, t)| (f.clone(), Ty::parse(t))).collect()))
                .collect(),
            functions: decls
                .functions
                .iter()
                .map(|(n, _, ret)| (n.clone(), ret.as_deref().map_or(Ty::Unknown, Ty::parse)))
                .collect(),
        };
        for (name, ty) in &f.params {
            env.names.insert(name.clone(), Ty::parse(ty));
        }
        env.declare(&f.body);
        env
    }

    fn declare(&mut self, body: &[Stmt]) {
        for s in body {
            match s {
                Stmt::Decl { name, ty, value, .. } => {
                    let t = match (ty, value) {
                        (Some(t), _) => Ty::parse(t),
                        (None, Some(v)) => self.of(v),
                        (None, None) => Ty::Unknown,
                    };
                    self.names.insert(name.clone(), t);
                }
                Stmt::If { then, otherwise, .. } => {
                    self.declare(then);
                    if let Some(o) = otherwise {
                        self.declare(o);
                    }
                }
                Stmt::For { init, body, .. } => {
                    if let Some(i) = init {
                        self.declare(std::slice::from_ref(i));
                    }
                    self.declare(body);
                }
                Stmt::Loop(body) | Stmt::Block(body) | Stmt::While { body, .. } => self.declare(body),
                _ => {}
            }
        }
    }

    pub fn name(&self, name: &str) -> Ty {
        self.names.get(name).cloned().unwrap_or(Ty::Unknown)
    }

    /// Whether `name` is a local or parameter rather than a global or function.
    pub fn has(&self, name: &str) -> bool {
        self.names.contains_key(name)
    }

    /// The type of `e`, or [`Ty::Unknown`] where it is beyond this module.
    pub fn of(&self, e: &Expr) -> Ty {
        match e {
            Expr::Literal(l) => literal(l),
            Expr::Ident(n) => self.name(n),
            Expr::Call(callee, args) => self.call(callee, args),
            Expr::Member(base, m) => match self.of(base) {
                Ty::Vector(_, s) if m.len() == 1 => Ty::Scalar(s),
                Ty::Vector(_, s) => Ty::Vector(m.len() as u8, s),
                Ty::Named(n) => self
                    .structs
                    .get(&n)
                    .and_then(|fields| fields.iter().find(|(f, _)| f == m))
                    .map_or(Ty::Unknown, |(_, t)| t.clone()),
                _ => Ty::Unknown,
            },
            Expr::Index(base, _) => match self.of(base) {
                Ty::Matrix(_, r) => Ty::Vector(r, Scalar::F32),
                Ty::Vector(_, s) => Ty::Scalar(s),
                _ => Ty::Unknown,
            },
            Expr::Unary(UnOp::Not, _) => Ty::Scalar(Scalar::Bool),
            Expr::Unary(_, inner) => self.of(inner),
            Expr::Binary(op, l, r) => {
                let (a, b) = (self.of(l), self.of(r));
                if op.is_comparison() {
                    return match (a.width(), b.width()) {
                        (Some(n), _) | (_, Some(n)) => Ty::Vector(n, Scalar::Bool),
                        _ => Ty::Scalar(Scalar::Bool),
                    };
                }
                match op {
                    BinOp::And | BinOp::Or => Ty::Scalar(Scalar::Bool),
                    BinOp::Mul => match (a, b) {
                        (Ty::Matrix(_, r), Ty::Vector(..)) => Ty::Vector(r, Scalar::F32),
                        (Ty::Vector(..), Ty::Matrix(c, _)) => Ty::Vector(c, Scalar::F32),
                        (Ty::Matrix(_, r), Ty::Matrix(c, _)) => Ty::Matrix(c, r),
                        (m @ Ty::Matrix(..), _) | (_, m @ Ty::Matrix(..)) => m,
                        (a, b) => wider(a, b),
                    },
                    _ => wider(a, b),
                }
            }
        }
    }

    fn call(&self, callee: &str, args: &[Expr]) -> Ty {
        let arg = |k: usize| args.get(k).map_or(Ty::Unknown, |a| self.of(a));
        let base = callee.split('<').next().unwrap_or(callee);
        if base.starts_with("vec") || base.starts_with("mat") || ["f32", "i32", "u32", "bool"].contains(&base) {
            if callee.contains('<') || ["f32", "i32", "u32", "bool"].contains(&base) {
                return Ty::parse(callee);
            }
            // `vec3(...)`: the element type from the arguments.
            let element = args.iter().map(|a| self.of(a)).find_map(|t| match t {
                Ty::Scalar(s) | Ty::Vector(_, s) => Some(s),
                _ => None,
            });
            return match Ty::parse(callee) {
                Ty::Vector(n, _) => Ty::Vector(n, element.unwrap_or(Scalar::F32)),
                t => t,
            };
        }
        match base {
            "dot" | "length" | "distance" | "determinant" => Ty::Scalar(Scalar::F32),
            "cross" => Ty::Vector(3, Scalar::F32),
            "any" | "all" => Ty::Scalar(Scalar::Bool),
            "transpose" => match arg(0) {
                Ty::Matrix(c, r) => Ty::Matrix(r, c),
                t => t,
            },
            "step" => arg(1),
            "smoothstep" => arg(2),
            "select" => arg(0),
            "textureSampleCompare" | "textureSampleCompareLevel" => Ty::Scalar(Scalar::F32),
            "textureDimensions" => Ty::Vector(2, Scalar::U32),
            b if b.starts_with("texture") => Ty::Vector(4, Scalar::F32),
            "abs" | "normalize" | "floor" | "ceil" | "fract" | "round" | "trunc" | "sign" | "sqrt" | "inverseSqrt"
            | "exp" | "exp2" | "log" | "log2" | "sin" | "cos" | "tan" | "saturate" | "min" | "max" | "clamp"
            | "mix" | "pow" | "fma" | "reflect" | "refract" | "faceForward" | "dpdx" | "dpdy" | "fwidth" => arg(0),
            other => self.functions.get(other).cloned().unwrap_or(Ty::Unknown),
        }
    }
}

fn literal(l: &str) -> Ty {
    if l == "true" || l == "false" {
        Ty::Scalar(Scalar::Bool)
    } else if l.ends_with('u') {
        Ty::Scalar(Scalar::U32)
    } else if l.starts_with("0x") {
        Ty::Scalar(Scalar::I32)
    } else if l.contains('.') || l.contains('e') || l.contains('E') || l.ends_with('f') || l.ends_with('h') {
        Ty::Scalar(Scalar::F32)
    } else {
        Ty::Scalar(Scalar::I32)
    }
}

/// The type of an arithmetic result: the vector where one operand is a vector.
/// Integer literals are abstract in WGSL and take the float operand's type.
fn wider(a: Ty, b: Ty) -> Ty {
    match (&a, &b) {
        (Ty::Vector(..), _) => a,
        (_, Ty::Vector(..)) => b,
        (Ty::Unknown, _) | (Ty::Scalar(Scalar::I32), Ty::Scalar(Scalar::F32)) => b,
        _ => a,
    }
}

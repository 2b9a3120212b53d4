//! A normal form of a function: what is left of its code when everything a light edit changes
//! without changing the code's shape is taken out. Two functions have the same normal form
//! when they differ only in
//! - layout and comments (the code is parsed and printed again);
//! - the names of parameters and local variables (they become `p0, p1, ...` and `v0, v1, ...`
//!   in the order they are declared);
//! - how a literal is spelt (`1.0`, `1.`, `1.0f`, `1e0` are one float; `0x10` and `16` one
//!   integer; a `u` or `i` suffix stays, since it changes the type);
//! - the order of the operands of `+`, `*`, `==`, `!=`, `&&`, `||`, `&`, `|`, `^` (a chain
//!   such as `a + b + c` in any order) and the side of a comparison (`a > b` is `b < a`).
//!
//! `*` counts as commutative although a matrix product is not: the form is for finding code
//! written alike, where `m * v` against `v * m` is one difference among many, never for
//! judging what code computes.

use crate::syntax::{BinOp, Expr, Function, ParseError, Stmt, parse_function, print_function};
use std::collections::HashMap;

/// A function in normal form.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Normal {
    /// The normal form as WGSL text: equal texts, equal forms.
    pub text: String,
    /// How much code it holds: its statements and expressions, counted. A one-line answer
    /// counts a handful; the tasks' reference functions count tens.
    pub size: usize,
}

/// The normal form of the function definition `text` (see the module's documentation), or
/// why it does not parse.
pub fn normal_form(text: &str) -> Result<Normal, ParseError> {
    let f = parse_function(text)?;
    let mut names = Names::default();
    let params = f
        .params
        .iter()
        .enumerate()
        .map(|(i, (name, ty))| {
            let normal = format!("p{i}");
            names.map.insert(name.clone(), normal.clone());
            (normal, ty.replace(' ', ""))
        })
        .collect();
    let body = names.block(&f.body);
    let normal = Function { name: f.name, params, ret: f.ret.map(|r| r.replace(' ', "")), body };
    let size = normal.body.iter().map(stmt_size).sum();
    Ok(Normal { text: print_function(&normal), size })
}

/// The local names seen so far and their normal names.
#[derive(Default)]
struct Names {
    map: HashMap<String, String>,
    locals: usize,
}

impl Names {
    fn declare(&mut self, name: &str) -> String {
        let normal = format!("v{}", self.locals);
        self.locals += 1;
        self.map.insert(name.to_owned(), normal.clone());
        normal
    }

    fn block(&mut self, body: &[Stmt]) -> Vec<Stmt> {
        body.iter().map(|s| self.stmt(s)).collect()
    }

    fn stmt(&mut self, s: &Stmt) -> Stmt {
        match s {
            Stmt::Decl { binding, name, ty, value } => {
                // The value is read before the name it initialises exists.
                let value = value.as_ref().map(|v| self.expr(v));
                Stmt::Decl {
                    binding: *binding,
                    name: self.declare(name),
                    ty: ty.as_ref().map(|t| t.replace(' ', "")),
                    value,
                }
            }
            Stmt::Assign { target, op, value } => {
                Stmt::Assign { target: self.expr(target), op: *op, value: self.expr(value) }
            }
            Stmt::Step { target, up } => Stmt::Step { target: self.expr(target), up: *up },
            Stmt::Return(value) => Stmt::Return(value.as_ref().map(|v| self.expr(v))),
            Stmt::If { cond, then, otherwise } => Stmt::If {
                cond: self.expr(cond),
                then: self.block(then),
                otherwise: otherwise.as_ref().map(|o| self.block(o)),
            },
            Stmt::For { init, cond, update, body } => {
                let init = init.as_ref().map(|i| Box::new(self.stmt(i)));
                Stmt::For {
                    init,
                    cond: cond.as_ref().map(|c| self.expr(c)),
                    update: update.as_ref().map(|u| Box::new(self.stmt(u))),
                    body: self.block(body),
                }
            }
            Stmt::Loop(body) => Stmt::Loop(self.block(body)),
            Stmt::While { cond, body } => Stmt::While { cond: self.expr(cond), body: self.block(body) },
            Stmt::Break => Stmt::Break,
            Stmt::Continue => Stmt::Continue,
            Stmt::Call(call) => Stmt::Call(self.expr(call)),
            Stmt::Block(body) => Stmt::Block(self.block(body)),
        }
    }

    fn expr(&self, e: &Expr) -> Expr {
        match e {
            Expr::Literal(text) => Expr::Literal(literal(text)),
            Expr::Ident(name) => Expr::Ident(self.map.get(name).cloned().unwrap_or_else(|| name.clone())),
            Expr::Call(callee, args) => {
                Expr::Call(callee.replace(' ', ""), args.iter().map(|a| self.expr(a)).collect())
            }
            Expr::Member(of, field) => Expr::Member(Box::new(self.expr(of)), field.clone()),
            Expr::Index(of, at) => Expr::Index(Box::new(self.expr(of)), Box::new(self.expr(at))),
            Expr::Unary(op, of) => Expr::Unary(*op, Box::new(self.expr(of))),
            Expr::Binary(op, a, b) => {
                let (op, a, b) = match op {
                    BinOp::Gt => (BinOp::Lt, b, a),
                    BinOp::Ge => (BinOp::Le, b, a),
                    _ => (*op, a, b),
                };
                if !commutes(op) {
                    return Expr::Binary(op, Box::new(self.expr(a)), Box::new(self.expr(b)));
                }
                // The whole chain of `op`, its operands in one order.
                let mut operands = Vec::new();
                for side in [a, b] {
                    chain(op, side, &mut operands);
                }
                let mut operands: Vec<(String, Expr)> = operands
                    .into_iter()
                    .map(|o| {
                        let o = self.expr(o);
                        (crate::syntax::print_expr(&o), o)
                    })
                    .collect();
                operands.sort_by(|x, y| x.0.cmp(&y.0));
                let mut operands = operands.into_iter().map(|(_, o)| o);
                let first = operands.next().expect("a binary expression has two operands");
                operands.fold(first, |left, right| Expr::Binary(op, Box::new(left), Box::new(right)))
            }
        }
    }
}

/// Operators whose operands may be written in any order (and chained, for the associative
/// ones) without changing the code's shape.
fn commutes(op: BinOp) -> bool {
    matches!(
        op,
        BinOp::Add
            | BinOp::Mul
            | BinOp::Eq
            | BinOp::Ne
            | BinOp::And
            | BinOp::Or
            | BinOp::BitAnd
            | BinOp::BitOr
            | BinOp::BitXor
    )
}

/// The operands of a chain of `op` (`a + b + c`: `a`, `b`, `c`); `==` and `!=` do not chain.
fn chain<'e>(op: BinOp, e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match e {
        Expr::Binary(inner, a, b) if *inner == op && !matches!(op, BinOp::Eq | BinOp::Ne) => {
            chain(op, a, out);
            chain(op, b, out);
        }
        _ => out.push(e),
    }
}

/// One spelling per literal value: floats by their value (`1.`, `1.0f`, `1e0` are `1.0`),
/// integers in decimal with their `u` or `i` suffix; anything else (`true`) as written.
fn literal(text: &str) -> String {
    let hex = text.starts_with("0x") || text.starts_with("0X");
    if hex {
        let (digits, suffix) = match text[2..].strip_suffix(['u', 'i']) {
            Some(digits) => (digits, &text[text.len() - 1..]),
            None => (&text[2..], ""),
        };
        return match u128::from_str_radix(digits, 16) {
            Ok(value) => format!("{value}{suffix}"),
            Err(_) => text.to_owned(),
        };
    }
    let (digits, suffix) = match text.strip_suffix(['f', 'h', 'u', 'i']) {
        Some(digits) => (digits, &text[text.len() - 1..]),
        None => (text, ""),
    };
    let float = matches!(suffix, "f" | "h") || digits.contains(['.', 'e', 'E']);
    if float {
        return match digits.parse::<f64>() {
            Ok(value) => format!("{value:?}{}", if suffix == "h" { "h" } else { "" }),
            Err(_) => text.to_owned(),
        };
    }
    match digits.parse::<u128>() {
        Ok(value) => format!("{value}{suffix}"),
        Err(_) => text.to_owned(),
    }
}

fn stmt_size(s: &Stmt) -> usize {
    let exprs = |es: &[&Expr]| es.iter().map(|e| expr_size(e)).sum::<usize>();
    let blocks = |bs: &[&Vec<Stmt>]| bs.iter().flat_map(|b| b.iter()).map(stmt_size).sum::<usize>();
    1 + match s {
        Stmt::Decl { value, .. } => value.as_ref().map_or(0, expr_size),
        Stmt::Assign { target, value, .. } => exprs(&[target, value]),
        Stmt::Step { target, .. } => expr_size(target),
        Stmt::Return(value) => value.as_ref().map_or(0, expr_size),
        Stmt::If { cond, then, otherwise } => {
            expr_size(cond) + blocks(&[then]) + otherwise.as_ref().map_or(0, |o| blocks(&[o]))
        }
        Stmt::For { init, cond, update, body } => {
            init.as_deref().map_or(0, stmt_size)
                + cond.as_ref().map_or(0, expr_size)
                + update.as_deref().map_or(0, stmt_size)
                + blocks(&[body])
        }
        Stmt::Loop(body) | Stmt::Block(body) => blocks(&[body]),
        Stmt::While { cond, body } => expr_size(cond) + blocks(&[body]),
        Stmt::Break | Stmt::Continue => 0,
        Stmt::Call(call) => expr_size(call),
    }
}

fn expr_size(e: &Expr) -> usize {
    1 + match e {
        Expr::Literal(_) | Expr::Ident(_) => 0,
        Expr::Call(_, args) => args.iter().map(expr_size).sum(),
        Expr::Member(of, _) | Expr::Unary(_, of) => expr_size(of),
        Expr::Index(a, b) | Expr::Binary(_, a, b) => expr_size(a) + expr_size(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WRITTEN: &str = "fn shade(n: vec3<f32>, l: vec3<f32>) -> f32 {
    // the diffuse term
    let d = max(dot(n, l), 0.0);
    var total = 0.1 + d * 0.9;
    if d > 0.5 { total += 1e-3; }
    return total;
}";

    #[test]
    fn light_edits_keep_the_form() {
        let edited = "fn shade(normal : vec3<f32>,   light: vec3 < f32 >) -> f32
{
    /* renamed, reordered, respelt */
    let diffuse = max(dot(normal, light), 0.);
    var sum = 0.9 * diffuse + 0.1f;
    if (0.5 < diffuse) {
        sum += 0.001;
    }
    return sum;
}";
        let (a, b) = (normal_form(WRITTEN).unwrap(), normal_form(edited).unwrap());
        assert_eq!(a, b, "{}\n{}", a.text, b.text);
        assert!(a.size > 10, "{a:?}");
    }

    #[test]
    fn a_changed_meaning_changes_the_form() {
        let base = normal_form(WRITTEN).unwrap();
        for changed in [
            WRITTEN.replace("0.9", "0.8"),
            WRITTEN.replace("d * 0.9", "d - 0.9"),
            WRITTEN.replace("max(dot(n, l), 0.0)", "max(dot(l, n), 0.0)").replace("max(", "min("),
            WRITTEN.replace("d > 0.5", "d < 0.5"),
            WRITTEN.replace("0.0)", "0)"),
            WRITTEN.replace("return total;", "return d;"),
        ] {
            assert_ne!(normal_form(&changed).unwrap(), base, "{changed}");
        }
    }

    #[test]
    fn chains_are_one_set_of_operands_and_calls_keep_their_order() {
        let f = |body: &str| normal_form(&format!("fn f(a: f32, b: f32, c: f32) -> f32 {{ return {body}; }}")).unwrap();
        assert_eq!(f("a + b + c"), f("c + (a + b)"));
        assert_eq!(f("a * b * c"), f("b * c * a"));
        assert_ne!(f("a - b"), f("b - a"));
        assert_ne!(f("pow(a, b)"), f("pow(b, a)"));
        assert_ne!(f("a + b * c"), f("(a + b) * c"));
    }

    #[test]
    fn literals_are_spelt_by_value_and_keep_their_type() {
        assert_eq!(literal("1."), literal("1.0f"));
        assert_eq!(literal("1e0"), literal("1.0"));
        assert_eq!(literal("0x10u"), literal("16u"));
        assert_ne!(literal("1"), literal("1.0"));
        assert_ne!(literal("1u"), literal("1"));
        assert_eq!(literal("true"), "true");
    }
}

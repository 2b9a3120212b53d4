//! The operators that make variants: rewrites that keep the meaning (a correct student may
//! write any of them) and mutations that change it (the mistakes cargo-mutants would make:
//! a flipped comparison, swapped operands, a dropped term, a scaled constant, a swapped or
//! negated component, a call replaced by its argument, an off-by-one bound).
//!
//! Each operator is applied at the n-th place in the function where it fits; the generator
//! enumerates n until the operator no longer applies.

use crate::edit::{assigns_or_jumps, identifiers, is_plain, nth_expr, nth_stmt, rename};
use crate::types::{Env, Scalar, Ty};
use shadelab_wgsl::{BinOp, Binding, Expr, Function, Stmt, UnOp};

/// What a task lets a solution choose, from its manifest.
#[derive(Clone, Debug, Default)]
pub struct Facts {
    /// `(shader expression, from, to)`: a uniform the task allows to be replaced by any
    /// value in the range (`shadow.bias`).
    pub accepted: Vec<(String, f64, f64)>,
    /// The function's result is judged only as a direction: its length is free.
    pub direction_result: bool,
}

pub struct Ctx<'a> {
    pub env: &'a Env,
    pub facts: &'a Facts,
    /// Makes names for new items unique across the variants of one run.
    pub tag: &'a str,
}

/// A function after an operator, with the module-level items it now needs.
#[derive(Clone, Debug)]
pub struct Edited {
    pub function: Function,
    pub items: Vec<String>,
}

impl Edited {
    fn plain(function: Function) -> Self {
        Self { function, items: Vec::new() }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Keeps the meaning: every one must pass.
    Rewrite,
    /// Changes the meaning: every one that changes the pictures must fail.
    Mutation,
}

pub struct Operator {
    pub name: &'static str,
    pub kind: Kind,
    pub apply: fn(&Ctx, &Function, usize) -> Option<Edited>,
}

pub const OPERATORS: &[Operator] = &[
    // Rewrites.
    Operator { name: "commute", kind: Kind::Rewrite, apply: commute },
    Operator { name: "mirror-comparison", kind: Kind::Rewrite, apply: mirror_comparison },
    Operator { name: "divide-by-reciprocal", kind: Kind::Rewrite, apply: reciprocal },
    Operator { name: "subtract-as-add-negated", kind: Kind::Rewrite, apply: sub_as_add },
    Operator { name: "double-negation", kind: Kind::Rewrite, apply: double_negation },
    Operator { name: "fma", kind: Kind::Rewrite, apply: fma },
    Operator { name: "distribute", kind: Kind::Rewrite, apply: distribute },
    Operator { name: "if-return-to-select", kind: Kind::Rewrite, apply: if_to_select },
    Operator { name: "select-to-if", kind: Kind::Rewrite, apply: select_to_if },
    Operator { name: "swap-if-branches", kind: Kind::Rewrite, apply: swap_branches },
    Operator { name: "unroll-loop", kind: Kind::Rewrite, apply: unroll },
    Operator { name: "loop-over-u32", kind: Kind::Rewrite, apply: loop_over_u32 },
    Operator { name: "rename-local", kind: Kind::Rewrite, apply: rename_local },
    Operator { name: "rename-parameter", kind: Kind::Rewrite, apply: rename_parameter },
    Operator { name: "name-subexpression", kind: Kind::Rewrite, apply: name_subexpression },
    Operator { name: "extract-helper-fn", kind: Kind::Rewrite, apply: extract_helper },
    Operator { name: "extract-const", kind: Kind::Rewrite, apply: extract_const },
    Operator { name: "alias-type", kind: Kind::Rewrite, apply: alias_type },
    Operator { name: "box-in-struct", kind: Kind::Rewrite, apply: box_in_struct },
    Operator { name: "expand-splat", kind: Kind::Rewrite, apply: expand_splat },
    Operator { name: "expand-compound-assignment", kind: Kind::Rewrite, apply: expand_compound },
    Operator { name: "transpose-identity", kind: Kind::Rewrite, apply: transpose_identity },
    Operator { name: "scale-by-powers-of-two", kind: Kind::Rewrite, apply: scale_pair },
    Operator { name: "matrix-product-by-columns", kind: Kind::Rewrite, apply: by_columns },
    Operator { name: "normalise-direction", kind: Kind::Rewrite, apply: normalise_direction },
    Operator { name: "accepted-range-low", kind: Kind::Rewrite, apply: accepted_low },
    Operator { name: "accepted-range-high", kind: Kind::Rewrite, apply: accepted_high },
    Operator { name: "name-result", kind: Kind::Rewrite, apply: name_result },
    Operator { name: "rebuild-vector", kind: Kind::Rewrite, apply: rebuild_vector },
    Operator { name: "multiply-by-identity", kind: Kind::Rewrite, apply: multiply_by_identity },
    Operator { name: "sample-with-zero-bias", kind: Kind::Rewrite, apply: sample_with_zero_bias },
    Operator { name: "scale-cube-direction", kind: Kind::Rewrite, apply: scale_cube_direction },
    // Mutations.
    Operator { name: "negate-comparison", kind: Kind::Mutation, apply: negate_comparison },
    Operator { name: "shift-comparison-boundary", kind: Kind::Mutation, apply: shift_boundary },
    Operator { name: "swap-operands", kind: Kind::Mutation, apply: swap_operands },
    Operator { name: "swap-call-arguments", kind: Kind::Mutation, apply: swap_arguments },
    Operator { name: "replace-arithmetic-operator", kind: Kind::Mutation, apply: replace_arithmetic },
    Operator { name: "drop-term", kind: Kind::Mutation, apply: drop_term },
    Operator { name: "scale-constant", kind: Kind::Mutation, apply: scale_constant },
    Operator { name: "swizzle-component", kind: Kind::Mutation, apply: swizzle },
    Operator { name: "swap-vector-components", kind: Kind::Mutation, apply: swap_components },
    Operator { name: "negate-vector-component", kind: Kind::Mutation, apply: negate_component },
    Operator { name: "call-to-argument", kind: Kind::Mutation, apply: call_to_argument },
    Operator { name: "negate-result", kind: Kind::Mutation, apply: negate_result },
    Operator { name: "remove-negation", kind: Kind::Mutation, apply: remove_negation },
    Operator { name: "replace-variable", kind: Kind::Mutation, apply: replace_variable },
    Operator { name: "negate-operand", kind: Kind::Mutation, apply: negate_operand },
    Operator { name: "constant-operand", kind: Kind::Mutation, apply: constant_operand },
    Operator { name: "delete-statement", kind: Kind::Mutation, apply: delete_statement },
    Operator { name: "swap-logic", kind: Kind::Mutation, apply: swap_logic },
    Operator { name: "off-by-one-loop", kind: Kind::Mutation, apply: off_by_one },
    Operator { name: "drop-uniform", kind: Kind::Mutation, apply: drop_uniform },
    Operator { name: "permute-components", kind: Kind::Mutation, apply: permute_components },
    Operator { name: "negate-one-component", kind: Kind::Mutation, apply: negate_one_component },
    Operator { name: "scale-result", kind: Kind::Mutation, apply: scale_result },
    Operator { name: "constant-result", kind: Kind::Mutation, apply: constant_result },
    Operator { name: "sample-another-level", kind: Kind::Mutation, apply: sample_another_level },
    Operator { name: "transpose-operand", kind: Kind::Mutation, apply: transpose_operand },
    Operator { name: "identity-operand", kind: Kind::Mutation, apply: identity_operand },
    Operator { name: "swap-matrix-columns", kind: Kind::Mutation, apply: swap_columns },
    Operator { name: "drop-translation", kind: Kind::Mutation, apply: drop_translation },
];

fn b(e: Expr) -> Box<Expr> {
    Box::new(e)
}

fn lit(v: &str) -> Expr {
    Expr::Literal(v.to_owned())
}

fn is_matrix(t: &Ty) -> bool {
    matches!(t, Ty::Matrix(..))
}

/// The same value in another form, for a rewrite that must not change any digit of it.
fn float_literal(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') { s } else { format!("{s}.0") }
}

// ---- rewrites ----

fn commute(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(op @ (BinOp::Add | BinOp::Mul | BinOp::Eq | BinOp::Ne), l, r) => {
            let (a, bt) = (ctx.env.of(l), ctx.env.of(r));
            let known = a != Ty::Unknown && bt != Ty::Unknown;
            (known && !is_matrix(&a) && !is_matrix(&bt)).then(|| Expr::Binary(*op, r.clone(), l.clone()))
        }
        Expr::Binary(op @ (BinOp::And | BinOp::Or), l, r) if is_plain(l) && is_plain(r) => {
            Some(Expr::Binary(*op, r.clone(), l.clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn mirror_comparison(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(op @ (BinOp::Lt | BinOp::Gt | BinOp::Le | BinOp::Ge), l, r) => {
            let mirrored = match op {
                BinOp::Lt => BinOp::Gt,
                BinOp::Gt => BinOp::Lt,
                BinOp::Le => BinOp::Ge,
                _ => BinOp::Le,
            };
            Some(Expr::Binary(mirrored, r.clone(), l.clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn reciprocal(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::Div, x, w) if ctx.env.of(x).is_float() && ctx.env.of(w).is_float() => {
            Some(Expr::Binary(BinOp::Mul, x.clone(), b(Expr::Binary(BinOp::Div, b(lit("1.0")), w.clone()))))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn sub_as_add(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::Sub, l, r) if ctx.env.of(e).is_float() => {
            Some(Expr::Binary(BinOp::Add, l.clone(), b(Expr::Unary(UnOp::Neg, r.clone()))))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// WGSL negates scalars and vectors, not matrices.
fn double_negation(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Ident(_) | Expr::Member(..) if ctx.env.of(e).is_float() => {
            Some(Expr::Unary(UnOp::Neg, b(Expr::Unary(UnOp::Neg, b(e.clone())))))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// `x * y + z` as `fma(x, y, z)`, scalars splatted to the result's width.
fn fma(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| {
        let Expr::Binary(BinOp::Add, l, r) = e else { return None };
        let (product, addend) = match (&**l, &**r) {
            (Expr::Binary(BinOp::Mul, x, y), z) | (z, Expr::Binary(BinOp::Mul, x, y)) => ((x, y), z),
            _ => return None,
        };
        let result = ctx.env.of(e);
        if !result.is_float() {
            return None;
        }
        let fit = |a: &Expr| {
            let t = ctx.env.of(a);
            if t == result {
                Some(a.clone())
            } else if t == Ty::Scalar(Scalar::F32) && result.width().is_some() {
                Some(Expr::Call(result.spelled()?, vec![a.clone()]))
            } else {
                None
            }
        };
        Some(Expr::Call("fma".into(), vec![fit(product.0)?, fit(product.1)?, fit(addend)?]))
    })
    .map(Edited::plain)
}

/// `a * (b + c)` as `a * b + a * c`.
fn distribute(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::Mul, a, sum) if is_plain(a) && !is_matrix(&ctx.env.of(a)) => match &**sum {
            Expr::Binary(op @ (BinOp::Add | BinOp::Sub), x, y) if !is_matrix(&ctx.env.of(x)) => Some(Expr::Binary(
                *op,
                b(Expr::Binary(BinOp::Mul, a.clone(), x.clone())),
                b(Expr::Binary(BinOp::Mul, a.clone(), y.clone())),
            )),
            _ => None,
        },
        _ => None,
    })
    .map(Edited::plain)
}

/// `if c { return a; } return b;` as `return select(b, a, c);` (both sides plain).
fn if_to_select(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| match (&body[i], body.get(i + 1)) {
        (Stmt::If { cond, then, otherwise: None }, Some(Stmt::Return(Some(other))))
            if is_plain(cond) && is_plain(other) =>
        {
            match then.as_slice() {
                [Stmt::Return(Some(a))] if is_plain(a) => Some((
                    2,
                    vec![Stmt::Return(Some(Expr::Call("select".into(), vec![other.clone(), a.clone(), cond.clone()])))],
                )),
                _ => None,
            }
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn select_to_if(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Return(Some(Expr::Call(callee, args))) if callee == "select" && args.len() == 3 => Some((
            1,
            vec![
                Stmt::If { cond: args[2].clone(), then: vec![Stmt::Return(Some(args[1].clone()))], otherwise: None },
                Stmt::Return(Some(args[0].clone())),
            ],
        )),
        _ => None,
    })
    .map(Edited::plain)
}

fn swap_branches(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::If { cond, then, otherwise: Some(other) } if !matches!(other.as_slice(), [Stmt::If { .. }]) => Some((
            1,
            vec![Stmt::If {
                cond: Expr::Unary(UnOp::Not, b(cond.clone())),
                then: other.clone(),
                otherwise: Some(then.clone()),
            }],
        )),
        _ => None,
    })
    .map(Edited::plain)
}

/// A counted loop `for (var i = A; i <= B; i++)` (or `<`, `+= 1`) with literal bounds.
fn counted(s: &Stmt) -> Option<(String, i64, i64, &Vec<Stmt>)> {
    let Stmt::For { init: Some(init), cond: Some(cond), update: Some(update), body } = s else { return None };
    let Stmt::Decl { binding: Binding::Var, name, value: Some(start), .. } = init.as_ref() else { return None };
    let int = |e: &Expr| -> Option<i64> {
        match e {
            Expr::Literal(l) => l.trim_end_matches(['i', 'u']).parse().ok(),
            Expr::Unary(UnOp::Neg, inner) => match inner.as_ref() {
                Expr::Literal(l) => l.trim_end_matches(['i', 'u']).parse::<i64>().ok().map(|v| -v),
                _ => None,
            },
            _ => None,
        }
    };
    let from = int(start)?;
    let to = match cond {
        Expr::Binary(BinOp::Le, v, limit) if **v == Expr::Ident(name.clone()) => int(limit)?,
        Expr::Binary(BinOp::Lt, v, limit) if **v == Expr::Ident(name.clone()) => int(limit)? - 1,
        _ => return None,
    };
    let steps_by_one = match update.as_ref() {
        Stmt::Step { target: Expr::Ident(t), up: true } => t == name,
        Stmt::Assign { target: Expr::Ident(t), op: Some(BinOp::Add), value: Expr::Literal(one) } => {
            t == name && one.trim_end_matches(['i', 'u']) == "1"
        }
        _ => false,
    };
    (steps_by_one && to >= from && to - from < 16 && !assigns_or_jumps(body, name))
        .then(|| (name.clone(), from, to, body))
}

fn unroll(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| {
        let (name, from, to, inner) = counted(&body[i])?;
        let copies = (from..=to)
            .map(|k| {
                let mut block = vec![Stmt::Decl {
                    binding: Binding::Let,
                    name: name.clone(),
                    ty: Some("i32".into()),
                    value: Some(lit(&k.to_string())),
                }];
                block.extend(inner.iter().cloned());
                Stmt::Block(block)
            })
            .collect();
        Some((1, copies))
    })
    .map(Edited::plain)
}

fn loop_over_u32(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| {
        let (name, from, to, inner) = counted(&body[i])?;
        let k = format!("{name}_{}", ctx.tag);
        let mut new_body = vec![Stmt::Decl {
            binding: Binding::Let,
            name: name.clone(),
            ty: None,
            value: Some(Expr::Binary(
                BinOp::Add,
                b(Expr::Call("i32".into(), vec![Expr::Ident(k.clone())])),
                b(lit(&format!("({from})"))),
            )),
        }];
        new_body.extend(inner.iter().cloned());
        Some((
            1,
            vec![Stmt::For {
                init: Some(Box::new(Stmt::Decl {
                    binding: Binding::Var,
                    name: k.clone(),
                    ty: None,
                    value: Some(lit("0u")),
                })),
                cond: Some(Expr::Binary(BinOp::Lt, b(Expr::Ident(k.clone())), b(lit(&format!("{}u", to - from + 1))))),
                update: Some(Box::new(Stmt::Step { target: Expr::Ident(k), up: true })),
                body: new_body,
            }],
        ))
    })
    .map(Edited::plain)
}

fn locals(body: &[Stmt], out: &mut Vec<String>) {
    for s in body {
        match s {
            Stmt::Decl { name, .. } => out.push(name.clone()),
            Stmt::For { init: Some(i), .. } => {
                if let Stmt::Decl { name, .. } = i.as_ref() {
                    out.push(name.clone());
                }
            }
            _ => {}
        }
        for b in crate::edit::stmt_bodies(s) {
            locals(b, out);
        }
    }
}

fn rename_local(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let mut names = Vec::new();
    locals(&f.body, &mut names);
    names.dedup();
    let name = names.get(n)?;
    Some(Edited::plain(rename(f, name, &format!("my_{name}_{}", ctx.tag))))
}

fn rename_parameter(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let (name, _) = f.params.get(n)?;
    Some(Edited::plain(rename(f, name, &format!("{name}_{}", ctx.tag))))
}

/// A subexpression of a `return` computed into a `let` just before it.
fn name_subexpression(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let name = format!("part_{}", ctx.tag);
    let mut seen = 0;
    nth_stmt(f, 0, &mut |body, i| {
        let Stmt::Return(Some(e)) = &body[i] else { return None };
        let mut candidates = Vec::new();
        crate::edit::walk_exprs(std::slice::from_ref(&body[i]), &mut |x| {
            if matches!(x, Expr::Binary(..) | Expr::Call(..)) && x != e && ctx.env.of(x).spelled().is_some() {
                candidates.push(x.clone());
            }
        });
        let here = n.checked_sub(seen).filter(|k| *k < candidates.len());
        seen += candidates.len();
        let target = candidates.swap_remove(here?);
        // The first occurrence of the subexpression becomes the new name.
        let alone = Function { name: String::new(), params: vec![], ret: None, body: vec![body[i].clone()] };
        let edited = nth_expr(&alone, 0, &mut |x| (*x == target).then(|| Expr::Ident(name.clone())))?;
        let decl = Stmt::Decl { binding: Binding::Let, name: name.clone(), ty: None, value: Some(target) };
        Some((1, vec![decl, edited.body.into_iter().next()?]))
    })
    .map(Edited::plain)
}

/// A subexpression over parameters and globals only, moved into a helper function that takes
/// all of the function's parameters.
fn extract_helper(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let helper = format!("task_helper_{}", ctx.tag);
    let params: Vec<String> = f.params.iter().map(|(p, _)| p.clone()).collect();
    let mut locals_in_f = Vec::new();
    locals(&f.body, &mut locals_in_f);
    let mut found = None;
    let edited = nth_expr(f, n, &mut |e| {
        let eligible = matches!(e, Expr::Binary(..) | Expr::Call(..))
            && is_plain(e)
            && identifiers(e).iter().all(|i| !locals_in_f.contains(i))
            && ctx.env.of(e).spelled().is_some();
        eligible.then(|| {
            found = Some((e.clone(), ctx.env.of(e)));
            Expr::Call(helper.clone(), params.iter().map(|p| Expr::Ident(p.clone())).collect())
        })
    })?;
    let (body, ty) = found?;
    let signature: Vec<String> = f.params.iter().map(|(p, t)| format!("{p}: {t}")).collect();
    let item = format!(
        "fn {helper}({}) -> {} {{\n    return {};\n}}",
        signature.join(", "),
        ty.spelled()?,
        shadelab_wgsl::print_expr(&body)
    );
    Some(Edited { function: edited, items: vec![item] })
}

fn extract_const(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let name = format!("TASK_CONSTANT_{}", ctx.tag.to_uppercase());
    let mut value = None;
    let edited = nth_expr(f, n, &mut |e| match e {
        Expr::Literal(l) if l != "true" && l != "false" => {
            value = Some(l.clone());
            Some(Expr::Ident(name.clone()))
        }
        _ => None,
    })?;
    Some(Edited { function: edited, items: vec![format!("const {name} = {};", value?)] })
}

/// A declaration given its type through an alias.
fn alias_type(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let alias = format!("TaskType{}", ctx.tag);
    let mut spelled = None;
    let edited = nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Decl { binding: Binding::Let | Binding::Var, name, ty: None, value: Some(v) } => {
            let t = ctx.env.of(v);
            let t = matches!(t, Ty::Vector(..) | Ty::Matrix(..) | Ty::Scalar(Scalar::F32)).then(|| t.spelled())??;
            spelled = Some(t);
            let binding = if let Stmt::Decl { binding, .. } = &body[i] { *binding } else { Binding::Let };
            Some((1, vec![Stmt::Decl { binding, name: name.clone(), ty: Some(alias.clone()), value: Some(v.clone()) }]))
        }
        _ => None,
    })?;
    Some(Edited { function: edited, items: vec![format!("alias {alias} = {};", spelled?)] })
}

/// `let x = e;` as `let x_box = Box(e); let x = x_box.value;` with a struct of the student's.
fn box_in_struct(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let strukt = format!("TaskBox{}", ctx.tag);
    let mut spelled = None;
    let edited = nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Decl { binding: Binding::Let, name, ty: None, value: Some(v) } => {
            let t = ctx.env.of(v);
            let t = matches!(t, Ty::Vector(..) | Ty::Matrix(..) | Ty::Scalar(Scalar::F32)).then(|| t.spelled())??;
            spelled = Some(t);
            let boxed = format!("{name}_boxed");
            Some((
                1,
                vec![
                    Stmt::Decl {
                        binding: Binding::Let,
                        name: boxed.clone(),
                        ty: None,
                        value: Some(Expr::Call(strukt.clone(), vec![v.clone()])),
                    },
                    Stmt::Decl {
                        binding: Binding::Let,
                        name: name.clone(),
                        ty: None,
                        value: Some(Expr::Member(b(Expr::Ident(boxed)), "value".into())),
                    },
                ],
            ))
        }
        _ => None,
    })?;
    Some(Edited { function: edited, items: vec![format!("struct {strukt} {{\n    value: {},\n}}", spelled?)] })
}

fn expand_splat(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Call(callee, args) if callee.starts_with("vec") && args.len() == 1 && is_plain(&args[0]) => {
            let width = ctx.env.of(e).width()?;
            matches!(ctx.env.of(&args[0]), Ty::Scalar(_))
                .then(|| Expr::Call(callee.clone(), vec![args[0].clone(); width as usize]))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn expand_compound(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Assign { target, op: Some(op), value } => Some((
            1,
            vec![Stmt::Assign {
                target: target.clone(),
                op: None,
                value: Expr::Binary(*op, b(target.clone()), b(value.clone())),
            }],
        )),
        _ => None,
    })
    .map(Edited::plain)
}

/// `A * B` with a matrix as `transpose(transpose(B) * transpose(A))`; `M * v` as
/// `v * transpose(M)`.
fn transpose_identity(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let t = |e: &Expr| Expr::Call("transpose".into(), vec![e.clone()]);
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::Mul, l, r) => match (ctx.env.of(l), ctx.env.of(r)) {
            (Ty::Matrix(..), Ty::Matrix(..)) => Some(t(&Expr::Binary(BinOp::Mul, b(t(r)), b(t(l))))),
            (Ty::Matrix(..), Ty::Vector(..)) => Some(Expr::Binary(BinOp::Mul, r.clone(), b(t(l)))),
            _ => None,
        },
        _ => None,
    })
    .map(Edited::plain)
}

/// `A * B` as `(2 * A) * (0.5 * B)`: exact in floating point.
fn scale_pair(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::Mul, l, r) if ctx.env.of(l).is_float() || is_matrix(&ctx.env.of(l)) => {
            (is_matrix(&ctx.env.of(l)) || is_matrix(&ctx.env.of(r))).then(|| {
                Expr::Binary(
                    BinOp::Mul,
                    b(Expr::Binary(BinOp::Mul, b(lit("2.0")), l.clone())),
                    b(Expr::Binary(BinOp::Mul, b(lit("0.5")), r.clone())),
                )
            })
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn by_columns(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::Mul, l, r) if is_plain(l) && is_plain(r) => match (ctx.env.of(l), ctx.env.of(r)) {
            (Ty::Matrix(c, rows), Ty::Matrix(c2, _)) if c == c2 && c == rows => Some(Expr::Call(
                format!("mat{c}x{c}<f32>"),
                (0..c)
                    .map(|k| Expr::Binary(BinOp::Mul, l.clone(), b(Expr::Index(r.clone(), b(lit(&k.to_string()))))))
                    .collect(),
            )),
            _ => None,
        },
        _ => None,
    })
    .map(Edited::plain)
}

fn normalise_direction(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    // Only a vector's length is free: a task judged on a direction may return the basis it is
    // made from (Task 4.1's tangent frame), which `normalize` does not take.
    if !ctx.facts.direction_result || !f.ret.as_deref().is_some_and(|t| t.starts_with("vec")) {
        return None;
    }
    nth_stmt(f, n / 2, &mut |body, i| match &body[i] {
        Stmt::Return(Some(e)) => Some((
            1,
            vec![Stmt::Return(Some(if n.is_multiple_of(2) {
                Expr::Call("normalize".into(), vec![e.clone()])
            } else {
                Expr::Binary(BinOp::Mul, b(e.clone()), b(lit("2.5")))
            }))],
        )),
        _ => None,
    })
    .map(Edited::plain)
}

fn accepted(ctx: &Ctx, f: &Function, n: usize, high: bool) -> Option<Edited> {
    let (expr, from, to) = ctx.facts.accepted.first()?;
    let value = float_literal(if high { *to } else { *from });
    nth_expr(f, n, &mut |e| (shadelab_wgsl::print_expr(e) == *expr).then(|| lit(&value))).map(Edited::plain)
}

fn accepted_low(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    accepted(ctx, f, n, false)
}

fn accepted_high(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    accepted(ctx, f, n, true)
}

// ---- mutations ----

fn negate_comparison(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(op, l, r) if op.is_comparison() => {
            let negated = match op {
                BinOp::Lt => BinOp::Ge,
                BinOp::Ge => BinOp::Lt,
                BinOp::Gt => BinOp::Le,
                BinOp::Le => BinOp::Gt,
                BinOp::Eq => BinOp::Ne,
                _ => BinOp::Eq,
            };
            Some(Expr::Binary(negated, l.clone(), r.clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn shift_boundary(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(op @ (BinOp::Lt | BinOp::Gt | BinOp::Le | BinOp::Ge), l, r) => {
            let shifted = match op {
                BinOp::Lt => BinOp::Le,
                BinOp::Le => BinOp::Lt,
                BinOp::Gt => BinOp::Ge,
                _ => BinOp::Gt,
            };
            Some(Expr::Binary(shifted, l.clone(), r.clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn swap_operands(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(op @ (BinOp::Sub | BinOp::Div), l, r) if l != r => Some(Expr::Binary(*op, r.clone(), l.clone())),
        Expr::Binary(BinOp::Mul, l, r) if is_matrix(&ctx.env.of(l)) || is_matrix(&ctx.env.of(r)) => {
            Some(Expr::Binary(BinOp::Mul, r.clone(), l.clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn swap_arguments(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Call(callee, args)
            if ["cross", "reflect", "step", "pow", "atan2", "select", "mix", "smoothstep"]
                .contains(&callee.as_str())
                && args.len() >= 2
                && args[0] != args[1] =>
        {
            let mut swapped = args.clone();
            swapped.swap(0, 1);
            Some(Expr::Call(callee.clone(), swapped))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn replace_arithmetic(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(op @ (BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div), l, r) => {
            let other = match op {
                BinOp::Add => BinOp::Sub,
                BinOp::Sub => BinOp::Add,
                BinOp::Mul if is_matrix(&ctx.env.of(r)) => return None,
                BinOp::Mul => BinOp::Div,
                _ => BinOp::Mul,
            };
            Some(Expr::Binary(other, l.clone(), r.clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn drop_term(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n / 2, &mut |e| match e {
        Expr::Binary(BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div, l, r) => {
            let whole = ctx.env.of(e);
            let keep = if n.is_multiple_of(2) { l } else { r };
            (ctx.env.of(keep) == whole && whole != Ty::Unknown).then(|| (**keep).clone())
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn scale_constant(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n / 2, &mut |e| match e {
        Expr::Literal(l) if l != "true" && l != "false" => {
            let t = ctx.env.of(e);
            let digits = l.trim_end_matches(['f', 'h', 'u', 'i']);
            let suffix = &l[digits.len()..];
            if t == Ty::Scalar(Scalar::F32) {
                let v: f64 = digits.parse().ok()?;
                let scaled = if v == 0.0 { [1.0, -1.0][n % 2] } else { v * [2.0, 0.5][n % 2] };
                Some(lit(&format!("{}{suffix}", float_literal(scaled))))
            } else {
                let v: i64 = digits.parse().ok()?;
                Some(lit(&format!("{}{suffix}", v + [1, -1][n % 2])))
            }
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn swizzle(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Member(base, m) if ctx.env.of(base).width().is_some() && m.chars().all(|c| "xyzwrgba".contains(c)) => {
            let width = ctx.env.of(base).width()? as usize;
            let letters = ["x", "y", "z", "w"];
            let mut chars: Vec<String> = m.chars().map(|c| c.to_string()).collect();
            if chars.len() == 1 {
                let k = letters.iter().position(|l| *l == chars[0]).unwrap_or(0);
                chars[0] = letters[(k + 1) % width].to_owned();
            } else {
                chars.swap(0, 1);
                if chars[0] == chars[1] {
                    return None;
                }
            }
            Some(Expr::Member(base.clone(), chars.concat()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn swap_components(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Call(callee, args) if callee.starts_with("vec") && args.len() >= 2 && args[0] != args[1] => {
            let mut swapped = args.clone();
            swapped.swap(0, 1);
            Some(Expr::Call(callee.clone(), swapped))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn negate_component(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let mut count = 0;
    nth_expr(f, 0, &mut |e| match e {
        Expr::Call(callee, args) if callee.starts_with("vec") && args.len() >= 2 => {
            let here = count;
            count += args.len();
            let k = n.checked_sub(here).filter(|k| *k < args.len())?;
            if !ctx.env.of(&args[k]).is_float()
                || matches!(&args[k], Expr::Literal(l) if l.trim_start_matches('-').parse::<f64>() == Ok(0.0))
            {
                return None;
            }
            let mut negated = args.clone();
            negated[k] = Expr::Unary(UnOp::Neg, b(args[k].clone()));
            Some(Expr::Call(callee.clone(), negated))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn call_to_argument(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Call(callee, args)
            if ["normalize", "abs", "transpose", "floor", "clamp", "max", "min", "saturate", "fract", "sqrt"]
                .contains(&callee.as_str())
                && !args.is_empty()
                && ctx.env.of(&args[0]) == ctx.env.of(e) =>
        {
            Some(args[0].clone())
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn negate_result(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Return(Some(e)) if ctx.env.of(e).is_float() => {
            Some((1, vec![Stmt::Return(Some(Expr::Unary(UnOp::Neg, b(e.clone()))))]))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn remove_negation(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Unary(UnOp::Neg | UnOp::Not, inner) => Some((**inner).clone()),
        _ => None,
    })
    .map(Edited::plain)
}

/// A use of a parameter or local replaced by each other one of the same type, in turn.
fn replace_variable(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let mut names: Vec<String> = f.params.iter().map(|(p, _)| p.clone()).collect();
    locals(&f.body, &mut names);
    names.dedup();
    let mut seen = 0;
    nth_expr(f, 0, &mut |e| match e {
        Expr::Ident(name) if names.contains(name) => {
            let t = ctx.env.name(name);
            let others: Vec<&String> =
                names.iter().filter(|o| *o != name && ctx.env.name(o) == t && t != Ty::Unknown).collect();
            let here = n.checked_sub(seen).filter(|k| *k < others.len());
            seen += others.len();
            here.map(|k| Expr::Ident(others[k].clone()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// A float operand (a name or a member) negated.
fn negate_operand(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Ident(_) | Expr::Member(..) if ctx.env.of(e).is_float() => Some(Expr::Unary(UnOp::Neg, b(e.clone()))),
        _ => None,
    })
    .map(Edited::plain)
}

/// A float operand replaced by zero or by one, of its type.
fn constant_operand(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n / 2, &mut |e| match e {
        Expr::Ident(_) | Expr::Member(..) if ctx.env.of(e).is_float() => {
            let value = lit(["0.0", "1.0"][n % 2]);
            Some(match ctx.env.of(e) {
                t @ Ty::Vector(..) => Expr::Call(t.spelled()?, vec![value]),
                _ => value,
            })
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn delete_statement(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Assign { .. } | Stmt::Step { .. } | Stmt::Call(_) => Some((1, vec![])),
        Stmt::If { otherwise: None, .. } => Some((1, vec![])),
        _ => None,
    })
    .map(Edited::plain)
}

fn swap_logic(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Binary(BinOp::And, l, r) => Some(Expr::Binary(BinOp::Or, l.clone(), r.clone())),
        Expr::Binary(BinOp::Or, l, r) => Some(Expr::Binary(BinOp::And, l.clone(), r.clone())),
        Expr::Call(c, args) if c == "any" => Some(Expr::Call("all".into(), args.clone())),
        Expr::Call(c, args) if c == "all" => Some(Expr::Call("any".into(), args.clone())),
        _ => None,
    })
    .map(Edited::plain)
}

fn off_by_one(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n / 2, &mut |body, i| {
        let Stmt::For { init, cond: Some(Expr::Binary(op @ (BinOp::Le | BinOp::Lt), v, limit)), update, body: inner } =
            &body[i]
        else {
            return None;
        };
        let cond = if n.is_multiple_of(2) {
            // One more (or one fewer) iteration at the end.
            Expr::Binary(if *op == BinOp::Le { BinOp::Lt } else { BinOp::Le }, v.clone(), limit.clone())
        } else {
            Expr::Binary(*op, v.clone(), b(Expr::Binary(BinOp::Add, limit.clone(), b(lit("1")))))
        };
        Some((1, vec![Stmt::For { init: init.clone(), cond: Some(cond), update: update.clone(), body: inner.clone() }]))
    })
    .map(Edited::plain)
}

/// A uniform the task's code reads (`shadow.bias`) replaced by zero or by ten times itself.
fn drop_uniform(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let mut own: Vec<String> = f.params.iter().map(|(p, _)| p.clone()).collect();
    locals(&f.body, &mut own);
    nth_expr(f, n / 2, &mut |e| match e {
        Expr::Member(base, _)
            if matches!(&**base, Expr::Ident(g) if !own.contains(g)) && ctx.env.of(e) == Ty::Scalar(Scalar::F32) =>
        {
            Some(if n.is_multiple_of(2) { lit("0.0") } else { Expr::Binary(BinOp::Mul, b(e.clone()), b(lit("10.0"))) })
        }
        _ => None,
    })
    .map(Edited::plain)
}

// ---- more rewrites ----

/// `return e;` as `let result = e; return result;`.
fn name_result(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let name = format!("result_{}", ctx.tag);
    nth_stmt(f, n, &mut |body, i| match &body[i] {
        Stmt::Return(Some(e)) if !matches!(e, Expr::Ident(_) | Expr::Literal(_)) => Some((
            1,
            vec![
                Stmt::Decl { binding: Binding::Let, name: name.clone(), ty: None, value: Some(e.clone()) },
                Stmt::Return(Some(Expr::Ident(name.clone()))),
            ],
        )),
        _ => None,
    })
    .map(Edited::plain)
}

/// A vector name `v` as `vecN<T>(v.x, v.y, ...)`.
fn rebuild_vector(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Ident(_) => {
            let t = ctx.env.of(e);
            let width = t.width()?;
            let parts = ["x", "y", "z", "w"][..width as usize]
                .iter()
                .map(|c| Expr::Member(b(e.clone()), (*c).to_owned()))
                .collect();
            Some(Expr::Call(t.spelled()?, parts))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn identity(c: u8) -> Expr {
    Expr::Call(
        format!("mat{c}x{c}<f32>"),
        (0..c)
            .map(|k| {
                Expr::Call(format!("vec{c}<f32>"), (0..c).map(|j| lit(if j == k { "1.0" } else { "0.0" })).collect())
            })
            .collect(),
    )
}

/// A square matrix name `M` as `M * identity`: exact.
fn multiply_by_identity(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match (e, ctx.env.of(e)) {
        (Expr::Ident(_), Ty::Matrix(c, r)) if c == r => Some(Expr::Binary(BinOp::Mul, b(e.clone()), b(identity(c)))),
        _ => None,
    })
    .map(Edited::plain)
}

fn sample_with_zero_bias(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Call(callee, args) if callee == "textureSample" && args.len() == 3 => {
            let mut biased = args.clone();
            biased.push(lit("0.0"));
            Some(Expr::Call("textureSampleBias".into(), biased))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// A cube lookup's direction scaled: a cube map reads the same texel and level along a ray.
fn scale_cube_direction(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match e {
        Expr::Call(callee, args)
            if callee.starts_with("textureSample")
                && args.len() >= 3
                && matches!(args.first(), Some(Expr::Ident(t)) if ctx.env.name(t) == Ty::Named("texture_cube<f32>".into())) =>
        {
            let mut scaled = args.clone();
            scaled[2] = Expr::Binary(BinOp::Mul, b(args[2].clone()), b(lit("3.0")));
            Some(Expr::Call(callee.clone(), scaled))
        }
        _ => None,
    })
    .map(Edited::plain)
}

// ---- more mutations ----

/// A vector value read with its components in another order.
fn permute_components(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    const PERMUTATIONS: [&[&str]; 5] =
        [&[], &[], &["yx"], &["xzy", "yxz", "zyx", "yzx", "zxy"], &["yxzw", "xzyw", "xywz", "wxyz", "yzwx"]];
    let mut seen = 0;
    nth_expr(f, 0, &mut |e| match e {
        Expr::Ident(_) | Expr::Call(..) | Expr::Member(..) => {
            let width = ctx.env.of(e).width()? as usize;
            let options = PERMUTATIONS[width];
            let here = n.checked_sub(seen).filter(|k| *k < options.len());
            seen += options.len();
            here.map(|k| Expr::Member(b(e.clone()), options[k].to_owned()))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// One component of a vector name negated: `v * vec3(1.0, -1.0, 1.0)`.
fn negate_one_component(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let mut seen = 0;
    nth_expr(f, 0, &mut |e| match e {
        Expr::Ident(_) if ctx.env.of(e).is_float() => {
            let t = ctx.env.of(e);
            let width = t.width()? as usize;
            let here = n.checked_sub(seen).filter(|k| *k < width);
            seen += width;
            let k = here?;
            let signs = (0..width).map(|j| lit(if j == k { "-1.0" } else { "1.0" })).collect();
            Some(Expr::Binary(BinOp::Mul, b(e.clone()), b(Expr::Call(t.spelled()?, signs))))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn scale_result(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n / 2, &mut |body, i| match &body[i] {
        Stmt::Return(Some(e)) if ctx.env.of(e).is_float() || is_matrix(&ctx.env.of(e)) => {
            let factor = lit(["0.5", "2.0"][n % 2]);
            Some((1, vec![Stmt::Return(Some(Expr::Binary(BinOp::Mul, b(e.clone()), b(factor))))]))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn constant_result(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_stmt(f, n / 2, &mut |body, i| match &body[i] {
        Stmt::Return(Some(e)) => {
            let t = ctx.env.of(e);
            let value = match (&t, n % 2) {
                (Ty::Matrix(c, r), 1) if c == r => identity(*c),
                (Ty::Matrix(..), _) => Expr::Call(t.spelled()?, vec![]),
                (Ty::Vector(..), k) => Expr::Call(t.spelled()?, vec![lit(["0.0", "1.0"][k])]),
                (Ty::Scalar(Scalar::F32), k) => lit(["0.0", "1.0"][k]),
                _ => return None,
            };
            (value != *e).then(|| (1, vec![Stmt::Return(Some(value))]))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// `textureSample` as a read of a fixed level or with a bias.
fn sample_another_level(_: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n / 4, &mut |e| match e {
        Expr::Call(callee, args) if callee == "textureSample" && args.len() == 3 => {
            let (call, extra) = [
                ("textureSampleLevel", "0.0"),
                ("textureSampleLevel", "2.0"),
                ("textureSampleBias", "1.5"),
                ("textureSampleBias", "-1.5"),
            ][n % 4];
            let mut changed = args.clone();
            changed.push(lit(extra));
            Some(Expr::Call(call.into(), changed))
        }
        _ => None,
    })
    .map(Edited::plain)
}

fn transpose_operand(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match (e, ctx.env.of(e)) {
        (Expr::Ident(_), Ty::Matrix(c, r)) if c == r => Some(Expr::Call("transpose".into(), vec![e.clone()])),
        _ => None,
    })
    .map(Edited::plain)
}

fn identity_operand(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match (e, ctx.env.of(e)) {
        (Expr::Ident(_), Ty::Matrix(c, r)) if c == r => Some(identity(c)),
        _ => None,
    })
    .map(Edited::plain)
}

/// A matrix name with two of its columns exchanged.
fn swap_columns(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    let mut seen = 0;
    nth_expr(f, 0, &mut |e| match (e, ctx.env.of(e)) {
        (Expr::Ident(_), Ty::Matrix(c, r)) => {
            let pairs: Vec<(u8, u8)> = (0..c - 1).map(|k| (k, k + 1)).collect();
            let here = n.checked_sub(seen).filter(|k| *k < pairs.len());
            seen += pairs.len();
            let (a, bb) = pairs[here?];
            let columns = (0..c)
                .map(|k| {
                    let from = if k == a {
                        bb
                    } else if k == bb {
                        a
                    } else {
                        k
                    };
                    Expr::Index(b(e.clone()), b(lit(&from.to_string())))
                })
                .collect();
            Some(Expr::Call(format!("mat{c}x{r}<f32>"), columns))
        }
        _ => None,
    })
    .map(Edited::plain)
}

/// A 4 x 4 matrix name with its translation column replaced by (0, 0, 0, 1).
fn drop_translation(ctx: &Ctx, f: &Function, n: usize) -> Option<Edited> {
    nth_expr(f, n, &mut |e| match (e, ctx.env.of(e)) {
        (Expr::Ident(_), Ty::Matrix(4, 4)) => {
            let mut columns: Vec<Expr> = (0..3).map(|k| Expr::Index(b(e.clone()), b(lit(&k.to_string())))).collect();
            columns.push(Expr::Call("vec4<f32>".into(), vec![lit("0.0"), lit("0.0"), lit("0.0"), lit("1.0")]));
            Some(Expr::Call("mat4x4<f32>".into(), columns))
        }
        _ => None,
    })
    .map(Edited::plain)
}

//! Walking a function's statements and expressions in one fixed order, to change exactly the
//! n-th place where an edit applies.

use shadelab_wgsl::{Expr, Function, Stmt};

/// Calls `f` on every expression of `body`, parents before children, left to right.
pub fn walk_exprs(body: &[Stmt], f: &mut dyn FnMut(&Expr)) {
    for s in body {
        for e in stmt_exprs(s) {
            walk_expr(e, f);
        }
        for b in stmt_bodies(s) {
            walk_exprs(b, f);
        }
    }
}

fn walk_expr(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    f(e);
    for c in children(e) {
        walk_expr(c, f);
    }
}

fn children(e: &Expr) -> Vec<&Expr> {
    match e {
        Expr::Literal(_) | Expr::Ident(_) => vec![],
        Expr::Call(_, args) => args.iter().collect(),
        Expr::Member(b, _) | Expr::Unary(_, b) => vec![b],
        Expr::Index(b, i) => vec![b, i],
        Expr::Binary(_, l, r) => vec![l, r],
    }
}

fn children_mut(e: &mut Expr) -> Vec<&mut Expr> {
    match e {
        Expr::Literal(_) | Expr::Ident(_) => vec![],
        Expr::Call(_, args) => args.iter_mut().collect(),
        Expr::Member(b, _) | Expr::Unary(_, b) => vec![b],
        Expr::Index(b, i) => vec![b, i],
        Expr::Binary(_, l, r) => vec![l, r],
    }
}

/// The expressions a statement holds directly (not those of nested bodies), in order.
/// Assignment targets are places, not values, and are left out.
fn stmt_exprs(s: &Stmt) -> Vec<&Expr> {
    match s {
        Stmt::Decl { value, .. } => value.iter().collect(),
        Stmt::Assign { value, .. } => vec![value],
        Stmt::Step { .. } => vec![],
        Stmt::Return(e) => e.iter().collect(),
        Stmt::If { cond, .. } | Stmt::While { cond, .. } => vec![cond],
        Stmt::For { init, cond, update, .. } => {
            let mut out: Vec<&Expr> = Vec::new();
            if let Some(i) = init {
                out.extend(stmt_exprs(i));
            }
            out.extend(cond.iter());
            if let Some(u) = update {
                out.extend(stmt_exprs(u));
            }
            out
        }
        Stmt::Call(e) => vec![e],
        Stmt::Loop(_) | Stmt::Block(_) | Stmt::Break | Stmt::Continue => vec![],
    }
}

fn stmt_exprs_mut(s: &mut Stmt) -> Vec<&mut Expr> {
    match s {
        Stmt::Decl { value, .. } => value.iter_mut().collect(),
        Stmt::Assign { value, .. } => vec![value],
        Stmt::Step { .. } => vec![],
        Stmt::Return(e) => e.iter_mut().collect(),
        Stmt::If { cond, .. } | Stmt::While { cond, .. } => vec![cond],
        Stmt::For { init, cond, update, .. } => {
            let mut out: Vec<&mut Expr> = Vec::new();
            if let Some(i) = init {
                out.extend(stmt_exprs_mut(i));
            }
            out.extend(cond.iter_mut());
            if let Some(u) = update {
                out.extend(stmt_exprs_mut(u));
            }
            out
        }
        Stmt::Call(e) => vec![e],
        Stmt::Loop(_) | Stmt::Block(_) | Stmt::Break | Stmt::Continue => vec![],
    }
}

pub fn stmt_bodies(s: &Stmt) -> Vec<&Vec<Stmt>> {
    match s {
        Stmt::If { then, otherwise, .. } => std::iter::once(then).chain(otherwise.iter()).collect(),
        Stmt::For { body, .. } | Stmt::While { body, .. } | Stmt::Loop(body) | Stmt::Block(body) => vec![body],
        _ => vec![],
    }
}

fn stmt_bodies_mut(s: &mut Stmt) -> Vec<&mut Vec<Stmt>> {
    match s {
        Stmt::If { then, otherwise, .. } => std::iter::once(then).chain(otherwise.iter_mut()).collect(),
        Stmt::For { body, .. } | Stmt::While { body, .. } | Stmt::Loop(body) | Stmt::Block(body) => vec![body],
        _ => vec![],
    }
}

/// `f` with the `n`-th expression for which `edit` returns a replacement replaced by it.
pub fn nth_expr(f: &Function, n: usize, edit: &mut dyn FnMut(&Expr) -> Option<Expr>) -> Option<Function> {
    let mut g = f.clone();
    let mut count = 0;
    let done = exprs_in_body(&mut g.body, n, &mut count, edit);
    done.then_some(g)
}

fn exprs_in_body(body: &mut [Stmt], n: usize, count: &mut usize, edit: &mut dyn FnMut(&Expr) -> Option<Expr>) -> bool {
    for s in body.iter_mut() {
        for e in stmt_exprs_mut(s) {
            if expr_nth(e, n, count, edit) {
                return true;
            }
        }
        for b in stmt_bodies_mut(s) {
            if exprs_in_body(b, n, count, edit) {
                return true;
            }
        }
    }
    false
}

fn expr_nth(e: &mut Expr, n: usize, count: &mut usize, edit: &mut dyn FnMut(&Expr) -> Option<Expr>) -> bool {
    if let Some(new) = edit(e) {
        if *count == n {
            *e = new;
            return true;
        }
        *count += 1;
    }
    children_mut(e).into_iter().any(|c| expr_nth(c, n, count, edit))
}

/// An edit of a body at an index: how many statements from there it replaces, and with what.
pub type StmtEdit<'a> = dyn FnMut(&[Stmt], usize) -> Option<(usize, Vec<Stmt>)> + 'a;

/// `f` with the `n`-th body position for which `edit` returns replacements changed: `edit`
/// sees a body and an index into it and returns how many statements from there it replaces
/// and with what.
pub fn nth_stmt(f: &Function, n: usize, edit: &mut StmtEdit<'_>) -> Option<Function> {
    let mut g = f.clone();
    let mut count = 0;
    stmts_in_body(&mut g.body, n, &mut count, edit).then_some(g)
}

fn stmts_in_body(body: &mut Vec<Stmt>, n: usize, count: &mut usize, edit: &mut StmtEdit<'_>) -> bool {
    let mut i = 0;
    while i < body.len() {
        if let Some((len, with)) = edit(body, i) {
            if *count == n {
                body.splice(i..i + len, with);
                return true;
            }
            *count += 1;
        }
        for b in stmt_bodies_mut(&mut body[i]) {
            if stmts_in_body(b, n, count, edit) {
                return true;
            }
        }
        i += 1;
    }
    false
}

/// Every identifier an expression uses.
pub fn identifiers(e: &Expr) -> Vec<String> {
    let mut out = Vec::new();
    walk_expr(e, &mut |x| {
        if let Expr::Ident(n) = x {
            out.push(n.clone());
        }
    });
    out
}

/// Whether an expression calls anything but plain arithmetic built-ins: texture reads (whose
/// implicit derivatives need uniform control flow) and user functions are not moved or
/// duplicated.
pub fn is_plain(e: &Expr) -> bool {
    let mut plain = true;
    walk_expr(e, &mut |x| {
        if let Expr::Call(callee, _) = x {
            let base = callee.split('<').next().unwrap_or(callee);
            let builtin_math = [
                "abs",
                "normalize",
                "dot",
                "cross",
                "length",
                "min",
                "max",
                "clamp",
                "mix",
                "step",
                "select",
                "any",
                "all",
                "sqrt",
                "inverseSqrt",
                "reflect",
                "transpose",
                "f32",
                "i32",
                "u32",
                "floor",
                "fma",
                "pow",
                "saturate",
                "sign",
                "round",
            ];
            if !(base.starts_with("vec") || base.starts_with("mat") || builtin_math.contains(&base)) {
                plain = false;
            }
        }
    });
    plain
}

/// Replaces every `Ident(from)` in `f` (uses and declarations) with `to`.
pub fn rename(f: &Function, from: &str, to: &str) -> Function {
    let mut g = f.clone();
    for p in &mut g.params {
        if p.0 == from {
            p.0 = to.to_owned();
        }
    }
    rename_body(&mut g.body, from, to);
    g
}

fn rename_body(body: &mut [Stmt], from: &str, to: &str) {
    for s in body.iter_mut() {
        if let Stmt::Decl { name, .. } = s
            && name == from
        {
            *name = to.to_owned();
        }
        if let Stmt::For { init: Some(i), .. } = s
            && let Stmt::Decl { name, .. } = i.as_mut()
            && name == from
        {
            *name = to.to_owned();
        }
        match s {
            Stmt::Assign { target, .. } | Stmt::Step { target, .. } => rename_expr(target, from, to),
            Stmt::For { update: Some(u), .. } => match u.as_mut() {
                Stmt::Assign { target, .. } | Stmt::Step { target, .. } => rename_expr(target, from, to),
                _ => {}
            },
            _ => {}
        }
        for e in stmt_exprs_mut(s) {
            rename_expr(e, from, to);
        }
        for b in stmt_bodies_mut(s) {
            rename_body(b, from, to);
        }
    }
}

fn rename_expr(e: &mut Expr, from: &str, to: &str) {
    if let Expr::Ident(n) = e
        && n == from
    {
        *n = to.to_owned();
    }
    for c in children_mut(e) {
        rename_expr(c, from, to);
    }
}

/// Whether a body (nested ones included) assigns to `name` or leaves its loop early.
pub fn assigns_or_jumps(body: &[Stmt], name: &str) -> bool {
    body.iter().any(|s| {
        let own = match s {
            Stmt::Assign { target: Expr::Ident(n), .. } | Stmt::Step { target: Expr::Ident(n), .. } => n == name,
            Stmt::Break | Stmt::Continue | Stmt::Return(_) => true,
            _ => false,
        };
        own || stmt_bodies(s).into_iter().any(|b| assigns_or_jumps(b, name))
    })
}

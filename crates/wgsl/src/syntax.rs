//! The syntax tree for the WGSL a task function is written in — statements, expressions,
//! `let`/`var`, `if`, `for` — with a parser and a printer, so that code can be rewritten by
//! structure rather than by text. Module-level declarations (structs, globals, other
//! functions' signatures) are read only for their types.

use std::fmt::Write;

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number or boolean as written: `1.0`, `1e-6`, `3u`, `true`.
    Literal(String),
    Ident(String),
    /// A function or constructor call; `callee` keeps its template: `vec3<f32>`.
    Call(String, Vec<Expr>),
    Member(Box<Expr>, String),
    Index(Box<Expr>, Box<Expr>),
    Unary(UnOp, Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnOp {
    Neg,
    Not,
    BitNot,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Or,
    And,
    BitOr,
    BitXor,
    BitAnd,
    Eq,
    Ne,
    Lt,
    Gt,
    Le,
    Ge,
    Shl,
    Shr,
    Add,
    Sub,
    Mul,
    Div,
    Rem,
}

impl BinOp {
    const ALL: [(BinOp, &'static str); 18] = [
        (BinOp::Or, "||"),
        (BinOp::And, "&&"),
        (BinOp::BitOr, "|"),
        (BinOp::BitXor, "^"),
        (BinOp::BitAnd, "&"),
        (BinOp::Eq, "=="),
        (BinOp::Ne, "!="),
        (BinOp::Lt, "<"),
        (BinOp::Gt, ">"),
        (BinOp::Le, "<="),
        (BinOp::Ge, ">="),
        (BinOp::Shl, "<<"),
        (BinOp::Shr, ">>"),
        (BinOp::Add, "+"),
        (BinOp::Sub, "-"),
        (BinOp::Mul, "*"),
        (BinOp::Div, "/"),
        (BinOp::Rem, "%"),
    ];

    pub fn symbol(self) -> &'static str {
        Self::ALL.iter().find(|(op, _)| *op == self).map(|(_, s)| *s).expect("every operator has a symbol")
    }

    fn from_symbol(s: &str) -> Option<Self> {
        Self::ALL.iter().find(|(_, sym)| *sym == s).map(|(op, _)| *op)
    }

    fn precedence(self) -> u8 {
        match self {
            BinOp::Or => 1,
            BinOp::And => 2,
            BinOp::BitOr => 3,
            BinOp::BitXor => 4,
            BinOp::BitAnd => 5,
            BinOp::Eq | BinOp::Ne => 6,
            BinOp::Lt | BinOp::Gt | BinOp::Le | BinOp::Ge => 7,
            BinOp::Shl | BinOp::Shr => 8,
            BinOp::Add | BinOp::Sub => 9,
            BinOp::Mul | BinOp::Div | BinOp::Rem => 10,
        }
    }

    pub fn is_comparison(self) -> bool {
        matches!(self, BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Gt | BinOp::Le | BinOp::Ge)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    Let,
    Var,
    Const,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    Decl {
        binding: Binding,
        name: String,
        ty: Option<String>,
        value: Option<Expr>,
    },
    /// `target = value`, or `target op= value`.
    Assign {
        target: Expr,
        op: Option<BinOp>,
        value: Expr,
    },
    /// `target++` (`up`) or `target--`.
    Step {
        target: Expr,
        up: bool,
    },
    Return(Option<Expr>),
    If {
        cond: Expr,
        then: Vec<Stmt>,
        otherwise: Option<Vec<Stmt>>,
    },
    For {
        init: Option<Box<Stmt>>,
        cond: Option<Expr>,
        update: Option<Box<Stmt>>,
        body: Vec<Stmt>,
    },
    Loop(Vec<Stmt>),
    While {
        cond: Expr,
        body: Vec<Stmt>,
    },
    Break,
    Continue,
    /// A call for its effect.
    Call(Expr),
    Block(Vec<Stmt>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    pub name: String,
    /// (name, type as written)
    pub params: Vec<(String, String)>,
    pub ret: Option<String>,
    pub body: Vec<Stmt>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Tok {
    Ident(String),
    Number(String),
    Punct(&'static str),
}

#[derive(Debug, PartialEq, Eq)]
pub struct ParseError(pub String);

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

const PUNCT: [&str; 37] = [
    "->", "<<=", ">>=", "<=", ">=", "==", "!=", "&&", "||", "++", "--", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=",
    "(", ")", "{", "}", "[", "]", "<", ">", ",", ";", ":", ".", "=", "+", "-", "*", "/", "@",
];
const SINGLE: [&str; 6] = ["%", "!", "~", "&", "|", "^"];

fn lex(text: &str) -> Result<Vec<Tok>, ParseError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    'outer: while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() || text[i..].starts_with('\u{feff}') {
            i += if c.is_ascii() { 1 } else { 3 };
            continue;
        }
        if text[i..].starts_with("//") {
            i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
            continue;
        }
        if text[i..].starts_with("/*") {
            let mut depth = 0;
            while i < bytes.len() {
                if text[i..].starts_with("/*") {
                    depth += 1;
                    i += 2;
                } else if text[i..].starts_with("*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        continue 'outer;
                    }
                } else {
                    i += 1;
                }
            }
            continue;
        }
        if c.is_ascii_digit() || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let start = i;
            if text[i..].starts_with("0x") || text[i..].starts_with("0X") {
                i += 2;
                while i < bytes.len() && (bytes[i].is_ascii_hexdigit() || bytes[i] == b'.') {
                    i += 1;
                }
            } else {
                while i < bytes.len() {
                    let b = bytes[i];
                    let exponent_sign = (b == b'-' || b == b'+') && matches!(bytes[i - 1], b'e' | b'E');
                    if b.is_ascii_digit() || b == b'.' || b == b'e' || b == b'E' || exponent_sign {
                        i += 1;
                    } else {
                        break;
                    }
                }
            }
            while i < bytes.len() && matches!(bytes[i], b'f' | b'h' | b'u' | b'i') {
                i += 1;
            }
            out.push(Tok::Number(text[start..i].to_owned()));
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push(Tok::Ident(text[start..i].to_owned()));
            continue;
        }
        for p in PUNCT.iter().chain(&SINGLE) {
            if text[i..].starts_with(p) {
                out.push(Tok::Punct(p));
                i += p.len();
                continue 'outer;
            }
        }
        return Err(ParseError(format!("unexpected character {:?}", &text[i..].chars().next().unwrap_or(' '))));
    }
    Ok(out)
}

/// Names that take a template before their argument list.
fn is_templated(name: &str) -> bool {
    name.starts_with("vec") || name.starts_with("mat") || name == "array" || name == "ptr" || name == "atomic"
}

struct Parser {
    toks: Vec<Tok>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at)
    }

    fn peek_punct(&self, p: &str) -> bool {
        matches!(self.peek(), Some(Tok::Punct(q)) if *q == p)
    }

    fn peek_ident(&self, word: &str) -> bool {
        matches!(self.peek(), Some(Tok::Ident(w)) if w == word)
    }

    fn eat_punct(&mut self, p: &str) -> bool {
        let here = self.peek_punct(p);
        self.at += usize::from(here);
        here
    }

    fn expect(&mut self, p: &str) -> Result<(), ParseError> {
        if self.eat_punct(p) { Ok(()) } else { Err(self.error(&format!("expected `{p}`"))) }
    }

    fn error(&self, what: &str) -> ParseError {
        ParseError(format!("{what}, found {:?}", self.peek()))
    }

    fn ident(&mut self) -> Result<String, ParseError> {
        match self.peek().cloned() {
            Some(Tok::Ident(name)) => {
                self.at += 1;
                Ok(name)
            }
            _ => Err(self.error("expected a name")),
        }
    }

    /// A type as written: a name and its template, `vec3<f32>`, `array<f32, 9>`.
    fn ty(&mut self) -> Result<String, ParseError> {
        let mut text = self.ident()?;
        if self.peek_punct("<") {
            text.push_str(&self.template()?);
        }
        Ok(text)
    }

    /// `<...>` as text, nested templates included.
    fn template(&mut self) -> Result<String, ParseError> {
        self.expect("<")?;
        let mut parts = Vec::new();
        loop {
            if self.peek_punct(">") {
                self.at += 1;
                break;
            }
            if self.eat_punct(",") {
                continue;
            }
            match self.peek().cloned() {
                Some(Tok::Number(n)) => {
                    self.at += 1;
                    parts.push(n);
                }
                Some(Tok::Ident(_)) => parts.push(self.ty()?),
                _ => return Err(self.error("expected a template argument")),
            }
        }
        Ok(format!("<{}>", parts.join(", ")))
    }

    fn function(&mut self) -> Result<Function, ParseError> {
        while self.eat_punct("@") {
            self.ident()?;
            if self.peek_punct("(") {
                self.skip_group("(", ")")?;
            }
        }
        if !self.peek_ident("fn") {
            return Err(self.error("expected `fn`"));
        }
        self.at += 1;
        let name = self.ident()?;
        self.expect("(")?;
        let mut params = Vec::new();
        while !self.eat_punct(")") {
            let p = self.ident()?;
            self.expect(":")?;
            params.push((p, self.ty()?));
            if !self.eat_punct(",") {
                self.expect(")")?;
                break;
            }
        }
        let ret = if self.eat_punct("->") { Some(self.ty()?) } else { None };
        let body = self.block()?;
        Ok(Function { name, params, ret, body })
    }

    fn skip_group(&mut self, open: &str, close: &str) -> Result<(), ParseError> {
        let mut depth = 0;
        loop {
            match self.peek() {
                None => return Err(self.error("unbalanced brackets")),
                Some(Tok::Punct(p)) if *p == open => depth += 1,
                Some(Tok::Punct(p)) if *p == close => {
                    depth -= 1;
                    if depth == 0 {
                        self.at += 1;
                        return Ok(());
                    }
                }
                _ => {}
            }
            self.at += 1;
        }
    }

    fn block(&mut self) -> Result<Vec<Stmt>, ParseError> {
        self.expect("{")?;
        let mut body = Vec::new();
        while !self.eat_punct("}") {
            if self.peek().is_none() {
                return Err(self.error("expected `}`"));
            }
            if self.eat_punct(";") {
                continue;
            }
            body.push(self.statement()?);
        }
        Ok(body)
    }

    fn statement(&mut self) -> Result<Stmt, ParseError> {
        if self.peek_punct("{") {
            return Ok(Stmt::Block(self.block()?));
        }
        let word = match self.peek() {
            Some(Tok::Ident(w)) => w.clone(),
            _ => String::new(),
        };
        match word.as_str() {
            "return" => {
                self.at += 1;
                let value = if self.peek_punct(";") { None } else { Some(self.expr()?) };
                self.expect(";")?;
                Ok(Stmt::Return(value))
            }
            "if" => self.if_statement(),
            "for" => {
                self.at += 1;
                self.expect("(")?;
                let init = if self.peek_punct(";") { None } else { Some(Box::new(self.simple()?)) };
                self.expect(";")?;
                let cond = if self.peek_punct(";") { None } else { Some(self.expr()?) };
                self.expect(";")?;
                let update = if self.peek_punct(")") { None } else { Some(Box::new(self.simple()?)) };
                self.expect(")")?;
                Ok(Stmt::For { init, cond, update, body: self.block()? })
            }
            "loop" => {
                self.at += 1;
                Ok(Stmt::Loop(self.block()?))
            }
            "while" => {
                self.at += 1;
                let cond = self.expr()?;
                Ok(Stmt::While { cond, body: self.block()? })
            }
            "break" | "continue" => {
                self.at += 1;
                self.expect(";")?;
                Ok(if word == "break" { Stmt::Break } else { Stmt::Continue })
            }
            _ => {
                let s = self.simple()?;
                self.expect(";")?;
                Ok(s)
            }
        }
    }

    fn if_statement(&mut self) -> Result<Stmt, ParseError> {
        self.at += 1; // `if`
        let cond = self.expr()?;
        let then = self.block()?;
        let otherwise = if self.peek_ident("else") {
            self.at += 1;
            if self.peek_ident("if") { Some(vec![self.if_statement()?]) } else { Some(self.block()?) }
        } else {
            None
        };
        Ok(Stmt::If { cond, then, otherwise })
    }

    /// A statement without its `;`: declarations, assignments, steps, calls.
    fn simple(&mut self) -> Result<Stmt, ParseError> {
        let word = match self.peek() {
            Some(Tok::Ident(w)) => w.clone(),
            _ => String::new(),
        };
        let binding = match word.as_str() {
            "let" => Some(Binding::Let),
            "var" => Some(Binding::Var),
            "const" => Some(Binding::Const),
            _ => None,
        };
        if let Some(binding) = binding {
            self.at += 1;
            if binding == Binding::Var && self.peek_punct("<") {
                self.template()?;
            }
            let name = self.ident()?;
            let ty = if self.eat_punct(":") { Some(self.ty()?) } else { None };
            let value = if self.eat_punct("=") { Some(self.expr()?) } else { None };
            return Ok(Stmt::Decl { binding, name, ty, value });
        }
        let target = self.expr()?;
        if self.eat_punct("++") {
            return Ok(Stmt::Step { target, up: true });
        }
        if self.eat_punct("--") {
            return Ok(Stmt::Step { target, up: false });
        }
        if self.eat_punct("=") {
            return Ok(Stmt::Assign { target, op: None, value: self.expr()? });
        }
        for (p, op) in [
            ("+=", BinOp::Add),
            ("-=", BinOp::Sub),
            ("*=", BinOp::Mul),
            ("/=", BinOp::Div),
            ("%=", BinOp::Rem),
            ("&=", BinOp::BitAnd),
            ("|=", BinOp::BitOr),
            ("^=", BinOp::BitXor),
        ] {
            if self.eat_punct(p) {
                return Ok(Stmt::Assign { target, op: Some(op), value: self.expr()? });
            }
        }
        match target {
            Expr::Call(..) => Ok(Stmt::Call(target)),
            _ => Err(self.error("expected an assignment or a call")),
        }
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        self.binary(1)
    }

    fn binary(&mut self, min: u8) -> Result<Expr, ParseError> {
        let mut left = self.unary()?;
        loop {
            let op = match self.peek() {
                Some(Tok::Punct(p)) => BinOp::from_symbol(p),
                _ => None,
            };
            let Some(op) = op.filter(|op| op.precedence() >= min) else { break };
            self.at += 1;
            let right = self.binary(op.precedence() + 1)?;
            left = Expr::Binary(op, Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        for (p, op) in [("-", UnOp::Neg), ("!", UnOp::Not), ("~", UnOp::BitNot)] {
            if self.eat_punct(p) {
                return Ok(Expr::Unary(op, Box::new(self.unary()?)));
            }
        }
        let mut e = self.primary()?;
        loop {
            if self.eat_punct(".") {
                e = Expr::Member(Box::new(e), self.ident()?);
            } else if self.eat_punct("[") {
                let index = self.expr()?;
                self.expect("]")?;
                e = Expr::Index(Box::new(e), Box::new(index));
            } else {
                return Ok(e);
            }
        }
    }

    fn primary(&mut self) -> Result<Expr, ParseError> {
        match self.peek().cloned() {
            Some(Tok::Number(n)) => {
                self.at += 1;
                Ok(Expr::Literal(n))
            }
            Some(Tok::Ident(name)) if name == "true" || name == "false" => {
                self.at += 1;
                Ok(Expr::Literal(name))
            }
            Some(Tok::Ident(name)) => {
                self.at += 1;
                let mut callee = name.clone();
                if is_templated(&name) && self.peek_punct("<") {
                    callee.push_str(&self.template()?);
                }
                if self.eat_punct("(") {
                    let mut args = Vec::new();
                    while !self.eat_punct(")") {
                        args.push(self.expr()?);
                        if !self.eat_punct(",") {
                            self.expect(")")?;
                            break;
                        }
                    }
                    Ok(Expr::Call(callee, args))
                } else {
                    Ok(Expr::Ident(callee))
                }
            }
            Some(Tok::Punct("(")) => {
                self.at += 1;
                let e = self.expr()?;
                self.expect(")")?;
                Ok(e)
            }
            _ => Err(self.error("expected an expression")),
        }
    }
}

/// Parses one function definition.
pub fn parse_function(text: &str) -> Result<Function, ParseError> {
    let mut p = Parser { toks: lex(text)?, at: 0 };
    let f = p.function()?;
    if p.at != p.toks.len() {
        return Err(p.error("expected the end of the function"));
    }
    Ok(f)
}

/// What module-level declarations say about types: struct fields, globals, function
/// signatures. Read leniently: anything else is skipped.
#[derive(Clone, Debug, Default)]
pub struct Declarations {
    pub structs: Vec<(String, Vec<(String, String)>)>,
    pub globals: Vec<(String, String)>,
    pub functions: Vec<(String, Vec<String>, Option<String>)>,
}

pub fn declarations(text: &str) -> Declarations {
    let mut d = Declarations::default();
    let Ok(toks) = lex(text) else { return d };
    let mut p = Parser { toks, at: 0 };
    while let Some(tok) = p.peek().cloned() {
        let start = p.at;
        let word = if let Tok::Ident(w) = &tok { w.as_str() } else { "" };
        let parsed: Result<(), ParseError> = (|| {
            match word {
                "struct" => {
                    p.at += 1;
                    let name = p.ident()?;
                    p.expect("{")?;
                    let mut fields = Vec::new();
                    while !p.eat_punct("}") {
                        while p.eat_punct("@") {
                            p.ident()?;
                            if p.peek_punct("(") {
                                p.skip_group("(", ")")?;
                            }
                        }
                        let field = p.ident()?;
                        p.expect(":")?;
                        fields.push((field, p.ty()?));
                        p.eat_punct(",");
                    }
                    d.structs.push((name, fields));
                }
                "var" | "const" | "override" => {
                    p.at += 1;
                    if p.peek_punct("<") {
                        p.template()?;
                    }
                    let name = p.ident()?;
                    if p.eat_punct(":") {
                        d.globals.push((name, p.ty()?));
                    }
                    while !p.eat_punct(";") {
                        p.at += 1;
                        if p.peek().is_none() {
                            break;
                        }
                    }
                }
                "fn" => {
                    let f = p.function()?;
                    d.functions.push((f.name, f.params.into_iter().map(|(_, t)| t).collect(), f.ret));
                }
                _ => p.at += 1,
            }
            Ok(())
        })();
        if parsed.is_err() {
            p.at = start + 1;
        }
    }
    d
}

const INDENT: &str = "    ";

/// The function as WGSL text.
pub fn print_function(f: &Function) -> String {
    let params: Vec<String> = f.params.iter().map(|(n, t)| format!("{n}: {t}")).collect();
    let mut out = format!("fn {}({})", f.name, params.join(", "));
    if let Some(ret) = &f.ret {
        write!(out, " -> {ret}").unwrap();
    }
    out.push_str(" {\n");
    for s in &f.body {
        print_stmt(s, 1, &mut out);
    }
    out.push_str("}\n");
    out
}

fn print_block(body: &[Stmt], depth: usize, out: &mut String) {
    out.push_str("{\n");
    for s in body {
        print_stmt(s, depth + 1, out);
    }
    out.push_str(&INDENT.repeat(depth));
    out.push('}');
}

fn print_stmt(s: &Stmt, depth: usize, out: &mut String) {
    out.push_str(&INDENT.repeat(depth));
    match s {
        Stmt::If { .. } => print_if(s, depth, out),
        Stmt::For { init, cond, update, body } => {
            out.push_str("for (");
            if let Some(i) = init {
                out.push_str(&simple(i));
            }
            out.push_str("; ");
            if let Some(c) = cond {
                out.push_str(&print_expr(c));
            }
            out.push_str("; ");
            if let Some(u) = update {
                out.push_str(&simple(u));
            }
            out.push_str(") ");
            print_block(body, depth, out);
        }
        Stmt::Loop(body) => {
            out.push_str("loop ");
            print_block(body, depth, out);
        }
        Stmt::While { cond, body } => {
            write!(out, "while {} ", print_expr(cond)).unwrap();
            print_block(body, depth, out);
        }
        Stmt::Block(body) => print_block(body, depth, out),
        Stmt::Return(None) => out.push_str("return;"),
        Stmt::Return(Some(e)) => write!(out, "return {};", print_expr(e)).unwrap(),
        Stmt::Break => out.push_str("break;"),
        Stmt::Continue => out.push_str("continue;"),
        other => {
            out.push_str(&simple(other));
            out.push(';');
        }
    }
    out.push('\n');
}

fn print_if(s: &Stmt, depth: usize, out: &mut String) {
    let Stmt::If { cond, then, otherwise } = s else { return };
    write!(out, "if {} ", print_expr(cond)).unwrap();
    print_block(then, depth, out);
    match otherwise.as_deref() {
        None => {}
        Some([nested @ Stmt::If { .. }]) => {
            out.push_str(" else ");
            print_if(nested, depth, out);
        }
        Some(body) => {
            out.push_str(" else ");
            print_block(body, depth, out);
        }
    }
}

fn simple(s: &Stmt) -> String {
    match s {
        Stmt::Decl { binding, name, ty, value } => {
            let keyword = match binding {
                Binding::Let => "let",
                Binding::Var => "var",
                Binding::Const => "const",
            };
            let mut text = format!("{keyword} {name}");
            if let Some(t) = ty {
                write!(text, ": {t}").unwrap();
            }
            if let Some(v) = value {
                write!(text, " = {}", print_expr(v)).unwrap();
            }
            text
        }
        Stmt::Assign { target, op, value } => {
            let op = op.map_or(String::new(), |o| o.symbol().to_owned());
            format!("{} {op}= {}", print_expr(target), print_expr(value))
        }
        Stmt::Step { target, up } => format!("{}{}", print_expr(target), if *up { "++" } else { "--" }),
        Stmt::Call(e) => print_expr(e),
        _ => String::new(),
    }
}

/// The expression with the parentheses its structure needs, no more.
pub fn print_expr(e: &Expr) -> String {
    match e {
        Expr::Literal(l) => l.clone(),
        Expr::Ident(n) => n.clone(),
        Expr::Call(callee, args) => {
            let args: Vec<String> = args.iter().map(print_expr).collect();
            format!("{callee}({})", args.join(", "))
        }
        Expr::Member(base, m) => format!("{}.{m}", postfix_operand(base)),
        Expr::Index(base, i) => format!("{}[{}]", postfix_operand(base), print_expr(i)),
        Expr::Unary(op, inner) => {
            let sym = match op {
                UnOp::Neg => "-",
                UnOp::Not => "!",
                UnOp::BitNot => "~",
            };
            match **inner {
                Expr::Binary(..) | Expr::Unary(..) => format!("{sym}({})", print_expr(inner)),
                Expr::Literal(ref l) if l.starts_with('-') => format!("{sym}({l})"),
                _ => format!("{sym}{}", print_expr(inner)),
            }
        }
        Expr::Binary(op, l, r) => {
            let side = |e: &Expr, right: bool| match e {
                Expr::Binary(child, ..) if needs_parens(*op, *child, right) => format!("({})", print_expr(e)),
                _ => print_expr(e),
            };
            format!("{} {} {}", side(l, false), op.symbol(), side(r, true))
        }
    }
}

/// Whether a binary child of a binary parent needs parentheses. WGSL's grammar, not just
/// precedence: comparisons do not chain, `&&` and `||` do not mix, and bit operations and
/// shifts take only unary operands (or, for bit operations, a chain of the same one).
fn needs_parens(parent: BinOp, child: BinOp, right: bool) -> bool {
    let (p, c) = (parent.precedence(), child.precedence());
    match p {
        9 | 10 => c < p || (right && c == p),
        6 | 7 => c <= 7,
        1 | 2 => !(c >= 6 || (child == parent && !right)),
        _ => !(child == parent && !right && p != 8),
    }
}

fn postfix_operand(e: &Expr) -> String {
    match e {
        Expr::Binary(..) | Expr::Unary(..) => format!("({})", print_expr(e)),
        _ => print_expr(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn functions_print_back_as_they_parse() {
        let text = "fn f(coords: vec3<f32>, t: mat4x4<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        sum += g(vec3<f32>(coords.xy + vec2<f32>(f32(dy)) * texel, coords.z - 1e-3));
    }
    if any(coords.xy < vec2<f32>(0.0)) || coords.z > 1.0 {
        return 1.0;
    } else if !(sum > 2.0) {
        return -(sum - 1.0) * (t[0].x / 2.0);
    }
    return sum / 9.0;
}
";
        let f = parse_function(text).unwrap();
        let printed = print_function(&f);
        assert_eq!(printed, text);
        assert_eq!(parse_function(&printed).unwrap(), f);
    }

    #[test]
    fn precedence_survives_printing() {
        let f =
            parse_function("fn f(a: f32, b: f32, c: f32) -> f32 { return (a - b) - (c - a) * b / (a * c); }").unwrap();
        let Stmt::Return(Some(e)) = &f.body[0] else { panic!() };
        assert_eq!(print_expr(e), "a - b - (c - a) * b / (a * c)");
    }

    #[test]
    fn declarations_give_structs_globals_and_signatures() {
        let d = declarations(
            "struct S { @location(0) a: vec3<f32>, b: f32, }\n@group(0) @binding(1) var<uniform> s: S;\n\
             var t: texture_2d<f32>;\nfn g(x: f32) -> vec2<f32> { return vec2<f32>(x); }\n",
        );
        assert_eq!(d.structs[0].1[0], ("a".to_owned(), "vec3<f32>".to_owned()));
        assert_eq!(d.globals, [("s".to_owned(), "S".to_owned()), ("t".to_owned(), "texture_2d<f32>".to_owned())]);
        assert_eq!(d.functions[0], ("g".to_owned(), vec!["f32".to_owned()], Some("vec2<f32>".to_owned())));
    }
}

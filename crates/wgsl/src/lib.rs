//! The WGSL a task function is written in, as a syntax tree: [`parse_function`] and
//! [`print_function`] read and write it, so that code can be rewritten by structure rather
//! than by text (the variant generator), and [`normal_form`] gives the code two students
//! wrote the same shape when they differ only in layout, comments, local names, the spelling
//! of literals and the order of commutative operands (the class report's similar
//! submissions).

mod normal;
mod syntax;

pub use normal::{Normal, normal_form};
pub use syntax::{
    BinOp, Binding, Declarations, Expr, Function, ParseError, Stmt, UnOp, declarations, parse_function, print_expr,
    print_function,
};

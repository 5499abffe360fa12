//! Printing syntax trees back as plain text with as few parentheses as the
//! precedence rules allow, using the symbols' names as written.

use super::ast::{Expr, ExprKind, Func, RelOp, Relation, Side, UnitFactor};
use std::fmt;

/// Binding strength: sums 1, products 2, unary minus 3, powers 4, atoms 5.
fn precedence(e: &Expr) -> u8 {
    match &e.kind {
        ExprKind::Add(..) | ExprKind::Sub(..) => 1,
        ExprKind::Mul(..) | ExprKind::Div(..) => 2,
        ExprKind::Neg(_) => 3,
        ExprKind::Pow(..) => 4,
        ExprKind::Call(f, _) if matches!(f.value, Func::Root(_)) => 4,
        ExprKind::Number(q) if *q < 0 || *q.denom() != 1 => 3,
        _ => 5,
    }
}

fn child(f: &mut fmt::Formatter<'_>, e: &Expr, min: u8) -> fmt::Result {
    if precedence(e) < min {
        write!(f, "({e})")
    } else {
        write!(f, "{e}")
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            ExprKind::Number(q) => write!(f, "{q}"),
            ExprKind::Symbol(s) => f.write_str(s),
            ExprKind::Neg(a) => {
                f.write_str("-")?;
                child(f, a, 3)
            }
            ExprKind::Add(a, b) => {
                child(f, a, 1)?;
                f.write_str(" + ")?;
                child(f, b, 2)
            }
            ExprKind::Sub(a, b) => {
                child(f, a, 1)?;
                f.write_str(" - ")?;
                child(f, b, 2)
            }
            ExprKind::Mul(a, b) => {
                child(f, a, 2)?;
                f.write_str("*")?;
                child(f, b, 3)
            }
            ExprKind::Div(a, b) => {
                child(f, a, 2)?;
                f.write_str("/")?;
                child(f, b, 4)
            }
            ExprKind::Pow(a, n) => {
                if let ExprKind::Call(root, x) = &a.kind {
                    if let Func::Root(q) = root.value {
                        child(f, x, 5)?;
                        return write!(f, "^({}/{q})", n.value);
                    }
                }
                child(f, a, 5)?;
                if n.value < 0 {
                    write!(f, "^({})", n.value)
                } else {
                    write!(f, "^{}", n.value)
                }
            }
            ExprKind::Call(func, a) => match func.value {
                Func::Root(q) => {
                    child(f, a, 5)?;
                    write!(f, "^(1/{q})")
                }
                other => {
                    let name = other.name().expect("every function but a root has a name");
                    write!(f, "{name}({a})")
                }
            },
        }
    }
}

impl RelOp {
    /// The operator as written in a derivation file.
    pub fn ascii(self) -> &'static str {
        match self {
            RelOp::Eq => "=",
            RelOp::Lt => "<",
            RelOp::Le => "<=",
            RelOp::Gt => ">",
            RelOp::Ge => ">=",
            RelOp::Ne => "!=",
            RelOp::Approx => "~=",
        }
    }
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = |side: Side| match &self.unit {
            Some(u) if u.side == side => format!(" {}", unit_text(&u.dimension)),
            _ => String::new(),
        };
        write!(
            f,
            "{}{} {} {}{}",
            self.lhs,
            unit(Side::Lhs),
            self.op.value.ascii(),
            self.rhs,
            unit(Side::Rhs)
        )
    }
}

/// SI base units as a derivation writes them: `kg m s^-2`.
pub fn unit_text(factors: &[UnitFactor]) -> String {
    factors
        .iter()
        .map(|f| match f.exponent {
            1 => f.unit.clone(),
            e => format!("{}^{e}", f.unit),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

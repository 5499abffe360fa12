//! The display form of an expression: the syntax tree regrouped the way a
//! mathematician would write it, before any markup is chosen.
//!
//! The checker's trees follow the grammar (`1/2*A*B/(sigma*nu)*eta` is a
//! left-leaning chain of products and quotients); printed literally they put
//! ½ inside numerators and a `·1` where the note multiplies by one. Here a
//! chain of products and quotients becomes one [`Node::Product`]: its sign,
//! its rational coefficient, and the factors above and below the bar, in the
//! order written. Sums become a list of signed terms, so that `a + (−b)`
//! reads `a − b`. Nothing is simplified beyond that: no factor is cancelled,
//! reordered or merged, so what is shown is the checked expression, regrouped.
//!
//! [`width`] estimates the typeset width in em, which is what the typesetter
//! uses to decide where a long relation needs more than one line.

use crate::syntax::ast::{Expr, ExprKind, Func};
use rug::{Integer, Rational};

/// A sign of a term or a product.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sign {
    /// `+`
    Plus,
    /// `−`
    Minus,
}

impl Sign {
    fn flip(self) -> Sign {
        match self {
            Sign::Plus => Sign::Minus,
            Sign::Minus => Sign::Plus,
        }
    }
}

/// An expression as it is displayed.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// A nonnegative integer.
    Integer(Integer),
    /// A number shown as it was written (`0.75`, `1.5e-300`): decimals in
    /// a table or a message keep their digits rather than become fractions.
    Written(String),
    /// A symbol, by its name in the derivation.
    Symbol(String),
    /// Signed terms; the first may carry a minus.
    Sum(Vec<(Sign, Node)>),
    /// `sign · (numer/denom) · Π above / Π below`, the coefficient in
    /// lowest terms and positive.
    Product {
        /// The sign of the whole product.
        sign: Sign,
        /// The coefficient's numerator (≥ 1).
        numer: Integer,
        /// The coefficient's denominator (≥ 1).
        denom: Integer,
        /// Factors above the fraction bar, in the order written.
        above: Vec<Node>,
        /// Factors below it, in the order written.
        below: Vec<Node>,
    },
    /// `base^n`, `n ≠ 0`.
    Power(Box<Node>, i64),
    /// `base^(p/q)`, `q ≥ 2`, the fraction in lowest terms.
    FractionalPower(Box<Node>, i64, u32),
    /// `sin(x)`, `cos(x)`, `exp(x)`, `log(x)`, by name.
    Function(&'static str, Box<Node>),
    /// `√x`
    Sqrt(Box<Node>),
    /// `|x|`
    Abs(Box<Node>),
    /// `O(x)`: the order of a remainder (limit statements only).
    BigO(Box<Node>),
    /// `…`: the terms of a series that are not shown.
    Ellipsis,
}

fn rational(q: &Rational) -> (Sign, Integer, Integer) {
    let sign = if *q < 0 { Sign::Minus } else { Sign::Plus };
    (sign, q.numer().clone().abs(), q.denom().clone())
}

/// The pieces of a product while it is being gathered.
struct Gathered {
    sign: Sign,
    coefficient: Rational,
    above: Vec<Node>,
    below: Vec<Node>,
}

impl Node {
    /// The display form of `e`.
    pub fn of(e: &Expr) -> Node {
        match &e.kind {
            ExprKind::Add(..) | ExprKind::Sub(..) => {
                let mut terms = Vec::new();
                gather_terms(e, Sign::Plus, &mut terms);
                Node::Sum(terms)
            }
            ExprKind::Mul(..) | ExprKind::Div(..) | ExprKind::Neg(_) | ExprKind::Number(_) => {
                let mut g = Gathered {
                    sign: Sign::Plus,
                    coefficient: Rational::from(1),
                    above: Vec::new(),
                    below: Vec::new(),
                };
                gather_factors(e, false, &mut g);
                Node::product(g)
            }
            ExprKind::Symbol(s) => Node::Symbol(s.clone()),
            ExprKind::Pow(base, n) => match &base.kind {
                ExprKind::Call(f, x) if matches!(f.value, Func::Root(_)) => {
                    let Func::Root(q) = f.value else {
                        unreachable!()
                    };
                    Node::FractionalPower(Box::new(Node::of(x)), n.value, q)
                }
                _ => Node::Power(Box::new(Node::of(base)), n.value),
            },
            ExprKind::Call(f, a) => match f.value {
                Func::Sqrt => Node::Sqrt(Box::new(Node::of(a))),
                Func::Abs => Node::Abs(Box::new(Node::of(a))),
                Func::Root(q) => Node::FractionalPower(Box::new(Node::of(a)), 1, q),
                other => Node::Function(
                    other.name().expect("a named function"),
                    Box::new(Node::of(a)),
                ),
            },
        }
    }

    /// A product made of gathered pieces, or the one factor it reduces to.
    fn product(g: Gathered) -> Node {
        let (coefficient_sign, numer, denom) = rational(&g.coefficient);
        let sign = if coefficient_sign == Sign::Minus {
            g.sign.flip()
        } else {
            g.sign
        };
        if numer == 0 {
            return Node::Integer(Integer::new());
        }
        let plain = numer == 1 && denom == 1 && g.below.is_empty();
        if plain && g.above.len() == 1 && sign == Sign::Plus {
            return g.above.into_iter().next().expect("one factor");
        }
        if g.above.is_empty() && g.below.is_empty() && denom == 1 && sign == Sign::Plus {
            return Node::Integer(numer);
        }
        Node::Product {
            sign,
            numer,
            denom,
            above: g.above,
            below: g.below,
        }
    }

    /// Whether the node is shown with a leading minus.
    pub fn is_negative(&self) -> bool {
        matches!(
            self,
            Node::Product {
                sign: Sign::Minus,
                ..
            }
        ) || matches!(self, Node::Sum(terms) if terms.first().is_some_and(|(s, _)| *s == Sign::Minus))
    }

    /// The node without a leading minus of a product (a sum is unchanged).
    pub fn without_sign(self) -> Node {
        match self {
            Node::Product {
                sign: Sign::Minus,
                numer,
                denom,
                above,
                below,
            } => Node::product(Gathered {
                sign: Sign::Plus,
                coefficient: Rational::from((numer, denom)),
                above,
                below,
            }),
            other => other,
        }
    }
}

fn gather_terms(e: &Expr, sign: Sign, terms: &mut Vec<(Sign, Node)>) {
    match &e.kind {
        ExprKind::Add(a, b) => {
            gather_terms(a, sign, terms);
            gather_terms(b, sign, terms);
        }
        ExprKind::Sub(a, b) => {
            gather_terms(a, sign, terms);
            gather_terms(b, sign.flip(), terms);
        }
        _ => {
            let node = Node::of(e);
            // `a + (−b)` is written `a − b`; a negated sum keeps its
            // parentheses (it is one term with a minus).
            if matches!(
                node,
                Node::Product {
                    sign: Sign::Minus,
                    ..
                }
            ) {
                terms.push((sign.flip(), node.without_sign()));
            } else {
                terms.push((sign, node));
            }
        }
    }
}

fn gather_factors(e: &Expr, below: bool, g: &mut Gathered) {
    match &e.kind {
        ExprKind::Mul(a, b) => {
            gather_factors(a, below, g);
            gather_factors(b, below, g);
        }
        ExprKind::Div(a, b) => {
            gather_factors(a, below, g);
            gather_factors(b, !below, g);
        }
        ExprKind::Neg(a) => {
            g.sign = g.sign.flip();
            gather_factors(a, below, g);
        }
        ExprKind::Number(q) => {
            if below {
                if *q == 0 {
                    // A division by zero is shown as written.
                    g.below.push(Node::Integer(Integer::new()));
                } else {
                    g.coefficient /= q;
                }
            } else {
                g.coefficient *= q;
            }
        }
        _ => {
            let node = Node::of(e);
            if below {
                g.below.push(node);
            } else {
                g.above.push(node);
            }
        }
    }
}

/// Typeset widths, in em, of the pieces of a formula (display style).
mod em {
    pub const LETTER: f64 = 0.6;
    pub const DIGIT: f64 = 0.5;
    pub const BINARY_OPERATOR: f64 = 1.25;
    pub const PARENTHESIS: f64 = 0.45;
    pub const FRACTION_PADDING: f64 = 0.3;
    pub const RADICAL: f64 = 1.0;
    pub const SCRIPT: f64 = 0.7;
}

/// The estimated width of `n` typeset in display style, in em, with
/// `shown(name)` the number of characters a symbol is shown with.
pub fn width(n: &Node, shown: &dyn Fn(&str) -> f64) -> f64 {
    match n {
        Node::Integer(i) => em::DIGIT * i.to_string().len() as f64,
        Node::Written(w) => {
            em::DIGIT * w.len() as f64 + if w.contains(['e', 'E']) { 1.5 } else { 0.0 }
        }
        Node::Symbol(s) => shown(s),
        Node::Ellipsis => 1.0,
        Node::Sum(terms) => terms
            .iter()
            .enumerate()
            .map(|(i, (sign, t))| {
                let operator = if i > 0 || *sign == Sign::Minus {
                    em::BINARY_OPERATOR
                } else {
                    0.0
                };
                operator + width(t, shown)
            })
            .sum(),
        Node::Product {
            sign,
            numer,
            denom,
            above,
            below,
        } => {
            let minus = if *sign == Sign::Minus { 0.8 } else { 0.0 };
            let row = |factors: &[Node], coefficient: &Integer| -> f64 {
                let digits = if *coefficient == 1 {
                    0.0
                } else {
                    em::DIGIT * coefficient.to_string().len() as f64
                };
                digits
                    + factors
                        .iter()
                        .map(|f| factor_width(f, factors.len() > 1, shown))
                        .sum::<f64>()
            };
            let top = row(above, numer).max(if above.is_empty() { em::DIGIT } else { 0.0 });
            if below.is_empty() && *denom == 1 {
                minus + top
            } else {
                minus + top.max(row(below, denom)) + em::FRACTION_PADDING
            }
        }
        Node::Power(base, k) => {
            let digits = k.unsigned_abs().to_string().len() as f64 + if *k < 0 { 1.0 } else { 0.0 };
            factor_width(base, true, shown) + em::SCRIPT * em::DIGIT * digits + 0.1
        }
        Node::FractionalPower(base, p, q) => {
            let digits = format!("{p}/{q}").len() as f64;
            factor_width(base, true, shown) + em::SCRIPT * em::DIGIT * digits + 0.1
        }
        Node::Function(name, a) => {
            name.len() as f64 * 0.5 + 2.0 * em::PARENTHESIS + width(a, shown) + 0.2
        }
        Node::Sqrt(a) => em::RADICAL + width(a, shown),
        Node::Abs(a) | Node::BigO(a) => 2.0 * em::PARENTHESIS + width(a, shown) + 0.3,
    }
}

/// The width of a factor of a product, with the parentheses it needs.
fn factor_width(n: &Node, with_others: bool, shown: &dyn Fn(&str) -> f64) -> f64 {
    let w = width(n, shown);
    if with_others && matches!(n, Node::Sum(_)) {
        w + 2.0 * em::PARENTHESIS
    } else {
        w
    }
}

/// The default width of a symbol shown as `text`.
pub fn text_width(text: &str) -> f64 {
    if let Some((above, below)) = text.split_once('/') {
        return text_width(above).max(text_width(below)) + em::FRACTION_PADDING;
    }
    em::LETTER * text.chars().count() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(src: &str) -> Node {
        let full = format!(
            "symbol a \"a\" sign real dim 1\nsymbol b \"b\" sign real dim 1\n\
             symbol c \"c\" sign real dim 1\nstep 1 {src} = 0 given\n"
        );
        let d = crate::syntax::parse(&full).expect("parses");
        Node::of(&d.steps[0].relation.lhs)
    }

    fn sym(s: &str) -> Node {
        Node::Symbol(s.into())
    }

    #[test]
    fn a_half_leaves_the_numerator_for_the_coefficient() {
        assert_eq!(
            node("1/2*a*b/(c*a)*b"),
            Node::Product {
                sign: Sign::Plus,
                numer: Integer::from(1),
                denom: Integer::from(2),
                above: vec![sym("a"), sym("b"), sym("b")],
                below: vec![sym("c"), sym("a")],
            }
        );
    }

    #[test]
    fn a_factor_one_disappears_and_signs_move_to_the_front() {
        assert_eq!(
            node("a*1/(b*c)"),
            Node::Product {
                sign: Sign::Plus,
                numer: Integer::from(1),
                denom: Integer::from(1),
                above: vec![sym("a")],
                below: vec![sym("b"), sym("c")],
            }
        );
        assert!(node("-a*b/c").is_negative());
        assert_eq!(node("a*1"), sym("a"));
    }

    #[test]
    fn adding_a_negative_term_is_a_subtraction() {
        assert_eq!(
            node("a + -b*c - -c"),
            Node::Sum(vec![
                (Sign::Plus, sym("a")),
                (
                    Sign::Minus,
                    Node::Product {
                        sign: Sign::Plus,
                        numer: Integer::from(1),
                        denom: Integer::from(1),
                        above: vec![sym("b"), sym("c")],
                        below: vec![],
                    }
                ),
                (Sign::Plus, sym("c")),
            ])
        );
    }

    #[test]
    fn widths_grow_with_the_expression() {
        let shown = |s: &str| text_width(s);
        let short = width(&node("a + b"), &shown);
        let long = width(&node("a + b + c*a*b/(c + a)"), &shown);
        assert!(short > 1.0 && long > short + 2.0, "{short} {long}");
    }
}

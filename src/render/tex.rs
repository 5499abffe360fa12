//! TeX for displayed expressions: the annotation a reader can copy into a
//! LaTeX document. It follows the same display form ([`Node`]) and the same
//! typesetting decisions as the MathML, so both say the same thing.

use super::layout::{Node, Sign};
use rug::Integer;
use std::collections::HashMap;

/// Writes TeX with a table of display names.
pub struct Tex<'a> {
    names: &'a HashMap<String, String>,
}

/// The TeX of one character of a name.
fn tex_char(c: char) -> String {
    const GREEK: &[(char, &str)] = &[
        ('α', "\\alpha"),
        ('β', "\\beta"),
        ('γ', "\\gamma"),
        ('δ', "\\delta"),
        ('ε', "\\varepsilon"),
        ('ζ', "\\zeta"),
        ('η', "\\eta"),
        ('θ', "\\theta"),
        ('ι', "\\iota"),
        ('κ', "\\kappa"),
        ('λ', "\\lambda"),
        ('μ', "\\mu"),
        ('ν', "\\nu"),
        ('ξ', "\\xi"),
        ('π', "\\pi"),
        ('ρ', "\\rho"),
        ('σ', "\\sigma"),
        ('τ', "\\tau"),
        ('υ', "\\upsilon"),
        ('φ', "\\varphi"),
        ('χ', "\\chi"),
        ('ψ', "\\psi"),
        ('ω', "\\omega"),
        ('Γ', "\\Gamma"),
        ('Δ', "\\Delta"),
        ('Θ', "\\Theta"),
        ('Λ', "\\Lambda"),
        ('Ξ', "\\Xi"),
        ('Π', "\\Pi"),
        ('Σ', "\\Sigma"),
        ('Φ', "\\Phi"),
        ('Ψ', "\\Psi"),
        ('Ω', "\\Omega"),
        ('∂', "\\partial"),
        ('∇', "\\nabla"),
    ];
    match GREEK.iter().find(|(g, _)| *g == c) {
        Some((_, tex)) => format!("{tex} "),
        None if c.is_ascii_alphanumeric() => c.to_string(),
        None => c.to_string(),
    }
}

fn name_token(text: &str) -> String {
    let ascii_word = text.chars().count() > 1 && text.chars().all(|c| c.is_ascii_alphabetic());
    if ascii_word {
        return format!("\\mathrm{{{text}}}");
    }
    text.chars()
        .map(tex_char)
        .collect::<String>()
        .trim_end()
        .to_string()
}

/// A symbol's typeset name as TeX.
pub fn symbol_tex(shown: &str) -> String {
    if let Some((above, below)) = shown.split_once('/') {
        if !above.is_empty() && !below.is_empty() {
            return format!("\\frac{{{}}}{{{}}}", symbol_tex(above), symbol_tex(below));
        }
    }
    if let Some((base, sub)) = shown.split_once('_') {
        if !base.is_empty() && !sub.is_empty() {
            return format!("{}_{{{}}}", name_token(base), name_token(sub));
        }
    }
    name_token(shown)
}

fn parenthesised(inner: &str) -> String {
    format!("\\left({inner}\\right)")
}

impl<'a> Tex<'a> {
    /// A writer using `names` (symbol name → typeset name).
    pub fn new(names: &'a HashMap<String, String>) -> Self {
        Tex { names }
    }

    fn shown<'s>(&'s self, name: &'s str) -> &'s str {
        self.names.get(name).map_or(name, String::as_str)
    }

    fn is_fraction_symbol(&self, n: &Node) -> bool {
        matches!(n, Node::Symbol(s) if self.shown(s).contains('/'))
    }

    /// Whether `n` has a fraction in it (as the MathML decides).
    fn is_tall(&self, n: &Node) -> bool {
        match n {
            Node::Product {
                denom,
                above,
                below,
                ..
            } => !below.is_empty() || *denom != 1 || above.iter().any(|f| self.is_tall(f)),
            Node::Symbol(_) => self.is_fraction_symbol(n),
            Node::Sum(terms) => terms.iter().any(|(_, t)| self.is_tall(t)),
            Node::Power(a, _)
            | Node::FractionalPower(a, ..)
            | Node::Function(_, a)
            | Node::Sqrt(a)
            | Node::Abs(a)
            | Node::BigO(a) => self.is_tall(a),
            Node::Integer(_) | Node::Written(_) | Node::Ellipsis => false,
        }
    }

    /// A displayed node as TeX.
    pub fn node(&self, n: &Node) -> String {
        match n {
            Node::Integer(i) => i.to_string(),
            Node::Written(w) => match w.split_once(['e', 'E']) {
                Some((m, e)) => format!("{m} \\times 10^{{{e}}}"),
                None => w.clone(),
            },
            Node::Symbol(s) => symbol_tex(self.shown(s)),
            Node::Ellipsis => "\\dots".into(),
            Node::Sum(terms) => {
                let mut out = String::new();
                for (i, (sign, term)) in terms.iter().enumerate() {
                    match (i, sign) {
                        (0, Sign::Plus) => {}
                        (0, Sign::Minus) => out.push('-'),
                        (_, Sign::Plus) => out.push_str(" + "),
                        (_, Sign::Minus) => out.push_str(" - "),
                    }
                    let t = self.node(term);
                    if matches!(term, Node::Sum(_)) {
                        out.push_str(&parenthesised(&t));
                    } else {
                        out.push_str(&t);
                    }
                }
                out
            }
            Node::Product {
                sign,
                numer,
                denom,
                above,
                below,
            } => {
                let fraction = !below.is_empty() || *denom != 1;
                let flat_above = above.iter().any(|f| !self.is_tall(f));
                let (beside, inside): (Vec<&Node>, Vec<&Node>) = above.iter().partition(|f| {
                    fraction && (self.is_fraction_symbol(f) || (flat_above && self.is_tall(f)))
                });
                let mut out = String::new();
                if *sign == Sign::Minus {
                    out.push('-');
                }
                if fraction {
                    let below: Vec<&Node> = below.iter().collect();
                    out.push_str(&format!(
                        "\\frac{{{}}}{{{}}}",
                        self.factors(numer, &inside),
                        self.factors(denom, &below)
                    ));
                } else {
                    out.push_str(&self.factors(numer, &inside));
                }
                for f in beside {
                    out.push_str(" \\, ");
                    let t = self.node(f);
                    if matches!(f, Node::Sum(_)) {
                        out.push_str(&parenthesised(&t));
                    } else {
                        out.push_str(&t);
                    }
                }
                out
            }
            Node::Power(base, k) => {
                let bare = match &**base {
                    Node::Integer(_) | Node::Sqrt(_) | Node::Abs(_) => true,
                    Node::Written(w) => !w.contains(['e', 'E', '-']),
                    Node::Symbol(_) => !self.is_fraction_symbol(base),
                    _ => false,
                };
                let b = self.node(base);
                let b = if bare { b } else { parenthesised(&b) };
                format!("{{{b}}}^{{{k}}}")
            }
            Node::FractionalPower(base, p, q) => {
                let bare = match &**base {
                    Node::Integer(_) | Node::Sqrt(_) | Node::Abs(_) => true,
                    Node::Written(w) => !w.contains(['e', 'E', '-']),
                    Node::Symbol(_) => !self.is_fraction_symbol(base),
                    _ => false,
                };
                let b = self.node(base);
                let b = if bare { b } else { parenthesised(&b) };
                format!("{{{b}}}^{{{p}/{q}}}")
            }
            Node::Function(name, a) => format!("\\{name}{}", parenthesised(&self.node(a))),
            Node::Sqrt(a) => format!("\\sqrt{{{}}}", self.node(a)),
            Node::Abs(a) => format!("\\left|{}\\right|", self.node(a)),
            Node::BigO(a) => format!("O{}", parenthesised(&self.node(a))),
        }
    }

    fn factors(&self, coefficient: &Integer, factors: &[&Node]) -> String {
        let mut parts = Vec::new();
        if *coefficient != 1 || factors.is_empty() {
            parts.push(coefficient.to_string());
        }
        let alone = factors.len() == 1 && parts.is_empty();
        for f in factors {
            let t = self.node(f);
            parts.push(if matches!(f, Node::Sum(_)) && !alone {
                parenthesised(&t)
            } else {
                t
            });
        }
        parts.join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_tex_macros() {
        assert_eq!(symbol_tex("Δt"), "\\Delta t");
        assert_eq!(symbol_tex("∂p/∂n"), "\\frac{\\partial p}{\\partial n}");
        assert_eq!(symbol_tex("σ"), "\\sigma");
        assert_eq!(symbol_tex("rho"), "\\mathrm{rho}");
        assert_eq!(symbol_tex("H_0"), "H_{0}");
    }
}

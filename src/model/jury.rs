//! The Schur–Cohn / Jury conditions: when every root of a real monic
//! polynomial lies in the closed unit disc.
//!
//! For `λ + a₀`: `|a₀| ≤ 1`, that is `1 − a₀ ≥ 0` and `1 + a₀ ≥ 0`.
//!
//! For `λ² + a₁λ + a₀`: `p(1) = 1 + a₁ + a₀ ≥ 0`, `p(−1) = 1 − a₁ + a₀ ≥ 0`
//! and `1 − a₀ ≥ 0`. (These say `|a₀| ≤ 1` and `|a₁| ≤ 1 + a₀`: `1 + a₀ ≥ 0`
//! is half the sum of the first two. Complex roots have `|λ|² = a₀ ≤ 1`;
//! real roots lie in `[−1, 1]` because `p(±1) ≥ 0` and the vertex `−a₁/2`
//! lies in `[−1, 1]`; conversely each condition is necessary.)
//!
//! Higher degrees are not reduced here (their closed-disc conditions need
//! the full Jury table with its singular cases); the caller reports them
//! unproved.

use crate::algebra::context::{Context, RatFun, TooLarge};
use rug::Rational;

/// One condition `expression ≥ 0`.
#[derive(Clone, Debug)]
pub struct JuryCondition {
    /// Its name, e.g. `p(−1) ≥ 0`.
    pub name: String,
    /// The expression that must be `≥ 0`.
    pub expression: RatFun,
}

/// The conditions for the characteristic polynomial `Σ c_k λ^k` (`c_n = 1`),
/// or `None` for a degree above 2.
pub fn conditions(cx: &Context, c: &[RatFun]) -> Result<Option<Vec<JuryCondition>>, TooLarge> {
    let one = RatFun::constant(Rational::from(1));
    let cond = |name: &str, e: RatFun| JuryCondition {
        name: name.to_string(),
        expression: e,
    };
    Ok(Some(match c.len() {
        2 => vec![
            cond("1 − a₀ ≥ 0", cx.sub(&one, &c[0])?),
            cond("1 + a₀ ≥ 0", cx.add(&one, &c[0])?),
        ],
        3 => {
            let p1 = cx.add(&cx.add(&one, &c[1])?, &c[0])?;
            let pm1 = cx.add(&cx.sub(&one, &c[1])?, &c[0])?;
            vec![
                cond("p(1) = 1 + a₁ + a₀ ≥ 0", p1),
                cond("p(−1) = 1 − a₁ + a₀ ≥ 0", pm1),
                cond("1 − a₀ ≥ 0", cx.sub(&one, &c[0])?),
            ]
        }
        _ => return Ok(None),
    }))
}

//! `transitivity`: from `a ⋈₁ b` and `b ⋈₂ c` to `a ⋈ c`.
//!
//! The premises are read as `lo ⋈ hi` (the sides of `>` and `≥` swapped;
//! an equation either way round), and chained where the larger side of one
//! is exactly the smaller side of the other: equal as rational functions
//! after normalisation, so `2*b` and `b + b` match, `b` and `b + 0*c` too,
//! but `b` and `1.0001*b` do not. The chain is strict when either link is
//! (`a < b ≤ c` gives `a < c`), an equation when both are, non-strict
//! otherwise. The step's normal form must be `m · (a − c)` with `m`
//! certified positive (any certified multiple for an equation); a strict
//! chain may be stated non-strictly. The conclusion says less than the two
//! premises together, so it is one-way (⇒).

use super::{
    certificate, failed_to_lower, kind_symbol, lower, normal, not_certified, quotient, sides, text,
};
use crate::algebra::context::RatFun;
use crate::algebra::lower::LowerError;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, Step};

/// One premise read as `lo ⋈ hi`.
#[derive(Clone)]
struct Link<'a> {
    id: &'a str,
    lo: (&'a Expr, RatFun),
    hi: (&'a Expr, RatFun),
    kind: Kind,
}

/// A link as written, and an equation also the other way round.
fn readings<'a>(l: &Link<'a>) -> Vec<Link<'a>> {
    let mut out = vec![l.clone()];
    if l.kind == Kind::Eq {
        out.push(Link {
            lo: l.hi.clone(),
            hi: l.lo.clone(),
            ..l.clone()
        });
    }
    out
}

/// Two links chained through their common middle term, with the
/// relation `a ⋈ c` they give.
struct Chain<'a> {
    first: Link<'a>,
    second: Link<'a>,
    /// The chain's relation.
    kind: Kind,
    /// `a ⋈ c` as text.
    shape: String,
}

impl<'a> Chain<'a> {
    fn new(first: Link<'a>, second: Link<'a>) -> Self {
        let kind = chained(first.kind, second.kind);
        let shape = format!("{} {} {}", first.lo.0, kind_symbol(kind), second.hi.0);
        Chain {
            first,
            second,
            kind,
            shape,
        }
    }
}

/// The relation of a chain of two links.
fn chained(first: Kind, second: Kind) -> Kind {
    match (first, second) {
        (Kind::Eq, k) | (k, Kind::Eq) => k,
        (Kind::Lt, _) | (_, Kind::Lt) => Kind::Lt,
        _ => Kind::Le,
    }
}

/// Check a `transitivity` step.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise_steps: &[&Step]) -> Outcome {
    let mut conditions = Vec::new();
    let lowered = (|| {
        let mut normals = Vec::new();
        let mut links = Vec::new();
        for p in premise_steps {
            normals.push(normal(setup, &p.relation, &mut conditions)?);
            let s = sides(&p.relation);
            let lo = lower(setup, s.lo, &mut conditions)?;
            let hi = lower(setup, s.hi, &mut conditions)?;
            links.push(Link {
                id: p.id.value.as_str(),
                lo: (s.lo, lo),
                hi: (s.hi, hi),
                kind: s.kind,
            });
        }
        let conclusion = normal(setup, &step.relation, &mut conditions)?;
        Ok::<_, LowerError>((normals, links, conclusion))
    })();
    let (normals, links, conclusion) = match lowered {
        Ok(v) => v,
        Err(e) => return failed_to_lower(e),
    };
    let chain = match find_chain(setup, &links) {
        Ok(chain) => chain,
        Err(reason) => {
            return not_certified(
                setup,
                step,
                &normals,
                Some(&conclusion),
                &conditions,
                reason,
            )
        }
    };
    let (a, c) = (&chain.first.lo, &chain.second.hi);
    let target = match setup.cx.sub(&a.1, &c.1) {
        Ok(t) => t,
        Err(_) => return failed_to_lower(LowerError::TooLarge(step.span)),
    };
    let multiple = quotient(setup, &conclusion.d, &target);
    let failure = chain_failure(&chain, &multiple, conclusion.kind);
    if let Some(reason) = failure {
        return not_certified(
            setup,
            step,
            &normals,
            Some(&conclusion),
            &conditions,
            reason,
        );
    }
    let Some((m, sign)) = multiple else {
        unreachable!("checked above")
    };
    let mut o = certified(setup, step, &chain, (&m, sign));
    o.conditions = condition_reports(setup, &conditions);
    o
}

/// Two links (the premises in some order and reading) where the larger
/// side of the first is exactly the smaller side of the second; why there
/// are none, naming how the ends differ.
fn find_chain<'a>(setup: &mut Setup<'_>, links: &[Link<'a>]) -> Result<Chain<'a>, String> {
    for (i, j) in [(0, 1), (1, 0)] {
        for first in readings(&links[i]) {
            for second in readings(&links[j]) {
                if setup.cx.equal(&first.hi.1, &second.lo.1) == Ok(true) {
                    return Ok(Chain::new(first, second));
                }
            }
        }
    }
    let differences: Vec<String> = [(0, 1), (1, 0)]
        .into_iter()
        .filter_map(|(i, j)| {
            let (a, b) = (&links[i], &links[j]);
            let d = setup.cx.sub(&a.hi.1, &b.lo.1).ok()?;
            Some(format!(
                "({}) ends at `{}` and ({}) starts at `{}`, which differ by {}",
                a.id,
                a.hi.0,
                b.id,
                b.lo.0,
                text(setup, &d)
            ))
        })
        .collect();
    Err(format!(
        "the premises share no middle term: transitivity needs the larger side of one to \
         be exactly the smaller side of the other (after normalisation); {}",
        differences.join("; ")
    ))
}

/// Why the step is not what the chain gives: not a certified multiple of
/// `a − c`, or a relation stronger than the chain's (`None`: it is).
fn chain_failure(
    chain: &Chain<'_>,
    multiple: &Option<(RatFun, SignSet)>,
    step_kind: Kind,
) -> Option<String> {
    let Chain {
        first,
        second,
        kind,
        shape,
    } = chain;
    let (a, c) = (&first.lo, &second.hi);
    match (multiple, *kind, step_kind) {
        (None, _, _) => Some(format!(
            "the step is not `{shape}` (up to a certified factor), which the chain {} {} {} {} \
             {} gives",
            a.0,
            kind_symbol(first.kind),
            first.hi.0,
            kind_symbol(second.kind),
            c.0
        )),
        (_, _, Kind::Ne) => Some("transitivity does not chain `≠`".into()),
        (_, Kind::Eq, Kind::Eq | Kind::Le) => None,
        (_, _, Kind::Eq) => Some(format!(
            "the chain gives the inequality `{shape}`, not an equation"
        )),
        (_, Kind::Eq | Kind::Le, Kind::Lt) => Some(format!(
            "neither premise is strict, so the chain gives only `{shape}`"
        )),
        (Some((_, sign)), _, _) if *sign == SignSet::POS => None,
        (Some((_, sign)), _, _) => Some(format!(
            "the step is `{shape}` times a factor {sign} under the assumptions, not a \
             certified positive one"
        )),
    }
}

/// The certified outcome of a step `m` times `a − c` of the chain.
fn certified(
    setup: &Setup<'_>,
    step: &Step,
    chain: &Chain<'_>,
    (m, sign): (&RatFun, SignSet),
) -> Outcome {
    let Chain {
        first,
        second,
        shape,
        ..
    } = chain;
    let (a, c) = (&first.lo, &second.hi);
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Implies);
    o.orientation = Some(1);
    o.certificate = Some(certificate(
        setup,
        format!(
            "({}) {} {} {} and ({}) {} {} {}: the middle term agrees exactly, so {shape}; \
             (step) = m · (({}) − ({}))",
            first.id,
            a.0,
            kind_symbol(first.kind),
            first.hi.0,
            second.id,
            second.lo.0,
            kind_symbol(second.kind),
            c.0,
            a.0,
            c.0
        ),
        m,
        sign,
    ));
    o.notes.push(format!(
        "chains ({}) and ({}) through their common term {}: the conclusion says less than \
         both together",
        first.id, second.id, first.hi.0
    ));
    let mut facts = vec![Claim::Equal {
        a: first.hi.0.clone(),
        b: second.lo.0.clone(),
    }];
    if matches!(sign, SignSet::POS | SignSet::NEG) {
        facts.push(Claim::RatioSign {
            num: claims::difference(&step.relation),
            den: claims::sub(a.0, c.0),
            signs: sign,
        });
    }
    o.claims = Some(Claims::certified(facts));
    o
}

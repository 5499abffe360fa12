//! What the checker found: one record per step, findings, limits.
//!
//! These types are the checker's whole output and the schema of
//! `dtcheck verify --format json` (documented in `docs/verify-json.md`).
//! Every field is plain data so renderers (terminal, JSON, HTML) never need
//! to redo any reasoning.

use serde::Serialize;

/// The outcome for one step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Proved by exact arithmetic from its premises and the assumptions.
    Certified,
    /// Shown false: a point where the premises hold and the step does not.
    Refuted,
    /// Neither: the rule does not justify it, or a needed sign is unknown.
    Unproved,
    /// A modelling assumption the note takes as given; not checked.
    Given,
}

impl Verdict {
    /// The verdict's name, as in JSON: `certified`, `refuted`, `unproved`,
    /// `given`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Certified => "certified",
            Verdict::Refuted => "refuted",
            Verdict::Unproved => "unproved",
            Verdict::Given => "given",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Whether a step can be reversed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Implication {
    /// The step and its premise are equivalent under the assumptions (⇔).
    Equivalent,
    /// The step follows from its premise, not necessarily conversely (⇒).
    Implies,
}

impl Implication {
    /// `⇔` or `⇒`.
    pub fn arrow(self) -> &'static str {
        match self {
            Implication::Equivalent => "⇔",
            Implication::Implies => "⇒",
        }
    }
}

/// A sign that was certified, and the assumptions it rests on.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SignFact {
    /// The expression, as text.
    pub expression: String,
    /// The certified sign, e.g. `> 0`.
    pub sign: String,
    /// The symbol assumptions used, e.g. `ρ > 0`.
    pub because: Vec<String>,
}

/// Why a step holds: the identity that was checked.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Certificate {
    /// The identity in words: `(lhs − rhs) of the step = m · (lhs − rhs) of
    /// the premise`.
    pub identity: String,
    /// The multiplier `m` and its certified sign.
    pub multiplier: SignFact,
}

/// A side condition of a step: a divisor, a radicand, a multiplier.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ConditionReport {
    /// What is required, e.g. `≠ 0`.
    pub requirement: String,
    /// The expression, as text.
    pub expression: String,
    /// Whether the assumptions certify it.
    pub holds: bool,
    /// The symbol assumptions used.
    pub because: Vec<String>,
}

/// A concrete point refuting a step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Counterexample {
    /// Every symbol's value (exact, as text).
    pub values: Vec<(String, String)>,
    /// The step's left-hand side there (decimal approximation).
    pub lhs: String,
    /// The step's right-hand side there (decimal approximation).
    pub rhs: String,
    /// What was checked: the premises hold and the step fails.
    pub explanation: String,
}

/// A step that another rests on and that is not certified itself.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct UncertifiedPremise {
    /// Its id.
    pub id: String,
    /// Its verdict: `refuted` or `unproved`.
    pub verdict: Verdict,
}

/// The dimensional check of a step.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct DimensionReport {
    /// Whether every sum and the relation itself are consistent.
    pub consistent: bool,
    /// The common dimension of both sides when consistent.
    pub dimension: Option<String>,
    /// What disagrees, when not.
    pub mismatch: Option<String>,
}

/// The independent floating-point re-evaluation of a step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NumericReport {
    /// Points evaluated.
    pub points: usize,
    /// Working precision in bits.
    pub precision: u32,
    /// Whether the numbers agree with the exact verdict.
    pub agrees: bool,
    /// Largest relative residual of the checked identity over the points.
    pub max_residual: f64,
}

/// Everything about one step.
#[derive(Clone, Debug, Serialize)]
pub struct StepReport {
    /// The step's id, e.g. `1.5.3`.
    pub id: String,
    /// The note's words for the step, if any.
    pub title: Option<String>,
    /// The relation, as written.
    pub relation: String,
    /// The verdict.
    pub verdict: Verdict,
    /// ⇔ or ⇒ (`None` for given steps and steps not certified).
    pub implication: Option<Implication>,
    /// The rule, in words.
    pub rule: String,
    /// Premise ids.
    pub premises: Vec<String>,
    /// The certificate of a certified step.
    pub certificate: Option<Certificate>,
    /// Side conditions used (divisors, radicands, multipliers).
    pub conditions: Vec<ConditionReport>,
    /// Why the step is refuted or unproved.
    pub reason: Option<String>,
    /// A point refuting the step.
    pub counterexample: Option<Counterexample>,
    /// Remarks (e.g. the side of a square root that was dropped).
    pub notes: Vec<String>,
    /// The steps this one rests on that are not certified: its premises
    /// that are refuted or unproved and, through premises that are
    /// certified, theirs. The verdict is about the step's own inference;
    /// a certified step listed here holds only if these do.
    pub uncertified_premises: Vec<UncertifiedPremise>,
    /// Dimensional check.
    pub dimension: DimensionReport,
    /// Numeric cross-check (`None` for given steps).
    pub numeric: Option<NumericReport>,
}

/// How serious a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FindingKind {
    /// A condition the note relies on without stating it.
    Unstated,
    /// A dimensional inconsistency.
    Dimension,
    /// A one-way step, and what was dropped.
    OneWay,
    /// A given step no other step uses.
    Unused,
    /// The exact and numeric layers disagree: a bug in the checker.
    Internal,
    /// The given steps and `assume` facts were not shown to hold together
    /// (inconsistent, or no witness found): the derived steps may be vacuous.
    Inputs,
    /// The derivation's result against the stability limit of its own
    /// scheme (see `crate::model`).
    Stability,
}

/// Whether the inputs of a derivation can hold together.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InputsStatus {
    /// A point of the declared domains satisfies every input.
    Consistent,
    /// Certified: no admissible point satisfies them all.
    Inconsistent,
    /// Neither a witness nor a contradiction was found.
    NotShown,
}

/// The consistency of the inputs: the given steps and `assume` facts.
#[derive(Clone, Debug, Serialize)]
pub struct InputsReport {
    /// The verdict.
    pub status: InputsStatus,
    /// The inputs considered: step ids and assumption names.
    pub inputs: Vec<String>,
    /// For a consistent set, a point where every input holds (exact values,
    /// `≈` for enclosures), symbol by symbol.
    pub witness: Vec<(String, String)>,
    /// How it was decided, or why it could not be.
    pub explanation: String,
}

/// Something a careful reader should know about the derivation.
#[derive(Clone, Debug, Serialize)]
pub struct Finding {
    /// What kind.
    pub kind: FindingKind,
    /// The condition or problem, e.g. `σ > 0`.
    pub subject: String,
    /// The explanation.
    pub message: String,
    /// The steps concerned.
    pub steps: Vec<String>,
}

/// One term of an expansion.
#[derive(Clone, Debug, Serialize)]
pub struct SeriesTerm {
    /// The power of the limit variable itself in this term (at ∞ these are
    /// negative after the leading term: η, 1/η, 1/η³, …).
    pub order: i32,
    /// The term, as text.
    pub term: String,
}

/// A numeric sample of the approach to a limit.
#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceRow {
    /// The value of the limit variable.
    pub at: String,
    /// |side − expected| (absolute), at the working precision.
    pub error: String,
    /// The observed order log(error ratio)/log(variable ratio) against the
    /// previous row.
    pub observed_order: Option<f64>,
}

/// A certified limit.
#[derive(Clone, Debug, Serialize)]
pub struct LimitReport {
    /// The limit's name.
    pub name: String,
    /// `rhs of 1.9` etc.
    pub of: String,
    /// The approach, e.g. `eta → 0`.
    pub approach: String,
    /// The expected expression, as written.
    pub expected: String,
    /// Whether the leading behaviour was certified exactly.
    pub certified: bool,
    /// How: the statement certified, e.g. `side = expected + O(η^3)`.
    pub statement: String,
    /// The expansion of the side, first terms.
    pub expansion: Vec<SeriesTerm>,
    /// The first order at which side and expected differ.
    pub error_order: Option<i32>,
    /// The error order the declaration asks for (`error N`), if any.
    pub error_required: Option<i32>,
    /// What the convergence rows measure: `|side − expected|` at 0,
    /// `|side/expected − 1|` at ∞.
    pub error_measure: String,
    /// High-precision numbers showing the approach.
    pub convergence: Vec<ConvergenceRow>,
    /// Why not certified, if not.
    pub reason: Option<String>,
}

/// A symbol as the checker used it.
#[derive(Clone, Debug, Serialize)]
pub struct SymbolReport {
    /// Name in expressions.
    pub name: String,
    /// Typeset name.
    pub display: String,
    /// The note's legend.
    pub meaning: String,
    /// What the checker assumes, e.g. `> 0, integer`.
    pub assumed: String,
    /// What the note states.
    pub stated: String,
    /// SI dimension.
    pub dimension: String,
}

/// The checker's whole output.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The derivation's title.
    pub title: Option<String>,
    /// The symbol table.
    pub symbols: Vec<SymbolReport>,
    /// One record per step, in file order.
    pub steps: Vec<StepReport>,
    /// Findings.
    pub findings: Vec<Finding>,
    /// Limits.
    pub limits: Vec<LimitReport>,
    /// Whether the inputs can hold together.
    pub inputs: InputsReport,
    /// The declared result, if any.
    pub result: Option<ResultReport>,
}

/// The derivation's declared result: the certified bound the rest of the
/// tool evaluates.
#[derive(Clone, Debug, Serialize)]
pub struct ResultReport {
    /// `rhs of 1.9`.
    pub of: String,
    /// The step's relation, as text (`dt < …`).
    pub relation: String,
    /// The result's expression, as text.
    pub expression: String,
    /// The symbols it depends on, in order of first occurrence (constants
    /// such as π excluded): the inputs of `eval --derivation`.
    pub inputs: Vec<String>,
    /// Whether its step is certified (a result must be derived and
    /// certified, not given).
    pub certified: bool,
    /// Why not, when it is not.
    pub reason: Option<String>,
}

impl Report {
    /// Whether every derived step and every declared limit is certified,
    /// with consistent dimensions and no internal disagreement.
    pub fn all_certified(&self) -> bool {
        self.steps
            .iter()
            .all(|s| matches!(s.verdict, Verdict::Certified | Verdict::Given))
            && self.limits.iter().all(|l| l.certified)
            && self.result.as_ref().is_none_or(|r| r.certified)
            && self
                .findings
                .iter()
                .all(|f| f.kind != FindingKind::Internal)
            && self
                .findings
                .iter()
                .all(|f| !matches!(f.kind, FindingKind::Dimension | FindingKind::Inputs))
    }
}

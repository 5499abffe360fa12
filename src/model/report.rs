//! What the stability analysis found: plain data, the `stability` part of
//! `dtcheck verify --format json` (schema in `docs/verify-json.md`).

use crate::check::{Finding, LimitReport, StepReport};
use serde::Serialize;

/// The whole analysis of a derivation's schemes.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityReport {
    /// One record per `scheme`, in file order.
    pub schemes: Vec<SchemeReport>,
    /// Findings: how the derivation's result compares with each scheme's
    /// own limit (`verify` moves them among the report's findings, kind
    /// `stability`, so they are not serialized here).
    #[serde(skip)]
    pub findings: Vec<Finding>,
    /// The generated derivation the chains were certified in (runnable
    /// with `dtcheck verify`).
    pub derivation: String,
    /// What the accuracy requirement behind the result means against the
    /// first scheme's stability limit, in one sentence generated from the
    /// certified limit comparison (`None` without one).
    pub accuracy: Option<String>,
}

impl StabilityReport {
    /// Whether every scheme's conclusion is certified, with its evidence
    /// (where computed) agreeing.
    pub fn all_certified(&self) -> bool {
        self.schemes.iter().all(|s| s.certified)
    }
}

/// What the analysis concludes about the bound variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Conclusion {
    /// Stable exactly when the variable is at most `bound`.
    Bounded,
    /// Stable for every admissible value.
    StableForAll,
    /// Unstable for every admissible value.
    UnstableForAll,
    /// No reduction was certified.
    Unproved,
}

/// One scheme.
#[derive(Clone, Debug, Serialize)]
pub struct SchemeReport {
    /// The scheme's name.
    pub name: String,
    /// The bounded symbol (`dt`).
    pub variable: String,
    /// The state variables.
    pub state: Vec<String>,
    /// `G`, row by row, in the derivation format.
    pub matrix: Vec<Vec<String>>,
    /// `det(λI − G)` with `lambda` for λ.
    pub characteristic_polynomial: String,
    /// Whether `p(G) = 0` was verified exactly (Cayley–Hamilton).
    pub cayley_hamilton: bool,
    /// The Jury conditions and what each reduces to.
    pub conditions: Vec<ConditionOutcome>,
    /// The conclusion.
    pub conclusion: Conclusion,
    /// `dt <= …` when bounded.
    pub bound: Option<String>,
    /// Whether every step of the chains the conclusion rests on is
    /// certified (the conclusion is "unproved" otherwise).
    pub certified: bool,
    /// Why not, or a remark (a bound that vanishes somewhere).
    pub reason: Option<String>,
    /// Remarks.
    pub notes: Vec<String>,
    /// The certified chain, step by step (the checker's records).
    pub steps: Vec<StepReport>,
    /// The comparison with the derivation's result.
    pub comparison: Option<Comparison>,
    /// MPFR evidence at the scheme's `at` point.
    pub evidence: Option<Evidence>,
    /// The exact `G`, bound and result, to be evaluated at other points
    /// (the report's figures); `None` without a bound.
    #[serde(skip)]
    pub sampler: Option<Box<super::sampler::Sampler>>,
}

/// One Jury condition.
#[derive(Clone, Debug, Serialize)]
pub struct ConditionOutcome {
    /// Its name (`p(−1) ≥ 0`), with the mode value for a stencil.
    pub name: String,
    /// The expression that must be `≥ 0`.
    pub expression: String,
    /// `always`, `never`, `bound` or `unproved`.
    pub outcome: String,
    /// The bound it gives.
    pub bound: Option<String>,
    /// The ids of its chain's steps.
    pub steps: Vec<String>,
    /// Whether all of them are certified.
    pub certified: bool,
    /// Why not.
    pub reason: Option<String>,
}

/// The scheme's bound against the derivation's result.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// `rhs of 1.9`.
    pub result: String,
    /// The result's expression.
    pub result_expression: String,
    /// In each limit the derivation declares for its result.
    pub limits: Vec<LimitComparison>,
    /// Ratio scheme bound / result across the limit variable at the `at`
    /// point.
    pub table: Vec<RatioRow>,
}

/// The comparison in one limit.
#[derive(Clone, Debug, Serialize)]
pub struct LimitComparison {
    /// `eta → 0`.
    pub approach: String,
    /// Leading term of the scheme's bound.
    pub scheme_leading: String,
    /// Leading term of the result.
    pub result_leading: String,
    /// Both leading terms certified by the limit machinery.
    pub certified: bool,
    /// The limit of (scheme bound)/(result), exact (`0`, `inf` or an
    /// expression).
    pub ratio: String,
    /// When the ratio is a finite expression: for which values it is 1.
    pub coincide_when: Option<String>,
    /// The inverse limit, (result)/(scheme bound), exact, when the ratio
    /// is a finite nonzero expression.
    pub result_over_scheme: Option<String>,
    /// The ratio at the `at` point.
    pub ratio_at_point: Option<f64>,
    /// `stricter`, `looser` or `equal`: the result against the scheme's
    /// limit, at the `at` point (the result is stricter when the ratio > 1).
    pub result_is: Option<String>,
    /// The two limit records from the checker.
    pub checked: Vec<LimitReport>,
}

/// One row of the ratio table.
#[derive(Clone, Debug, Serialize)]
pub struct RatioRow {
    /// The limit variable's value.
    pub at: String,
    /// `Z = b/(2√c)` when the result has the shape `b/2 + √(b²/4 + c)`.
    pub z: Option<f64>,
    /// The scheme's bound.
    pub scheme: f64,
    /// The result.
    pub result: f64,
    /// scheme / result.
    pub ratio: f64,
}

/// The numeric evidence.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// The parameter values (exact).
    pub point: Vec<(String, String)>,
    /// Working precision in bits.
    pub precision: u32,
    /// The bound's value there.
    pub bound: String,
    /// The spectral radius of G at the bound.
    pub spectral_radius_at_bound: String,
    /// |ρ − 1| there.
    pub deviation: String,
    /// Whether `|ρ − 1|` is within the working precision (`2^(20 − prec)`).
    pub radius_is_one: bool,
    /// Iterations at `(1 − ε)` and `(1 + ε)` times the bound.
    pub iterations: Vec<IterationRow>,
    /// Whether the numbers agree with the certified claim: spectral radius
    /// 1 at the bound (to the working precision), at most 1 at `(1 − ε)`
    /// and above 1 at `(1 + ε)`. (A radius of exactly 1 below the bound, a
    /// root on the circle for every step, is stable without decaying.)
    pub agrees: bool,
}

/// The recurrence iterated at one step size.
#[derive(Clone, Debug, Serialize)]
pub struct IterationRow {
    /// `1 - 1e-3` etc.
    pub factor: String,
    /// The step size.
    pub value: String,
    /// log₂ of the number of steps.
    pub log2_steps: u32,
    /// |x_N|/|x₀|.
    pub growth: String,
    /// ρ(G) there.
    pub spectral_radius: String,
    /// `decays` or `grows`.
    pub behaviour: String,
}

//! What a mutation run found: counts, tallies, every survivor with its
//! class, and where each caught mutant was caught.
//!
//! These types are the schema of `dtcheck mutate --format json` (described
//! in `derivation/README.md`, section "Mutation self-test"); they are plain
//! data so the text and JSON renderers never redo any reasoning.

use super::operator::Operator;
use super::sample::SampleInfo;
use crate::check::Verdict;
use serde::Serialize;

/// The score a run must reach to pass: caught over the mutants that could
/// have been caught.
pub const PASS_SCORE: f64 = 0.98;

/// Why a mutant that the checker did not flag is not counted as a miss, or
/// that it is one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SurvivorClass {
    /// The mutated relation says the same as the original (decided exactly
    /// on normal forms): nothing could catch it.
    Equivalent,
    /// The mutated step is given and no step uses it: only its dimensions
    /// could contradict it, and they still agree.
    Unconstrained,
    /// The mutated relation is no wrong step (decided exactly, as `weaken`
    /// certifies): a derived step made weaker, which still follows from its
    /// premises, or a given step made stronger, from which everything
    /// derived still follows.
    Implied,
    /// A real miss: a different statement the checker accepted.
    Missed,
}

impl SurvivorClass {
    /// The class's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            SurvivorClass::Equivalent => "equivalent",
            SurvivorClass::Unconstrained => "unconstrained",
            SurvivorClass::Implied => "implied",
            SurvivorClass::Missed => "missed",
        }
    }
}

/// A mutant the checker did not flag.
#[derive(Clone, Debug, Serialize)]
pub struct Survivor {
    /// The mutated step's id.
    pub step: String,
    /// The operator applied.
    pub operator: Operator,
    /// What changed.
    pub change: String,
    /// The step's relation as written.
    pub original: String,
    /// The step's relation after the change.
    pub mutated: String,
    /// Its class.
    pub class: SurvivorClass,
    /// Why it survives, in one line.
    pub why: String,
}

/// Where and how one mutant was flagged.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Catch {
    /// The step that stopped certifying.
    pub step: String,
    /// Its verdict on the mutant (`certified` when only its dimensions fail).
    pub verdict: Verdict,
    /// The checker's reason for the verdict, if any.
    pub reason: Option<String>,
    /// Whether the checker produced a refuting point.
    pub counterexample: bool,
    /// The dimension mismatch, when one appeared.
    pub dimension: Option<String>,
}

/// A mutant the checker flagged.
#[derive(Clone, Debug, Serialize)]
pub struct CaughtDetail {
    /// The mutated step's id.
    pub step: String,
    /// The operator applied.
    pub operator: Operator,
    /// What changed.
    pub change: String,
    /// The step's relation after the change.
    pub mutated: String,
    /// Every step where the change was noticed, in file order.
    pub caught_at: Vec<Catch>,
    /// When the mutated relation is nevertheless equivalent to the original,
    /// why. A catch by dimensions alone is then still right (the same truth
    /// in wrong units); a fallen verdict is a completeness gap of the checker.
    pub equivalent: Option<String>,
}

/// Counts for one operator or one step.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Tally {
    /// The operator's name or the step's id.
    pub name: String,
    /// Mutants generated.
    pub mutants: usize,
    /// Flagged by the checker.
    pub caught: usize,
    /// Survivors equivalent to the original.
    pub equivalent: usize,
    /// Survivors in unconstrained given steps.
    pub unconstrained: usize,
    /// Survivors that are weaker consequences (or stronger givens).
    pub implied: usize,
    /// Real misses.
    pub missed: usize,
}

/// Counts for one step: of the mutants of this step, and of the catches made
/// here (a wrong premise is usually caught at the step that uses it).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct StepTally {
    /// The mutants of this step.
    #[serde(flatten)]
    pub counts: Tally,
    /// Caught mutants, of any step, that this step flagged.
    pub caught_here: usize,
}

/// The whole result of a mutation run.
#[derive(Clone, Debug, Serialize)]
pub struct MutationReport {
    /// The derivation's title.
    pub title: Option<String>,
    /// Whether the unmutated derivation is certified (every derived step,
    /// dimensions consistent); mutants are judged against it either way.
    pub baseline_certified: bool,
    /// Mutants the operators produced before the cap.
    pub generated: usize,
    /// Mutants checked.
    pub mutants: usize,
    /// What the checked mutants cover, and the seed they were drawn with.
    pub sample: SampleInfo,
    /// Flagged by the checker.
    pub caught: usize,
    /// Survivors equivalent to the original.
    pub equivalent: usize,
    /// Survivors in given steps nothing uses.
    pub unconstrained: usize,
    /// Survivors that say less than a derived step or more than a given
    /// one: no wrong step.
    pub implied: usize,
    /// Real misses.
    pub missed: usize,
    /// `caught / (mutants − equivalent − unconstrained − implied)`, in
    /// [0, 1]; 1 when
    /// nothing could have been caught.
    pub score: f64,
    /// Counts per operator, in operator order.
    pub by_operator: Vec<Tally>,
    /// Counts per step, in file order.
    pub by_step: Vec<StepTally>,
    /// Every mutant the checker did not flag.
    pub survivors: Vec<Survivor>,
    /// Every mutant the checker flagged.
    pub caught_details: Vec<CaughtDetail>,
    /// The mutants of the `scheme` statements, when the file declares any
    /// (see [`super::scheme`]).
    pub schemes: Option<super::scheme::SchemeMutationReport>,
}

impl MutationReport {
    /// Whether the run passes: the derivation itself is certified and the
    /// score reaches [`PASS_SCORE`].
    pub fn passed(&self) -> bool {
        self.baseline_certified
            && self.score >= PASS_SCORE
            && self
                .schemes
                .as_ref()
                .is_none_or(|s| s.score >= PASS_SCORE && s.wrong_certificates == 0)
    }

    /// What was checked: `"400 of 1584 mutants, sampled across 19 steps and
    /// 8 operators, seed 1"`.
    pub fn sampled(&self) -> String {
        self.sample.describe(self.mutants, self.generated)
    }
}

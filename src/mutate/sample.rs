//! Which mutants to check when more are generated than the cap allows: a
//! stratified, seeded sample over steps and operators.
//!
//! The strata are the cells (step, operator). The sample is drawn in three
//! passes, each stopping once the cap is reached:
//!
//! 1. every operator that has mutants gets one, from a step (drawn at
//!    random) that has none in the sample yet where possible;
//! 2. then, in rounds, every step in a seeded random order gives one more
//!    mutant, as long as it gives no more than the others in the round;
//!    the step gives it from its operator that is least represented in the
//!    whole sample so far (ties drawn at random);
//! 3. within a cell, the mutants taken are drawn at random.
//!
//! So when the cap is at least the number of steps, every step is in the
//! sample, and when it is at least the number of operators, every operator
//! is; and the shares of two steps that both still have mutants differ by
//! at most one (two when there are fewer steps than operators). Only the counts per cell are
//! needed to draw the sample, so a plan costs memory for the steps and the
//! mutants chosen, never for the mutants generated. The same counts, cap and
//! seed always give the same plan.

use super::operator::Operator;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Number of operators, the width of a row of counts.
pub const OPERATORS: usize = Operator::ALL.len();

/// Mutants generated for one step, per operator in [`Operator::ALL`] order.
pub type StepCounts = [usize; OPERATORS];

/// What a sample covers, for the summary line and the JSON document.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SampleInfo {
    /// The seed the sample was drawn with.
    pub seed: u64,
    /// Whether every generated mutant is checked (the seed then plays no part).
    pub complete: bool,
    /// Steps with at least one mutant generated.
    pub steps: usize,
    /// Of those, steps with at least one mutant in the sample.
    pub steps_sampled: usize,
    /// Operators with at least one mutant generated.
    pub operators: usize,
    /// Of those, operators with at least one mutant in the sample.
    pub operators_sampled: usize,
}

impl SampleInfo {
    /// `"400 of 1584 mutants, sampled across 19 steps and 8 operators, seed
    /// 1"`; a part of the steps or operators is written `"400 of 2000 steps"`.
    pub fn describe(&self, mutants: usize, generated: usize) -> String {
        let part = |sampled: usize, all: usize, what: &str| {
            if sampled == all {
                format!("{all} {what}")
            } else {
                format!("{sampled} of {all} {what}")
            }
        };
        let steps = part(self.steps_sampled, self.steps, "steps");
        let operators = part(self.operators_sampled, self.operators, "operators");
        if self.complete {
            format!("all {generated} mutants, across {steps} and {operators}")
        } else {
            format!(
                "{mutants} of {generated} mutants, sampled across {steps} and {operators}, seed {}",
                self.seed
            )
        }
    }
}

/// The mutants to check: for each step, indices into its mutants in
/// generation order, increasing.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Per step, the chosen indices.
    pub picks: Vec<Vec<usize>>,
    /// What the plan covers.
    pub info: SampleInfo,
}

impl Plan {
    /// Number of mutants chosen.
    pub fn len(&self) -> usize {
        self.picks.iter().map(Vec::len).sum()
    }

    /// Whether nothing is chosen.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Choose at most `cap` mutants from the cells counted in `counts` (one row
/// per step), as the module documentation describes.
pub fn plan(counts: &[StepCounts], cap: usize, seed: u64) -> Plan {
    let total: usize = counts.iter().flatten().sum();
    let take = if total <= cap {
        counts.to_vec()
    } else {
        allocate(counts, cap, &mut ChaCha8Rng::seed_from_u64(seed))
    };
    // The indices within each cell, from their own stream so that the
    // allocation above does not shift them.
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let picks = counts
        .iter()
        .zip(&take)
        .map(|(row, taken)| {
            let mut chosen = Vec::with_capacity(taken.iter().sum());
            let mut offset = 0;
            for (&n, &k) in row.iter().zip(taken) {
                chosen.extend(
                    distinct_below(&mut rng, n, k)
                        .into_iter()
                        .map(|i| offset + i),
                );
                offset += n;
            }
            chosen
        })
        .collect();
    let covered = |rows: &[StepCounts]| rows.iter().filter(|r| r.iter().any(|&n| n > 0)).count();
    let operators = |rows: &[StepCounts]| {
        (0..OPERATORS)
            .filter(|&o| rows.iter().any(|r| r[o] > 0))
            .count()
    };
    Plan {
        picks,
        info: SampleInfo {
            seed,
            complete: total <= cap,
            steps: covered(counts),
            steps_sampled: covered(&take),
            operators: operators(counts),
            operators_sampled: operators(&take),
        },
    }
}

/// The sample being allocated: how many from each cell, and the totals per
/// step and per operator that the passes balance.
struct Allocation {
    take: Vec<StepCounts>,
    step_total: Vec<usize>,
    op_total: [usize; OPERATORS],
    left: usize,
}

impl Allocation {
    fn give(&mut self, s: usize, o: usize) {
        self.take[s][o] += 1;
        self.step_total[s] += 1;
        self.op_total[o] += 1;
        self.left -= 1;
    }
}

/// How many mutants to take from each cell; `cap` is below the total.
fn allocate(counts: &[StepCounts], cap: usize, rng: &mut ChaCha8Rng) -> Vec<StepCounts> {
    let mut a = Allocation {
        take: vec![[0usize; OPERATORS]; counts.len()],
        step_total: vec![0usize; counts.len()],
        op_total: [0usize; OPERATORS],
        left: cap,
    };

    // 1. Every operator once, preferably at a step not yet in the sample.
    for o in 0..OPERATORS {
        if a.left == 0 {
            break;
        }
        let with: Vec<usize> = (0..counts.len()).filter(|&s| counts[s][o] > 0).collect();
        let fresh: Vec<usize> = with
            .iter()
            .copied()
            .filter(|&s| a.step_total[s] == 0)
            .collect();
        let pool = if fresh.is_empty() { &with } else { &fresh };
        if pool.is_empty() {
            continue;
        }
        let s = pool[rng.random_range(0..pool.len())];
        a.give(s, o);
    }

    // 2. Rounds over the steps in a seeded order.
    let mut order: Vec<usize> = (0..counts.len())
        .filter(|&s| counts[s].iter().any(|&n| n > 0))
        .collect();
    shuffle(rng, &mut order);
    let mut round = 0;
    while a.left > 0 {
        let mut gave = false;
        for &s in &order {
            if a.left == 0 {
                break;
            }
            if a.step_total[s] > round {
                continue;
            }
            let open: Vec<usize> = (0..OPERATORS)
                .filter(|&o| a.take[s][o] < counts[s][o])
                .collect();
            let Some(least) = open.iter().map(|&o| a.op_total[o]).min() else {
                continue;
            };
            let ties: Vec<usize> = open
                .into_iter()
                .filter(|&o| a.op_total[o] == least)
                .collect();
            let o = ties[rng.random_range(0..ties.len())];
            a.give(s, o);
            gave = true;
        }
        if !gave && order.iter().all(|&s| a.step_total[s] <= round) {
            // No step can give any more (cannot happen below the total, but
            // never loop on a miscount).
            break;
        }
        round += 1;
    }
    a.take
}

/// `k` distinct indices below `n`, increasing (Floyd's algorithm, so the
/// cost is in `k`, not `n`).
fn distinct_below(rng: &mut ChaCha8Rng, n: usize, k: usize) -> Vec<usize> {
    if k >= n {
        return (0..n).collect();
    }
    let mut chosen = std::collections::BTreeSet::new();
    for j in n - k..n {
        let t = rng.random_range(0..=j);
        if !chosen.insert(t) {
            chosen.insert(j);
        }
    }
    chosen.into_iter().collect()
}

/// Fisher–Yates, written out so that the order depends on the seed only.
fn shuffle(rng: &mut ChaCha8Rng, items: &mut [usize]) {
    for i in (1..items.len()).rev() {
        let j = rng.random_range(0..=i);
        items.swap(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(steps: usize, per_cell: usize) -> Vec<StepCounts> {
        vec![[per_cell; OPERATORS]; steps]
    }

    #[test]
    fn a_cap_above_the_total_takes_everything() {
        let counts = uniform(3, 2);
        let p = plan(&counts, 100, 7);
        assert_eq!(p.len(), 3 * 2 * OPERATORS);
        assert!(p.info.complete);
        assert_eq!(p.picks[1], (0..2 * OPERATORS).collect::<Vec<_>>());
    }

    #[test]
    fn fewer_mutants_than_steps_still_cover_every_operator_and_spread() {
        let counts = uniform(2000, 5);
        let p = plan(&counts, 400, 1);
        assert_eq!(p.len(), 400);
        assert_eq!(p.info.steps_sampled, 400);
        assert_eq!(p.info.operators_sampled, OPERATORS);
        // Not the first 400 steps: the sample reaches the end of the file.
        let last = p.picks.iter().rposition(|v| !v.is_empty()).unwrap();
        assert!(last > 1900, "last sampled step {last}");
        assert!(p.picks.iter().all(|v| v.len() <= 1));
    }

    #[test]
    fn a_rare_operator_is_sampled() {
        // Only step 7 has the last operator.
        let mut counts = vec![[10; OPERATORS]; 50];
        for c in &mut counts {
            c[OPERATORS - 1] = 0;
        }
        counts[7][OPERATORS - 1] = 1;
        let p = plan(&counts, 20, 3);
        assert_eq!(p.info.operators_sampled, OPERATORS);
        assert!(
            p.picks[7].contains(&(10 * (OPERATORS - 1))),
            "{:?}",
            p.picks[7]
        );
    }

    #[test]
    fn the_seed_decides_the_sample_and_nothing_else_does() {
        let counts = uniform(30, 4);
        assert_eq!(plan(&counts, 50, 1).picks, plan(&counts, 50, 1).picks);
        assert_ne!(plan(&counts, 50, 1).picks, plan(&counts, 50, 2).picks);
    }

    #[test]
    fn steps_and_operators_stay_balanced() {
        let counts = uniform(19, 20);
        let p = plan(&counts, 400, 1);
        let per_step: Vec<usize> = p.picks.iter().map(Vec::len).collect();
        let (lo, hi) = (
            per_step.iter().min().unwrap(),
            per_step.iter().max().unwrap(),
        );
        assert!(hi - lo <= 1, "{per_step:?}");
        let mut per_op = [0usize; OPERATORS];
        for v in &p.picks {
            for &i in v {
                per_op[i / 20] += 1;
            }
        }
        let (lo, hi) = (per_op.iter().min().unwrap(), per_op.iter().max().unwrap());
        assert!(hi - lo <= 2, "{per_op:?}");
        for v in &p.picks {
            assert!(v.windows(2).all(|w| w[0] < w[1]));
        }
    }
}

//! The measured cost of an arithmetic on a scene's own points: a quick
//! run-time timing (a few thousand evaluations, median of rounds), to show
//! what the chosen arithmetic costs against the alternatives. It informs;
//! it never decides (see [`super::precision`]), so a loaded machine cannot
//! change a scene's answer.

use crate::criterion::{Arithmetic, Evaluator, Point};
use std::hint::black_box;
use std::time::Instant;

/// Evaluations per candidate, about.
const EVALUATIONS: usize = 3000;
/// Rounds whose median is taken.
const ROUNDS: usize = 15;

/// Median nanoseconds per evaluation of Δt in `arithmetic` over `points`
/// (repeated as needed); `None` for no points.
pub fn ns_per_eval(arithmetic: Arithmetic, points: &[Point]) -> Option<f64> {
    if points.is_empty() {
        return None;
    }
    let mut evaluator = Evaluator::new(arithmetic);
    let per_round = EVALUATIONS / ROUNDS;
    // A long range is sampled evenly, so the cost stays a few thousand
    // evaluations whatever the count.
    let stride = points.len().div_ceil(per_round).max(1);
    let sample: Vec<&Point> = points.iter().step_by(stride).collect();
    // One warm-up pass: allocation of MPFR limbs, caches.
    for p in &sample {
        let _ = black_box(evaluator.dt_at(p));
    }
    let mut rounds: Vec<f64> = (0..ROUNDS)
        .map(|_| {
            let start = Instant::now();
            for p in sample.iter().cycle().take(per_round) {
                let _ = black_box(evaluator.dt_at(black_box(p)));
            }
            start.elapsed().as_nanos() as f64 / per_round as f64
        })
        .collect();
    rounds.sort_by(f64::total_cmp);
    Some(rounds[ROUNDS / 2])
}

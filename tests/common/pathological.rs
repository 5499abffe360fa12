//! Derivations within every documented input limit that make exact algebra
//! explode without the checker's work limits: the worst inputs found, by
//! hand and by fuzzing, shared by `tests/work_limits.rs` and the benchmark
//! `benches/verify.rs`.

/// The largest file accepted, in bytes (`dtcheck::syntax::MAX_SOURCE_LEN`).
const FILE_LIMIT: usize = 256 << 10;

const SYMBOLS: &str = "abcdefgh";

fn prelude() -> String {
    let mut text = String::from("title \"pathological\"\n");
    for v in SYMBOLS.chars() {
        text.push_str(&format!(
            "symbol {v} \"{v}\" sign positive stated nonnegative dim 1\n"
        ));
    }
    text
}

/// `±√(a + (1+k)·b) ∓ √(a + (2+k)·b) …` with `n − 1` alternating terms:
/// no sign rule decides it, and each split of it asks again for every
/// root, so the sign search grows exponentially with `n`.
pub fn alternating_roots(n: usize, k: usize) -> String {
    let mut text = String::new();
    for i in 1..n {
        if i > 1 {
            text.push_str(if i % 2 == 1 { " + " } else { " - " });
        }
        text.push_str(&format!("sqrt(a + {}*b)", i + k));
    }
    text
}

/// As many copies of `make(i)` after the prelude as fit in the largest file.
fn fill(make: impl Fn(usize) -> String) -> String {
    let mut text = prelude();
    for i in 0.. {
        let next = make(i);
        if text.len() + next.len() > FILE_LIMIT - 64 {
            break;
        }
        text.push_str(&next);
    }
    text
}

/// The worst inputs, each with a name: what they stress, in a few words.
pub fn cases() -> Vec<(&'static str, String)> {
    vec![
        (
            "sign search: 2 steps, 1 KB",
            format!(
                "{}step s1 {} < a by identity\n\
                 step s2 (a + b)^2 = a^2 + 2*a*b + b^2 by identity\n",
                prelude(),
                alternating_roots(40, 0)
            ),
        ),
        (
            "sign searches filling the largest file",
            fill(|i| format!("step s{i} {} < a by identity\n", alternating_roots(30, i))),
        ),
        (
            "sums of 99 fractions with distinct denominators, filling the file",
            fill(|i| {
                let terms: Vec<String> = (1..100)
                    .map(|j| format!("{j}/(a + {}*b + c)", j + i))
                    .collect();
                format!("step r{i} {} > 0 by identity\n", terms.join(" + "))
            }),
        ),
        (
            "products of powers of sums, filling the file",
            fill(|i| {
                format!(
                    "step p{i} (a+b+c+d+{i})^7*(e+f+g+h)^7 = (e+f+g+h)^7*(a+b+c+d+{i})^7 by \
                     identity\n"
                )
            }),
        ),
        (
            "false identities of degree 64 in roots, refuted by exact intervals",
            fill(|i| {
                format!(
                    "step q{i} (sqrt(a) + sqrt(b) + {i})^64 = (sqrt(a) + sqrt(b))^64 + {} by \
                     identity\n",
                    i + 1
                )
            }),
        ),
        (
            "a limit to error order 64 of nested roots: 2 steps",
            format!(
                "{}step s1 d = sqrt(a + b*sqrt(a + c*sqrt(a + b))) + sqrt(b + a*c)/(a + b + c) \
                 given\nstep s2 d = d by identity\n\
                 limit \"l\" rhs of s1 as a -> 0: sqrt(b*sqrt(c*sqrt(b))) + sqrt(b)/(b + c) \
                 order 64 error 64\n",
                prelude()
            ),
        ),
        (
            "200 limits of order 64 of nested roots",
            format!(
                "{}step s0 h = {} given\n{}",
                prelude(),
                (1..30)
                    .map(|i| format!("sqrt(a + {i}*b + c*sqrt(d + {i}*e))"))
                    .collect::<Vec<_>>()
                    .join(" + "),
                (0..200)
                    .map(|i| format!(
                        "limit \"l{i}\" rhs of s0 as a -> {}: sqrt(b) order 64\n",
                        if i % 2 == 0 { "0" } else { "inf" }
                    ))
                    .collect::<String>()
            ),
        ),
        (
            "60 assumptions of sums of roots",
            format!(
                "{}{}step s1 a < b given\nstep s2 2*a < 2*b from s1 by multiply by 2\n",
                prelude(),
                (0..60)
                    .map(|i| format!(
                        "assume \"x{i}\" {} > {i}*c\n",
                        (1..12)
                            .map(|j| format!("sqrt(a + {j}*b)"))
                            .collect::<Vec<_>>()
                            .join(" + ")
                    ))
                    .collect::<String>()
            ),
        ),
        (
            "simple steps filling the file",
            fill(|i| {
                format!(
                    "step s{} a*b/c^2 - a < 1/2 + b given\n\
                     step s{} a*b/c^2 < 1/2 + b + a from s{} by add a\n",
                    2 * i,
                    2 * i + 1,
                    2 * i
                )
            }),
        ),
    ]
}

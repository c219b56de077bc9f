//! FZW0105: inputs where an output is decided only by rules firing below a threshold.
//!
//! With curved terms (a Gaussian is never 0) or a missing table cell, there can be inputs where
//! every rule concluding an output fires at, say, 0.004: no rule is 0, so FZW0101 stays silent,
//! but the output is decided by the tails of the terms and jumps with the smallest change of
//! the input. The lint searches for the input where the strongest such conclusion (firing
//! strength times weight) is weakest: a grid over each input's term breakpoints, the midpoints
//! between them and the range ends (evenly spaced points for curved terms), thinned to a fixed
//! budget of rule evaluations, then (unless every grid point is decided at 0.25 or more) a few
//! rounds of descent along each input from the weakest grid point. It reports the point it found, so every finding is true (`fuzzc eval --trace`
//! there shows it); a narrower weak spot than the grid can be missed.

use super::cells::strength;
use super::coverage::Coverage;
use super::{exact, num, Lint, LintCode};
use crate::ir::{Consequent, Controller};

/// The default threshold: outputs whose strongest conclusion is weaker than this somewhere.
pub const DEFAULT_THRESHOLD: f64 = 0.01;
/// At most this many rule evaluations on the grid.
const BUDGET: usize = 300_000;
/// Evenly spaced points per input with a curved term, and per descent scan.
const SPACED: usize = 24;
/// Descent rounds from the weakest grid point.
const ROUNDS: usize = 2;
/// No descent when the weakest grid point is at least this strong.
const FIRM: f64 = 0.25;

/// FZW0105 for every output that the coverage search found no gap in (a gap is weaker still,
/// and FZW0101 says so). Where that search had to probe (`and = lukasiewicz`, ...), a point
/// where nothing fires found here is reported as FZW0101, and otherwise FZN0106 says the coverage
/// result is approximate.
pub(crate) fn lint(c: &Controller, coverage: &[Coverage], threshold: f64) -> Vec<Lint> {
    let mut found = Vec::new();
    for (o, output) in c.outputs.iter().enumerate() {
        let probed = match coverage[o] {
            Coverage::Unconcluded | Coverage::Gap => continue,
            Coverage::Covered if threshold <= 0.0 => continue,
            Coverage::Covered => 0,
            Coverage::Probed(n) => n,
        };
        let rules: Vec<(usize, &Consequent)> = c
            .rules
            .iter()
            .enumerate()
            .flat_map(|(i, r)| {
                r.consequents
                    .iter()
                    .filter(|q| q.output.index() == o && q.weight > 0.0)
                    .map(move |q| (i, q))
            })
            .collect();
        if rules.is_empty() {
            continue;
        }
        let (x, weakest) = search(c, &rules);
        let at: Vec<String> = c
            .inputs
            .iter()
            .zip(&x)
            .map(|(v, x)| format!("{} = {}", v.name, exact(*x)))
            .collect();
        let witness: Vec<(String, f64)> = c
            .inputs
            .iter()
            .zip(&x)
            .map(|(v, x)| (v.name.clone(), *x))
            .collect();
        let operators = format!(
            "`and = {}`, `or = {}`",
            crate::formats::fz::tnorm(c.operators.and),
            crate::formats::fz::snorm(c.operators.or)
        );
        if weakest == 0.0 {
            found.push(
                Lint::new(
                    LintCode::CoverageGap,
                    format!(
                        "no rule concluding `{}` fires at {}",
                        output.variable.name,
                        at.join(", ")
                    ),
                    output.variable.name_span,
                )
                .with_primary(super::coverage::falls_back(output))
                .with_help(format!(
                    "found by searching the input space: with {operators} whether a rule fires \
                     depends on the degrees, not only on which terms are 0 or 1, so the exact \
                     cell analysis probed {probed} {} and the gap may be larger than this \
                     point; add a rule, widen a term, or allow FZW0101 with a reason",
                    if probed == 1 { "box" } else { "boxes" }
                ))
                .with_witness(witness),
            );
            continue;
        }
        if weakest >= threshold {
            if probed > 0 {
                found.push(
                    Lint::new(
                        LintCode::CoverageApproximate,
                        format!(
                            "the coverage of `{}` is approximate: no gap was found, but none \
                             can be ruled out",
                            output.variable.name
                        ),
                        output.variable.name_span,
                    )
                    .with_primary(format!(
                        "{probed} box{} of the input space decided by probing",
                        if probed == 1 { "" } else { "es" }
                    ))
                    .with_help(format!(
                        "with {operators} whether a rule fires depends on the degrees, not only \
                         on which terms are 0 or 1; those boxes were probed at a few points each \
                         and the whole space searched (weakest point {}: degree {}), so a small \
                         gap can be missed; `min`/`max` make the analysis exact",
                        at.join(", "),
                        num(weakest)
                    ))
                    .with_witness(witness),
                );
            }
            continue;
        }
        let strongest = rules
            .iter()
            .map(|&(r, q)| (r, activation(q, strength(c, &c.rules[r].antecedent, &x))))
            .max_by(|p, q| p.1.total_cmp(&q.1));
        let mut lint = Lint::new(
            LintCode::WeakDecision,
            format!(
                "`{}` is decided by conclusions of degree at most {} (below {}) at {}",
                output.variable.name,
                num(weakest),
                num(threshold),
                at.join(", ")
            ),
            output.variable.name_span,
        )
        .with_primary("nearly no rule fires there, so the tails of the terms decide the output")
        .with_help(format!(
            "add a rule or a table cell for this corner, or widen the terms; `fuzzc eval \
             --trace -i {}` shows every rule there; `--weak-below X` sets the threshold (0 \
             turns the lint off)",
            c.inputs
                .iter()
                .zip(&x)
                .map(|(v, x)| format!("{}={}", v.name, exact(*x)))
                .collect::<Vec<_>>()
                .join(" -i ")
        ))
        .with_witness(witness);
        if let Some((r, degree)) = strongest.filter(|s| s.1 > 0.0) {
            lint = lint.with_label(
                c.rules[r].span,
                format!("the strongest rule there, at {}", num(degree)),
            );
        }
        found.push(lint);
    }
    found
}

/// The strongest conclusion at `x`. Each term's membership is computed once, not once per
/// rule naming it (a 2,401-rule table names each term 343 times).
fn decided(c: &Controller, rules: &[(usize, &Consequent)], x: &[f64]) -> f64 {
    let memberships: Vec<Vec<f64>> = c
        .inputs
        .iter()
        .zip(x)
        .map(|(v, &x)| v.terms.iter().map(|t| t.shape.membership(x)).collect())
        .collect();
    rules
        .iter()
        .map(|&(r, q)| {
            activation(
                q,
                // The lints see chained rules flattened (`chain`): nothing is concluded yet.
                crate::engine::degree(c, &c.rules[r].antecedent, &memberships, &[]),
            )
        })
        .fold(0.0, f64::max)
}

/// Candidate values of one input: the range ends, term breakpoints inside, the midpoints
/// between them, and evenly spaced points when a term is curved.
fn candidates(c: &Controller, input: usize) -> Vec<f64> {
    let v = &c.inputs[input];
    let (lo, hi) = (v.range.lo, v.range.hi);
    let mut xs = vec![lo, hi];
    for t in &v.terms {
        xs.extend(
            t.shape
                .breakpoints()
                .into_iter()
                .filter(|x| *x > lo && *x < hi),
        );
        if !t.shape.is_piecewise_linear() {
            xs.extend((1..SPACED).map(|k| spaced(lo, hi, k)));
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let middles: Vec<f64> = xs.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    xs.extend(middles);
    xs.sort_by(f64::total_cmp);
    xs
}

/// The `k`-th of [`SPACED`] even steps from `lo` to `hi`, never outside them (rounding).
fn spaced(lo: f64, hi: f64, k: usize) -> f64 {
    (lo + (hi - lo) * k as f64 / SPACED as f64).clamp(lo, hi)
}

/// `keep` values spread evenly over `xs`, both ends kept.
fn thin(xs: &[f64], keep: usize) -> Vec<f64> {
    if xs.len() <= keep || keep < 2 {
        return xs.to_vec();
    }
    (0..keep)
        .map(|i| xs[i * (xs.len() - 1) / (keep - 1)])
        .collect()
}

/// The weakest point found and its strongest conclusion.
fn search(c: &Controller, rules: &[(usize, &Consequent)]) -> (Vec<f64>, f64) {
    let n = c.inputs.len();
    // Inputs no such rule names are held at their middles; the others get their candidates.
    let mut named = vec![false; n];
    for &(r, _) in rules {
        super::coverage::mark_inputs(&c.rules[r].antecedent, &mut named);
    }
    let middle = |i: usize| 0.5 * (c.inputs[i].range.lo + c.inputs[i].range.hi);
    let mut axes: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            if named[i] {
                candidates(c, i)
            } else {
                vec![middle(i)]
            }
        })
        .collect();
    // Halve the longest axis until the grid fits the budget (a long axis last becomes its
    // middle alone, so any number of inputs fits).
    let points = (BUDGET / rules.len()).max(16) as f64;
    while axes.iter().map(|a| a.len() as f64).product::<f64>() > points {
        let Some((i, len)) = axes
            .iter()
            .map(Vec::len)
            .enumerate()
            .max_by_key(|&(_, l)| l)
        else {
            break;
        };
        if len <= 1 {
            break;
        }
        axes[i] = if len / 2 >= 2 {
            thin(&axes[i], len / 2)
        } else {
            vec![middle(i)]
        };
    }
    let mut index = vec![0usize; n];
    let mut x: Vec<f64> = axes.iter().map(|a| a[0]).collect();
    let mut best = (x.clone(), f64::INFINITY);
    'grid: loop {
        for (i, axis) in axes.iter().enumerate() {
            x[i] = axis[index[i]];
        }
        let d = decided(c, rules, &x);
        if d < best.1 {
            best = (x.clone(), d);
            if d == 0.0 {
                break;
            }
        }
        let mut k = 0;
        loop {
            if k == n {
                break 'grid;
            }
            index[k] += 1;
            if index[k] < axes[k].len() {
                break;
            }
            index[k] = 0;
            k += 1;
        }
    }
    // Descent along each input in turn, over its candidates and evenly spaced points; not when
    // every grid point is firmly decided (a full table of crossing triangles: 0.5 everywhere),
    // which keeps the search to the grid for well-covered rule bases.
    if best.1 >= FIRM {
        return best;
    }
    for _ in 0..ROUNDS {
        let before = best.1;
        for i in (0..n).filter(|&i| named[i]) {
            let v = &c.inputs[i];
            let (lo, hi) = (v.range.lo, v.range.hi);
            let mut scan = candidates(c, i);
            scan.extend((0..=SPACED).map(|k| spaced(lo, hi, k)));
            let mut y = best.0.clone();
            for value in scan {
                y[i] = value;
                let d = decided(c, rules, &y);
                if d < best.1 {
                    best = (y.clone(), d);
                }
            }
        }
        if best.1 == 0.0 || best.1 >= before {
            break;
        }
    }
    best
}

/// A conclusion's activation at a firing strength: times its weight, then its hedges.
fn activation(q: &Consequent, strength: f64) -> f64 {
    q.hedges
        .iter()
        .rev()
        .fold(strength * q.weight, |m, h| h.apply(m))
}

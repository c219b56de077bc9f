//! Rules against each other: duplicates (FZW0401), contradictions (FZW0402), subsumed rules
//! (FZW0403); and rules on their own: zero weights (FZW0103), too many rules (FZW0502).
//!
//! Conditions are compared in a canonical form up to logical equivalence ([`normal`]).

use std::collections::{HashMap, HashSet};

use super::{normal, Lint, LintCode, MAX_RULES};
use crate::display::rule_text;
use crate::ir::{Aggregation, Controller, Expr, OutputId, Rule};

/// All lints of this module.
pub(crate) fn lint(c: &Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    let keys: Vec<String> = c
        .rules
        .iter()
        .map(|r| normal::key(c, &r.antecedent))
        .collect();
    found.extend(same_condition(c, &keys));
    if c.operators.aggregation == Aggregation::Max {
        found.extend(subsumed(c, &keys));
    }
    for r in &c.rules {
        for q in &r.consequents {
            if q.weight == 0.0 {
                found.push(
                    Lint::new(
                        LintCode::ZeroWeight,
                        "a conclusion `with 0` never contributes to its output",
                        q.span,
                    )
                    .with_primary("weight 0")
                    .with_help("delete the conclusion or give it a positive weight"),
                );
            }
        }
    }
    if c.rules.len() > MAX_RULES {
        found.push(
            Lint::new(
                LintCode::TooManyRules,
                format!(
                    "controller `{}` has {} rules, more than {MAX_RULES}",
                    c.name,
                    c.rules.len()
                ),
                c.name_span,
            )
            .with_primary("too many rules to review")
            .with_help(
                "split it into a hierarchy of smaller controllers, use fewer terms per input, or \
                 allow FZW0502 with a reason",
            ),
        );
    }
    found
}

fn flatten<'e>(e: &'e Expr, and: bool, out: &mut Vec<&'e Expr>) {
    match (e, and) {
        (Expr::And(items, _), true) | (Expr::Or(items, _), false) => {
            items.iter().for_each(|i| flatten(i, and, out))
        }
        _ => out.push(e),
    }
}

fn describe(c: &Controller, i: usize, r: &Rule) -> String {
    format!("rule {} (`{}`)", i + 1, rule_text(c, r))
}

/// FZW0401 and FZW0402: a later rule with the same condition as an earlier one.
fn same_condition(c: &Controller, keys: &[String]) -> Vec<Lint> {
    let mut found = Vec::new();
    // Per condition, per output: the first rule concluding it and that conclusion. One lookup
    // per conclusion, so a rule repeated 10^5 times costs 10^5 lookups, not 10^10 comparisons.
    let mut first: HashMap<&str, HashMap<OutputId, (usize, usize)>> = HashMap::new();
    // The text of each rule that was copied, written once however many copies it has.
    let mut described: HashMap<usize, String> = HashMap::new();
    for (j, rule) in c.rules.iter().enumerate() {
        let earlier = first.entry(keys[j].as_str()).or_default();
        for q in &rule.consequents {
            let output = &c.outputs[q.output.index()].variable;
            let Some(&(i, k)) = earlier.get(&q.output) else {
                continue;
            };
            let p = &c.rules[i].consequents[k];
            let same_text = crate::display::expr_text(c, &rule.antecedent)
                == crate::display::expr_text(c, &c.rules[i].antecedent);
            let condition = if same_text {
                "same condition"
            } else {
                "an equivalent condition"
            };
            let original = described
                .entry(i)
                .or_insert_with(|| describe(c, i, &c.rules[i]));
            let lint = if p.term == q.term {
                Lint::new(
                    LintCode::DuplicateRule,
                    format!(
                        "rule {} repeats the conclusion `{} is {}` of {}",
                        j + 1,
                        output.name,
                        output.terms[q.term.index()].name,
                        original
                    ),
                    q.span,
                )
                .with_primary(format!("{condition}, same conclusion"))
                .with_label(p.span, "first concluded here")
                .with_help(if c.operators.aggregation == Aggregation::Max {
                    "delete one of the two; with `aggregation = max` the copy changes nothing"
                } else {
                    "delete one of the two; with a summing aggregation the copy doubles its weight"
                })
            } else {
                Lint::new(
                    LintCode::ContradictoryRules,
                    format!(
                        "rule {} concludes `{} is {}` where {} concludes `{} is {}`",
                        j + 1,
                        output.name,
                        output.terms[q.term.index()].name,
                        original,
                        output.name,
                        output.terms[p.term.index()].name
                    ),
                    q.span,
                )
                .with_primary(format!("{condition}, different term"))
                .with_label(p.span, "the other conclusion")
                .with_help(
                    "the output lands between the two terms; keep the one you mean, or make the \
                     conditions differ",
                )
            };
            found.push(lint.same_finding_as((p.span, q.term.index())));
        }
        for (k, q) in rule.consequents.iter().enumerate() {
            earlier.entry(q.output).or_insert((j, k));
        }
    }
    found
}

/// The propositions of a condition that is one proposition or an `and` of propositions.
fn conjunction(e: &Expr) -> Option<Vec<String>> {
    let mut parts = Vec::new();
    flatten(e, true, &mut parts);
    let mut keys = Vec::with_capacity(parts.len());
    for p in parts {
        keys.push(normal::atom(p)?);
    }
    keys.sort();
    keys.dedup();
    Some(keys)
}

/// A rule's conclusions as comparable values: output, term, weight bits.
type Conclusions = Vec<(OutputId, usize, u64, Vec<String>)>;

/// FZW0403: rule A whose propositions include all of rule B's and more (or all of one operand of
/// B's `or`), with B concluding at least as much. Every t-norm is at most each operand and
/// every s-norm at least each, so A is never stronger than B, and under `aggregation = max` A
/// never changes an output.
fn subsumed(c: &Controller, keys: &[String]) -> Vec<Lint> {
    /// Rules with more propositions than this are not compared (2^n subsets).
    const MAX_PROPOSITIONS: usize = 10;
    let sets: Vec<Option<Vec<String>>> =
        c.rules.iter().map(|r| conjunction(&r.antecedent)).collect();
    // A general rule is found by its propositions, or, for an `or`, by those of any operand:
    // every s-norm is at least each operand, so an `or` rule is at least as strong as each.
    //
    // Of rules with the same condition and the same conclusions only the first is kept as a
    // candidate: a copy is more general exactly where its first is, and the first is the one
    // reported. This keeps a rule repeated many times linear instead of quadratic.
    let mut seen: HashSet<(&str, Conclusions)> = HashSet::new();
    let first_copy: Vec<bool> = c
        .rules
        .iter()
        .zip(keys)
        .map(|(rule, key)| {
            let conclusions = rule
                .consequents
                .iter()
                .map(|q| {
                    (
                        q.output,
                        q.term.index(),
                        q.weight.to_bits(),
                        q.hedges
                            .iter()
                            .map(|h| format!("{h:?}"))
                            .collect::<Vec<_>>(),
                    )
                })
                .collect();
            seen.insert((key.as_str(), conclusions))
        })
        .collect();
    let mut general_by_set: HashMap<String, Vec<usize>> = HashMap::new();
    for (i, set) in sets.iter().enumerate() {
        if let (Some(set), true) = (set, first_copy[i]) {
            general_by_set.entry(set.join(",")).or_default().push(i);
        }
    }
    for (i, rule) in c.rules.iter().enumerate() {
        if !first_copy[i] {
            continue;
        }
        let mut operands = Vec::new();
        if matches!(rule.antecedent, Expr::Or(..)) {
            flatten(&rule.antecedent, false, &mut operands);
        }
        for operand in operands {
            if let Some(set) = conjunction(operand) {
                general_by_set.entry(set.join(",")).or_default().push(i);
            }
        }
    }
    let mut found = Vec::new();
    for (a, set) in sets.iter().enumerate() {
        let Some(set) = set else { continue };
        let n = set.len();
        if !(1..=MAX_PROPOSITIONS).contains(&n) {
            continue;
        }
        // Every non-empty subset, the whole set included (an `or` with this very condition
        // as an operand is more general too; a rule with the same key is a duplicate instead).
        let general = (1..1u32 << n).find_map(|mask| {
            let subset: Vec<&str> = (0..n)
                .filter(|k| mask & (1 << k) != 0)
                .map(|k| set[k].as_str())
                .collect();
            general_by_set
                .get(&subset.join(","))?
                .iter()
                .copied()
                .find(|&b| b != a && keys[b] != keys[a] && dominates(&c.rules[b], &c.rules[a]))
        });
        if let Some(b) = general {
            found.push(
                Lint::new(
                    LintCode::SubsumedRule,
                    format!(
                        "rule {} never changes the result: {} is more general and concludes the \
                         same",
                        a + 1,
                        describe(c, b, &c.rules[b])
                    ),
                    c.rules[a].span,
                )
                .with_primary("fires only where the more general rule fires at least as strongly")
                .with_label(c.rules[b].span, "the more general rule")
                .with_help("delete it, or give it a different conclusion if it is an exception"),
            );
        }
    }
    found
}

/// Whether `general` concludes every conclusion of `special` with at least its weight.
fn dominates(general: &Rule, special: &Rule) -> bool {
    special.consequents.iter().all(|q| {
        general.consequents.iter().any(|p| {
            p.output == q.output && p.term == q.term && p.weight >= q.weight && p.hedges == q.hedges
        })
    })
}

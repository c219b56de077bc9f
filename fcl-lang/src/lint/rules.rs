//! Rules against each other: duplicates (FZW0401), contradictions (FZW0402), subsumed rules
//! (FZW0403); and rules on their own: zero weights (FZW0103), too many rules (FZW0502).
//!
//! Conditions are compared in a canonical form up to logical equivalence ([`normal`]).

use std::collections::{HashMap, HashSet};

use super::{normal, Lint, LintCode, MAX_RULES};
use crate::display::rule_text;
use crate::ir::{Aggregation, Controller, Expr, Hedge, OutputId, Rule};

/// All lints of this module.
pub(crate) fn lint(c: &Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    let classes = Classes::new(c);
    found.extend(same_condition(c, &classes));
    // Only where every output takes the largest: a weaker rule may still add under a sum.
    if c.aggregates_with(Aggregation::Max) {
        found.extend(subsumed(c, &classes));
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

/// Rules grouped by what they say: conditions written alike (the same propositions, hedges
/// and connectives, wherever they are) share one canonical key, and rules that also conclude
/// alike share every comparison. A rule pasted 10^5 times is keyed and compared once.
struct Classes {
    /// Per rule: the index of its condition's shape in `conditions`.
    condition: Vec<usize>,
    /// Per distinct condition shape: its canonical key ([`normal::key`]) as a small number,
    /// equal for equivalent conditions.
    key: Vec<usize>,
    /// Per rule: the index of its (condition shape, conclusions) class.
    class: Vec<usize>,
    /// Per class: its first rule.
    first: Vec<usize>,
    /// Per rule: whether it is the first with its condition key and its conclusions (the
    /// only rules FZW0403 takes as the more general one).
    candidate: Vec<bool>,
}

impl Classes {
    fn new(c: &Controller) -> Self {
        let mut shapes: HashMap<Vec<u64>, usize> = HashMap::new();
        let mut keys: HashMap<String, usize> = HashMap::new();
        let mut classes: HashMap<Vec<u64>, usize> = HashMap::new();
        let mut meanings: HashSet<Vec<u64>> = HashSet::new();
        let (mut condition, mut key, mut class, mut first, mut candidate) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut words = Vec::new();
        for (i, rule) in c.rules.iter().enumerate() {
            words.clear();
            shape(&rule.antecedent, &mut words);
            let (shape_index, new_shape) = intern(&mut shapes, &words);
            if new_shape {
                let next_key = keys.len();
                key.push(
                    *keys
                        .entry(normal::key(c, &rule.antecedent))
                        .or_insert(next_key),
                );
            }
            condition.push(shape_index);
            // The class is the condition's shape and the conclusions, as one list of words.
            words.clear();
            words.push(shape_index as u64);
            for q in &rule.consequents {
                words.extend([
                    q.output.index() as u64,
                    q.term.index() as u64,
                    q.weight.to_bits(),
                ]);
                hedge_words(&q.hedges, &mut words);
            }
            let (class_index, new_class) = intern(&mut classes, &words);
            if new_class {
                first.push(i);
                // What it means: the condition's key in place of its shape.
                words[0] = key[shape_index] as u64;
                candidate.push(meanings.insert(words.clone()));
            } else {
                candidate.push(false);
            }
            class.push(class_index);
        }
        Classes {
            condition,
            key,
            class,
            first,
            candidate,
        }
    }

    /// The canonical key of rule `i`'s condition.
    fn key_of(&self, i: usize) -> usize {
        self.key[self.condition[i]]
    }
}

/// Per rule, a number for its condition as written (spans left out): rules with the same
/// number have the same condition, so they fire alike everywhere.
pub(crate) fn condition_shapes(c: &Controller) -> Vec<usize> {
    let mut shapes: HashMap<Vec<u64>, usize> = HashMap::new();
    let mut words = Vec::new();
    c.rules
        .iter()
        .map(|rule| {
            words.clear();
            shape(&rule.antecedent, &mut words);
            intern(&mut shapes, &words).0
        })
        .collect()
}

/// The number of `words` in `seen` (a new one if not there, copied only then) and whether it
/// is new.
fn intern(seen: &mut HashMap<Vec<u64>, usize>, words: &[u64]) -> (usize, bool) {
    if let Some(&known) = seen.get(words) {
        return (known, false);
    }
    let next = seen.len();
    seen.insert(words.to_vec(), next);
    (next, true)
}

/// The structure of a condition as words, spans left out: equal words, equal conditions as
/// written.
fn shape(e: &Expr, out: &mut Vec<u64>) {
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => {
            out.extend([0, input.index() as u64, term.index() as u64]);
            hedge_words(hedges, out);
        }
        Expr::Concluded {
            output,
            hedges,
            term,
            ..
        } => {
            out.extend([1, output.index() as u64, term.index() as u64]);
            hedge_words(hedges, out);
        }
        Expr::And(items, _) | Expr::Or(items, _) => {
            out.extend([2 + u64::from(matches!(e, Expr::Or(..))), items.len() as u64]);
            items.iter().for_each(|i| shape(i, out));
        }
        Expr::Not(inner, _) => {
            out.push(4);
            shape(inner, out);
        }
    }
}

/// Hedges as words: their count, then one word each (a power by its bits).
fn hedge_words(hedges: &[Hedge], out: &mut Vec<u64>) {
    out.push(hedges.len() as u64);
    for h in hedges {
        match h {
            Hedge::Not => out.push(0),
            Hedge::Very => out.push(1),
            Hedge::Somewhat => out.push(2),
            Hedge::Extremely => out.push(3),
            Hedge::Seldom => out.push(4),
            Hedge::Power(p) => out.extend([5, p.to_bits()]),
        }
    }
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
fn same_condition(c: &Controller, classes: &Classes) -> Vec<Lint> {
    let mut found = Vec::new();
    // Per condition key, per output: the first rule concluding it and that conclusion. One
    // lookup per conclusion, so a rule repeated 10^5 times costs 10^5 lookups, not 10^10
    // comparisons.
    let mut first: HashMap<usize, HashMap<OutputId, (usize, usize)>> = HashMap::new();
    // The text of each rule that was copied, written once however many copies it has.
    let mut described: HashMap<usize, String> = HashMap::new();
    // Per (first rule, its conclusion, this conclusion's term, same condition or equivalent):
    // the lint already made, whose later places differ only in span and rule number.
    let mut made: HashMap<(usize, usize, usize, bool), usize> = HashMap::new();
    for (j, rule) in c.rules.iter().enumerate() {
        let earlier = first.entry(classes.key_of(j)).or_default();
        for q in &rule.consequents {
            let output = &c.outputs[q.output.index()].variable;
            let Some(&(i, k)) = earlier.get(&q.output) else {
                continue;
            };
            let p = &c.rules[i].consequents[k];
            let same = classes.condition[i] == classes.condition[j];
            if let Some(&at) = made.get(&(i, k, q.term.index(), same)) {
                let lint: &mut Lint = &mut found[at];
                lint.copies.push((q.span, j));
                continue;
            }
            made.insert((i, k, q.term.index(), same), found.len());
            let condition = if same {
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
                .with_help(if c.outputs[q.output.index()].operators(c.operators).aggregation
                    == Aggregation::Max
                {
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

/// FZW0403: rule A whose propositions include all of rule B's and more (or all of one operand of
/// B's `or`), with B concluding at least as much. Every t-norm is at most each operand and
/// every s-norm at least each, so A is never stronger than B, and under `aggregation = max` A
/// never changes an output.
fn subsumed(c: &Controller, classes: &Classes) -> Vec<Lint> {
    /// Rules with more propositions than this are not compared (2^n subsets).
    const MAX_PROPOSITIONS: usize = 10;
    // Rules of one class have the same propositions: found once, for its first rule.
    let sets: Vec<Option<Vec<String>>> = classes
        .first
        .iter()
        .map(|&i| conjunction(&c.rules[i].antecedent))
        .collect();
    let set_of = |i: usize| sets[classes.class[i]].as_ref();
    // A general rule is found by its propositions, or, for an `or`, by those of any operand:
    // every s-norm is at least each operand, so an `or` rule is at least as strong as each.
    //
    // Of rules with the same condition and the same conclusions only the first is kept as a
    // candidate: a copy is more general exactly where its first is, and the first is the one
    // reported. This keeps a rule repeated many times linear instead of quadratic.
    let mut general_by_set: HashMap<String, Vec<usize>> = HashMap::new();
    for (i, rule) in c.rules.iter().enumerate() {
        if !classes.candidate[i] {
            continue;
        }
        if let Some(set) = set_of(i) {
            general_by_set.entry(set.join(",")).or_default().push(i);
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
    // The more general rule of each class: every rule of a class has the same propositions,
    // key and conclusions, and a candidate never has its own key, so one search serves all.
    let general_of_class: Vec<Option<usize>> = classes
        .first
        .iter()
        .map(|&a| {
            let set = set_of(a)?;
            let n = set.len();
            if !(1..=MAX_PROPOSITIONS).contains(&n) {
                return None;
            }
            // Every non-empty subset, the whole set included (an `or` with this very
            // condition as an operand is more general too; a rule with the same key is a
            // duplicate instead).
            (1..1u32 << n).find_map(|mask| {
                let subset: Vec<&str> = (0..n)
                    .filter(|k| mask & (1 << k) != 0)
                    .map(|k| set[k].as_str())
                    .collect();
                general_by_set
                    .get(&subset.join(","))?
                    .iter()
                    .copied()
                    .find(|&b| {
                        classes.key_of(b) != classes.key_of(a)
                            && dominates(&c.rules[b], &c.rules[a])
                    })
            })
        })
        .collect();
    let mut found = Vec::new();
    for a in 0..c.rules.len() {
        if let Some(b) = general_of_class[classes.class[a]] {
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

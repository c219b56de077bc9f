//! FLL rule blocks to the controller's one set of operators and its rules.
//!
//! fuzzylite gives each rule block its own conjunction, disjunction and implication and each
//! output its own aggregation; a `.fz` controller has one of each. Blocks and outputs that agree
//! merge; where they disagree the file cannot be expressed and we say so. fuzzylite's weighted
//! defuzzifiers ignore the output's aggregation and add every conclusion's activation (checked
//! against fuzzylite 6); ours combine a term's activations with the controller's aggregation,
//! which is the same when it is `sum` or when no term of the output is concluded twice.

use std::collections::BTreeMap;

use super::lex::Tok;
use super::read::{Builder, ReadOutput, Section, IMPLICATIONS, SNORMS, TNORMS};
use super::rule::{self, Scope};
use crate::diag::{Code, Diagnostic};
use crate::ir::*;
use crate::span::Span;

/// fuzzylite 6's activation methods; only `General` (every rule, in order) is ours.
const ACTIVATIONS: &[&str] = &[
    "General",
    "First",
    "Last",
    "Highest",
    "Lowest",
    "Proportional",
    "Threshold",
];

/// One operator as merged across blocks: its value and where it was first set.
type Merged<T> = Option<(T, Span)>;

impl Builder {
    /// The operators and rules of every block.
    pub(super) fn rules(
        &mut self,
        blocks: &[&Section<'_>],
        inputs: &[Variable],
        outputs: &[Output],
    ) -> (Operators, Vec<Rule>) {
        let failed = std::mem::take(&mut self.failed_terms);
        let scope = Scope {
            inputs,
            outputs,
            failed: &failed,
        };
        let mut and: Merged<TNorm> = None;
        let mut or: Merged<SNorm> = None;
        let mut implication: Merged<Implication> = None;
        let mut rules = Vec::new();
        for block in blocks {
            let mut conjunction = None;
            let mut disjunction = None;
            let mut implied = None;
            // An implication written but not expressible is reported once, not again as missing.
            let mut implication_written = false;
            for (key, value) in &block.entries {
                match key.text {
                    "enabled" => {
                        if self.flag(*value) == Some(false) {
                            self.unsupported(
                                format!("disabled rule block `{}`", block.name.text),
                                value.span,
                                "fuzzylite skips a disabled block; delete its rules or enable it",
                            );
                        }
                    }
                    "conjunction" if value.text != "none" => {
                        conjunction = self
                            .named(*value, TNORMS, "conjunction", SNORMS.iter().map(|s| s.0))
                            .map(|t| (t, value.span))
                    }
                    "disjunction" if value.text != "none" => {
                        disjunction = self
                            .named(*value, SNORMS, "disjunction", TNORMS.iter().map(|s| s.0))
                            .map(|t| (t, value.span))
                    }
                    "implication" if value.text != "none" => {
                        implication_written = true;
                        implied = self.implication(*value);
                    }
                    "activation" => {
                        if TNORMS.iter().any(|(n, _)| *n == value.text) {
                            // fuzzylite 5 named the implication `activation`.
                            if !implication_written {
                                implication_written = true;
                                implied = self.implication(*value);
                            }
                        } else if value.text != "General" && value.text != "none" {
                            if ACTIVATIONS
                                .contains(&value.text.split_whitespace().next().unwrap_or(""))
                            {
                                self.unsupported(
                                    format!("activation method `{}`", value.text),
                                    value.span,
                                    "every .fz rule fires with its own strength (fuzzylite's `General`)",
                                );
                            } else {
                                self.error(
                                    Diagnostic::new(
                                        Code::UnknownSettingValue,
                                        format!("`{}` is not a fuzzylite activation", value.text),
                                        value.span,
                                    )
                                    .with_primary("unknown activation")
                                    .with_help("write `activation: General`"),
                                );
                            }
                        }
                    }
                    "conjunction" | "disjunction" | "implication" => {}
                    _ => self.unknown_key(
                        *key,
                        "a rule block",
                        &[
                            "enabled",
                            "conjunction",
                            "disjunction",
                            "implication",
                            "activation",
                            "rule",
                        ],
                    ),
                }
            }
            let mut needs_implication = None;
            for (doc, text) in &block.items {
                let Some(parsed) = rule::parse(*text, &scope, &mut self.errors) else {
                    continue;
                };
                if let Some(at) = parsed.carried_hedges {
                    self.note(at, "fuzzylite hedges a rule's activation in place, so this conclusion also carries the hedges of the conclusions before it: read so (a `.fz` conclusion's hedges are its own)".into());
                }
                if let (Some(at), None) = (parsed.and_at, conjunction) {
                    self.missing_operator(block, at, "and", "conjunction");
                }
                if let (Some(at), None) = (parsed.or_at, disjunction) {
                    self.missing_operator(block, at, "or", "disjunction");
                }
                if parsed
                    .consequents
                    .iter()
                    .any(|q| !outputs[q.output.index()].defuzzifier.is_weighted())
                {
                    needs_implication.get_or_insert(text.span);
                }
                rules.push(Rule {
                    doc: doc.clone(),
                    antecedent: parsed.antecedent,
                    consequents: parsed.consequents,
                    span: text.span,
                    origin: RuleOrigin::Written,
                });
            }
            if let (Some(at), None, false) = (needs_implication, implied, implication_written) {
                self.error(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        format!(
                            "rule block `{}` concludes a Mamdani output but has no implication",
                            block.name.text
                        ),
                        at,
                    )
                    .with_primary("this rule needs an implication")
                    .with_help("fuzzylite cannot evaluate it either: add `implication: Minimum`"),
                );
            }
            self.merge(&mut and, conjunction, "conjunction");
            self.merge(&mut or, disjunction, "disjunction");
            self.merge(&mut implication, implied, "implication");
        }
        let operators = Operators {
            and: and.map_or_else(TNorm::default, |v| v.0),
            or: or.map_or_else(SNorm::default, |v| v.0),
            implication: implication.map_or_else(Implication::default, |v| v.0),
            aggregation: Aggregation::default(),
        };
        (operators, rules)
    }

    fn implication(&mut self, value: Tok<'_>) -> Merged<Implication> {
        let other = TNORMS.iter().map(|t| t.0).chain(SNORMS.iter().map(|s| s.0));
        self.named(value, IMPLICATIONS, "implication", other)
            .map(|i| (i, value.span))
    }

    fn missing_operator(&mut self, block: &Section<'_>, at: Span, word: &str, operator: &str) {
        self.error(
            Diagnostic::new(
                Code::ImportSyntax,
                format!(
                    "a rule uses `{word}` but rule block `{}` has no {operator}",
                    block.name.text
                ),
                at,
            )
            .with_primary(format!("`{word}` needs a {operator}"))
            .with_help(format!(
                "fuzzylite cannot evaluate it either: set `{operator}:` in the block"
            )),
        );
    }

    fn merge<T: Copy + PartialEq>(&mut self, merged: &mut Merged<T>, block: Merged<T>, what: &str) {
        match (*merged, block) {
            (None, b) => *merged = b,
            (Some((m, first)), Some((b, span))) if m != b => self.error(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    format!("rule blocks with different {what}s cannot be expressed"),
                    span,
                )
                .with_primary(format!("another {what} here"))
                .with_label(first, format!("the {what} of an earlier block"))
                .with_help(format!(
                    "a .fz controller has one {what}: use the same one in every block"
                )),
            ),
            _ => {}
        }
    }

    /// The controller's aggregation, with each output's own set where it differs. A Mamdani
    /// output aggregates with the one it names. A weighted output adds its activations, as
    /// fuzzylite does whatever it names; where it concludes each term once any aggregation
    /// gives that, and it is left to the controller's. The controller's is the first Mamdani
    /// output's; without one, the one every output names (so that a file we wrote reads back
    /// the same), else `sum`.
    pub(super) fn aggregation(
        &mut self,
        outputs: &mut [ReadOutput],
        rules: &[Rule],
    ) -> Aggregation {
        let mut concluded: BTreeMap<(OutputId, TermId), Vec<Span>> = BTreeMap::new();
        for r in rules {
            for q in &r.consequents {
                concluded
                    .entry((q.output, q.term))
                    .or_default()
                    .push(q.span);
            }
        }
        let mut summed = vec![false; outputs.len()];
        for ((output, term), spans) in &concluded {
            let o = &outputs[output.index()].0;
            let t = &o.variable.terms[term.index()];
            if !o.defuzzifier.is_weighted() || spans.len() < 2 {
                continue;
            }
            if !t.shape.is_monotonic() {
                summed[output.index()] = true;
                continue;
            }
            // fuzzylite inverts each activation on its own; `.fz` inverts the term's aggregate.
            self.error(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    format!(
                        "Tsukamoto output `{}` concluding `{}` in {} rules cannot be expressed",
                        o.variable.name,
                        t.name,
                        spans.len()
                    ),
                    spans[1],
                )
                .with_primary("second conclusion of the term")
                .with_label(spans[0], "first conclusion")
                .with_help("fuzzylite inverts each activation of a Tsukamoto term on its own; a .fz controller inverts their aggregate: conclude each term once"),
            );
        }
        // Each output's own: named (Mamdani), summed (weighted, a term concluded twice), or
        // free (weighted otherwise).
        let mut own: Vec<Option<Aggregation>> = Vec::with_capacity(outputs.len());
        for ((o, aggregation, span), summed) in outputs.iter().zip(&summed) {
            own.push(match (o.defuzzifier.is_weighted(), aggregation, span) {
                (true, _, _) => summed.then_some(Aggregation::Sum),
                (false, Some((a, _)), _) => Some(*a),
                (false, None, None) => None,
                (false, None, Some(span)) => {
                    self.error(
                        Diagnostic::new(
                            Code::ImportSyntax,
                            format!("output `{}` has no aggregation", o.variable.name),
                            *span,
                        )
                        .with_primary("aggregation none")
                        .with_help("fuzzylite cannot evaluate a Mamdani output without one either: add `aggregation: Maximum`"),
                    );
                    None
                }
            });
        }
        let first_mamdani = outputs
            .iter()
            .zip(&own)
            .find(|((o, _, _), _)| !o.defuzzifier.is_weighted())
            .and_then(|(_, a)| *a);
        let named: Vec<Option<Aggregation>> =
            outputs.iter().map(|(_, a, _)| a.map(|a| a.0)).collect();
        let common = match named.first() {
            Some(Some(first)) if named.iter().all(|a| *a == Some(*first)) => Some(*first),
            _ => None,
        };
        let controller = first_mamdani.or(common).unwrap_or(Aggregation::Sum);
        for ((o, _, _), own) in outputs.iter_mut().zip(own) {
            o.aggregation = own.filter(|a| *a != controller);
        }
        controller
    }
}

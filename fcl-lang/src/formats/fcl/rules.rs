//! Rules: `RULE n : IF condition THEN conclusions [WITH w] [;]`, conditions with `AND`, `OR`,
//! `NOT`, parentheses and hedges, in the `.fz` syntax tree's shapes.

use super::lexer::Kind;
use super::parser::Parser;
use super::MixedAndOr;
use crate::ast::{self, HedgeWord, Number};
use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// Hedge words of conditions (fuzzylite's); `None`: known but without a `.fz` equivalent.
const HEDGES: &[(&str, Option<HedgeWord>)] = &[
    ("NOT", Some(HedgeWord::Not)),
    ("VERY", Some(HedgeWord::Very)),
    ("SOMEWHAT", Some(HedgeWord::Somewhat)),
    ("EXTREMELY", Some(HedgeWord::Extremely)),
    ("SELDOM", Some(HedgeWord::Seldom)),
    ("ANY", None),
];

impl Parser<'_> {
    pub(super) fn rule(&mut self) -> Result<ast::Rule, Diagnostic> {
        let doc = self.peek().doc.clone();
        let start = self.bump().span;
        let help = "write `RULE 1 : IF variable IS term THEN output IS term;`";
        match &self.peek().kind {
            Kind::Word(_) | Kind::Number(_) => {
                self.bump();
            }
            _ => return Err(self.error("a rule number or name", help)),
        }
        self.punct(":", help)?;
        self.keyword("IF", help)?;
        let antecedent = self.condition()?;
        self.keyword("THEN", help)?;
        let mut consequents = Vec::new();
        let mut rule_weight: Option<Number> = None;
        // fuzzylite (whose exporter writes hedged conclusions) hedges one activation in place:
        // a conclusion gets its own hedges on top of every earlier conclusion's.
        let mut carried: Vec<(HedgeWord, Span)> = Vec::new();
        loop {
            let variable = self.name("an output variable", help)?;
            self.keyword("IS", help)?;
            let mut own = Vec::new();
            while let Some((word, hedge)) = self.hedge_ahead() {
                let t = self.bump();
                match hedge {
                    Some(h) if h != HedgeWord::Not => own.push((h, t.span)),
                    _ => {
                        return Err(Diagnostic::new(
                            Code::ImportUnsupported,
                            format!("hedge `{word}` in a conclusion"),
                            t.span,
                        )
                        .with_primary("hedged conclusion")
                        .with_help("conclusions take `VERY`, `SOMEWHAT`, `EXTREMELY` and `SELDOM` (on the activation, as fuzzylite applies them)"));
                    }
                }
            }
            let term = self.name("an output term", help)?;
            const CARRIED: &str = "fuzzylite hedges a rule's activation in place";
            if !carried.is_empty() && !self.notes.iter().any(|n| n.message.starts_with(CARRIED)) {
                self.notes.push(crate::formats::Note {
                    span: variable.span.join(term.span),
                    message: format!("{CARRIED}: this conclusion (and any like it in the file) also gets the hedges of the ones before it, and is read so"),
                    format: "fcl",
                });
            }
            let mut hedges = own;
            hedges.extend(carried.iter().copied());
            carried = hedges.clone();
            let mut c = ast::Consequent {
                hedges,
                span: variable.span.join(term.span),
                variable,
                term,
                weight: None,
            };
            let weight = if self.peek().is_word("WITH") {
                self.bump();
                Some(self.number("write `WITH 0.5`")?)
            } else {
                None
            };
            // fuzzylite's FCL joins conclusions with `and`, IEC 61131-7 with `,`.
            let more = self.eat_punct(",") || {
                let and = self.peek().is_word("AND");
                if and {
                    self.bump();
                }
                and
            };
            match (weight, more) {
                (Some(w), true) => {
                    c.span = c.span.join(w.span);
                    c.weight = Some(w);
                }
                // A `WITH` after the last conclusion weighs the whole rule (as in jFuzzyLogic).
                (Some(w), false) => rule_weight = Some(w),
                (None, _) => {}
            }
            consequents.push(c);
            if !more {
                break;
            }
        }
        if let Some(w) = rule_weight {
            for c in &mut consequents {
                let own = c.weight.as_ref().map_or(1.0, |n| n.value);
                c.weight = Some(Number::plain(own * w.value, w.span));
            }
        }
        self.eat_punct(";");
        Ok(ast::Rule {
            doc,
            antecedent,
            consequents,
            span: start.join(Span::new(self.prev_end(), self.prev_end())),
        })
    }

    /// A rule concluding one output twice (`THEN valve IS a, valve IS b`, as jFuzzyLogic's
    /// tests write) as rules with the same condition, one per group of conclusions that name
    /// each output once, with a note: each conclusion is activated and accumulated on its own
    /// either way. Any other rule as it is.
    pub(super) fn split_repeated_outputs(&mut self, rule: ast::Rule) -> Vec<ast::Rule> {
        let mut groups: Vec<Vec<ast::Consequent>> = Vec::new();
        for c in &rule.consequents {
            let free = groups
                .iter()
                .position(|g| g.iter().all(|d| d.variable.text != c.variable.text));
            match free {
                Some(g) => groups[g].push(c.clone()),
                None => groups.push(vec![c.clone()]),
            }
        }
        if groups.len() == 1 {
            return vec![rule];
        }
        let repeated = groups[1][0].variable.text.clone();
        self.notes.push(crate::formats::Note {
            span: rule.span,
            message: format!(
                "this rule concludes `{repeated}` more than once: read as {} rules with its condition, one per conclusion (the same result: each conclusion is activated and accumulated on its own)",
                groups.len()
            ),
            format: "fcl",
        });
        groups
            .into_iter()
            .map(|consequents| ast::Rule {
                doc: rule.doc.clone(),
                antecedent: rule.antecedent.clone(),
                consequents,
                span: rule.span,
            })
            .collect()
    }

    /// The hedge at the cursor, if the word there is a hedge followed by another word.
    fn hedge_ahead(&self) -> Option<(&'static str, Option<HedgeWord>)> {
        let t = self.peek();
        if !matches!(self.peek_at(1).kind, Kind::Word(_)) {
            return None;
        }
        let next = self.peek_at(1);
        if ["AND", "OR", "THEN", "WITH"]
            .iter()
            .any(|k| next.is_word(k))
        {
            return None;
        }
        HEDGES.iter().find(|(w, _)| t.is_word(w)).copied()
    }

    /// Operands joined by `AND` / `OR` at one level of parentheses.
    fn condition(&mut self) -> Result<ast::Expr, Diagnostic> {
        let mut operands = vec![self.unary()?];
        let mut ops: Vec<(bool, Span)> = Vec::new(); // (is_and, span)
        loop {
            let t = self.peek();
            let is_and = t.is_word("AND");
            if !is_and && !t.is_word("OR") {
                break;
            }
            ops.push((is_and, self.bump().span));
            operands.push(self.unary()?);
        }
        if ops.is_empty() {
            return Ok(operands.pop().expect("one operand"));
        }
        let mixed = ops.iter().any(|o| o.0) && ops.iter().any(|o| !o.0);
        if mixed && self.mixed == MixedAndOr::Reject {
            let (and, or) = (
                ops.iter().find(|o| o.0).expect("an AND").1,
                ops.iter().find(|o| !o.0).expect("an OR").1,
            );
            let span = operands[0].span().join(operands[operands.len() - 1].span());
            self.errors.push(
                Diagnostic::new(
                    Code::AmbiguousCondition,
                    "condition mixes AND and OR without parentheses",
                    span,
                )
                .with_primary("add parentheses to this condition")
                .with_label(and, "AND")
                .with_label(or, "OR")
                .with_help(
                    "tools disagree here: jFuzzyLogic reads AND and OR left to right with equal \
                     precedence, fuzzylite and `.fz` bind AND tighter; write `(a AND b) OR c` \
                     or `a AND (b OR c)`",
                ),
            );
        }
        Ok(if mixed && self.mixed == MixedAndOr::LeftToRight {
            let mut items = operands.into_iter();
            let mut acc = items.next().expect("one operand");
            for ((is_and, _), rhs) in ops.into_iter().zip(items) {
                acc = join(acc, rhs, is_and);
            }
            acc
        } else {
            // AND binds tighter: split at every OR into groups joined by AND.
            let mut groups: Vec<Vec<ast::Expr>> = vec![Vec::new()];
            let mut items = operands.into_iter();
            groups[0].push(items.next().expect("one operand"));
            for ((is_and, _), rhs) in ops.into_iter().zip(items) {
                if !is_and {
                    groups.push(Vec::new());
                }
                groups.last_mut().expect("a group").push(rhs);
            }
            let mut ors: Vec<ast::Expr> = groups.into_iter().map(|g| n_ary(g, true)).collect();
            if ors.len() == 1 {
                ors.pop().expect("one group")
            } else {
                n_ary(ors, false)
            }
        })
    }

    fn unary(&mut self) -> Result<ast::Expr, Diagnostic> {
        let t = self.peek();
        if t.is_word("NOT") {
            let start = self.bump().span;
            self.nesting.enter(start)?;
            // `NOT (...)` is one group, as `not (...)` is in `.fz`.
            let inner = if self.peek().is_punct("(") {
                self.bump();
                let inner = self.condition()?;
                self.punct(")", "close the parenthesis")?;
                inner
            } else {
                self.unary()?
            };
            self.nesting.exit();
            let span = start.join(inner.span());
            return Ok(ast::Expr::Not(Box::new(inner), span));
        }
        if t.is_punct("(") {
            let open = self.bump().span;
            self.nesting.enter(open)?;
            let inner = self.condition()?;
            self.punct(")", "close the parenthesis")?;
            self.nesting.exit();
            return Ok(inner);
        }
        let help =
            "a condition is `variable IS term`, `variable IS NOT term`, `NOT (...)` or `(...)`";
        let variable = self.name("a condition", help)?;
        self.keyword("IS", help)?;
        let mut hedges = Vec::new();
        while let Some((word, hedge)) = self.hedge_ahead() {
            let span = self.bump().span;
            match hedge {
                Some(h) => hedges.push((h, span)),
                None => {
                    return Err(Diagnostic::new(
                        Code::ImportUnsupported,
                        format!("hedge `{}` is not supported", word.to_ascii_lowercase()),
                        span,
                    )
                    .with_primary("unsupported hedge")
                    .with_help(
                        "the hedges are `not`, `very`, `somewhat`, `extremely` and `seldom`",
                    ))
                }
            }
        }
        let term = self.name("a term", help)?;
        Ok(ast::Expr::Is {
            span: variable.span.join(term.span),
            variable,
            hedges,
            term,
        })
    }
}

/// `a AND b` / `a OR b`, flattening a left operand of the same operator into one n-ary node.
fn join(lhs: ast::Expr, rhs: ast::Expr, is_and: bool) -> ast::Expr {
    let span = lhs.span().join(rhs.span());
    match (lhs, is_and) {
        (ast::Expr::And(mut items, _), true) => {
            items.push(rhs);
            ast::Expr::And(items, span)
        }
        (ast::Expr::Or(mut items, _), false) => {
            items.push(rhs);
            ast::Expr::Or(items, span)
        }
        (lhs, true) => ast::Expr::And(vec![lhs, rhs], span),
        (lhs, false) => ast::Expr::Or(vec![lhs, rhs], span),
    }
}

fn n_ary(mut items: Vec<ast::Expr>, is_and: bool) -> ast::Expr {
    if items.len() == 1 {
        return items.pop().expect("one item");
    }
    let span = items[0].span().join(items[items.len() - 1].span());
    if is_and {
        ast::Expr::And(items, span)
    } else {
        ast::Expr::Or(items, span)
    }
}

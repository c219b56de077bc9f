//! FLL rules: `if ANTECEDENT then OUTPUT is TERM [and OUTPUT is TERM ...] [with WEIGHT]`.
//!
//! As in fuzzylite, `and` binds tighter than `or`, both fold left, parentheses group, and the
//! hedges between `is` and the term apply right to left. A chain `a and b and c` becomes one
//! [`Expr::And`] of three operands, as the `.fz` parser builds it, so that a rule written by
//! [`super::write`] reads back as the same IR.

use super::lex::Tok;
use super::number;
use crate::diag::{did_you_mean, Code, Diagnostic};
use crate::formats::fz_name;
use crate::ir::{Consequent, Expr, Hedge, InputId, Output, OutputId, TermId, Variable};
use crate::span::Span;

/// The variables a rule may name.
pub(super) struct Scope<'s> {
    /// Input variables, by id.
    pub inputs: &'s [Variable],
    /// Output variables, by id.
    pub outputs: &'s [Output],
    /// Terms (variable, term) that could not be read and have their error: a rule naming one
    /// is left out without a second error.
    pub failed: &'s [(String, String)],
}

/// A rule read from FLL.
pub(super) struct ParsedRule {
    /// The condition.
    pub antecedent: Expr,
    /// The conclusions, each with the rule's weight.
    pub consequents: Vec<Consequent>,
    /// Where `and` joins propositions (so the block needs a conjunction), if anywhere.
    pub and_at: Option<Span>,
    /// Where `or` joins propositions, if anywhere.
    pub or_at: Option<Span>,
    /// A conclusion that inherits the hedges of an earlier one (fuzzylite hedges the rule's
    /// activation in place, conclusion after conclusion), if any.
    pub carried_hedges: Option<Span>,
}

/// The words of a rule, with `(` and `)` split off as words of their own.
fn tokens(text: Tok<'_>) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    for word in text.words() {
        let mut start = 0;
        for (i, ch) in word.text.char_indices() {
            if ch == '(' || ch == ')' {
                if start < i {
                    out.push(word.sub(start, i));
                }
                out.push(word.sub(i, i + 1));
                start = i + 1;
            }
        }
        if start < word.text.len() {
            out.push(word.sub(start, word.text.len()));
        }
    }
    out
}

/// The variables a rule names with fuzzylite's `any` hedge and no term (`x is any`, `x is not
/// any`), with where: the reader gives each such input a term `any` for them to name.
pub(super) fn any_propositions<'t>(text: Tok<'t>) -> Vec<Tok<'t>> {
    let words = tokens(text);
    let mut found = Vec::new();
    for (i, w) in words.iter().enumerate() {
        if w.text != "is" || i == 0 {
            continue;
        }
        let mut j = i + 1;
        while words.get(j).is_some_and(|h| {
            HEDGES
                .iter()
                .any(|(name, hedge)| hedge.is_some() && *name == h.text)
        }) {
            j += 1;
        }
        let after = words.get(j + 1).map(|t| t.text);
        if words.get(j).is_some_and(|t| t.text == "any")
            && matches!(after, None | Some("and" | "or" | ")" | "then"))
        {
            found.push(words[i - 1]);
        }
    }
    found
}

struct Parser<'t, 's> {
    tokens: Vec<Tok<'t>>,
    pos: usize,
    /// Open `(` groups, against the limit every reader shares.
    nesting: crate::limits::Nesting,
    scope: &'s Scope<'s>,
    errors: Vec<Diagnostic>,
    end: Span,
    and_at: Option<Span>,
    or_at: Option<Span>,
}

/// Parses one rule; every error found is added to `errors`.
pub(super) fn parse(
    text: Tok<'_>,
    scope: &Scope<'_>,
    errors: &mut Vec<Diagnostic>,
) -> Option<ParsedRule> {
    let mut p = Parser {
        tokens: tokens(text),
        pos: 0,
        nesting: crate::limits::Nesting::default(),
        scope,
        errors: Vec::new(),
        end: Span::new(text.span.end, text.span.end),
        and_at: None,
        or_at: None,
    };
    let rule = p.rule();
    errors.append(&mut p.errors);
    rule
}

/// A conclusion as read: output, term, its own hedges (outermost first), where.
type Conclusion = (OutputId, TermId, Vec<Hedge>, Span);

const HEDGES: &[(&str, Option<Hedge>)] = &[
    ("not", Some(Hedge::Not)),
    ("very", Some(Hedge::Very)),
    ("somewhat", Some(Hedge::Somewhat)),
    ("extremely", Some(Hedge::Extremely)),
    ("seldom", Some(Hedge::Seldom)),
    ("any", None),
];

impl<'t> Parser<'t, '_> {
    fn peek(&self) -> Option<Tok<'t>> {
        self.tokens.get(self.pos).copied()
    }

    fn here(&self) -> Span {
        self.peek().map_or(self.end, |t| t.span)
    }

    fn at(&self, word: &str) -> bool {
        self.peek().is_some_and(|t| t.text == word)
    }

    fn syntax(&mut self, expected: &str, help: &str) {
        let found = self.peek().map_or("the end of the rule".to_string(), |t| {
            format!("`{}`", t.text)
        });
        let d = Diagnostic::new(
            Code::ImportSyntax,
            format!("expected {expected}, found {found}"),
            self.here(),
        )
        .with_primary(format!("expected {expected}"))
        .with_help(help.to_string());
        self.errors.push(d);
    }

    fn expect(&mut self, word: &str) -> Option<Tok<'t>> {
        if self.at(word) {
            self.pos += 1;
            return self.tokens.get(self.pos - 1).copied();
        }
        self.syntax(
            &format!("`{word}`"),
            "an FLL rule reads `if INPUT is TERM [and|or ...] then OUTPUT is TERM [with W]`",
        );
        None
    }

    fn name(&mut self, what: &str) -> Option<Tok<'t>> {
        match self.peek() {
            Some(t) if !matches!(t.text, "(" | ")" | "and" | "or" | "then" | "with" | "is") => {
                self.pos += 1;
                Some(t)
            }
            _ => {
                self.syntax(
                    what,
                    "name a variable and one of its terms: `speed is fast`",
                );
                None
            }
        }
    }

    fn rule(&mut self) -> Option<ParsedRule> {
        self.expect("if")?;
        let antecedent = self.or();
        if antecedent.is_some() && !self.at("then") {
            self.syntax(
                "`and`, `or` or `then`",
                "join propositions with `and` or `or`, end the condition with `then`",
            );
        }
        let antecedent = antecedent?;
        self.expect("then")?;
        let mut conclusions = Vec::new();
        loop {
            conclusions.push(self.conclusion());
            if self.at("and") {
                self.pos += 1;
            } else {
                break;
            }
        }
        let mut weight = 1.0;
        if self.at("with") {
            self.pos += 1;
            match self.peek() {
                Some(t) => {
                    self.pos += 1;
                    match number(t.text) {
                        Some(w) => weight = w,
                        None => self.errors.push(super::terms::not_a_number(t)),
                    }
                }
                None => self.syntax("a weight", "write `with 0.5` after the conclusions"),
            }
        }
        if self.peek().is_some() {
            self.syntax(
                "the end of the rule",
                "conclusions are joined with `and`; `with W` comes last",
            );
            return None;
        }
        let conclusions: Option<Vec<Conclusion>> = conclusions.into_iter().collect();
        // fuzzylite (6 and pyfuzzylite 8) hedges one activation degree in place: a conclusion
        // gets its own hedges on top of every earlier conclusion's.
        let mut carried: Vec<Hedge> = Vec::new();
        let mut carried_hedges = None;
        let mut consequents = Vec::new();
        for (output, term, own, span) in conclusions? {
            if !carried.is_empty() {
                carried_hedges.get_or_insert(span);
            }
            let mut hedges = own;
            hedges.extend(carried.iter().copied());
            carried = hedges.clone();
            consequents.push(Consequent {
                output,
                hedges,
                term,
                weight,
                span,
            });
        }
        Some(ParsedRule {
            antecedent,
            consequents,
            and_at: self.and_at,
            or_at: self.or_at,
            carried_hedges,
        })
    }

    fn or(&mut self) -> Option<Expr> {
        let mut items = vec![self.and()];
        while self.at("or") {
            self.or_at.get_or_insert(self.here());
            self.pos += 1;
            items.push(self.and());
        }
        fold(items, Expr::Or)
    }

    fn and(&mut self) -> Option<Expr> {
        let mut items = vec![self.factor()];
        while self.at("and") {
            self.and_at.get_or_insert(self.here());
            self.pos += 1;
            items.push(self.factor());
        }
        fold(items, Expr::And)
    }

    fn factor(&mut self) -> Option<Expr> {
        if self.at("(") {
            if let Err(d) = self.nesting.enter(self.here()) {
                self.errors.push(d);
                // Abandon the rule: nothing after a refused group is worth reporting.
                self.pos = self.tokens.len();
                return None;
            }
            self.pos += 1;
            let inner = self.or();
            self.nesting.exit();
            if inner.is_some() {
                self.expect(")")?;
            }
            return inner;
        }
        let variable = self.name("an input variable")?;
        self.expect("is")?;
        let mut hedges = Vec::new();
        let mut ok = true;
        while let Some(t) = self.peek() {
            let Some((_, hedge)) = HEDGES.iter().find(|(w, _)| *w == t.text) else {
                break;
            };
            // A hedge word right before `and`/`or`/`)`/`then` is the term's own name.
            let next = self.tokens.get(self.pos + 1).map(|n| n.text);
            if matches!(next, None | Some("and" | "or" | ")" | "then")) {
                break;
            }
            self.pos += 1;
            match hedge {
                Some(h) => hedges.push(*h),
                None => {
                    ok = false;
                    self.errors.push(
                        Diagnostic::new(
                            Code::ImportUnsupported,
                            format!("hedge `{}` cannot be expressed", t.text),
                            t.span,
                        )
                        .with_primary("unsupported hedge")
                        .with_help(
                            "`.fz` has the hedges `not`, `very`, `somewhat`, `extremely` and `seldom`",
                        ),
                    );
                }
            }
        }
        let term = self.name("a term")?;
        let scope = self.scope;
        // `x is any` (no term: fuzzylite's `any` hedge, 1 whatever `x` is), unless `x` has a
        // term of that name.
        let declares_any = scope
            .inputs
            .iter()
            .chain(scope.outputs.iter().map(|o| &o.variable))
            .find(|v| v.name == fz_name(variable.text))
            .is_some_and(|v| v.terms.iter().any(|t| t.name == "any"));
        if term.text == "any" && !declares_any {
            self.errors.push(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    "hedge `any` cannot be expressed",
                    term.span,
                )
                .with_primary("unsupported hedge")
                .with_help("`x is any` is 1 whatever `x` is: the rule without this proposition (or with `x is a or x is not a`, at least 1/2) is the closest `.fz` can say"),
            );
            return None;
        }
        let span = variable.span.join(term.span);
        // fuzzylite reads an output in a condition as the degree its term has been concluded
        // by the rules above: `.fz`'s chained rules (`Expr::Concluded`).
        if let Some(index) = scope
            .outputs
            .iter()
            .position(|o| o.variable.name == fz_name(variable.text))
        {
            let term = self.term(&scope.outputs[index].variable, term)?;
            return ok.then_some(Expr::Concluded {
                output: OutputId(index as u32),
                hedges,
                term,
                span,
            });
        }
        let (input, term) = self.input_term(variable, term)?;
        ok.then_some(Expr::Is {
            input,
            hedges,
            term,
            span,
        })
    }

    fn input_term(&mut self, variable: Tok<'_>, term: Tok<'_>) -> Option<(InputId, TermId)> {
        let scope = self.scope;
        let Some(index) = scope
            .inputs
            .iter()
            .position(|v| v.name == fz_name(variable.text))
        else {
            let d = self.unknown_variable(variable);
            self.errors.push(d);
            return None;
        };
        let v = &scope.inputs[index];
        let term = self.term(v, term)?;
        Some((InputId(index as u32), term))
    }

    fn unknown_variable(&self, variable: Tok<'_>) -> Diagnostic {
        let names = self
            .scope
            .inputs
            .iter()
            .map(|v| v.name.as_str())
            .chain(self.scope.outputs.iter().map(|o| o.variable.name.as_str()));
        let d = Diagnostic::new(
            Code::UnknownVariable,
            format!("unknown variable `{}`", variable.text),
            variable.span,
        )
        .with_primary("no variable of this name");
        match did_you_mean(variable.text, names) {
            Some(close) => d.with_help(format!("did you mean `{close}`?")),
            None => d.with_help("declare it with `InputVariable:` or `OutputVariable:`"),
        }
    }

    fn term(&mut self, v: &Variable, term: Tok<'_>) -> Option<TermId> {
        if let Some(id) = v.term(&fz_name(term.text)) {
            return Some(id);
        }
        let name = fz_name(term.text);
        if self
            .scope
            .failed
            .iter()
            .any(|(var, t)| *var == v.name && *t == name)
        {
            return None;
        }
        let d = Diagnostic::new(
            Code::UnknownTerm,
            format!("`{}` is not a term of `{}`", term.text, v.name),
            term.span,
        )
        .with_primary("unknown term")
        .with_label(v.name_span, format!("`{}` is declared here", v.name));
        let known = v
            .terms
            .iter()
            .map(|t| format!("`{}`", t.name))
            .collect::<Vec<_>>()
            .join(", ");
        self.errors.push(
            match did_you_mean(term.text, v.terms.iter().map(|t| t.name.as_str())) {
                Some(close) => d.with_help(format!("did you mean `{close}`?")),
                None => d.with_help(format!("the terms of `{}` are {known}", v.name)),
            },
        );
        None
    }

    fn conclusion(&mut self) -> Option<Conclusion> {
        let variable = self.name("an output variable")?;
        self.expect("is")?;
        let mut hedges = Vec::new();
        let mut refused = None;
        while let Some(t) = self.peek() {
            let next = self.tokens.get(self.pos + 1).map(|n| n.text);
            let Some((_, hedge)) = HEDGES.iter().find(|(w, _)| *w == t.text) else {
                break;
            };
            if matches!(next, None | Some("and" | "with")) {
                break;
            }
            match hedge {
                Some(Hedge::Not) | None => {
                    refused.get_or_insert(t);
                }
                Some(h) => hedges.push(*h),
            }
            self.pos += 1;
        }
        let term = self.name("a term")?;
        let span = variable.span.join(term.span);
        if let Some(t) = refused {
            self.errors.push(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    format!("the hedge `{}` on a conclusion cannot be expressed", t.text),
                    t.span,
                )
                .with_primary("hedged conclusion")
                .with_help("`.fz` conclusions take `very`, `somewhat` and `extremely` (on the activation, as fuzzylite applies them)"),
            );
            return None;
        }
        let scope = self.scope;
        let Some(index) = scope
            .outputs
            .iter()
            .position(|o| o.variable.name == fz_name(variable.text))
        else {
            let d = if scope
                .inputs
                .iter()
                .any(|v| v.name == fz_name(variable.text))
            {
                Diagnostic::new(
                    Code::WrongRole,
                    format!("`{}` is an input, not an output", variable.text),
                    variable.span,
                )
                .with_primary("an input here")
                .with_help("conclusions after `then` set outputs")
            } else {
                self.unknown_variable(variable)
            };
            self.errors.push(d);
            return None;
        };
        let term = self.term(&scope.outputs[index].variable, term)?;
        Some((OutputId(index as u32), term, hedges, span))
    }
}

/// One operand stays itself; several become one node spanning them all.
fn fold(items: Vec<Option<Expr>>, node: fn(Vec<Expr>, Span) -> Expr) -> Option<Expr> {
    let mut items: Vec<Expr> = items.into_iter().collect::<Option<_>>()?;
    if items.len() == 1 {
        return items.pop();
    }
    let span = items[0].span().join(items[items.len() - 1].span());
    Some(node(items, span))
}

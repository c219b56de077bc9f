//! FCL syntax tree to the `.fz` syntax tree: every FCL name mapped to its `.fz` meaning, or an
//! error naming what has no equivalent. The result goes through the same [`crate::lower`] and
//! [`crate::check`] as a `.fz` file, so a bad value gets the same diagnostic either way.
//! Terms are mapped in [`super::shapes`], operators in [`super::operators`].

use super::parser::{FunctionBlock, RangeDecl, Value, VarBlock};
use super::ReadOptions;
use crate::ast::{self, Name, Number};
use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// Builds one `.fz` controller per function block, with the errors found on the way.
pub(crate) fn build(blocks: &[FunctionBlock], fallback_name: &str, options: &ReadOptions) -> Built {
    let mut errors = Vec::new();
    let mut failed = Vec::new();
    let mut notes = Vec::new();
    let controllers = blocks
        .iter()
        .map(|fb| {
            Builder {
                errors: &mut errors,
                options,
                failed: &mut failed,
                notes: &mut notes,
            }
            .controller(fb, fallback_name)
        })
        .collect();
    (ast::File { controllers }, errors, failed, notes)
}

/// The syntax tree, its errors, the terms that could not be read, and the notes.
pub(crate) type Built = (
    ast::File,
    Vec<Diagnostic>,
    Vec<Failed>,
    Vec<crate::formats::Note>,
);

/// A variable, and one of its terms (`None`: all of them), already reported as unreadable.
pub(crate) type Failed = (String, Option<String>);

pub(super) struct Builder<'e> {
    pub(super) errors: &'e mut Vec<Diagnostic>,
    pub(super) options: &'e ReadOptions,
    /// Terms (or, with `None`, all terms of variables) already reported as unreadable, whose
    /// uses in rules must not be reported again.
    pub(super) failed: &'e mut Vec<Failed>,
    /// Where a construct is read with one tool's meaning, said once each.
    pub(super) notes: &'e mut Vec<crate::formats::Note>,
}

/// One variable as gathered from its declaration and its (DE)FUZZIFY block.
struct Var<'a> {
    name: Name,
    output: bool,
    doc: Vec<String>,
    unit: Option<String>,
    decl_range: Option<RangeDecl>,
    block: Option<&'a VarBlock>,
}

/// An `ACCU` written in a DEFUZZIFY block.
pub(super) struct Accu {
    /// The operator's name, upper case.
    pub value: String,
    /// Where it is written.
    pub span: Span,
    /// Whether the block's METHOD is a weighted one (COGS, COGSS).
    pub weighted: bool,
}

pub(super) fn name(text: &str, span: Span) -> Name {
    Name {
        text: text.to_string(),
        span,
    }
}

/// A variable without terms on [0, 1], standing in for one whose block is missing.
fn placeholder(v: &Var<'_>) -> ast::Variable {
    let span = v.name.span;
    ast::Variable {
        doc: Vec::new(),
        kind: if v.output {
            ast::VarKind::Output
        } else {
            ast::VarKind::Input
        },
        name: v.name.clone(),
        lo: Number::plain(0.0, span),
        hi: Number::plain(1.0, span),
        range_span: span,
        unit: None,
        terms: Vec::new(),
        settings: Vec::new(),
        span,
    }
}

/// The inputs a condition names with fuzzylite's `any` hedge (`x IS any`, no term).
fn any_propositions<'e>(e: &'e ast::Expr, out: &mut Vec<&'e Name>) {
    match e {
        ast::Expr::Is { variable, term, .. } if term.text.eq_ignore_ascii_case("any") => {
            out.push(variable)
        }
        ast::Expr::Is { .. } => {}
        ast::Expr::And(items, _) | ast::Expr::Or(items, _) => {
            items.iter().for_each(|i| any_propositions(i, out))
        }
        ast::Expr::Not(inner, _) => any_propositions(inner, out),
    }
}

pub(super) fn unsupported(what: String, span: Span, label: &str, help: &str) -> Diagnostic {
    Diagnostic::new(Code::ImportUnsupported, what, span)
        .with_primary(label)
        .with_help(help)
}

impl Builder<'_> {
    /// fuzzylite's `x IS any` (1 whatever `x` is) names a term `any` added to `x`, 1 over its
    /// range, where `x` has no term of that name; with a note (NaN has no membership in it).
    fn any_terms(&mut self, items: &mut [ast::Item]) {
        let mut named: Vec<Name> = Vec::new();
        for item in items.iter() {
            if let ast::Item::Rule(r) = item {
                let mut found = Vec::new();
                any_propositions(&r.antecedent, &mut found);
                named.extend(found.into_iter().cloned());
            }
        }
        for name_at in named {
            let Some(v) = items.iter_mut().find_map(|i| match i {
                ast::Item::Variable(v)
                    if v.kind == ast::VarKind::Input && v.name.text == name_at.text =>
                {
                    Some(v)
                }
                _ => None,
            }) else {
                continue;
            };
            if v.terms
                .iter()
                .any(|t| t.name.text.eq_ignore_ascii_case("any"))
            {
                continue;
            }
            let span = name_at.span;
            let (lo, hi) = (v.lo.value, v.hi.value);
            v.terms.push(ast::Term {
                doc: vec!["fuzzylite's `any` hedge: 1 over the whole range.".into()],
                name: name("any", span),
                shape: name("rectangle", span),
                args: vec![
                    super::shapes::number_arg(Number::plain(lo, span)),
                    super::shapes::number_arg(Number::plain(hi, span)),
                ],
                call_span: span,
            });
            self.notes.push(crate::formats::Note {
                span,
                message: format!(
                    "`{0} IS any` (fuzzylite's `any` hedge) reads as a term `any = rectangle({1}, {2})` added to `{0}`: 1 for every number, 0 where `{0}` is NaN (fuzzylite: 1)",
                    v.name.text,
                    crate::display::number(lo),
                    crate::display::number(hi)
                ),
                format: "fcl",
            });
        }
    }

    fn controller(&mut self, fb: &FunctionBlock, fallback_name: &str) -> ast::Controller {
        for option in &fb.options {
            self.errors.push(unsupported(
                "OPTION blocks are not supported".into(),
                *option,
                "manufacturer-specific block",
                "an OPTION block holds settings of one vendor's tool; remove it or express them in FCL",
            ));
        }
        let vars = self.variables(fb);
        let input_names: Vec<String> = vars
            .iter()
            .filter(|v| !v.output)
            .map(|v| v.name.text.clone())
            .collect();
        let mut items = Vec::new();
        let mut accus: Vec<Accu> = Vec::new();
        // An ACCU in a rule block is every output's; without one, each output has its own.
        let shared_accu = fb.rule_blocks.iter().any(|rb| {
            rb.settings
                .iter()
                .any(|s| s.key.text.eq_ignore_ascii_case("ACCU"))
        });
        for v in &vars {
            let variable = self.variable(v, &input_names, &mut accus, shared_accu);
            items.push(ast::Item::Variable(variable));
        }
        self.operators(fb, accus, &mut items);
        for rb in &fb.rule_blocks {
            items.extend(rb.rules.iter().cloned().map(ast::Item::Rule));
        }
        self.any_terms(&mut items);
        let name = match &fb.name {
            Some(n) => n.clone(),
            None => name(fallback_name, fb.keyword),
        };
        ast::Controller {
            doc: fb.doc.clone(),
            name,
            items,
            span: fb.span,
        }
    }

    /// Declarations and blocks matched by name, in declaration order; a block without a
    /// declaration declares its variable (as jFuzzyLogic does).
    fn variables<'a>(&mut self, fb: &'a FunctionBlock) -> Vec<Var<'a>> {
        let mut vars: Vec<Var<'a>> = Vec::new();
        for d in &fb.vars {
            if !d.ty.text.eq_ignore_ascii_case("REAL") {
                self.errors.push(unsupported(
                    format!("variable `{}` has type `{}`", d.name.text, d.ty.text),
                    d.ty.span,
                    "not REAL",
                    "fuzzy variables are `REAL`",
                ));
            }
            vars.push(Var {
                name: d.name.clone(),
                output: d.output,
                doc: d.doc.clone(),
                unit: d.unit.clone(),
                decl_range: d.range.clone(),
                block: None,
            });
        }
        for b in &fb.blocks {
            let kind = if b.output { "DEFUZZIFY" } else { "FUZZIFY" };
            match vars.iter_mut().find(|v| v.name.text == b.name.text) {
                Some(v) if v.output != b.output => self.errors.push(
                    Diagnostic::new(
                        Code::WrongRole,
                        format!(
                            "`{}` is declared as an {} but has a {kind} block",
                            b.name.text,
                            if v.output { "output" } else { "input" }
                        ),
                        b.name.span,
                    )
                    .with_primary(format!("{kind} block"))
                    .with_label(v.name.span, "declared here")
                    .with_help("inputs are fuzzified (FUZZIFY), outputs defuzzified (DEFUZZIFY)"),
                ),
                Some(v) if v.block.is_some() => self.errors.push(
                    Diagnostic::new(
                        Code::DuplicateVariable,
                        format!("second {kind} block for `{}`", b.name.text),
                        b.name.span,
                    )
                    .with_primary("second block")
                    .with_label(v.block.map_or(v.name.span, |f| f.name.span), "first block")
                    .with_help("merge the two blocks"),
                ),
                Some(v) => {
                    v.doc.extend(b.doc.iter().cloned());
                    v.block = Some(b);
                }
                None => vars.push(Var {
                    name: b.name.clone(),
                    output: b.output,
                    doc: b.doc.clone(),
                    unit: None,
                    decl_range: None,
                    block: Some(b),
                }),
            }
        }
        vars
    }

    fn variable(
        &mut self,
        v: &Var<'_>,
        inputs: &[String],
        accus: &mut Vec<Accu>,
        shared_accu: bool,
    ) -> ast::Variable {
        let Some(block) = v.block else {
            let kind = if v.output { "DEFUZZIFY" } else { "FUZZIFY" };
            self.errors.push(
                Diagnostic::new(
                    Code::ImportMissing,
                    format!("`{}` has no {kind} block", v.name.text),
                    v.name.span,
                )
                .with_primary("declared without terms")
                .with_help(format!("add `{kind} {} TERM ... END_{kind}`", v.name.text)),
            );
            self.failed.push((v.name.text.clone(), None));
            return placeholder(v);
        };
        let mut terms = Vec::new();
        let mut universe: Option<(f64, f64)> = None;
        for t in &block.terms {
            if let Some((term, extent)) = self.term(t, inputs) {
                if let Some((lo, hi)) = extent {
                    universe = Some(universe.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
                }
                terms.push(term);
            } else {
                self.failed
                    .push((v.name.text.clone(), Some(t.name.text.clone())));
            }
        }
        let mut settings = Vec::new();
        let mut default_seen = false;
        let mut default: Option<(DefaultValue, Span)> = None;
        let mut lock_previous = false;
        let mut lock_range = false;
        let mut accu: Option<(String, Span)> = None;
        for s in &block.settings {
            let key = s.key.text.to_ascii_uppercase();
            let first = s.values.first();
            let word = |v: Option<&Value>| match v {
                Some(Value::Word(n)) => Some(n.text.to_ascii_uppercase()),
                _ => None,
            };
            match (key.as_str(), v.output) {
                ("METHOD", true) => {
                    if let Some(setting) = self.method(s) {
                        settings.push(setting);
                    }
                }
                ("ACCU", true) => {
                    if let Some(Value::Word(n)) = first {
                        accu = Some((n.text.to_ascii_uppercase(), n.span));
                    }
                }
                ("DEFAULT", true) => {
                    default_seen = true;
                    default = self.default(s).map(|d| (d, s.span));
                }
                ("ENABLED", _) if word(first).as_deref() == Some("TRUE") => {}
                // fuzzylite's `LOCK : PREVIOUS | RANGE`: PREVIOUS holds the last output.
                ("LOCK", output)
                    if s.values.iter().all(|x| {
                        matches!(x, Value::Word(n) if n.text.eq_ignore_ascii_case("RANGE")
                            || (output && n.text.eq_ignore_ascii_case("PREVIOUS")))
                    }) =>
                {
                    lock_previous |= s.values.iter().any(
                        |x| matches!(x, Value::Word(n) if n.text.eq_ignore_ascii_case("PREVIOUS")),
                    );
                    lock_range |= s.values.iter().any(
                        |x| matches!(x, Value::Word(n) if n.text.eq_ignore_ascii_case("RANGE")),
                    );
                }
                _ => self.errors.push(unsupported(
                    format!("`{}` is not supported here", s.key.text),
                    s.span,
                    "unsupported setting",
                    match key.as_str() {
                        "LOCK" => "`LOCK` takes `RANGE` (the engine keeps values in range) and, on an output, `PREVIOUS`",
                        "ENABLED" => "a disabled variable has no equivalent; remove it",
                        _ if v.output => "a DEFUZZIFY block takes `TERM`, `RANGE`, `METHOD`, `DEFAULT`, `ACCU`",
                        _ => "a FUZZIFY block takes `TERM` and `RANGE`",
                    },
                )),
            }
        }
        if v.output {
            // The output's own ACCU is its aggregation (lowering drops it where it is the
            // controller's). A COGS output without one, and no ACCU in a rule block, sums its
            // activations, as fuzzylite and jFuzzyLogic both do, whatever the other outputs
            // accumulate with.
            let weighted = weighted_output(&settings);
            let own = match (&accu, weighted) {
                (Some((value, span)), _) => Some((value.clone(), *span)),
                (None, true) if !shared_accu => Some(("SUM".to_string(), block.name.span)),
                (None, _) => None,
            };
            // A weighted output's value may leave its range: fuzzylite keeps it in only with
            // `LOCK : RANGE`, and jFuzzyLogic's COGS is the weighted average as it is.
            if weighted && !lock_range {
                settings.push(ast::Setting {
                    key: name("clamp", block.name.span),
                    value: ast::SettingValue::Name(name("false", block.name.span)),
                    span: block.name.span,
                });
            }
            if let Some((value, span)) = own {
                if let Some(aggregation) = self.accu_name(&name(&value, span)) {
                    settings.push(ast::Setting {
                        key: name("aggregation", span),
                        value: ast::SettingValue::Name(name(aggregation, span)),
                        span,
                    });
                }
            }
            if let Some((value, span)) = accu {
                accus.push(Accu {
                    value,
                    span,
                    weighted,
                });
            }
        }
        if v.output && !default_seen {
            self.errors.push(
                Diagnostic::new(
                    Code::ImportMissing,
                    format!("output `{}` has no DEFAULT", v.name.text),
                    block.name.span,
                )
                .with_primary("no `DEFAULT := ...;` in this block")
                .with_help(
                    "IEC 61131-7 requires the value taken when no rule fires: write `DEFAULT := 0;`, \
                     or `DEFAULT := NC;` to keep the previous output there as jFuzzyLogic does",
                ),
            );
        }
        // A range that cannot be known is reported; [0, 1] stands in so that the rest is checked.
        let all_read = terms.len() == block.terms.len();
        // A weighted output that is not clamped never reads its range (jFuzzyLogic's FUNCTION
        // terms have no extent to take one from).
        let unread = v.output && weighted_output(&settings) && !lock_range;
        let range = self
            .range(v, block, universe, all_read, unread)
            .unwrap_or_else(|| {
                let span = block.name.span;
                RangeDecl {
                    lo: Number::plain(0.0, span),
                    hi: Number::plain(1.0, span),
                    span,
                }
            });
        if let Some((d, span)) = default {
            // `DEFAULT := NC` alone starts from the default `.fz` gives an output: 0 where the
            // range allows.
            let value = d
                .value
                .unwrap_or_else(|| 0.0_f64.max(range.lo.value).min(range.hi.value));
            let number = ast::SettingValue::Number(Number::plain(value, d.span));
            settings.push(ast::Setting {
                key: name("default", span),
                value: match d.hold || lock_previous {
                    true => ast::SettingValue::Hold {
                        initial: Box::new(number),
                        span: d.span,
                    },
                    false => number,
                },
                span,
            });
        }
        ast::Variable {
            doc: v.doc.clone(),
            kind: if v.output {
                ast::VarKind::Output
            } else {
                ast::VarKind::Input
            },
            name: v.name.clone(),
            lo: range.lo,
            hi: range.hi,
            range_span: range.span,
            unit: v.unit.as_ref().map(|u| name(u, v.name.span)),
            terms,
            settings,
            span: block.keyword.join(block.name.span),
        }
    }

    /// The written range (declaration or block; they must agree), else the terms' extent.
    fn range(
        &mut self,
        v: &Var<'_>,
        block: &VarBlock,
        universe: Option<(f64, f64)>,
        all_read: bool,
        unread: bool,
    ) -> Option<RangeDecl> {
        let mut written: Vec<RangeDecl> = v.decl_range.iter().cloned().collect();
        written.extend(block.ranges.iter().cloned());
        if let Some(first) = written.first() {
            for other in &written[1..] {
                if other.lo.value != first.lo.value || other.hi.value != first.hi.value {
                    self.errors.push(
                        Diagnostic::new(
                            Code::ImportConflict,
                            format!("`{}` has two different ranges", v.name.text),
                            other.span,
                        )
                        .with_primary("second range")
                        .with_label(first.span, "first range")
                        .with_help("keep one RANGE"),
                    );
                }
            }
            return Some(first.clone());
        }
        // jFuzzyLogic's universe: the union of the terms' extents (see `extent`).
        match universe {
            Some((lo, hi)) if lo < hi => {
                let span = block.name.span;
                Some(RangeDecl {
                    lo: Number::plain(lo, span),
                    hi: Number::plain(hi, span),
                    span,
                })
            }
            // Terms that could not be read were reported; their extent is unknown.
            _ if !all_read => None,
            // Its constant terms' extent (or 0) widened by 1 each way, as for FLL's `range: 0 0`.
            _ if unread => {
                let (lo, hi) = universe.map_or((-1.0, 1.0), |(lo, hi)| (lo - 1.0, hi + 1.0));
                let span = block.name.span;
                self.notes.push(crate::formats::Note {
                    span,
                    message: format!(
                        "`{}` has no RANGE and its terms span no interval: read as [{}, {}], which its value never reads (a weighted output without `LOCK : RANGE` is not clamped)",
                        v.name.text,
                        crate::display::number(lo),
                        crate::display::number(hi)
                    ),
                    format: "fcl",
                });
                Some(RangeDecl {
                    lo: Number::plain(lo, span),
                    hi: Number::plain(hi, span),
                    span,
                })
            }
            _ => {
                self.errors.push(
                    Diagnostic::new(
                        Code::ImportMissing,
                        format!(
                            "`{}` has no RANGE and its terms span no interval",
                            v.name.text
                        ),
                        block.name.span,
                    )
                    .with_primary("range unknown")
                    .with_help("write `RANGE := (lo .. hi);` in this block"),
                );
                None
            }
        }
    }

    fn method(&mut self, s: &super::parser::Setting) -> Option<ast::Setting> {
        let Some(Value::Word(n)) = s.values.first() else {
            self.errors.push(unsupported(
                "METHOD takes a name".into(),
                s.span,
                "not a method",
                "write `METHOD : COG;`",
            ));
            return None;
        };
        let value = match n.text.to_ascii_uppercase().as_str() {
            "COG" => "centroid",
            "COA" | "BIS" => "bisector",
            "LM" | "SOM" => "som",
            "RM" | "LOM" => "lom",
            "MM" | "MOM" => "mom",
            // jFuzzyLogic's COGF: the same sum over its FUNCTION terms' values (singletons).
            "COGS" | "COGF" => "weighted_average",
            "COGSS" => "weighted_sum",
            _ => {
                self.errors.push(unsupported(
                    format!("defuzzification method `{}` is not supported", n.text),
                    n.span,
                    "unsupported method",
                    "the methods are COG, COA, LM, RM, MM, COGS, COGSS and COGF",
                ));
                return None;
            }
        };
        Some(ast::Setting {
            key: name("defuzzify", s.key.span),
            value: ast::SettingValue::Name(name(value, n.span)),
            span: s.span,
        })
    }

    /// `DEFAULT := v`, `DEFAULT := NC` (IEC 61131-7: no change) or fuzzylite's `DEFAULT := v | NC`.
    fn default(&mut self, s: &super::parser::Setting) -> Option<DefaultValue> {
        let is_nc = |v: &Value| matches!(v, Value::Word(n) if n.text.eq_ignore_ascii_case("NC"));
        let (value, hold) = match s.values.as_slice() {
            [Value::Number(n)] => (Some(n), false),
            [Value::Number(n), nc] if is_nc(nc) => (Some(n), true),
            [nc] if is_nc(nc) => (None, true),
            _ => {
                self.errors.push(unsupported(
                    "DEFAULT takes a number, `NC`, or a number and `NC`".into(),
                    s.span,
                    "not a default",
                    "write `DEFAULT := 0;`, or `DEFAULT := NC;` to keep the last output where no rule fires",
                ));
                return None;
            }
        };
        let value = value.map(|n| {
            if n.value.is_nan() {
                // `default = nan`, as fuzzylite means it, unless the caller asks for a number.
                self.options.nan_default.unwrap_or(f64::NAN)
            } else {
                n.value
            }
        });
        let span = match s.values.first() {
            Some(v) => v.span(),
            None => s.span,
        };
        Some(DefaultValue { value, hold, span })
    }
}

/// A DEFUZZIFY block's `DEFAULT`.
struct DefaultValue {
    /// The number, if one is written (`NC` alone has none).
    value: Option<f64>,
    /// Whether `NC` is written: the output keeps its last value where no rule fires.
    hold: bool,
    /// Where the value is written.
    span: Span,
}

/// Whether an output's settings make it weighted (`weighted_average` or `weighted_sum`).
fn weighted_output(settings: &[ast::Setting]) -> bool {
    settings.iter().any(|s| {
        s.key.text == "defuzzify"
            && matches!(&s.value, ast::SettingValue::Name(n)
                if n.text == "weighted_average" || n.text == "weighted_sum")
    })
}

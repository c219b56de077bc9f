//! FLL lines to one controller of the IR, with every error and every note on meaning.

use std::collections::BTreeMap;

use super::lex::{lines, Line, Tok};
use super::{names, number, terms, Import, Note};
use crate::diag::{did_you_mean, Code, Diagnostic};
use crate::ir::*;
use crate::span::{SourceFile, Span};

/// An output read, its aggregation (if one that maps was named) and where `aggregation: none`
/// was written (or the section, when no aggregation was).
pub(super) type ReadOutput = (Output, Option<(Aggregation, Span)>, Option<Span>);

/// A section of the file before its entries are interpreted.
pub(super) struct Section<'a> {
    pub kind: Tok<'a>,
    pub name: Tok<'a>,
    pub doc: Vec<String>,
    pub unit: Option<String>,
    /// `key: value` entries other than terms and rules, in order.
    pub entries: Vec<(Tok<'a>, Tok<'a>)>,
    /// `term:` or `rule:` values with the comments above them.
    pub items: Vec<(Vec<String>, Tok<'a>)>,
}

/// Reads one FLL engine.
pub(super) fn read(file: &SourceFile) -> Result<Import, Vec<Diagnostic>> {
    let (lines, mut errors) = lines(&file.text);
    let mut engine_name: Option<Tok<'_>> = None;
    let mut doc = Vec::new();
    let mut sections: Vec<Section<'_>> = Vec::new();
    let mut pending: Vec<String> = Vec::new();
    for line in &lines {
        let (key, value) = match line {
            Line::Comment(c) => {
                let unit = c.text.strip_prefix("unit:").map(str::trim);
                match (unit, sections.last_mut()) {
                    (Some(u), Some(s))
                        if s.entries.is_empty() && s.items.is_empty() && valid_unit(u) =>
                    {
                        s.unit = Some(u.to_string())
                    }
                    _ => pending.push(c.text.to_string()),
                }
                continue;
            }
            Line::Entry { key, value, .. } => (*key, *value),
        };
        match key.text {
            "Engine" => {
                doc.append(&mut pending);
                engine_name = Some(value);
            }
            "InputVariable" | "OutputVariable" | "RuleBlock" => sections.push(Section {
                kind: key,
                name: value,
                doc: std::mem::take(&mut pending),
                unit: None,
                entries: Vec::new(),
                items: Vec::new(),
            }),
            "description" if sections.is_empty() => doc.push(value.text.to_string()),
            _ => match sections.last_mut() {
                Some(s) if matches!(key.text, "term" | "rule") => {
                    s.items.push((std::mem::take(&mut pending), value))
                }
                Some(s) if key.text == "description" => s.doc.push(value.text.to_string()),
                Some(s) => {
                    pending.clear();
                    s.entries.push((key, value));
                }
                None => errors.push(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        format!("`{}` outside a section", key.text),
                        key.span,
                    )
                    .with_primary("before any variable or rule block")
                    .with_help("entries follow `InputVariable: NAME`, `OutputVariable: NAME` or `RuleBlock: NAME`"),
                ),
            },
        }
    }
    let declared = |kind: &str| -> Vec<String> {
        sections
            .iter()
            .filter(|s| s.kind.text == kind)
            .map(|s| crate::formats::fz_name(s.name.text))
            .collect()
    };
    let mut b = Builder {
        errors,
        notes: Vec::new(),
        seen: BTreeMap::new(),
        names: (declared("InputVariable"), declared("OutputVariable")),
        failed_terms: Vec::new(),
    };
    let name = match engine_name {
        Some(n) if !n.text.is_empty() => b.name(n).unwrap_or_default(),
        _ => stem_name(&file.name),
    };
    let name_span = engine_name.map_or(Span::default(), |n| n.span);
    let mut inputs: Vec<Variable> = sections
        .iter()
        .filter(|s| s.kind.text == "InputVariable")
        .map(|s| b.input(s))
        .collect();
    b.any_terms(&sections, &mut inputs);
    let mut outputs: Vec<ReadOutput> = sections
        .iter()
        .filter(|s| s.kind.text == "OutputVariable")
        .map(|s| b.output(s, inputs.len()))
        .collect();
    let blocks: Vec<&Section<'_>> = sections
        .iter()
        .filter(|s| s.kind.text == "RuleBlock")
        .collect();
    let plain: Vec<Output> = outputs.iter().map(|o| o.0.clone()).collect();
    let (operators, rules) = b.rules(&blocks, &inputs, &plain);
    let aggregation = b.aggregation(&mut outputs, &rules);
    for (o, _, _) in &mut outputs {
        if o.defuzzifier.is_weighted() {
            o.resolution = None;
        }
    }
    let controller = Controller {
        name,
        name_span,
        doc,
        inputs,
        outputs: outputs.into_iter().map(|o| o.0).collect(),
        operators: Operators {
            aggregation,
            ..operators
        },
        rules,
        tunables: Vec::new(),
        span: Span::new(0, file.text.len()),
    };
    let mut errors = b.errors;
    if controller.inputs.is_empty() || controller.outputs.is_empty() {
        errors.push(
            Diagnostic::new(
                Code::MissingVariables,
                format!(
                    "engine `{}` has no {} variable",
                    controller.name,
                    if controller.inputs.is_empty() {
                        "input"
                    } else {
                        "output"
                    }
                ),
                name_span,
            )
            .with_primary("in this engine")
            .with_help("declare one with `InputVariable: NAME` or `OutputVariable: NAME`"),
        );
    }
    if errors.is_empty() {
        errors.extend(crate::check::check(std::slice::from_ref(&controller)));
    }
    if errors.is_empty() {
        let mut notes = b.notes;
        notes.sort_by_key(|n| n.span.start);
        Ok(Import {
            controllers: vec![controller],
            notes,
        })
    } else {
        Err(crate::formats::merge_repeats(errors))
    }
}

/// A term name a variable defines more than once (pyfuzzylite 8's `juggler`, nine `out1mf`):
/// the rules name the last such term, as pyfuzzylite 8 binds them (its `.fld` follows the
/// last; fuzzylite 6's `Variable::getTerm` takes the first). Each earlier one is renamed
/// `NAME_2`, `NAME_3`, ... (unique in the variable), which no rule names, with a note.
fn rename_repeated_terms(terms: &mut [Term], variable: &str, notes: &mut Vec<Note>) {
    let written: Vec<String> = terms.iter().map(|t| t.name.clone()).collect();
    let mut taken = written.clone();
    for i in 0..terms.len() {
        let name = &written[i];
        let Some(last) = written.iter().rposition(|n| n == name) else {
            continue;
        };
        if last == i {
            continue;
        }
        let mut k = 2;
        let mut mapped = format!("{name}_{k}");
        while taken.contains(&mapped) {
            k += 1;
            mapped = format!("{name}_{k}");
        }
        notes.push(Note {
            span: terms[i].name_span,
            message: format!(
                "term `{name}` of `{variable}` is defined again below: rules name the last one, as pyfuzzylite 8 does (fuzzylite 6 takes the first); this one is read as `{mapped}`, which no rule names"
            ),
            format: "fll",
        });
        taken.push(mapped.clone());
        terms[i].name = mapped;
    }
}

/// A controller name from the file name, for engines without one (`Engine:` left empty).
pub(crate) fn stem_name(path: &str) -> String {
    let stem = std::path::Path::new(path)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("engine");
    let mut name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') || names::is_keyword(&name)
    {
        name.insert(0, '_');
    }
    name
}

/// Whether `u` is a unit the `.fz` grammar takes (its `unit` rule), so that it can be written.
pub(crate) fn valid_unit(u: &str) -> bool {
    let mut chars = u.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || "%°µ".contains(c))
        && chars.all(|c| c.is_ascii_alphanumeric() || "/^*%_.°µ-".contains(c))
}

pub(super) struct Builder {
    pub errors: Vec<Diagnostic>,
    pub notes: Vec<Note>,
    /// Variable names seen, for duplicates.
    pub seen: BTreeMap<String, Span>,
    /// Every input's and every output's name (as `.fz` names), in order: what a `Function`
    /// term's formula may name.
    pub names: (Vec<String>, Vec<String>),
    /// Terms (variable, term) that could not be read: rules naming them get no second error.
    pub failed_terms: Vec<(String, String)>,
}

pub(super) const TNORMS: &[(&str, TNorm)] = &[
    ("Minimum", TNorm::Min),
    ("AlgebraicProduct", TNorm::Prod),
    ("BoundedDifference", TNorm::Lukasiewicz),
    ("DrasticProduct", TNorm::Drastic),
    ("EinsteinProduct", TNorm::Einstein),
    ("HamacherProduct", TNorm::Hamacher),
    ("NilpotentMinimum", TNorm::Nilpotent),
];
pub(super) const SNORMS: &[(&str, SNorm)] = &[
    ("Maximum", SNorm::Max),
    ("AlgebraicSum", SNorm::ProbSum),
    ("BoundedSum", SNorm::BoundedSum),
    ("DrasticSum", SNorm::DrasticSum),
    ("EinsteinSum", SNorm::EinsteinSum),
    ("HamacherSum", SNorm::HamacherSum),
    ("NilpotentMaximum", SNorm::NilpotentMax),
];
/// fuzzylite norms with no `.fz` counterpart in that role.
const OTHER_NORMS: &[&str] = &[
    "NormalizedSum",
    "UnboundedSum",
    "FunctionTNorm",
    "FunctionSNorm",
];
pub(super) const IMPLICATIONS: &[(&str, Implication)] = &[
    ("Minimum", Implication::Min),
    ("AlgebraicProduct", Implication::Prod),
    ("BoundedDifference", Implication::Lukasiewicz),
    ("DrasticProduct", Implication::Drastic),
    ("EinsteinProduct", Implication::Einstein),
    ("HamacherProduct", Implication::Hamacher),
    ("NilpotentMinimum", Implication::Nilpotent),
];
pub(super) const AGGREGATIONS: &[(&str, Aggregation)] = &[
    ("Maximum", Aggregation::Max),
    ("UnboundedSum", Aggregation::Sum),
    ("AlgebraicSum", Aggregation::ProbSum),
    ("BoundedSum", Aggregation::BoundedSum),
    ("DrasticSum", Aggregation::DrasticSum),
    ("EinsteinSum", Aggregation::EinsteinSum),
    ("HamacherSum", Aggregation::HamacherSum),
    ("NilpotentMaximum", Aggregation::NilpotentMax),
];
pub(super) const DEFUZZIFIERS: &[(&str, Defuzzifier)] = &[
    ("Centroid", Defuzzifier::Centroid),
    ("Bisector", Defuzzifier::Bisector),
    ("MeanOfMaximum", Defuzzifier::MeanOfMaximum),
    ("SmallestOfMaximum", Defuzzifier::SmallestOfMaximum),
    ("LargestOfMaximum", Defuzzifier::LargestOfMaximum),
    ("WeightedAverage", Defuzzifier::WeightedAverage),
    ("WeightedSum", Defuzzifier::WeightedSum),
];
/// The resolution of an integral defuzzifier that states none: pyfuzzylite 8's (and fuzzylite
/// 7's) default, 1000, which their writers leave out. fuzzylite 6 reads 100 there, but its
/// writer always states the number, so a file without one comes from a newer fuzzylite.
pub(super) const DEFAULT_RESOLUTION: u32 = 1000;

impl Builder {
    pub(super) fn error(&mut self, d: Diagnostic) {
        self.errors.push(d);
    }

    pub(super) fn unsupported(&mut self, what: String, span: Span, help: &str) {
        self.error(
            Diagnostic::new(
                Code::ImportUnsupported,
                format!("{what} cannot be expressed"),
                span,
            )
            .with_primary("not expressible in .fz")
            .with_help(help.to_string()),
        );
    }

    pub(super) fn note(&mut self, span: Span, message: String) {
        self.notes.push(Note {
            span,
            message,
            format: "fll",
        });
    }

    /// A variable, term or engine name as `.fz` writes it: mapped by
    /// [`crate::formats::fz_name`] when it is not one, with a note.
    fn name(&mut self, n: Tok<'_>) -> Option<String> {
        if names::is_name(n.text) {
            return Some(n.text.to_string());
        }
        let mapped = crate::formats::fz_name(n.text);
        let why = if names::is_keyword(n.text) {
            "is a keyword of .fz"
        } else {
            "is not a .fz name"
        };
        self.note(
            n.span,
            format!("the name `{}` {why}: read as `{mapped}`", n.text),
        );
        Some(mapped)
    }

    pub(super) fn flag(&mut self, value: Tok<'_>) -> Option<bool> {
        match value.text {
            "true" => Some(true),
            "false" => Some(false),
            _ => {
                self.error(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        format!("`{}` is not `true` or `false`", value.text),
                        value.span,
                    )
                    .with_primary("expected a boolean"),
                );
                None
            }
        }
    }

    /// Name, range, enabled, lock-range and terms: what inputs and outputs share.
    pub(super) fn variable(&mut self, s: &Section<'_>, inputs: usize) -> Variable {
        let name = self.name(s.name).unwrap_or_default();
        if let Some(first) = self.seen.get(&name) {
            let first = *first;
            self.error(
                Diagnostic::new(
                    Code::DuplicateVariable,
                    format!("variable `{name}` is declared twice"),
                    s.name.span,
                )
                .with_primary("second declaration")
                .with_label(first, "first declared here")
                .with_help("inputs and outputs share one namespace; rename one of them"),
            );
        } else if !name.is_empty() {
            self.seen.insert(name.clone(), s.name.span);
        }
        let mut range = None;
        // A range written but unreadable is reported as such, not again as missing.
        let mut range_written = false;
        let mut terms: Vec<Term> = Vec::new();
        for (doc, value) in &s.items {
            let words = value.words();
            let [term_name, class, params @ ..] = words.as_slice() else {
                self.error(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        "expected `term: NAME CLASS PARAMETERS`",
                        value.span,
                    )
                    .with_primary("incomplete term")
                    .with_help("write `term: low Triangle 0 0.5 1`"),
                );
                continue;
            };
            if s.kind.text == "RuleBlock" {
                continue;
            }
            let Some(term) = self.name(*term_name) else {
                continue;
            };
            let shape = match class.text {
                "Function" => self.function(*value, params),
                _ => terms::shape(*class, params, inputs, &mut self.errors),
            };
            let Some(shape) = shape else {
                self.failed_terms.push((name.clone(), term));
                continue;
            };
            terms.push(Term {
                name: term,
                name_span: term_name.span,
                doc: doc.clone(),
                shape,
                shape_span: class
                    .span
                    .join(params.last().map_or(class.span, |p| p.span)),
            });
        }
        rename_repeated_terms(&mut terms, &name, &mut self.notes);
        for (key, value) in &s.entries {
            let flag = || matches!(key.text, "enabled" | "lock-range" | "lock-valueInRange");
            let off = flag() && self.flag(*value) == Some(false);
            match key.text {
                "enabled" if off => {
                    self.unsupported(
                        format!("disabled variable `{name}`"),
                        value.span,
                        "fuzzylite leaves a disabled variable out of inference; delete it or enable it",
                    );
                }
                "range" => {
                    range_written = true;
                    range = self.range(*value);
                }
                // An output's `lock-range: false` is `clamp = false` (see `output`).
                "lock-range" | "lock-valueInRange" if off && s.kind.text == "InputVariable" => {
                    self.note(value.span, format!("input `{name}`: fuzzylite evaluates values outside the range as they are (lock-range: false); ours are clamped to the range first"));
                }
                _ => {}
            }
        }
        let range = range.unwrap_or_else(|| {
            if range_written {
                return Range {
                    lo: 0.0,
                    hi: 1.0,
                    span: s.name.span,
                };
            }
            self.error(
                Diagnostic::new(
                    Code::BadRange,
                    format!("variable `{name}` has no range"),
                    s.name.span,
                )
                .with_primary("no `range:` in this section")
                .with_help("add `range: LO HI`"),
            );
            Range {
                lo: 0.0,
                hi: 1.0,
                span: s.name.span,
            }
        });
        // A `Binary` term reaches to infinity on one side: to the range's end here (inputs are
        // clamped to the range and outputs sampled in it, so the two agree there).
        for t in &mut terms {
            if let Shape::Rectangle { start, end } = &mut t.shape {
                if *start == f64::NEG_INFINITY {
                    *start = range.lo;
                }
                if *end == f64::INFINITY {
                    *end = range.hi;
                }
            }
        }
        Variable {
            name,
            name_span: s.name.span,
            doc: s.doc.clone(),
            range,
            unit: s.unit.clone(),
            terms,
        }
    }

    /// fuzzylite's `x is any` (its `any` hedge, 1 whatever `x` is) names a term `any` that the
    /// reader adds to `x`, 1 over its whole range, where `x` has no term of that name; with a
    /// note, since a NaN input has no membership in it (fuzzylite's `any` is 1 there too).
    fn any_terms(&mut self, sections: &[Section<'_>], inputs: &mut [Variable]) {
        let rules = sections
            .iter()
            .filter(|s| s.kind.text == "RuleBlock")
            .flat_map(|s| &s.items);
        for (_, text) in rules {
            for variable in super::rule::any_propositions(*text) {
                let name = crate::formats::fz_name(variable.text);
                let Some(v) = inputs.iter_mut().find(|v| v.name == name) else {
                    continue;
                };
                if v.terms.iter().any(|t| t.name == "any") {
                    continue;
                }
                v.terms.push(Term {
                    name: "any".into(),
                    name_span: variable.span,
                    doc: vec!["fuzzylite's `any` hedge: 1 over the whole range.".into()],
                    shape: Shape::Rectangle {
                        start: v.range.lo,
                        end: v.range.hi,
                    },
                    shape_span: variable.span,
                });
                self.note(variable.span, format!(
                    "`{name} is any` (fuzzylite's `any` hedge) reads as a term `any = rectangle({}, {})` added to `{name}`: 1 for every number, 0 where `{name}` is NaN (fuzzylite: 1)",
                    crate::display::number(v.range.lo),
                    crate::display::number(v.range.hi)
                ));
            }
        }
    }

    /// A `Function` term: the rest of the line after its class is the formula, whose names
    /// are `x` and the engine's variables.
    fn function(&mut self, line: Tok<'_>, params: &[Tok<'_>]) -> Option<Shape> {
        use crate::formula::Operand;
        let (Some(first), Some(last)) = (params.first(), params.last()) else {
            self.error(
                Diagnostic::new(Code::ShapeArity, "`Function` needs a formula", line.span)
                    .with_primary("no formula")
                    .with_help("write `term: NAME Function sin(x) / x`"),
            );
            return None;
        };
        let from = first.span.start - line.span.start;
        let to = last.span.end - line.span.start;
        let parsed = match crate::formula::parse(&line.text[from..to], first.span.start) {
            Ok(f) => f,
            Err(e) => {
                self.error(
                    Diagnostic::new(Code::ShapeArgument, format!("bad formula: {}", e.message), e.span)
                        .with_primary("here")
                        .with_help("fuzzylite's formulas use numbers, names, `+ - * / % ^`, `~`, `!`, `and`, `or`, parentheses and functions such as `sin(x)`, `pow(a, b)`"),
                );
                return None;
            }
        };
        let (inputs, outputs) = &self.names;
        let mut unknown = None;
        let resolved = parsed.resolve(&mut |n: &crate::formula::Name| {
            let name = crate::formats::fz_name(&n.text);
            if n.text == "x" {
                Ok(Operand::X)
            } else if let Some(i) = inputs.iter().position(|v| *v == name) {
                Ok(Operand::Input(InputId(i as u32)))
            } else if let Some(k) = outputs.iter().position(|v| *v == name) {
                Ok(Operand::Output(OutputId(k as u32)))
            } else {
                unknown = Some(n.clone());
                Err(())
            }
        });
        match (resolved, unknown) {
            (Ok(f), _) => Some(Shape::Function(Box::new(f))),
            (Err(()), Some(n)) => {
                self.error(
                    Diagnostic::new(
                        Code::UnknownVariable,
                        format!("`{}` is not `x` or a variable of the engine", n.text),
                        n.span,
                    )
                    .with_primary("unknown name in the formula")
                    .with_help("a formula names `x` (a membership function's argument) and the engine's input and output variables"),
                );
                None
            }
            (Err(()), None) => None,
        }
    }

    fn range(&mut self, value: Tok<'_>) -> Option<Range> {
        let words = value.words();
        let [lo, hi] = words.as_slice() else {
            self.error(
                Diagnostic::new(Code::ImportSyntax, "expected `range: LO HI`", value.span)
                    .with_primary("two numbers here"),
            );
            return None;
        };
        match (number(lo.text), number(hi.text)) {
            (Some(l), Some(h)) => Some(Range {
                lo: l,
                hi: h,
                span: value.span,
            }),
            (l, _) => {
                let bad = if l.is_none() { *lo } else { *hi };
                self.error(terms::not_a_number(bad));
                None
            }
        }
    }

    fn input(&mut self, s: &Section<'_>) -> Variable {
        let v = self.variable(s, 0);
        for (key, _) in &s.entries {
            if !matches!(
                key.text,
                "enabled" | "range" | "lock-range" | "lock-valueInRange"
            ) {
                self.unknown_key(
                    *key,
                    "an input variable",
                    &["enabled", "range", "lock-range", "term"],
                );
            }
        }
        v
    }

    pub(super) fn unknown_key(&mut self, key: Tok<'_>, what: &str, known: &[&str]) {
        let d = Diagnostic::new(
            Code::ImportSyntax,
            format!("`{}` is not a key of {what}", key.text),
            key.span,
        )
        .with_primary("unknown key");
        let list = known
            .iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ");
        self.error(match did_you_mean(key.text, known.iter().copied()) {
            Some(close) => d.with_help(format!("did you mean `{close}`?")),
            None => d.with_help(format!("{what} takes {list}")),
        });
    }

    /// The value a name stands for in `table`; `other` are known names that do not map.
    pub(super) fn named<'n, T: Copy>(
        &mut self,
        tok: Tok<'_>,
        table: &[(&str, T)],
        role: &str,
        other: impl Iterator<Item = &'n str>,
    ) -> Option<T> {
        if let Some((_, v)) = table.iter().find(|(n, _)| *n == tok.text) {
            return Some(*v);
        }
        let mapped = table
            .iter()
            .map(|(n, _)| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let other: Vec<&str> = other.chain(OTHER_NORMS.iter().copied()).collect();
        if other.contains(&tok.text) {
            self.unsupported(
                format!("{role} `{}`", tok.text),
                tok.span,
                &format!("the {role}s that map to .fz are {mapped}"),
            );
            return None;
        }
        let d = Diagnostic::new(
            Code::UnknownSettingValue,
            format!("`{}` is not a fuzzylite {role}", tok.text),
            tok.span,
        )
        .with_primary("unknown name");
        self.error(
            match did_you_mean(tok.text, table.iter().map(|(n, _)| *n)) {
                Some(close) => d.with_help(format!("did you mean `{close}`?")),
                None => d.with_help(format!("the {role}s that map to .fz are {mapped}")),
            },
        );
        None
    }
}

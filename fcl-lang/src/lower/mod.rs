//! Syntax tree to IR: resolves every name to an id, builds shapes and settings, expands tables.
//!
//! Every error is collected; an item that cannot be resolved is left out of the IR so that the
//! value checks that follow still see the rest.

use std::collections::BTreeMap;

use crate::ast;
use crate::diag::{did_you_mean, Code, Diagnostic};
use crate::ir::*;
use crate::span::Span;

mod tunables;

/// Lowers a parsed file to controllers, with every naming and structure error found.
pub fn lower(file: &ast::File) -> (Vec<Controller>, Vec<Diagnostic>) {
    let mut errors = Vec::new();
    let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
    let mut controllers = Vec::new();
    for c in &file.controllers {
        if let Some(first) = seen.get(c.name.text.as_str()) {
            errors.push(
                Diagnostic::new(
                    Code::DuplicateController,
                    format!("controller `{}` is defined twice", c.name.text),
                    c.name.span,
                )
                .with_primary("second definition")
                .with_label(*first, "first defined here")
                .with_help("give each controller in a file its own name"),
            );
        } else {
            seen.insert(&c.name.text, c.name.span);
        }
        controllers.push(
            Lowerer {
                errors: &mut errors,
            }
            .controller(c),
        );
    }
    (controllers, errors)
}

struct Lowerer<'e> {
    errors: &'e mut Vec<Diagnostic>,
}

/// The names a setting accepts, with the value each stands for.
const TNORMS: &[(&str, TNorm)] = &[
    ("min", TNorm::Min),
    ("prod", TNorm::Prod),
    ("lukasiewicz", TNorm::Lukasiewicz),
    ("drastic", TNorm::Drastic),
    ("einstein", TNorm::Einstein),
    ("hamacher", TNorm::Hamacher),
    ("nilpotent", TNorm::Nilpotent),
];
const SNORMS: &[(&str, SNorm)] = &[
    ("max", SNorm::Max),
    ("probsum", SNorm::ProbSum),
    ("bounded_sum", SNorm::BoundedSum),
    ("drastic_sum", SNorm::DrasticSum),
    ("einstein_sum", SNorm::EinsteinSum),
    ("hamacher_sum", SNorm::HamacherSum),
    ("nilpotent_max", SNorm::NilpotentMax),
];
const IMPLICATIONS: &[(&str, Implication)] = &[
    ("min", Implication::Min),
    ("prod", Implication::Prod),
    ("lukasiewicz", Implication::Lukasiewicz),
    ("drastic", Implication::Drastic),
    ("einstein", Implication::Einstein),
    ("hamacher", Implication::Hamacher),
    ("nilpotent", Implication::Nilpotent),
];
const AGGREGATIONS: &[(&str, Aggregation)] = &[
    ("max", Aggregation::Max),
    ("sum", Aggregation::Sum),
    ("probsum", Aggregation::ProbSum),
    ("bounded_sum", Aggregation::BoundedSum),
    ("drastic_sum", Aggregation::DrasticSum),
    ("einstein_sum", Aggregation::EinsteinSum),
    ("hamacher_sum", Aggregation::HamacherSum),
    ("nilpotent_max", Aggregation::NilpotentMax),
];
const DEFUZZIFIERS: &[(&str, Defuzzifier)] = &[
    ("centroid", Defuzzifier::Centroid),
    ("bisector", Defuzzifier::Bisector),
    ("mom", Defuzzifier::MeanOfMaximum),
    ("som", Defuzzifier::SmallestOfMaximum),
    ("lom", Defuzzifier::LargestOfMaximum),
    ("weighted_average", Defuzzifier::WeightedAverage),
    ("weighted_sum", Defuzzifier::WeightedSum),
];

/// Shape keywords, their parameter names, in order, for messages and arity checks.
pub(crate) const SHAPES: &[(&str, &str)] = &[
    ("triangle", "a, b, c"),
    ("trapezoid", "a, b, c, d"),
    ("rectangle", "start, end"),
    ("ramp", "start, end"),
    ("points", "(x, y), (x, y), ..."),
    ("gauss", "mean, sigma"),
    ("gauss2", "mean1, sigma1, mean2, sigma2"),
    ("bell", "center, width, slope"),
    ("sigmoid", "inflection, slope"),
    ("dsigmoid", "left, rising, falling, right"),
    ("psigmoid", "left, rising, falling, right"),
    ("s", "start, end"),
    ("z", "start, end"),
    ("pi", "a, b, c, d"),
    ("concave", "inflection, end"),
    ("cosine", "center, width"),
    ("spike", "center, width"),
    ("arc", "start, end"),
    ("semiellipse", "start, end"),
    ("singleton", "x"),
    ("constant", "value"),
    ("linear", "c1 * input1 + c2 * input2 + ... + c0"),
    ("function", "\"formula\""),
];

/// Resolved names of the controller being lowered.
struct Scope<'a> {
    inputs: Vec<&'a ast::Variable>,
    outputs: Vec<&'a ast::Variable>,
    /// Per variable, the names of its terms as lowered: a term's id is its position here.
    lowered_terms: BTreeMap<String, Vec<String>>,
}

impl<'a> Scope<'a> {
    fn input(&self, name: &str) -> Option<(InputId, &'a ast::Variable)> {
        self.inputs
            .iter()
            .position(|v| v.name.text == name)
            .map(|i| (InputId(i as u32), self.inputs[i]))
    }

    fn output(&self, name: &str) -> Option<(OutputId, &'a ast::Variable)> {
        self.outputs
            .iter()
            .position(|v| v.name.text == name)
            .map(|i| (OutputId(i as u32), self.outputs[i]))
    }

    fn all_names(&self) -> impl Iterator<Item = &'a str> + '_ {
        self.inputs
            .iter()
            .chain(&self.outputs)
            .map(|v| v.name.text.as_str())
    }
}

impl Lowerer<'_> {
    fn error(&mut self, d: Diagnostic) {
        self.errors.push(d);
    }

    fn controller(&mut self, c: &ast::Controller) -> Controller {
        // Names of tunable numbers (`NAME`, `-NAME`) stand for their values from here on.
        let resolved = self.resolve_references(c);
        let c: &ast::Controller = &resolved;
        let mut scope = Scope {
            inputs: Vec::new(),
            outputs: Vec::new(),
            lowered_terms: BTreeMap::new(),
        };
        let mut names: BTreeMap<&str, Span> = BTreeMap::new();
        for item in &c.items {
            if let ast::Item::Variable(v) = item {
                if let Some(first) = names.get(v.name.text.as_str()) {
                    self.error(
                        Diagnostic::new(
                            Code::DuplicateVariable,
                            format!(
                                "variable `{}` is declared twice in controller `{}`",
                                v.name.text, c.name.text
                            ),
                            v.name.span,
                        )
                        .with_primary("second declaration")
                        .with_label(*first, "first declared here")
                        .with_help("inputs and outputs share one namespace; rename one of them"),
                    );
                    continue;
                }
                names.insert(&v.name.text, v.name.span);
                match v.kind {
                    ast::VarKind::Input => scope.inputs.push(v),
                    ast::VarKind::Output => scope.outputs.push(v),
                }
            }
        }
        if scope.inputs.is_empty() || scope.outputs.is_empty() {
            let missing = if scope.inputs.is_empty() {
                "input"
            } else {
                "output"
            };
            self.error(
                Diagnostic::new(
                    Code::MissingVariables,
                    format!("controller `{}` has no {missing} variable", c.name.text),
                    c.name.span,
                )
                .with_primary(format!("no `{missing}` declared in this controller"))
                .with_help(format!(
                    "declare one with `{missing} NAME in [lo, hi] {{ ... }}`"
                )),
            );
        }

        let settings = self.settings(c);
        let inputs: Vec<Variable> = scope
            .inputs
            .iter()
            .map(|v| self.variable(v, &scope))
            .collect();
        let outputs: Vec<Output> = scope
            .outputs
            .iter()
            .map(|v| self.output(v, &scope, &settings))
            .collect();
        // Duplicates and terms whose shape failed are not in the IR: ids come from what is.
        for v in inputs.iter().chain(outputs.iter().map(|o| &o.variable)) {
            let names = v.terms.iter().map(|t| t.name.clone()).collect();
            scope.lowered_terms.insert(v.name.clone(), names);
        }
        let mut rules = Vec::new();
        // The written rules that were lowered: their place among the written and in `rules`.
        let mut written = Vec::new();
        let mut ordinal = 0;
        for item in &c.items {
            match item {
                ast::Item::Rule(r) => {
                    ordinal += 1;
                    if let Some(lowered) = self.rule(r, &scope) {
                        written.push((ordinal, r, RuleId(rules.len() as u32)));
                        rules.push(lowered);
                    }
                }
                ast::Item::Table(t) => rules.extend(self.table(t, &scope)),
                ast::Item::Variable(_) | ast::Item::Setting(_) => {}
            }
        }
        let tunables = self.tunables(&scope, &inputs, &outputs, &written);
        Controller {
            name: c.name.text.clone(),
            name_span: c.name.span,
            doc: c.doc.clone(),
            inputs,
            outputs,
            operators: settings.operators,
            rules,
            tunables,
            span: c.span,
        }
    }

    fn settings(&mut self, c: &ast::Controller) -> ControllerSettings {
        let mut out = ControllerSettings::default();
        let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
        for item in &c.items {
            let ast::Item::Setting(s) = item else {
                continue;
            };
            if !self.first_setting(&mut seen, s) {
                continue;
            }
            match s.key.text.as_str() {
                "and" => out.operators.and = self.named(s, TNORMS).unwrap_or_default(),
                "or" => out.operators.or = self.named(s, SNORMS).unwrap_or_default(),
                "implication" => {
                    out.operators.implication = self.named(s, IMPLICATIONS).unwrap_or_default()
                }
                "aggregation" => {
                    out.operators.aggregation = self.named(s, AGGREGATIONS).unwrap_or_default()
                }
                "defuzzify" => out.defuzzifier = self.named(s, DEFUZZIFIERS).map(|d| (d, s.span)),
                "resolution" | "samples" => out.resolution = self.resolution(s),
                _ => out.default = self.default_setting(s).map(|(v, hold)| (v, hold, s.span)),
            }
        }
        out
    }

    /// Records a setting key; reports and returns false when it was already set in this block
    /// (`samples` and `resolution` are one setting: the grid of a sampled output).
    fn first_setting<'s>(
        &mut self,
        seen: &mut BTreeMap<&'s str, Span>,
        s: &'s ast::Setting,
    ) -> bool {
        let key = match s.key.text.as_str() {
            "samples" => "resolution",
            key => key,
        };
        if let Some(first) = seen.get(key) {
            let message = if key == s.key.text {
                format!("`{}` is set twice", s.key.text)
            } else {
                "`samples` and `resolution` are both set".to_string()
            };
            self.error(
                Diagnostic::new(Code::MisplacedSetting, message, s.span)
                    .with_primary("second setting")
                    .with_label(*first, "first set here")
                    .with_help("keep one of the two settings"),
            );
            return false;
        }
        seen.insert(key, s.span);
        true
    }

    fn named<T: Copy>(&mut self, s: &ast::Setting, table: &[(&str, T)]) -> Option<T> {
        let allowed = table
            .iter()
            .map(|(n, _)| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        match &s.value {
            ast::SettingValue::Name(n) => {
                if let Some((_, v)) = table.iter().find(|(name, _)| *name == n.text) {
                    return Some(*v);
                }
                let mut d = Diagnostic::new(
                    Code::UnknownSettingValue,
                    format!("`{}` is not a valid value for `{}`", n.text, s.key.text),
                    n.span,
                )
                .with_primary("unknown value");
                d = match did_you_mean(&n.text, table.iter().map(|(n, _)| *n)) {
                    Some(close) => d.with_help(format!(
                        "did you mean `{close}`? `{}` takes one of {allowed}",
                        s.key.text
                    )),
                    None => d.with_help(format!("`{}` takes one of {allowed}", s.key.text)),
                };
                self.error(d);
            }
            ast::SettingValue::Number(n) => self.error(
                Diagnostic::new(
                    Code::UnknownSettingValue,
                    format!("`{}` takes a name, not a number", s.key.text),
                    n.span,
                )
                .with_primary("a number here")
                .with_help(format!("`{}` takes one of {allowed}", s.key.text)),
            ),
            ast::SettingValue::Hold { span, .. } => self.error(
                Diagnostic::new(
                    Code::UnknownSettingValue,
                    format!("`{}` cannot be `hold(...)`", s.key.text),
                    *span,
                )
                .with_primary("only a default holds")
                .with_help(format!("`{}` takes one of {allowed}", s.key.text)),
            ),
        }
        None
    }

    /// The value of `resolution = N` (midpoints) or `samples = N` (both ends included), a whole
    /// number of samples from 2 to 100000, with its grid.
    fn resolution(&mut self, s: &ast::Setting) -> Option<(u32, Grid)> {
        let value = self.number(s)?;
        let grid = match s.key.text.as_str() {
            "samples" => Grid::Endpoints,
            _ => Grid::Midpoints,
        };
        if value.fract() == 0.0 && (2.0..=100_000.0).contains(&value) {
            return Some((value as u32, grid));
        }
        let help = match grid {
            Grid::Midpoints => "`resolution = N` samples the output at N cell midpoints; 1000 is fuzzylite's default",
            Grid::Endpoints => "`samples = N` samples the output at N points including both ends; 101 is MATLAB's default",
        };
        self.error(
            Diagnostic::new(
                Code::BadResolution,
                format!(
                    "{} {} is not a whole number from 2 to 100000",
                    s.key.text,
                    crate::display::Num(value)
                ),
                s.span,
            )
            .with_primary(format!("bad {}", s.key.text))
            .with_help(help),
        );
        None
    }

    /// `default = v` or `default = hold(v)`: the value, and whether the output holds its last one.
    fn default_setting(&mut self, s: &ast::Setting) -> Option<(f64, bool)> {
        match &s.value {
            ast::SettingValue::Hold { initial, .. } => {
                let initial = ast::Setting {
                    key: s.key.clone(),
                    value: (**initial).clone(),
                    span: s.span,
                };
                self.number(&initial).map(|v| (v, true))
            }
            _ => self.number(s).map(|v| (v, false)),
        }
    }

    fn number(&mut self, s: &ast::Setting) -> Option<f64> {
        match &s.value {
            ast::SettingValue::Hold { span, .. } => {
                self.error(
                    Diagnostic::new(
                        Code::UnknownSettingValue,
                        format!("`{}` cannot be `hold(...)`", s.key.text),
                        *span,
                    )
                    .with_primary("only a default holds")
                    .with_help("`default = hold(0)` keeps an output's last value where no rule fires; other settings take a plain value"),
                );
                None
            }
            ast::SettingValue::Number(n) => Some(n.value),
            // `default = nan`: the output is NaN where no rule fires, as fuzzylite's may be.
            ast::SettingValue::Name(n) if s.key.text == "default" && n.text == "nan" => {
                Some(f64::NAN)
            }
            ast::SettingValue::Name(n) => {
                self.error(
                    Diagnostic::new(
                        Code::UnknownSettingValue,
                        format!("`{}` takes a number, not a name", s.key.text),
                        n.span,
                    )
                    .with_primary("a name here")
                    .with_help("write the value the output takes when no rule fires, such as `default = 0` (or `default = nan`)"),
                );
                None
            }
        }
    }

    fn variable(&mut self, v: &ast::Variable, scope: &Scope<'_>) -> Variable {
        let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
        let mut terms = Vec::new();
        for t in &v.terms {
            if let Some(first) = seen.get(t.name.text.as_str()) {
                self.error(
                    Diagnostic::new(
                        Code::DuplicateTerm,
                        format!(
                            "term `{}` is defined twice in `{}`",
                            t.name.text, v.name.text
                        ),
                        t.name.span,
                    )
                    .with_primary("second definition")
                    .with_label(*first, "first defined here")
                    .with_help("give each term of a variable its own name"),
                );
                continue;
            }
            seen.insert(&t.name.text, t.name.span);
            if let Some(shape) = self.shape(t, scope) {
                terms.push(Term {
                    name: t.name.text.clone(),
                    name_span: t.name.span,
                    doc: t.doc.clone(),
                    shape,
                    shape_span: t.call_span,
                });
            }
        }
        if v.kind == ast::VarKind::Input {
            for s in &v.settings {
                self.error(
                    Diagnostic::new(
                        Code::MisplacedSetting,
                        format!("`{}` cannot be set on an input", s.key.text),
                        s.span,
                    )
                    .with_primary("setting inside an input block")
                    .with_help("operators are set on the controller; `defuzzify` and `default` belong in output blocks"),
                );
            }
        }
        Variable {
            name: v.name.text.clone(),
            name_span: v.name.span,
            doc: v.doc.clone(),
            range: Range {
                lo: v.lo.value,
                hi: v.hi.value,
                span: v.range_span,
            },
            unit: v.unit.as_ref().map(|u| u.text.clone()),
            terms,
        }
    }

    fn output(
        &mut self,
        v: &ast::Variable,
        scope: &Scope<'_>,
        settings: &ControllerSettings,
    ) -> Output {
        let variable = self.variable(v, scope);
        let mut defuzzifier = settings.defuzzifier;
        let mut default = settings.default;
        let mut resolution = settings.resolution;
        let mut seen = BTreeMap::new();
        let mut clamp = true;
        let mut aggregation = None;
        for s in &v.settings {
            if !self.first_setting(&mut seen, s) {
                continue;
            }
            match s.key.text.as_str() {
                "defuzzify" => {
                    defuzzifier = self
                        .named(s, DEFUZZIFIERS)
                        .map(|d| (d, s.span))
                        .or(defuzzifier)
                }
                "default" => {
                    default = self
                        .default_setting(s)
                        .map(|(v, hold)| (v, hold, s.span))
                        .or(default)
                }
                "resolution" | "samples" => resolution = self.resolution(s).or(resolution),
                "clamp" => {
                    clamp = self
                        .named(s, &[("true", true), ("false", false)])
                        .unwrap_or(true)
                }
                "aggregation" => aggregation = self.named(s, AGGREGATIONS),
                key => self.error(
                    Diagnostic::new(
                        Code::MisplacedSetting,
                        format!("`{key}` cannot be set on an output"),
                        s.span,
                    )
                    .with_primary("setting inside an output block")
                    .with_help(format!(
                        "`{key}` applies to the whole controller: move it out of `{}`",
                        v.name.text
                    )),
                ),
            }
        }
        let range = variable.range;
        // Zero action when the range allows it: the least surprising value for a controller.
        let implicit_default = 0.0_f64.max(range.lo).min(range.hi);
        Output {
            defuzzifier: defuzzifier.map_or(Defuzzifier::default(), |d| d.0),
            defuzzifier_span: defuzzifier.map(|d| d.1),
            default: default.map_or(implicit_default, |d| d.0),
            hold: default.is_some_and(|d| d.1),
            default_span: default.map(|d| d.2),
            resolution: resolution.map(|r| r.0),
            grid: resolution.map_or(Grid::default(), |r| r.1),
            clamp,
            // The controller's own is no override: one IR for one meaning.
            aggregation: aggregation.filter(|a| *a != settings.operators.aggregation),
            variable,
        }
    }

    fn shape(&mut self, t: &ast::Term, scope: &Scope<'_>) -> Option<Shape> {
        // A name no `as` declares has its error; the term is left out rather than built on NaN.
        let unresolved = |n: f64, r: bool| r && n.is_nan();
        if t.args.iter().any(|a| match a {
            ast::Arg::Point(x, y, _) => {
                unresolved(x.value, x.reference.is_some())
                    || unresolved(y.value, y.reference.is_some())
            }
            ast::Arg::Sum(terms, _) => terms
                .iter()
                .any(|s| unresolved(s.coefficient, s.reference.is_some())),
            ast::Arg::Text(..) => false,
        }) {
            return None;
        }
        let keyword = t.shape.text.as_str();
        let Some((_, params)) = SHAPES.iter().find(|(k, _)| *k == keyword) else {
            let mut d = Diagnostic::new(
                Code::UnknownShape,
                format!("unknown term shape `{keyword}`"),
                t.shape.span,
            )
            .with_primary("not a shape");
            d = match did_you_mean(keyword, SHAPES.iter().map(|(k, _)| *k)) {
                Some(close) => d.with_help(format!("did you mean `{close}`?")),
                None => d.with_help(format!(
                    "the shapes are {}",
                    SHAPES
                        .iter()
                        .map(|(k, _)| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            };
            self.error(d);
            return None;
        };
        match keyword {
            "points" => return self.points(t),
            "linear" => return self.linear(t, scope),
            "function" => return self.function(t, scope),
            _ => {}
        }
        let arity = params.split(", ").count();
        if t.args.len() != arity {
            self.error(
                Diagnostic::new(
                    Code::ShapeArity,
                    format!(
                        "`{keyword}` takes {arity} parameter{}, found {}",
                        plural(arity),
                        t.args.len()
                    ),
                    t.call_span,
                )
                .with_primary(format!(
                    "{} parameter{} here",
                    t.args.len(),
                    plural(t.args.len())
                ))
                .with_help(format!("write `{keyword}({params})`")),
            );
            return None;
        }
        let mut values = Vec::with_capacity(arity);
        for arg in &t.args {
            values.push(self.plain_number(arg, keyword)?);
        }
        let v = |i: usize| values[i];
        Some(match keyword {
            "triangle" => Shape::Triangle {
                a: v(0),
                b: v(1),
                c: v(2),
            },
            "trapezoid" => Shape::Trapezoid {
                a: v(0),
                b: v(1),
                c: v(2),
                d: v(3),
            },
            "rectangle" => Shape::Rectangle {
                start: v(0),
                end: v(1),
            },
            "ramp" => Shape::Ramp {
                start: v(0),
                end: v(1),
            },
            "gauss" => Shape::Gauss {
                mean: v(0),
                sigma: v(1),
            },
            "gauss2" => Shape::Gauss2 {
                mean1: v(0),
                sigma1: v(1),
                mean2: v(2),
                sigma2: v(3),
            },
            "bell" => Shape::Bell {
                center: v(0),
                width: v(1),
                slope: v(2),
            },
            "sigmoid" => Shape::Sigmoid {
                inflection: v(0),
                slope: v(1),
            },
            "dsigmoid" => Shape::DSigmoid {
                left: v(0),
                rising: v(1),
                falling: v(2),
                right: v(3),
            },
            "psigmoid" => Shape::PSigmoid {
                left: v(0),
                rising: v(1),
                falling: v(2),
                right: v(3),
            },
            "s" => Shape::S {
                start: v(0),
                end: v(1),
            },
            "z" => Shape::Z {
                start: v(0),
                end: v(1),
            },
            "pi" => Shape::Pi {
                a: v(0),
                b: v(1),
                c: v(2),
                d: v(3),
            },
            "concave" => Shape::Concave {
                inflection: v(0),
                end: v(1),
            },
            "cosine" => Shape::Cosine {
                center: v(0),
                width: v(1),
            },
            "spike" => Shape::Spike {
                center: v(0),
                width: v(1),
            },
            "arc" => Shape::Arc {
                start: v(0),
                end: v(1),
            },
            "semiellipse" => Shape::SemiEllipse {
                start: v(0),
                end: v(1),
            },
            "singleton" => Shape::Singleton { x: v(0) },
            _ => Shape::Constant { value: v(0) },
        })
    }

    /// `function("...")`: the formula parsed, its names resolved to `x`, inputs and outputs
    /// (which of them a term may read is `check`'s business).
    fn function(&mut self, t: &ast::Term, scope: &Scope<'_>) -> Option<Shape> {
        let [ast::Arg::Text(text, span)] = t.args.as_slice() else {
            self.error(
                Diagnostic::new(
                    Code::ShapeArity,
                    "`function` takes one quoted formula",
                    t.call_span,
                )
                .with_primary("not one formula")
                .with_help("write `function(\"sin(x) / x\")`: a membership function of `x`, or on a weighted output a value of the inputs"),
            );
            return None;
        };
        let parsed = match crate::formula::parse(text, span.start + 1) {
            Ok(f) => f,
            Err(e) => {
                self.error(
                    Diagnostic::new(Code::ShapeArgument, format!("bad formula: {}", e.message), e.span)
                        .with_primary("here")
                        .with_help("formulas use numbers, names, `pi`, `+ - * / % ^`, `and`, `or`, `!`, parentheses and functions such as `sin(x)`, `pow(a, b)`, `gt(a, b)`"),
                );
                return None;
            }
        };
        let mut unknown = None;
        let resolved = parsed.resolve(&mut |name: &crate::formula::Name| {
            use crate::formula::Operand;
            if name.text == "x" {
                return Ok(Operand::X);
            }
            if let Some((id, _)) = scope.input(&name.text) {
                return Ok(Operand::Input(id));
            }
            if let Some((id, _)) = scope.output(&name.text) {
                return Ok(Operand::Output(id));
            }
            unknown = Some(name.clone());
            Err(())
        });
        match (resolved, unknown) {
            (Ok(f), _) => Some(Shape::Function(Box::new(f))),
            (Err(()), Some(name)) => {
                let mut d = Diagnostic::new(
                    Code::UnknownVariable,
                    format!("`{}` is not `x` or a variable of the controller", name.text),
                    name.span,
                )
                .with_primary("unknown name in the formula");
                d = match did_you_mean(&name.text, scope.all_names().chain(["x", "pi"])) {
                    Some(close) => d.with_help(format!("did you mean `{close}`?")),
                    None => d.with_help("a formula names `x` (a membership function's argument), inputs and outputs"),
                };
                self.error(d);
                None
            }
            (Err(()), None) => None,
        }
    }

    fn plain_number(&mut self, arg: &ast::Arg, keyword: &str) -> Option<f64> {
        match arg {
            ast::Arg::Sum(terms, _) if terms.len() == 1 && terms[0].variable.is_none() => {
                Some(terms[0].coefficient)
            }
            ast::Arg::Sum(terms, span) => {
                let help = if terms.iter().any(|t| t.variable.is_some()) {
                    "only `linear(...)` terms may name inputs".to_string()
                } else {
                    "separate parameters with commas, as in `triangle(-1, 0, 1)`".to_string()
                };
                self.error(
                    Diagnostic::new(
                        Code::ShapeArgument,
                        format!("parameters of `{keyword}` must be plain numbers"),
                        *span,
                    )
                    .with_primary("an expression, not a number")
                    .with_help(help),
                );
                None
            }
            ast::Arg::Point(_, _, span) => {
                self.error(
                    Diagnostic::new(
                        Code::ShapeArgument,
                        format!("`{keyword}` takes numbers, not points"),
                        *span,
                    )
                    .with_primary("a point")
                    .with_help("only `points(...)` takes `(x, y)` vertices"),
                );
                None
            }
            ast::Arg::Text(_, span) => {
                self.error(
                    Diagnostic::new(
                        Code::ShapeArgument,
                        format!("`{keyword}` takes numbers, not a formula"),
                        *span,
                    )
                    .with_primary("a quoted formula")
                    .with_help("only `function(\"...\")` takes a formula"),
                );
                None
            }
        }
    }

    fn points(&mut self, t: &ast::Term) -> Option<Shape> {
        let mut vertices = Vec::new();
        let mut ok = true;
        for arg in &t.args {
            match arg {
                ast::Arg::Point(x, y, _) => vertices.push((x.value, y.value)),
                other => {
                    ok = false;
                    self.error(
                        Diagnostic::new(
                            Code::ShapeArgument,
                            "`points` takes `(x, y)` vertices",
                            other.span(),
                        )
                        .with_primary("not a vertex")
                        .with_help("write `points((0, 0), (1, 1), (2, 0))`"),
                    );
                }
            }
        }
        if ok && vertices.len() < 2 {
            self.error(
                Diagnostic::new(
                    Code::ShapeArity,
                    format!(
                        "`points` takes at least 2 vertices, found {}",
                        vertices.len()
                    ),
                    t.call_span,
                )
                .with_primary("too few vertices")
                .with_help("write `points((x1, y1), (x2, y2), ...)`"),
            );
            ok = false;
        }
        ok.then_some(Shape::Points(vertices))
    }

    fn linear(&mut self, t: &ast::Term, scope: &Scope<'_>) -> Option<Shape> {
        let [ast::Arg::Sum(terms, _)] = t.args.as_slice() else {
            self.error(
                Diagnostic::new(
                    Code::ShapeArity,
                    "`linear` takes one sum of input terms",
                    t.call_span,
                )
                .with_primary("not a single sum")
                .with_help("write `linear(2 * error - 0.5 * rate + 1)`"),
            );
            return None;
        };
        let mut coefficients = vec![0.0; scope.inputs.len()];
        let mut written: Vec<Option<Span>> = vec![None; scope.inputs.len()];
        let mut constant = 0.0;
        let mut ok = true;
        for term in terms {
            let Some(var) = &term.variable else {
                constant += term.coefficient;
                continue;
            };
            match scope.input(&var.text) {
                Some((id, _)) => {
                    if let Some(first) = written[id.index()] {
                        ok = false;
                        self.error(
                            Diagnostic::new(
                                Code::ShapeArgument,
                                format!("input `{}` appears twice in `linear`", var.text),
                                term.span,
                            )
                            .with_primary("second coefficient")
                            .with_label(first, "first coefficient")
                            .with_help("add the two coefficients into one"),
                        );
                    }
                    written[id.index()] = Some(term.span);
                    coefficients[id.index()] = term.coefficient;
                }
                None => {
                    ok = false;
                    self.unknown_input(var, scope);
                }
            }
        }
        ok.then_some(Shape::Linear {
            coefficients,
            constant,
        })
    }

    fn unknown_input(&mut self, var: &ast::Name, scope: &Scope<'_>) {
        let d = if scope.output(&var.text).is_some() {
            Diagnostic::new(
                Code::WrongRole,
                format!("`{}` is an output, not an input", var.text),
                var.span,
            )
            .with_primary("an output here")
            .with_help(
                "rule tables and `linear` terms read inputs; a rule's condition may read an output",
            )
        } else {
            self.unknown_variable(var, scope, "input")
        };
        self.error(d);
    }

    fn unknown_variable(&self, var: &ast::Name, scope: &Scope<'_>, role: &str) -> Diagnostic {
        let d = Diagnostic::new(
            Code::UnknownVariable,
            format!("unknown variable `{}`", var.text),
            var.span,
        )
        .with_primary(format!("no {role} of this name"));
        match did_you_mean(&var.text, scope.all_names()) {
            Some(close) => d.with_help(format!("did you mean `{close}`?")),
            None => d.with_help(format!(
                "declare it with `{role} {} in [lo, hi] {{ ... }}`",
                var.text
            )),
        }
    }

    fn resolve_term(
        &mut self,
        v: &ast::Variable,
        term: &ast::Name,
        scope: &Scope<'_>,
    ) -> Option<TermId> {
        let lowered = scope.lowered_terms.get(&v.name.text);
        if let Some(i) = lowered.and_then(|names| names.iter().position(|n| *n == term.text)) {
            return Some(TermId(i as u32));
        }
        if v.terms.iter().any(|t| t.name.text == term.text) {
            // The term exists but its shape was rejected, already reported: no cascade.
            return None;
        }
        let mut known: Vec<String> = Vec::new();
        for t in &v.terms {
            let quoted = format!("`{}`", t.name.text);
            // A term defined twice (already reported) is listed once.
            if !known.contains(&quoted) {
                known.push(quoted);
            }
        }
        let known = known.join(", ");
        let d = Diagnostic::new(
            Code::UnknownTerm,
            format!("`{}` is not a term of `{}`", term.text, v.name.text),
            term.span,
        )
        .with_primary("unknown term")
        .with_label(v.name.span, format!("`{}` is declared here", v.name.text));
        let d = match did_you_mean(&term.text, v.terms.iter().map(|t| t.name.text.as_str())) {
            Some(close) => d.with_help(format!("did you mean `{close}`?")),
            None if known.is_empty() => d.with_help(format!("`{}` has no terms", v.name.text)),
            None => d.with_help(format!("the terms of `{}` are {known}", v.name.text)),
        };
        self.error(d);
        None
    }

    fn resolve_input(&mut self, var: &ast::Name, scope: &Scope<'_>) -> Option<(InputId, usize)> {
        match scope.input(&var.text) {
            Some((id, _)) => Some((id, id.index())),
            None => {
                self.unknown_input(var, scope);
                None
            }
        }
    }

    fn resolve_output(&mut self, var: &ast::Name, scope: &Scope<'_>) -> Option<OutputId> {
        if let Some((id, _)) = scope.output(&var.text) {
            return Some(id);
        }
        let d = if scope.input(&var.text).is_some() {
            Diagnostic::new(
                Code::WrongRole,
                format!("`{}` is an input, not an output", var.text),
                var.span,
            )
            .with_primary("an input here")
            .with_help("conclusions after `then` set outputs; inputs belong in the condition")
        } else {
            self.unknown_variable(var, scope, "output")
        };
        self.error(d);
        None
    }

    /// The term's id on an input (reporting unknown names); `None` leaves the item out.
    fn proposition(
        &mut self,
        var: &ast::Name,
        term: &ast::Name,
        scope: &Scope<'_>,
    ) -> Option<(InputId, TermId)> {
        let (id, index) = self.resolve_input(var, scope)?;
        let term = self.resolve_term(scope.inputs[index], term, scope)?;
        Some((id, term))
    }

    fn expr(&mut self, e: &ast::Expr, scope: &Scope<'_>) -> Option<Expr> {
        Some(match e {
            ast::Expr::Is {
                variable,
                hedges,
                term,
                span,
            } => {
                let hedges = self.hedges(hedges);
                // A condition on an output reads what the rules above concluded (chained rules).
                if scope.input(&variable.text).is_none() {
                    if let Some((output, v)) = scope.output(&variable.text) {
                        let term = self.resolve_term(v, term, scope)?;
                        return Some(Expr::Concluded {
                            output,
                            hedges,
                            term,
                            span: *span,
                        });
                    }
                }
                let (input, term) = self.proposition(variable, term, scope)?;
                Expr::Is {
                    input,
                    hedges,
                    term,
                    span: *span,
                }
            }
            ast::Expr::And(items, span) => Expr::And(self.exprs(items, scope)?, *span),
            ast::Expr::Or(items, span) => Expr::Or(self.exprs(items, scope)?, *span),
            ast::Expr::Not(inner, span) => Expr::Not(Box::new(self.expr(inner, scope)?), *span),
        })
    }

    /// The hedges as written, reporting a `power(p)` whose exponent is not above 0 (the
    /// degree would not stay in [0, 1], or every degree would be 1).
    fn hedges(&mut self, hedges: &[(ast::HedgeWord, Span)]) -> Vec<Hedge> {
        for (h, span) in hedges {
            if let ast::HedgeWord::Power(p) = h {
                if !(*p > 0.0 && p.is_finite()) {
                    self.error(
                        Diagnostic::new(
                            Code::DegenerateShape,
                            format!("the power hedge `power({p})` needs a finite exponent above 0"),
                            *span,
                        )
                        .with_primary("exponent not above 0")
                        .with_help(
                            "`power(2)` is `very`, `power(0.5)` `somewhat`, `power(3)` cubes",
                        ),
                    );
                }
            }
        }
        hedges.iter().map(|(h, _)| hedge(*h)).collect()
    }

    /// Lowers every operand (so every error is seen) and fails if any failed.
    fn exprs(&mut self, items: &[ast::Expr], scope: &Scope<'_>) -> Option<Vec<Expr>> {
        let lowered: Vec<Option<Expr>> = items.iter().map(|e| self.expr(e, scope)).collect();
        lowered.into_iter().collect()
    }

    fn rule(&mut self, r: &ast::Rule, scope: &Scope<'_>) -> Option<Rule> {
        let antecedent = self.expr(&r.antecedent, scope);
        let mut consequents = Vec::new();
        let mut ok = true;
        let mut concluded: BTreeMap<OutputId, Span> = BTreeMap::new();
        for c in &r.consequents {
            let Some(output) = self.resolve_output(&c.variable, scope) else {
                ok = false;
                continue;
            };
            let Some(term) = self.resolve_term(scope.outputs[output.index()], &c.term, scope)
            else {
                ok = false;
                continue;
            };
            if let Some(first) = concluded.insert(output, c.span) {
                ok = false;
                self.error(
                    Diagnostic::new(
                        Code::DuplicateConsequent,
                        format!("rule concludes `{}` twice", c.variable.text),
                        c.span,
                    )
                    .with_primary("second conclusion")
                    .with_label(first, "first conclusion")
                    .with_help("split it into two rules if both conclusions are meant"),
                );
            }
            // A weight naming no declared number has its error; the rule is left out.
            if c.weight
                .as_ref()
                .is_some_and(|w| w.reference.is_some() && w.value.is_nan())
            {
                ok = false;
            }
            consequents.push(Consequent {
                output,
                hedges: self.hedges(&c.hedges),
                term,
                weight: c.weight.as_ref().map_or(1.0, |w| w.value),
                span: c.span,
            });
        }
        let antecedent = antecedent?;
        ok.then(|| Rule {
            doc: r.doc.clone(),
            antecedent,
            consequents,
            span: r.span,
            origin: RuleOrigin::Written,
        })
    }

    fn table(&mut self, t: &ast::Table, scope: &Scope<'_>) -> Vec<Rule> {
        let output = self.resolve_output(&t.output, scope);
        let row = self.resolve_input(&t.row_input, scope);
        let column = self.resolve_input(&t.column_input, scope);
        if let (Some((r, _)), Some((c, _))) = (row, column) {
            if r == c {
                self.error(
                    Diagnostic::new(
                        Code::TableSameInput,
                        format!(
                            "table uses `{}` for both rows and columns",
                            t.row_input.text
                        ),
                        t.column_input.span,
                    )
                    .with_primary("same input again")
                    .with_label(t.row_input.span, "rows")
                    .with_help("a table crosses two different inputs"),
                );
                return Vec::new();
            }
        }
        let columns: Vec<Option<TermId>> = match column {
            Some((_, ci)) => self.labels(&t.columns, scope.inputs[ci], "column", scope),
            None => Vec::new(),
        };
        let mut rules = Vec::new();
        let mut seen_rows: BTreeMap<&str, Span> = BTreeMap::new();
        for row_ast in &t.rows {
            if let Some(first) = seen_rows.insert(&row_ast.label.text, row_ast.label.span) {
                self.error(
                    Diagnostic::new(
                        Code::TableDuplicate,
                        format!("row `{}` appears twice", row_ast.label.text),
                        row_ast.label.span,
                    )
                    .with_primary("second row")
                    .with_label(first, "first row")
                    .with_help("merge the two rows"),
                );
                continue;
            }
            if row_ast.cells.len() != t.columns.len() {
                self.error(
                    Diagnostic::new(
                        Code::TableShape,
                        format!(
                            "row `{}` has {} cell{} but the table has {} column{}",
                            row_ast.label.text,
                            row_ast.cells.len(),
                            plural(row_ast.cells.len()),
                            t.columns.len(),
                            plural(t.columns.len())
                        ),
                        row_ast.span,
                    )
                    .with_primary("this row")
                    .with_label(
                        t.columns.first().map_or(t.span, |f| {
                            f.span.join(t.columns.last().map_or(f.span, |l| l.span))
                        }),
                        "the columns",
                    )
                    .with_help(if row_ast.cells.len() > t.columns.len() {
                        "write one output term or `-` per column; a row label without its `:` \
                         is read as a cell of the row above"
                    } else {
                        "write one output term or `-` per column"
                    }),
                );
                continue;
            }
            let row_term = match row {
                Some((_, ri)) => self.resolve_term(scope.inputs[ri], &row_ast.label, scope),
                None => None,
            };
            for (index, (cell, column_term)) in row_ast.cells.iter().zip(&columns).enumerate() {
                let ast::Cell::Term(cell_term) = cell else {
                    continue;
                };
                let out_term = output
                    .and_then(|o| self.resolve_term(scope.outputs[o.index()], cell_term, scope));
                let (
                    Some(output),
                    Some(out_term),
                    Some(row_term),
                    Some(column_term),
                    Some((r, _)),
                    Some((c, _)),
                ) = (output, out_term, row_term, *column_term, row, column)
                else {
                    continue;
                };
                let column_span = t.columns[index].span;
                rules.push(Rule {
                    doc: Vec::new(),
                    antecedent: Expr::And(
                        vec![
                            Expr::Is {
                                input: r,
                                hedges: Vec::new(),
                                term: row_term,
                                span: row_ast.label.span,
                            },
                            Expr::Is {
                                input: c,
                                hedges: Vec::new(),
                                term: column_term,
                                span: column_span,
                            },
                        ],
                        cell_term.span,
                    ),
                    consequents: vec![Consequent {
                        output,
                        hedges: Vec::new(),
                        term: out_term,
                        weight: 1.0,
                        span: cell_term.span,
                    }],
                    span: cell_term.span,
                    origin: RuleOrigin::Table { table: t.span },
                });
            }
        }
        rules
    }

    /// Resolves column labels, reporting unknown and repeated ones.
    fn labels(
        &mut self,
        labels: &[ast::Name],
        input: &ast::Variable,
        what: &str,
        scope: &Scope<'_>,
    ) -> Vec<Option<TermId>> {
        let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
        let mut out = Vec::new();
        for label in labels {
            if let Some(first) = seen.insert(&label.text, label.span) {
                self.error(
                    Diagnostic::new(
                        Code::TableDuplicate,
                        format!("{what} `{}` appears twice", label.text),
                        label.span,
                    )
                    .with_primary(format!("second {what}"))
                    .with_label(first, format!("first {what}"))
                    .with_help(format!("merge the two {what}s")),
                );
                out.push(None);
                continue;
            }
            out.push(self.resolve_term(input, label, scope));
        }
        out
    }
}

/// Settings written directly in a controller block.
#[derive(Default)]
struct ControllerSettings {
    operators: Operators,
    defuzzifier: Option<(Defuzzifier, Span)>,
    /// The value, whether it is `hold(value)`, and where.
    default: Option<(f64, bool, Span)>,
    resolution: Option<(u32, Grid)>,
}

fn hedge(h: ast::HedgeWord) -> Hedge {
    match h {
        ast::HedgeWord::Not => Hedge::Not,
        ast::HedgeWord::Very => Hedge::Very,
        ast::HedgeWord::Somewhat => Hedge::Somewhat,
        ast::HedgeWord::Extremely => Hedge::Extremely,
        ast::HedgeWord::Seldom => Hedge::Seldom,
        ast::HedgeWord::Power(p) => Hedge::Power(p),
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse::parse, SourceFile};

    #[test]
    fn term_ids_index_the_lowered_terms_even_when_some_are_rejected() {
        let text = "controller c {
            input x in [0, 1] { a = ramp(0, 1)  a = ramp(1, 0)  bad = nonsense(1)  b = triangle(0, 0.5, 1) }
            output y in [0, 1] { o = triangle(0, 0.5, 1) }
            rules { if x is b then y is o  if x is bad then y is o }
        }";
        let (controllers, errors) = lower(&parse(&SourceFile::new("t.fz", text)).unwrap());
        let codes: Vec<Code> = errors.iter().map(|e| e.code).collect();
        // The duplicate and the unknown shape are reported; `x is bad` is not reported again.
        assert_eq!(codes, [Code::DuplicateTerm, Code::UnknownShape]);
        let c = &controllers[0];
        let names: Vec<&str> = c.inputs[0].terms.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert_eq!(c.rules.len(), 1);
        let Expr::Is { term, .. } = &c.rules[0].antecedent else {
            panic!("a proposition")
        };
        assert_eq!(c.inputs[0].terms[term.index()].name, "b");
    }

    #[test]
    fn units_are_written_as_engineers_write_them() {
        for unit in ["1/s", "m/s^2", "%", "rad/s", "2pi.rad", "°C", "µm"] {
            let text = format!(
                "controller c {{
                    input x in [0, 1] {unit} {{ a = triangle(0, 0.5, 1) }}
                    output y in [0, 1] {{ o = triangle(0, 0.5, 1) }}
                    rules {{ if x is a then y is o }}
                }}"
            );
            let controllers = crate::compile(&SourceFile::new("t.fz", text)).expect("compiles");
            assert_eq!(controllers[0].inputs[0].unit.as_deref(), Some(unit));
        }
    }
}

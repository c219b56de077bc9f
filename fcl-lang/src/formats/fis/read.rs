//! `.fis` sections to one controller of the IR, with every error and every note on meaning.

use super::lex::{numbers, sections, string, vector, Section, Tok};
use super::{AGGREGATIONS, DEFUZZIFIERS, IMPLICATIONS, SAMPLES, SNORMS, TNORMS};
use crate::diag::{did_you_mean, Code, Diagnostic};
use crate::formats::{Import, Note};
use crate::ir::*;
use crate::span::{SourceFile, Span};

/// Reads one `.fis` system.
pub(super) fn read(file: &SourceFile) -> Result<Import, Vec<Diagnostic>> {
    let (sections, errors) = sections(&file.text);
    let mut b = Builder {
        errors,
        notes: Vec::new(),
        refused: Default::default(),
    };
    let system = sections.iter().find(|s| s.name.text == "System");
    let Some(system) = system else {
        b.errors.push(
            Diagnostic::new(
                Code::ImportMissing,
                "no `[System]` section",
                Span::new(0, 0),
            )
            .with_primary("expected here")
            .with_help("a .fis file starts with `[System]`, naming its type and methods"),
        );
        return Err(b.errors);
    };
    for s in &sections {
        let known = matches!(s.name.text, "System" | "Rules")
            || indexed(s.name.text, "Input").is_some()
            || indexed(s.name.text, "Output").is_some();
        if !known {
            b.error(
                Diagnostic::new(
                    Code::ImportSyntax,
                    format!("unknown section `[{}]`", s.name.text),
                    s.name.span,
                )
                .with_primary("not a .fis section")
                .with_help("the sections are `[System]`, `[InputN]`, `[OutputN]` and `[Rules]`"),
            );
        }
    }
    let sugeno = match b.text(system, "Type") {
        Some(t) if t.text.eq_ignore_ascii_case("mamdani") => false,
        Some(t) if t.text.eq_ignore_ascii_case("sugeno") => true,
        Some(t) => {
            b.error(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    format!("system type `{}` cannot be read", t.text),
                    t.span,
                )
                .with_primary("unknown type")
                .with_help("a .fis system is `mamdani` or `sugeno`"),
            );
            // Everything after depends on the type: one error, not one per output function.
            return Err(b.errors);
        }
        None => false,
    };
    let mut names = Names::default();
    let name = match b.text(system, "Name") {
        Some(n) if !n.text.is_empty() => names.unique(n, "system", &[]),
        _ => crate::formats::fll::read::stem_name(&file.name),
    };
    let name_span = b.entry(system, "Name").map_or(Span::default(), |t| t.span);
    let and = b.method(system, "AndMethod", TNORMS, "min");
    let or = b.method(system, "OrMethod", SNORMS, "max");
    let (implication, aggregation) = if sugeno {
        for key in ["ImpMethod", "AggMethod"] {
            b.sugeno_ignores(system, key);
        }
        (Implication::Min, Aggregation::Sum)
    } else {
        (
            b.method(system, "ImpMethod", IMPLICATIONS, "min"),
            b.method(system, "AggMethod", AGGREGATIONS, "max"),
        )
    };
    let defuzzifier = b.method(
        system,
        "DefuzzMethod",
        DEFUZZIFIERS,
        if sugeno { "wtaver" } else { "centroid" },
    );
    let defuzz_span = b.entry(system, "DefuzzMethod").map(|t| t.span);
    if let Some(span) = defuzz_span {
        match defuzzifier {
            Defuzzifier::Bisector => b.note(span, "this reading follows MATLAB's bisector (the first sample where the running sum of the samples reaches half their total); Octave's fuzzy-logic-toolkit 0.4.6 returns that sample's index instead of its value".into()),
            Defuzzifier::SmallestOfMaximum | Defuzzifier::LargestOfMaximum => b.note(span, "this reading takes the least or greatest maximising value, as Octave's fuzzy-logic-toolkit does; MATLAB takes the maximiser smallest or largest in magnitude, which differs on a range that straddles 0".into()),
            _ => {}
        }
    }
    match defuzz_span {
        Some(span) if defuzzifier.is_weighted() != sugeno => b.error(
            Diagnostic::new(
                Code::ImportUnsupported,
                format!(
                    "a {} system cannot be defuzzified this way",
                    if sugeno { "sugeno" } else { "mamdani" }
                ),
                span,
            )
            .with_primary("wrong kind of defuzzifier")
            .with_help(if sugeno {
                "a sugeno system is defuzzified by `wtaver` or `wtsum`"
            } else {
                "a mamdani system is defuzzified by `centroid`, `bisector`, `mom`, `som` or `lom`"
            }),
        ),
        _ => {}
    }
    for key in system.entries.iter().map(|(k, _)| k) {
        const KNOWN: [&str; 12] = [
            "Name",
            "Type",
            "Version",
            "NumInputs",
            "NumOutputs",
            "NumRules",
            "AndMethod",
            "OrMethod",
            "ImpMethod",
            "AggMethod",
            "DefuzzMethod",
            "DisableStructuralChecks",
        ];
        if !KNOWN.contains(&key.text) {
            b.error(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    format!("`{}` in `[System]` cannot be read", key.text),
                    key.span,
                )
                .with_primary("unknown key")
                .with_help(format!("`[System]` holds {}", KNOWN.join(", "))),
            );
        }
    }
    let input_sections = numbered(&sections, "Input");
    let output_sections = numbered(&sections, "Output");
    b.count(
        system,
        "NumInputs",
        input_sections.len(),
        "[InputN] sections",
    );
    b.count(
        system,
        "NumOutputs",
        output_sections.len(),
        "[OutputN] sections",
    );
    let mut taken: Vec<String> = Vec::new();
    let mut inputs: Vec<Variable> = Vec::new();
    for s in &input_sections {
        let v = b.variable(s, &mut names, Role::Input, 0, &taken);
        taken.push(v.name.clone());
        inputs.push(v);
    }
    let outputs: Vec<Output> = output_sections
        .iter()
        .map(|s| {
            let role = if sugeno { Role::Sugeno } else { Role::Mamdani };
            let variable = b.variable(s, &mut names, role, inputs.len(), &taken);
            taken.push(variable.name.clone());
            let range = variable.range;
            let sampled = !defuzzifier.is_weighted();
            Output {
                variable,
                defuzzifier,
                // MATLAB's rule where no rule fires: the middle of the output's range.
                default: 0.5 * (range.lo + range.hi),
                hold: false,
                defuzzifier_span: defuzz_span,
                default_span: None,
                resolution: sampled.then_some(SAMPLES),
                grid: Grid::Endpoints,
                // MATLAB leaves a Sugeno value where the rules put it, in range or not.
                clamp: !sugeno,
                // One aggMethod for the whole system.
                aggregation: None,
            }
        })
        .collect();
    let rules = match sections.iter().find(|s| s.name.text == "Rules") {
        Some(s) => {
            let rules: Vec<Rule> = s
                .lines
                .iter()
                .filter_map(|l| b.rule(*l, &inputs, &outputs))
                .collect();
            b.count(system, "NumRules", s.lines.len(), "rules in `[Rules]`");
            rules
        }
        None => Vec::new(),
    };
    if (inputs.is_empty() || outputs.is_empty()) && b.errors.is_empty() {
        b.error(
            Diagnostic::new(
                Code::MissingVariables,
                format!(
                    "system `{name}` has no {} variable",
                    if inputs.is_empty() { "input" } else { "output" }
                ),
                name_span,
            )
            .with_primary("in this system")
            .with_help("add an `[Input1]` and an `[Output1]` section"),
        );
    }
    let controller = Controller {
        name,
        name_span,
        doc: Vec::new(),
        inputs,
        outputs,
        operators: Operators {
            and,
            or,
            implication,
            aggregation,
        },
        rules,
        tunables: Vec::new(),
        span: Span::new(0, file.text.len()),
    };
    let mut errors = b.errors;
    if errors.is_empty() {
        errors.extend(crate::check::check(std::slice::from_ref(&controller)));
    }
    if errors.is_empty() {
        let mut notes = b.notes;
        notes.extend(names.notes);
        notes.sort_by_key(|n| n.span.start);
        Ok(Import {
            controllers: vec![controller],
            notes,
        })
    } else {
        Err(crate::formats::merge_repeats(errors))
    }
}

/// `Input3` -> 3.
fn indexed(name: &str, prefix: &str) -> Option<usize> {
    name.strip_prefix(prefix)?.parse().ok().filter(|n| *n >= 1)
}

/// The `[PrefixN]` sections in the order of N.
fn numbered<'s, 'a>(sections: &'s [Section<'a>], prefix: &str) -> Vec<&'s Section<'a>> {
    let mut found: Vec<(usize, &Section<'a>)> = sections
        .iter()
        .filter_map(|s| Some((indexed(s.name.text, prefix)?, s)))
        .collect();
    found.sort_by_key(|(n, _)| *n);
    found.into_iter().map(|(_, s)| s).collect()
}

/// What a variable section holds.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Input,
    Mamdani,
    Sugeno,
}

/// Names as `.fz` can write them: each other name rewritten once, with a note.
#[derive(Default)]
struct Names {
    notes: Vec<Note>,
}

impl Names {
    /// `raw` as a `.fz` name, unique among `taken`.
    fn unique(&mut self, raw: Tok<'_>, what: &str, taken: &[String]) -> String {
        let mut name = crate::formats::fz_name(raw.text);
        let base = name.clone();
        let mut k = 2;
        while taken.contains(&name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        if name != raw.text {
            self.notes.push(Note {
                span: raw.span,
                message: format!(
                    "the {what} name `{}` is not a .fz name: read as `{name}`",
                    raw.text
                ),
                format: "fis",
            });
        }
        name
    }
}

struct Builder {
    errors: Vec<Diagnostic>,
    notes: Vec<Note>,
    /// Variables with a membership function already refused: a rule's index into them is
    /// not reported again.
    refused: std::collections::BTreeSet<String>,
}

impl Builder {
    fn error(&mut self, d: Diagnostic) {
        self.errors.push(d);
    }

    fn note(&mut self, span: Span, message: String) {
        self.notes.push(Note {
            span,
            message,
            format: "fis",
        });
    }

    fn entry<'a>(&self, s: &Section<'a>, key: &str) -> Option<Tok<'a>> {
        s.entries
            .iter()
            .find(|(k, _)| k.text == key)
            .map(|(_, v)| *v)
    }

    /// A quoted value; an error when it is not quoted.
    fn text<'a>(&mut self, s: &Section<'a>, key: &str) -> Option<Tok<'a>> {
        let value = self.entry(s, key)?;
        match string(value) {
            Some((inner, _)) => Some(inner),
            None => {
                self.error(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        format!("`{key}` is not a quoted string"),
                        value.span,
                    )
                    .with_primary("expected `'...'`")
                    .with_help(format!("write it `{key}='...'`")),
                );
                None
            }
        }
    }

    /// A method by its MATLAB (or Octave toolkit) name.
    fn method<T: Copy + Default>(
        &mut self,
        s: &Section<'_>,
        key: &str,
        table: &[(&str, T)],
        default: &str,
    ) -> T {
        let Some(value) = self.text(s, key) else {
            let fallback = table.iter().find(|(n, _)| *n == default);
            return fallback.map_or(T::default(), |(_, v)| *v);
        };
        if let Some((_, v)) = table.iter().find(|(n, _)| *n == value.text) {
            return *v;
        }
        let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
        let help = match did_you_mean(value.text, names.iter().copied()) {
            Some(close) => format!(
                "did you mean `{close}`? `{key}` is one of {}",
                names.join(", ")
            ),
            None => format!("`{key}` is one of {}", names.join(", ")),
        };
        self.error(
            Diagnostic::new(
                Code::ImportUnsupported,
                format!("`{key}='{}'` cannot be read", value.text),
                value.span,
            )
            .with_primary("no .fz counterpart")
            .with_help(help),
        );
        T::default()
    }

    /// A note where MATLAB and the Octave toolkit differ on a Sugeno method we follow MATLAB on.
    fn sugeno_ignores(&mut self, s: &Section<'_>, key: &str) {
        let Some(value) = self.text(s, key) else {
            return;
        };
        let toolkit = match key {
            "AggMethod" if value.text != "sum" => {
                "; Octave's fuzzy-logic-toolkit instead merges conclusions at one value with it, which differs where two firing rules conclude the same value"
            }
            "AggMethod" | "ImpMethod" => return,
            _ => "",
        };
        self.note(
            value.span,
            format!(
                "MATLAB ignores `{key}` in a sugeno system (each rule's value is weighted by its own firing strength), and so does this reading{toolkit}"
            ),
        );
    }

    /// Checks a `NumX = n` entry against what the file holds.
    fn count(&mut self, s: &Section<'_>, key: &str, found: usize, what: &str) {
        let Some(value) = self.entry(s, key) else {
            return;
        };
        if value.text.parse::<usize>().ok() != Some(found) {
            self.error(
                Diagnostic::new(
                    Code::ImportConflict,
                    format!("`{key}={}` but the file has {found} {what}", value.text),
                    value.span,
                )
                .with_primary("does not match the file")
                .with_help(format!("set `{key}={found}`")),
            );
        }
    }

    fn variable(
        &mut self,
        s: &Section<'_>,
        names: &mut Names,
        role: Role,
        inputs: usize,
        taken: &[String],
    ) -> Variable {
        let name = match self.text(s, "Name") {
            Some(n) => names.unique(n, "variable", taken),
            None => {
                self.error(
                    Diagnostic::new(
                        Code::ImportMissing,
                        format!("`[{}]` has no `Name`", s.name.text),
                        s.name.span,
                    )
                    .with_primary("unnamed variable")
                    .with_help("add `Name='...'`"),
                );
                String::new()
            }
        };
        let range = match self.entry(s, "Range").map(|v| (v, vector(v))) {
            Some((_, Some(r)))
                if r.len() == 2 && r[0].0 < r[1].0 && r.iter().all(|x| x.0.is_finite()) =>
            {
                Range {
                    lo: r[0].0,
                    hi: r[1].0,
                    span: r[0].1.span.join(r[1].1.span),
                }
            }
            Some((v, _)) => {
                self.error(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        "a range that is not `[lo hi]` with lo < hi",
                        v.span,
                    )
                    .with_primary("bad range")
                    .with_help("write it `Range=[0 10]`"),
                );
                Range {
                    lo: 0.0,
                    hi: 1.0,
                    span: v.span,
                }
            }
            None => {
                self.error(
                    Diagnostic::new(
                        Code::ImportMissing,
                        format!("`[{}]` has no `Range`", s.name.text),
                        s.name.span,
                    )
                    .with_primary("no range")
                    .with_help("add `Range=[lo hi]`"),
                );
                Range {
                    lo: 0.0,
                    hi: 1.0,
                    span: s.name.span,
                }
            }
        };
        let mut mfs: Vec<(usize, Tok<'_>, Tok<'_>)> = Vec::new();
        for (k, v) in &s.entries {
            match k.text {
                "Name" | "Range" | "NumMFs" => {}
                _ => match indexed(k.text, "MF") {
                    Some(n) => mfs.push((n, *k, *v)),
                    None => self.error(
                        Diagnostic::new(
                            Code::ImportUnsupported,
                            format!("`{}` in `[{}]` cannot be read", k.text, s.name.text),
                            k.span,
                        )
                        .with_primary("unknown key")
                        .with_help(
                            "a variable holds `Name`, `Range`, `NumMFs` and `MF1`, `MF2`, ...",
                        ),
                    ),
                },
            }
        }
        mfs.sort_by_key(|m| m.0);
        self.count(s, "NumMFs", mfs.len(), "membership functions");
        let mut terms: Vec<Term> = Vec::new();
        for (_, _, value) in mfs {
            match self.term(value, names, &terms, role, inputs, range) {
                Some(t) => terms.push(t),
                None => {
                    self.refused.insert(name.clone());
                }
            }
        }
        Variable {
            name,
            name_span: self.entry(s, "Name").map_or(s.name.span, |t| t.span),
            doc: Vec::new(),
            range,
            unit: None,
            terms,
        }
    }

    /// `'name':'type',[params]`.
    fn term(
        &mut self,
        value: Tok<'_>,
        names: &mut Names,
        terms: &[Term],
        role: Role,
        inputs: usize,
        range: Range,
    ) -> Option<Term> {
        let bad = |b: &mut Self, span| {
            b.error(
                Diagnostic::new(
                    Code::ImportSyntax,
                    "a membership function that is not `'name':'type',[params]`",
                    span,
                )
                .with_primary("cannot read this")
                .with_help("write it `MF1='low':'trimf',[0 0 5]`"),
            );
        };
        let Some((raw_name, rest)) = string(value) else {
            bad(self, value.span);
            return None;
        };
        let Some(rest) = rest.text.strip_prefix(':').map(|r| {
            value
                .slice(value.text.len() - r.len()..value.text.len())
                .trim()
        }) else {
            bad(self, value.span);
            return None;
        };
        let Some((kind, rest)) = string(rest) else {
            bad(self, rest.span);
            return None;
        };
        let params_tok = match rest.text.strip_prefix(',') {
            Some(r) => rest
                .slice(rest.text.len() - r.len()..rest.text.len())
                .trim(),
            None => rest,
        };
        let Some(params) = vector(params_tok) else {
            bad(self, params_tok.span);
            return None;
        };
        let taken: Vec<String> = terms.iter().map(|t| t.name.clone()).collect();
        let name = names.unique(raw_name, "membership function", &taken);
        let p: Vec<f64> = params.iter().map(|p| p.0).collect();
        let shape = self.shape(kind, &p, params_tok, role, inputs, range)?;
        Some(Term {
            name,
            name_span: raw_name.span,
            doc: Vec::new(),
            shape,
            shape_span: kind.span.join(params_tok.span),
        })
    }

    fn shape(
        &mut self,
        kind: Tok<'_>,
        p: &[f64],
        at: Tok<'_>,
        role: Role,
        inputs: usize,
        range: Range,
    ) -> Option<Shape> {
        let sugeno_kind = matches!(kind.text, "constant" | "linear");
        if sugeno_kind != (role == Role::Sugeno) {
            let help = match role {
                Role::Sugeno => "a sugeno output's functions are `constant` and `linear`",
                _ => "`constant` and `linear` belong to sugeno outputs",
            };
            self.error(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    format!(
                        "a `{}` function on {}",
                        kind.text,
                        match role {
                            Role::Input => "an input",
                            Role::Mamdani => "a mamdani output",
                            Role::Sugeno => "a sugeno output",
                        }
                    ),
                    kind.span,
                )
                .with_primary("not allowed here")
                .with_help(help),
            );
            return None;
        }
        let arity = match kind.text {
            "trimf" | "gbellmf" => 3,
            "trapmf" | "gauss2mf" | "dsigmf" | "psigmf" | "pimf" => 4,
            "gaussmf" | "sigmf" | "smf" | "zmf" | "linsmf" | "linzmf" => 2,
            // fuzzylite's own .fis names for its shapes.
            "rampmf" | "rectmf" | "concavemf" | "cosinemf" | "spikemf" => 2,
            "discretemf" if p.len() >= 2 && p.len().is_multiple_of(2) => p.len(),
            "constant" => 1,
            "linear" => inputs + 1,
            other => {
                let known = [
                    "trimf",
                    "trapmf",
                    "gaussmf",
                    "gauss2mf",
                    "gbellmf",
                    "sigmf",
                    "dsigmf",
                    "psigmf",
                    "smf",
                    "zmf",
                    "pimf",
                    "linsmf",
                    "linzmf",
                    "constant",
                    "linear",
                    "rampmf",
                    "rectmf",
                    "concavemf",
                    "cosinemf",
                    "spikemf",
                    "discretemf",
                ];
                let help = match did_you_mean(other, known.iter().copied()) {
                    Some(close) => format!(
                        "did you mean `{close}`? the functions are {}",
                        known.join(", ")
                    ),
                    None => format!("the functions read are {}", known.join(", ")),
                };
                self.error(
                    Diagnostic::new(
                        Code::ImportUnsupported,
                        format!("membership function `{other}` cannot be read"),
                        kind.span,
                    )
                    .with_primary("unknown function")
                    .with_help(help),
                );
                return None;
            }
        };
        if p.len() != arity {
            self.error(
                Diagnostic::new(
                    Code::ImportSyntax,
                    format!("`{}` takes {arity} parameters, not {}", kind.text, p.len()),
                    at.span,
                )
                .with_primary("wrong number of parameters")
                .with_help(if kind.text == "linear" {
                    "a linear output function has one coefficient per input and then the constant"
                } else {
                    "see MATLAB's documentation of the function for its parameters"
                }),
            );
            return None;
        }
        Some(match kind.text {
            "trimf" => Shape::Triangle {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            "trapmf" => Shape::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            "gaussmf" => Shape::Gauss {
                mean: p[1],
                sigma: p[0],
            },
            "gauss2mf" => Shape::Gauss2 {
                mean1: p[1],
                sigma1: p[0],
                mean2: p[3],
                sigma2: p[2],
            },
            "gbellmf" => Shape::Bell {
                center: p[2],
                width: p[0],
                slope: p[1],
            },
            "sigmf" => Shape::Sigmoid {
                inflection: p[1],
                slope: p[0],
            },
            "psigmf" => Shape::PSigmoid {
                left: p[1],
                rising: p[0],
                falling: p[2],
                right: p[3],
            },
            "dsigmf" => {
                let shape = Shape::DSigmoid {
                    left: p[1],
                    rising: p[0],
                    falling: p[2],
                    right: p[3],
                };
                // MATLAB and Octave take max(0, s1 - s2), ours |s1 - s2|: the same wherever the
                // first sigmoid is the larger.
                if super::dsigmf_goes_negative(&shape, range) {
                    self.error(
                        Diagnostic::new(
                            Code::ImportUnsupported,
                            "this `dsigmf` falls below 0 in the range, where MATLAB takes 0 and `dsigmoid` the absolute value",
                            at.span,
                        )
                        .with_primary("the second sigmoid exceeds the first")
                        .with_help("`dsigmoid` is |s1 - s2|; only a dsigmf whose first sigmoid is the larger over the range reads exactly"),
                    );
                    return None;
                }
                shape
            }
            "smf" => Shape::S {
                start: p[0],
                end: p[1],
            },
            "zmf" => Shape::Z {
                start: p[0],
                end: p[1],
            },
            "pimf" => Shape::Pi {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            "linsmf" => Shape::Ramp {
                start: p[0],
                end: p[1],
            },
            "linzmf" => Shape::Ramp {
                start: p[1],
                end: p[0],
            },
            "rampmf" => Shape::Ramp {
                start: p[0],
                end: p[1],
            },
            "rectmf" => Shape::Rectangle {
                start: p[0],
                end: p[1],
            },
            "concavemf" => Shape::Concave {
                inflection: p[0],
                end: p[1],
            },
            "cosinemf" => Shape::Cosine {
                center: p[0],
                width: p[1],
            },
            "spikemf" => Shape::Spike {
                center: p[0],
                width: p[1],
            },
            "discretemf" => Shape::Points(p.chunks(2).map(|xy| (xy[0], xy[1])).collect()),
            "constant" => Shape::Constant { value: p[0] },
            _ => Shape::Linear {
                coefficients: p[..inputs].to_vec(),
                constant: p[inputs],
            },
        })
    }

    /// `a1 a2 ..., c1 c2 ... (w) : connection`.
    fn rule(&mut self, line: Tok<'_>, inputs: &[Variable], outputs: &[Output]) -> Option<Rule> {
        let bad = |b: &mut Self, message: String, span: Span, help: &str| {
            b.error(
                Diagnostic::new(Code::ImportSyntax, message, span)
                    .with_primary("cannot read this rule")
                    .with_help(help.to_string()),
            );
        };
        let format_help = "a rule is written `1 2, 3 (1) : 1`: one term index per input, a comma, one per output, the weight in parentheses, then 1 for and or 2 for or";
        let text = line.text;
        let (Some(open), Some(close), Some(colon)) =
            (text.find('('), text.find(')'), text.rfind(':'))
        else {
            bad(
                self,
                "a rule without `(weight) : connection`".into(),
                line.span,
                format_help,
            );
            return None;
        };
        if !(open < close && close < colon) {
            bad(
                self,
                "a rule without `(weight) : connection`".into(),
                line.span,
                format_help,
            );
            return None;
        }
        let head = line.slice(0..open);
        let weight_tok = line.slice(open + 1..close).trim();
        let connection_tok = line.slice(colon + 1..text.len()).trim();
        let (antecedent_tok, consequent_tok) = match head.text.find(',') {
            Some(comma) => (head.slice(0..comma), head.slice(comma + 1..head.text.len())),
            None => {
                // MATLAB also reads rules without the comma: inputs first, then outputs.
                let all = numbers(head)?;
                let split = inputs.len().min(all.len());
                let end = all
                    .get(split)
                    .map_or(head.text.len(), |t| t.1.span.start - head.span.start);
                (head.slice(0..end), head.slice(end..head.text.len()))
            }
        };
        let (Some(antecedents), Some(consequents)) =
            (numbers(antecedent_tok), numbers(consequent_tok))
        else {
            bad(
                self,
                "a rule with something other than numbers".into(),
                line.span,
                format_help,
            );
            return None;
        };
        if antecedents.len() != inputs.len() || consequents.len() != outputs.len() {
            bad(
                self,
                format!(
                    "a rule with {} input and {} output indices for {} inputs and {} outputs",
                    antecedents.len(),
                    consequents.len(),
                    inputs.len(),
                    outputs.len()
                ),
                line.span,
                format_help,
            );
            return None;
        }
        let weight = match weight_tok.text.parse::<f64>() {
            Ok(w) if (0.0..=1.0).contains(&w) => w,
            _ => {
                bad(
                    self,
                    format!(
                        "rule weight `{}` is not a number from 0 to 1",
                        weight_tok.text
                    ),
                    weight_tok.span,
                    format_help,
                );
                return None;
            }
        };
        let mut parts = Vec::new();
        for (j, (value, tok)) in antecedents.iter().enumerate() {
            if *value == 0.0 {
                continue;
            }
            let (index, hedges) = self.index_and_hedges(*value, *tok, &inputs[j], "input")?;
            parts.push(Expr::Is {
                input: InputId(j as u32),
                hedges,
                term: TermId(index as u32),
                span: tok.span,
            });
        }
        let antecedent = match parts.len() {
            0 => {
                bad(
                    self,
                    "a rule with no condition (every input index is 0)".into(),
                    antecedent_tok.span,
                    "give at least one input a term index",
                );
                return None;
            }
            1 => parts.pop()?,
            _ => match connection_tok.text {
                "1" => Expr::And(parts, antecedent_tok.span),
                "2" => Expr::Or(parts, antecedent_tok.span),
                other => {
                    bad(
                        self,
                        format!("connection `{other}` is neither 1 (and) nor 2 (or)"),
                        connection_tok.span,
                        format_help,
                    );
                    return None;
                }
            },
        };
        let mut conclusions = Vec::new();
        for (k, (value, tok)) in consequents.iter().enumerate() {
            if *value == 0.0 {
                continue;
            }
            let (index, hedges) =
                self.index_and_hedges(*value, *tok, &outputs[k].variable, "output")?;
            // The toolkit raises a sugeno conclusion's firing strength to 1 / power (`.2` is a
            // square root, `somewhat` on the activation); a mamdani one hedges the term's
            // membership instead, which `.fz` has no way to say, and `-` negates it.
            let weighted = outputs[k].defuzzifier.is_weighted();
            let on_activation: Option<Vec<Hedge>> = hedges
                .iter()
                .map(|h| match h {
                    Hedge::Very if weighted => Some(Hedge::Somewhat),
                    Hedge::Somewhat if weighted => Some(Hedge::Very),
                    Hedge::Power(p) if weighted => Some(Hedge::Power(1.0 / p)),
                    _ => None,
                })
                .collect();
            let Some(hedges) = on_activation else {
                self.error(
                    Diagnostic::new(Code::ImportUnsupported, "a negated conclusion, or a hedged mamdani conclusion, cannot be read", tok.span)
                        .with_primary("hedge or `-` on an output index")
                        .with_help("a sugeno conclusion takes hedges (`.2`, `.05`, `.3`, ...); a mamdani one none, and no conclusion a `-`"),
                );
                return None;
            };
            conclusions.push(Consequent {
                output: OutputId(k as u32),
                hedges,
                term: TermId(index as u32),
                weight,
                span: tok.span,
            });
        }
        if conclusions.is_empty() {
            self.note(
                line.span,
                "this rule concludes nothing (every output index is 0) and is left out".into(),
            );
            return None;
        }
        Some(Rule {
            doc: Vec::new(),
            antecedent,
            consequents: conclusions,
            span: line.span,
            origin: RuleOrigin::Written,
        })
    }

    /// A term index as the Octave toolkit reads it: a minus for `not`, and a fraction for a
    /// power hedge (`.2` squares, `.05` takes the square root).
    fn index_and_hedges(
        &mut self,
        value: f64,
        tok: Tok<'_>,
        v: &Variable,
        what: &str,
    ) -> Option<(usize, Vec<Hedge>)> {
        let not = value < 0.0;
        let magnitude = value.abs();
        let index = magnitude.trunc();
        let power = (100.0 * (magnitude - index)).round() / 10.0;
        if self.refused.contains(&v.name) {
            return None;
        }
        if index < 1.0 || index as usize > v.terms.len() {
            self.error(
                Diagnostic::new(
                    Code::UnknownTerm,
                    format!("{what} `{}` has no membership function {}", v.name, index),
                    tok.span,
                )
                .with_primary("no such term")
                .with_help(format!(
                    "`{}` has {} membership functions",
                    v.name,
                    v.terms.len()
                )),
            );
            return None;
        }
        let mut hedges = Vec::new();
        if not {
            hedges.push(Hedge::Not);
        }
        match power {
            0.0 => {}
            2.0 => hedges.push(Hedge::Very),
            0.5 => hedges.push(Hedge::Somewhat),
            // `.3` cubes, `.4` raises to the fourth, `.25` to 2.5: `power(p)`.
            p => hedges.push(Hedge::Power(p)),
        }
        Some((index as usize - 1, hedges))
    }
}

//! FLL output variables: aggregation, defuzzifier and resolution, default, lock-previous.

use super::read::{
    Builder, ReadOutput, Section, AGGREGATIONS, DEFAULT_RESOLUTION, DEFUZZIFIERS, SNORMS, TNORMS,
};
use super::{number, terms};
use crate::diag::{Code, Diagnostic};
use crate::ir::*;
use crate::span::Span;

impl Builder {
    /// A weighted output's inference from its terms, as fuzzylite's `WeightedAverage` and
    /// `WeightedSum` read them: Takagi-Sugeno (`constant`, `linear`) or Tsukamoto (monotonic
    /// membership terms); `Automatic` takes whichever every term is. A term of the other kind
    /// (or a non-monotonic membership term) is refused: fuzzylite would take its membership at
    /// the activation, a number with no meaning in `.fz`.
    fn weighted_kind(&mut self, variable: &Variable, kind: &str, span: Span) {
        // A formula is a Takagi-Sugeno value, as fuzzylite infers `Function` terms.
        let sugeno = variable
            .terms
            .iter()
            .all(|t| t.shape.is_sugeno() || matches!(t.shape, Shape::Function(_)));
        let tsukamoto = variable.terms.iter().all(|t| t.shape.is_monotonic());
        let fits = match kind {
            "TakagiSugeno" => sugeno,
            "Tsukamoto" => tsukamoto,
            _ => sugeno || tsukamoto,
        };
        if !fits {
            self.unsupported(
                format!(
                    "weighted output `{}` with {} terms ({kind})",
                    variable.name,
                    if kind == "Tsukamoto" || !sugeno && variable.terms.iter().any(|t| t.shape.is_monotonic()) {
                        "mixed or non-monotonic"
                    } else {
                        "membership"
                    }
                ),
                span,
                "`.fz` weighted outputs take constant or linear terms (Takagi-Sugeno) or only monotonic ones, `ramp`, `sigmoid`, `s`, `z`, `concave` (Tsukamoto)",
            );
        }
    }

    /// An output, its aggregation (if named) and where a Mamdani-only setting was written.
    pub(super) fn output(&mut self, s: &Section<'_>, inputs: usize) -> ReadOutput {
        let variable = self.variable(s, inputs);
        let name = variable.name.clone();
        let mut defuzzifier = None;
        let mut resolution = None;
        let mut default = None;
        let mut hold = false;
        let mut aggregation = None;
        // Where `aggregation: none` was written, or the section when no aggregation was.
        let mut aggregation_span = Some(s.name.span);
        for (key, value) in &s.entries {
            match key.text {
                "enabled" | "range" | "lock-range" | "lock-valueInRange" => {}
                "aggregation" | "accumulation" => {
                    if value.text == "none" {
                        aggregation_span = Some(value.span);
                    } else {
                        // A name that does not map is reported here, not again as missing.
                        aggregation_span = None;
                        aggregation = self
                            .named(
                                *value,
                                AGGREGATIONS,
                                "aggregation",
                                TNORMS.iter().map(|t| t.0).chain(SNORMS.iter().map(|t| t.0)),
                            )
                            .map(|a| (a, value.span));
                    }
                }
                "defuzzifier" => {
                    let words = value.words();
                    let Some(first) = words.first() else {
                        continue;
                    };
                    let Some(d) =
                        self.named(*first, DEFUZZIFIERS, "defuzzifier", std::iter::empty())
                    else {
                        continue;
                    };
                    defuzzifier = Some((d, value.span));
                    match (d.is_weighted(), words.get(1)) {
                        (false, Some(n)) => match number(n.text) {
                            Some(r) if r.fract() == 0.0 && (2.0..=100_000.0).contains(&r) => {
                                resolution = Some(r as u32)
                            }
                            _ => self.error(
                                Diagnostic::new(
                                    Code::BadResolution,
                                    format!(
                                        "resolution `{}` is not a whole number from 2 to 100000",
                                        n.text
                                    ),
                                    n.span,
                                )
                                .with_primary("bad resolution"),
                            ),
                        },
                        (false, None) => {
                            resolution = Some(DEFAULT_RESOLUTION);
                            self.note(value.span, format!(
                                "output `{name}`: no resolution stated; read as {DEFAULT_RESOLUTION}, pyfuzzylite 8's default (fuzzylite 6 would take 100)"
                            ));
                        }
                        (true, Some(kind))
                            if ["TakagiSugeno", "Tsukamoto", "Automatic"].contains(&kind.text) => {}
                        (true, Some(kind)) => self.error(
                            Diagnostic::new(
                                Code::UnknownSettingValue,
                                format!("`{}` is not a weighted defuzzifier type", kind.text),
                                kind.span,
                            )
                            .with_primary("unknown type")
                            .with_help("write `TakagiSugeno`, `Tsukamoto` or `Automatic`"),
                        ),
                        (true, None) => {}
                    }
                    if d.is_weighted() {
                        let kind = words.get(1).map_or("Automatic", |k| k.text);
                        self.weighted_kind(&variable, kind, value.span);
                    }
                    if matches!(d, Defuzzifier::Bisector | Defuzzifier::MeanOfMaximum) {
                        self.note(value.span, format!(
                            "output `{name}`: fuzzylite's {} differs from ours ({})",
                            first.text,
                            if d == Defuzzifier::Bisector {
                                "it sweeps from both ends by turns and interpolates; ours splits the sampled area in half"
                            } else {
                                "fuzzylite 6 averages the first plateau of maxima; ours, as pyfuzzylite 8, every sample at the maximum"
                            }
                        ));
                    }
                }
                "default" => match number(value.text) {
                    Some(d) => default = Some((d, value.span)),
                    None => self.error(terms::not_a_number(*value)),
                },
                // fuzzylite's previous value is `default = hold(v)`'s last value.
                "lock-previous" | "lock-previousValue" => hold = self.flag(*value) == Some(true),
                _ => self.unknown_key(
                    *key,
                    "an output variable",
                    &[
                        "enabled",
                        "range",
                        "lock-range",
                        "aggregation",
                        "defuzzifier",
                        "default",
                        "lock-previous",
                        "term",
                    ],
                ),
            }
        }
        let Some((defuzzifier, defuzzifier_span)) = defuzzifier else {
            self.error(
                Diagnostic::new(
                    Code::ImportSyntax,
                    format!("output `{name}` has no defuzzifier"),
                    s.name.span,
                )
                .with_primary("no `defuzzifier:` in this section")
                .with_help("fuzzylite cannot evaluate it either: add `defuzzifier: Centroid 100`"),
            );
            return (
                self.plain_output(variable, Defuzzifier::Centroid, None, None),
                aggregation,
                aggregation_span,
            );
        };
        // fuzzylite's default when none is written is NaN too.
        let default = default.or(Some((f64::NAN, s.name.span)));
        let mut out = self.plain_output(variable, defuzzifier, default, resolution);
        out.defuzzifier_span = Some(defuzzifier_span);
        out.clamp = !s.entries.iter().any(|(key, value)| {
            matches!(key.text, "lock-range" | "lock-valueInRange")
                && self.flag(*value) == Some(false)
        });
        out.hold = hold;
        // An unclamped weighted output never reads its range (MATLAB's Sugeno systems often
        // say `[0, 0]`, as pyfuzzylite 8's `juggler`): an empty one is widened by 1 each way,
        // which changes nothing it computes, so that `.fz`'s `lo < hi` holds.
        let range = &mut out.variable.range;
        if out.defuzzifier.is_weighted()
            && !out.clamp
            && range.lo == range.hi
            && range.lo.is_finite()
        {
            let (lo, hi) = (range.lo - 1.0, range.hi + 1.0);
            self.note(range.span, format!(
                "output `{name}`: its range [{0}, {0}] is empty, and fuzzylite never reads it (a weighted output with lock-range: false); read as [{1}, {2}]",
                crate::display::number(range.lo),
                crate::display::number(lo),
                crate::display::number(hi)
            ));
            range.lo = lo;
            range.hi = hi;
        }
        (out, aggregation, aggregation_span)
    }

    fn plain_output(
        &mut self,
        variable: Variable,
        defuzzifier: Defuzzifier,
        default: Option<(f64, Span)>,
        resolution: Option<u32>,
    ) -> Output {
        let range = variable.range;
        Output {
            defuzzifier,
            default: default.map_or(0.0_f64.max(range.lo).min(range.hi), |d| d.0),
            defuzzifier_span: None,
            default_span: default.map(|d| d.1),
            resolution,
            grid: Grid::Midpoints,
            clamp: true,
            hold: false,
            // Set from the output's `aggregation:` once the controller's is chosen.
            aggregation: None,
            variable,
        }
    }
}

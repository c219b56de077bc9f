//! Long descriptions of every code, for `fuzzc explain CODE`.
//!
//! Every lint's description ends with an example controller that triggers it; a test checks
//! that each example does.

use super::LintCode;
use crate::diag::Code;

/// The long description of a lint: what it finds, why it matters, how to fix or allow it.
pub fn lint_text(code: LintCode) -> &'static str {
    match code {
        LintCode::CoverageGap => {
            "For each output, the input space is searched for points where no rule concluding the \
output fires (every such rule's condition is 0). There the output silently takes its `default`.\n\n\
The search is exact when every term of the inputs involved is piecewise linear: each input's \
range is cut at every term vertex, and on each open interval between cuts every term is either \
0, strictly between 0 and 1, or 1 throughout. `not`, hedges, `and`/`or` with any operator and \
weights are evaluated over these classes (a rule fires where its strength is > 0; a conclusion \
`with 0` never fires). Inputs with a curved term (gauss, bell, sigmoid, ...) are sampled at \
their characteristic points and 400 evenly spaced points, so a gap narrower than the spacing can \
be missed. With `and = lukasiewicz` or `nilpotent`, or `or = bounded_sum` or `nilpotent_max`, \
whether a rule fires can depend on the degrees and not only on their classes; such cells are \
probed at a few points each, so a gap covering only part of a cell can be missed. The message \
gives the region's bounds and the help a witness point where no rule fires.\n\n\
In the example below, no rule fires for x in [4, 6]. Widen `low` or `high`, add a term for the middle, or, if the \
default is what you want there, allow the lint with a reason."
        }
        LintCode::AlwaysFires => {
            "A rule whose condition is 1 for every input in the ranges: its conclusion is added at \
full strength to every result, as a constant bias. The usual cause is an `or` of negations of \
terms that never overlap (`x is not low or x is not high` with `low` and `high` disjoint: at \
every x one of them is 0, so its negation is 1), or a term that is 1 across its whole range. \
The search is the coverage search's: it is exact for piecewise-linear terms and reports only \
rules certain to be 1 everywhere, so inputs with curved terms are not checked.\n\n\
Fix the condition (often `and` was meant), or allow the lint with a reason if a bias rule is \
intended."
        }
        LintCode::WeakDecision => {
            "Inputs where an output is decided only by conclusions of tiny degree: the strongest \
rule concluding it fires below a threshold (0.01 by default; `--weak-below X` on the command \
line, 0 turns the lint off), though not at 0 (that is FZW0101). Curved terms are never 0, so a \
missing table cell or an uncovered corner is not a gap but is decided by the terms' far tails: \
the output there jumps with the slightest change of the input, and noise decides it. The degree \
is the firing strength times the conclusion's weight.\n\n\
The search covers a grid of each input's term breakpoints, the midpoints between them, the \
range ends and evenly spaced points for curved terms (thinned to a fixed budget of rule \
evaluations on large rule bases), then descends along each input from the weakest grid point. \
The message gives the point found, so every finding is true (`fuzzc eval --trace` there shows \
the rules' strengths); a weak spot narrower than the grid can be missed. Outputs with a FZW0101 \
gap are not searched.\n\n\
Add the missing rule or cell, widen the terms, or allow the lint with a reason."
        }
        LintCode::CoverageApproximate => {
            "With `and = lukasiewicz` or `nilpotent`, or `or = bounded_sum` or `nilpotent_max`, \
whether a rule fires can depend on the degrees and not only on which terms are 0, partial or \
1, so the exact cell analysis of FZW0101 cannot decide some boxes of the input space. Those boxes \
are probed at a few points each, and the whole space is searched as for FZW0105; a point found \
where no rule fires is reported as FZW0101 with that point. When neither finds a gap, this note \
says that the absence of FZW0101 is not a proof: a gap smaller than the probes' spacing can be \
missed. It names how many boxes were probed and the weakest point found.\n\n\
`and = min` and `or = max` (or any operators whose result is 0 only when an operand is) make \
the analysis exact; otherwise allow the note with a reason once the weakest point is acceptable."
        }
        LintCode::ChainNotAnalysed => {
            "A condition may read an output (`if power is low then inverse is high`): how far the \
rules above have concluded that term so far. The lints that reason over the input space (FZW0101 \
coverage gaps, FZW0105 weak decisions, FZW0201 and the partition notes, the rule relations of \
FZW0401-FZW0403) see such a read as the condition of the rules above that conclude the term, which \
gives the same firing strength at every input when each of them concludes it at weight 1 without \
hedges and, if there are several, the aggregation folds them as `or` does (`max` with `max`, \
`probsum` with `probsum`, ...). When that does not hold (a weight or a hedge on one of those \
conclusions, a hedged read, no rule above concluding the term, or an aggregation unlike `or`), the \
strength is not a condition on the inputs, so those lints skip the controller rather than report \
what could be false, and this note says so, at the first such read, with the reason. The term, \
table and operator lints still run.\n\n\
Drop the weight or hedge, set `or` to match the aggregation, or allow the note with a reason."
        }
        LintCode::TableNotMonotone => {
            "Opt-in (`--warn FZW0503`, `--deny FZW0503` or `// fuzzc: deny(FZW0503)`): a rule table \
whose conclusions do not move one way along an input. With each input's terms and the output's \
terms in the order of their peaks (a singleton's or constant's value), a monotone controller \
(a PD law, most tracking controllers) has a table that rises, or falls, along every row and \
every column; a cell that goes against the table's trend is often a typo, and makes the \
control surface fold back. Each row's and each column's neighbouring filled cells are \
compared; the trend along an input is the sign of the sum of all its steps, and the first \
step against it is reported with the count. Tables with a linear Sugeno term are not \
checked.\n\n\
Fix the cell, or allow the lint with a reason where the surface is meant to turn (a \
non-monotone law, such as a dead band that pulls back)."
        }
        LintCode::NeverFires => {
            "A rule whose condition is 0 for every input in the ranges: it never contributes. \
Typical causes are `and` between two terms of one input that do not overlap, or a term that \
lies outside its range. Decided exactly for piecewise-linear terms, by sampling otherwise.\n\n\
In the example below, `low` and `high` only meet at x = 5, where both are 0."
        }
        LintCode::ZeroWeight => {
            "A conclusion `with 0`: its activation is always 0, so it never changes the output."
        }
        LintCode::PartitionHole => {
            "Points of an input's range where every term of the input is 0. An input there makes \
every proposition about it false (and every `not` proposition true), which is rarely meant. \
Point holes count too: two triangles whose feet just touch leave the touching point uncovered. \
Outputs are not checked: their terms only need to cover the values the output should take."
        }
        LintCode::TermOutsideRange => {
            "A term that never reaches full membership inside its variable's range: it is 0 \
everywhere in the range, or (inputs) its peak lies outside the range, or (singletons, \
constants) its value lies outside. Inputs are clamped to their range, so the part of a term \
outside it is never seen. Outer terms that are 1 at the range end (shoulders) are fine and are \
not reported. Curved terms are reported when they stay below 0.9 inside the range.\n\n\
In the example below, `high` peaks at 12, but x never exceeds 10: it is at most 0.714."
        }
        LintCode::OutputTermClipped => {
            "An output term whose peak lies outside the output range. Implied sets are cut at the \
range ends, so the term's most important part never counts and the output is pulled inward."
        }
        LintCode::OutputFlankClipped => {
            "A note for area defuzzifiers (`centroid`, `bisector`): an output term reaches past the \
output range, and the range cuts it. The output then never reaches that end of its range: the \
message gives the value the term yields alone, fully active. This is the classic design of \
symmetric controllers (and often intended); if the output must reach the end, centre the outer \
term on the end and extend the range by half its width, or use a maximum defuzzifier.\n\n\
In the example below, `y` stays within [-0.6667, 0.6667]."
        }
        LintCode::PartitionSum => {
            "A note: the memberships of an input's terms sum to less than 0.5 (where some term is \
positive) or more than 1.5 at some point. Partitions whose memberships sum to about 1 (Ruspini \
partitions: neighbouring triangles crossing at 0.5) make every input belong to the terms in \
proportion and keep the control surface smooth."
        }
        LintCode::WeakOverlap => {
            "A note: two neighbouring terms of an input (ordered by their peaks) are never both \
above 0.1. Where one term hands over to the next, the output jumps. (When a hole separates \
them, FZW0201 reports it instead.)"
        }
        LintCode::HeavyOverlap => {
            "A note: two neighbouring terms of an input are both at least 0.9 somewhere. Terms that \
are true together cannot tell inputs apart; rules on them tend to fight."
        }
        LintCode::BoundsOutsideRange => {
            "Tuning bounds (`in [lo, hi]` after a number) that let a foot, a peak, a centre or a \
singleton's value leave the variable's range, further than the number as written already is. \
A tuner may then spend its budget where an input never is or an output is clamped. Keep the \
bounds inside the range; a shoulder's foot written outside the range may move outside it."
        }
        LintCode::UnusedTerm => {
            "A term of an input that no condition mentions, or of an output that no rule \
concludes. Either a rule is missing or the term is dead weight. (An input or output that no \
rule uses at all is FZW0302 or FZW0303, and its terms are not listed one by one.)"
        }
        LintCode::UnusedInput => {
            "An input that no rule mentions (and no `linear` term reads). Its value never \
matters."
        }
        LintCode::OutputNeverConcluded => {
            "An output that no rule concludes: it is always its `default`."
        }
        LintCode::DuplicateRule => {
            "A rule (or table cell) with the same condition and the same conclusion as an earlier \
one. Conditions are compared after flattening and sorting `and`/`or` chains and removing double \
`not`, so `a and b` equals `b and a`. With `aggregation = max` the copy changes nothing; with a \
summing aggregation it silently doubles the rule's weight. Neither fuzzylite nor jFuzzyLogic \
warns about this."
        }
        LintCode::ContradictoryRules => {
            "Two rules with the same condition conclude different terms of one output. The output \
lands somewhere between the two terms, which is rarely either author's intent; usually one of \
the rules is a copy-paste leftover."
        }
        LintCode::SubsumedRule => {
            "Under `aggregation = max`, a rule whose condition is an `and` of propositions that \
include all of another rule's propositions (and more), or all of the propositions of one operand \
of another rule's `or`, with the same conclusions at no greater weight. Every s-norm is at least \
each of its operands. Every t-norm is at most each of its operands, so the more specific rule is never \
stronger than the general one, and the maximum never picks it: deleting it changes no output. \
If it was meant as an exception, give it a different conclusion."
        }
        LintCode::TableMissingCells => {
            "A rule table with combinations of a row term and a column term that hold no rule: \
`-` cells, and rows or columns of the inputs' terms that the table leaves out. Whether the \
default applies there depends on the other rules (FZW0101 tells), but an incomplete table is \
worth a second look."
        }
        LintCode::TooManyRules => {
            "A controller with more than 1000 rules. Rule bases grow as the product of the inputs' \
term counts (4 inputs of 7 terms: 2,401 rules); past about a thousand nobody can review them, \
and evaluation and generated code grow with them. Split the controller into a hierarchy of \
smaller ones, use fewer terms, or allow the lint with a reason.\n\n\
Example: a full table over four inputs of seven terms each (see `fcl-lang/benches/lint.rs`)."
        }
        LintCode::ResolutionIgnored => {
            "`resolution = N` on an output defuzzified by `weighted_average` or `weighted_sum`. \
Resolution only sets how area and maximum defuzzifiers sample the aggregated set; weighted \
outputs have no set to sample."
        }
        LintCode::ImplicationIgnored => {
            "`implication = ...` in a controller whose outputs are all weighted (Sugeno). \
Implication clips or scales fuzzy output sets; weighted outputs combine term values directly, so \
the setting does nothing. (The language already rejects the harder mismatches: Sugeno terms with \
an area defuzzifier, FZE0206; fuzzy sets with a weighted one, FZE0207; singletons with an area \
defuzzifier, FZE0208.)"
        }
        LintCode::AllowWithoutReason => {
            "`// fuzzc: allow(CODE)` without a reason after the closing parenthesis. The allow \
still applies, but the next reader needs to know why the finding is fine."
        }
        LintCode::BadDirective => {
            "A comment starting with `// fuzzc:` that is not `allow(CODES) reason` or \
`deny(CODES)`, or that names something that is not a lint code or name."
        }
        LintCode::UnusedAllow => {
            "A `// fuzzc: allow(...)` that suppresses nothing: the item after it has no such lint \
(any more), or no item starts on the next code line. Stale allows hide future findings."
        }
    }
}

/// A controller that triggers the lint (`fuzzc check` on it reports the code), if one fits on a
/// screen.
pub fn lint_example(code: LintCode) -> Option<&'static str> {
    Some(match code {
        LintCode::CoverageGap => include_str!("examples/W0101.fz"),
        LintCode::NeverFires => include_str!("examples/W0102.fz"),
        LintCode::ZeroWeight => include_str!("examples/W0103.fz"),
        LintCode::AlwaysFires => include_str!("examples/W0104.fz"),
        LintCode::WeakDecision => include_str!("examples/W0105.fz"),
        LintCode::CoverageApproximate => include_str!("examples/N0106.fz"),
        LintCode::ChainNotAnalysed => include_str!("examples/N0107.fz"),
        LintCode::PartitionHole => include_str!("examples/W0201.fz"),
        LintCode::TermOutsideRange => include_str!("examples/W0202.fz"),
        LintCode::OutputTermClipped => include_str!("examples/W0203.fz"),
        LintCode::OutputFlankClipped => include_str!("examples/N0204.fz"),
        LintCode::PartitionSum => include_str!("examples/N0205.fz"),
        LintCode::WeakOverlap => include_str!("examples/N0206.fz"),
        LintCode::HeavyOverlap => include_str!("examples/N0207.fz"),
        LintCode::BoundsOutsideRange => include_str!("examples/W0208.fz"),
        LintCode::UnusedTerm => include_str!("examples/W0301.fz"),
        LintCode::UnusedInput => include_str!("examples/W0302.fz"),
        LintCode::OutputNeverConcluded => include_str!("examples/W0303.fz"),
        LintCode::DuplicateRule => include_str!("examples/W0401.fz"),
        LintCode::ContradictoryRules => include_str!("examples/W0402.fz"),
        LintCode::SubsumedRule => include_str!("examples/W0403.fz"),
        LintCode::TableMissingCells => include_str!("examples/W0501.fz"),
        LintCode::ResolutionIgnored => include_str!("examples/W0601.fz"),
        LintCode::ImplicationIgnored => include_str!("examples/W0602.fz"),
        LintCode::AllowWithoutReason => include_str!("examples/W0901.fz"),
        LintCode::BadDirective => include_str!("examples/W0902.fz"),
        LintCode::UnusedAllow => include_str!("examples/W0903.fz"),
        LintCode::TooManyRules => return None,
        LintCode::TableNotMonotone => include_str!("examples/W0503.fz"),
    })
}

/// The one-line summary of a language error.
pub fn error_summary(code: Code) -> &'static str {
    match code.as_str() {
        "FZE0001" => "syntax error: the text does not follow the grammar",
        "FZE0101" => "two controllers in one file share a name",
        "FZE0102" => "two variables of a controller share a name",
        "FZE0103" => "two terms of a variable share a name",
        "FZE0104" => "a name that is not a variable of the controller",
        "FZE0105" => "a name that is not a term of the variable",
        "FZE0106" => "an input concluded, or an output heading a table or read by `linear`",
        "FZE0107" => "a shape name the language does not know",
        "FZE0108" => "a shape called with the wrong number of parameters",
        "FZE0109" => "a shape parameter of the wrong kind",
        "FZE0110" => "a setting whose value is not one of its allowed names",
        "FZE0111" => "a setting written where it does not apply, or written twice",
        "FZE0112" => "a controller without inputs or without outputs",
        "FZE0113" => "two tunable numbers with the same name (declared or generated)",
        "FZE0114" => "a name where a number goes that no `... as NAME` declares",
        "FZE0201" => "an empty, inverted or non-finite range",
        "FZE0202" => "shape parameters out of order",
        "FZE0203" => "a degenerate shape (zero width, sigma <= 0, slope 0, ...)",
        "FZE0204" => "a membership degree outside [0, 1] in `points`",
        "FZE0205" => "a rule weight outside [0, 1]",
        "FZE0206" => "a Sugeno term (constant, linear) with an area or maximum defuzzifier",
        "FZE0207" => "a membership function with a weighted defuzzifier",
        "FZE0208" => "a singleton output term with an area or maximum defuzzifier",
        "FZE0209" => "a default outside the output's range",
        "FZE0210" => "a Sugeno term (constant, linear) on an input",
        "FZE0211" => "a non-finite number",
        "FZE0212" => "a resolution that is not a whole number from 2 to 100000",
        "FZE0213" => "tuning bounds that are empty, inverted, not finite or without their number",
        "FZE0301" => "a table row whose cell count differs from the header's",
        "FZE0302" => "a table naming the same row or column term twice",
        "FZE0303" => "a table whose row and column inputs are the same variable",
        "FZE0304" => "a rule concluding the same output twice",
        "FZE0401" => {
            "a line or token of an imported file (FCL, FLL) that its format does not allow"
        }
        "FZE0402" => "a construct of an imported format that the `.fz` IR cannot express",
        "FZE0403" => "an imported condition mixing AND and OR without parentheses",
        "FZE0404" => "an item an imported file must have (a DEFAULT, a FUZZIFY block, a RANGE)",
        "FZE0405" => "two places of an imported file that give one setting different values",
        _ => "a language error (see the README's table of codes)",
    }
}

/// A file with the error, from the language's corpus of bad files (`tests/bad/`), if there is one.
pub fn error_example(code: Code) -> Option<&'static str> {
    Some(match code.as_str() {
        "FZE0001" => include_str!("../../tests/bad/syntax_missing_then.fz"),
        "FZE0101" => include_str!("../../tests/bad/duplicate_controller.fz"),
        "FZE0102" => include_str!("../../tests/bad/duplicate_variable.fz"),
        "FZE0103" => include_str!("../../tests/bad/duplicate_term.fz"),
        "FZE0104" => include_str!("../../tests/bad/unknown_variable.fz"),
        "FZE0105" => include_str!("../../tests/bad/unknown_term.fz"),
        "FZE0106" => include_str!("../../tests/bad/wrong_role_output_in_table.fz"),
        "FZE0107" => include_str!("../../tests/bad/unknown_shape.fz"),
        "FZE0108" => include_str!("../../tests/bad/shape_arity.fz"),
        "FZE0109" => include_str!("../../tests/bad/shape_argument.fz"),
        "FZE0110" => include_str!("../../tests/bad/unknown_setting_value.fz"),
        "FZE0111" => include_str!("../../tests/bad/misplaced_setting.fz"),
        "FZE0112" => include_str!("../../tests/bad/missing_input.fz"),
        "FZE0113" => include_str!("../../tests/bad/duplicate_tunable.fz"),
        "FZE0114" => include_str!("../../tests/bad/unknown_tunable.fz"),
        "FZE0201" => include_str!("../../tests/bad/bad_range.fz"),
        "FZE0202" => include_str!("../../tests/bad/shape_order.fz"),
        "FZE0203" => include_str!("../../tests/bad/degenerate_shape.fz"),
        "FZE0204" => include_str!("../../tests/bad/membership_out_of_range.fz"),
        "FZE0205" => include_str!("../../tests/bad/weight_out_of_range.fz"),
        "FZE0206" => include_str!("../../tests/bad/sugeno_with_centroid.fz"),
        "FZE0207" => include_str!("../../tests/bad/mamdani_with_weighted.fz"),
        "FZE0208" => include_str!("../../tests/bad/singleton_with_centroid.fz"),
        "FZE0209" => include_str!("../../tests/bad/default_out_of_range.fz"),
        "FZE0210" => include_str!("../../tests/bad/sugeno_on_input.fz"),
        "FZE0211" => include_str!("../../tests/bad/non_finite.fz"),
        "FZE0212" => include_str!("../../tests/bad/bad_resolution.fz"),
        "FZE0213" => include_str!("../../tests/bad/bounds_empty.fz"),
        "FZE0301" => include_str!("../../tests/bad/table_shape.fz"),
        "FZE0302" => include_str!("../../tests/bad/table_duplicate.fz"),
        "FZE0303" => include_str!("../../tests/bad/table_same_input.fz"),
        "FZE0304" => include_str!("../../tests/bad/duplicate_consequent.fz"),
        _ => return None,
    })
}

/// The long text for a language error: its summary and how it is usually fixed.
pub fn error_text(code: Code) -> String {
    let fix = match code.as_str() {
        "FZE0001" => {
            "The message says what was expected at the position, in words. Check for a \
missing `{`, `}`, `,` or `then`, and for keywords used as names."
        }
        "FZE0104" | "FZE0105" => {
            "The help line suggests the closest declared name when one is a \
likely typo. Declare the variable or term, or fix the spelling."
        }
        "FZE0206" | "FZE0207" | "FZE0208" => {
            "Area and maximum defuzzifiers (centroid, bisector, mom, \
som, lom) need fuzzy sets; weighted ones (weighted_average, weighted_sum) need values \
(constant, linear, singleton). Change the defuzzifier or the terms."
        }
        "FZE0202" | "FZE0203" => {
            "Shape parameters follow fuzzylite's order; the README's shape table \
lists the constraints (`triangle(a, b, c)` with a <= b <= c and a < c, sigma > 0, ...)."
        }
        "FZE0113" | "FZE0114" | "FZE0213" => {
            "A number followed by `in [lo, hi]` is tunable: `quadsim tune` and \
`fuzzy_controller!(..., tunable)` may move it anywhere in [lo, hi]. The bounds must hold the \
number, and every value inside them must keep its term valid (orders, positive widths), \
several numbers moved at once. Names are variable_term_parameter or rule<n>_<output>_weight, \
or the `as NAME` written after the bounds; `NAME` or `-NAME` where a number goes is that \
number (or its negation), moved with it."
        }
        "FZE0301" | "FZE0302" | "FZE0303" => {
            "A table has a header of column terms and one row per row \
term with one cell per column; `-` marks a cell without a rule."
        }
        _ => {
            "Every language error comes with the location, a snippet and a help line saying how \
to fix it."
        }
    };
    let example = error_example(code)
        .map(|e| {
            let indented: Vec<String> = e.lines().map(|l| format!("    {l}")).collect();
            format!("\n\nExample:\n\n{}", indented.join("\n"))
        })
        .unwrap_or_default();
    format!(
        "{}: {}.\n\nA language error: the file does not compile, and `fuzzc check` exits with \
status 2. {fix}{example}",
        code.as_str(),
        error_summary(code)
    )
}

/// The text `fuzzc explain CODE` prints, for a lint or language code (or name); `None` if
/// unknown.
pub fn explain(code: &str) -> Option<String> {
    if let Some(lint) = LintCode::parse(code) {
        let example = lint_example(lint)
            .map(|e| {
                let indented: Vec<String> = e.lines().map(|l| format!("    {l}")).collect();
                format!("\n\nExample:\n\n{}", indented.join("\n"))
            })
            .unwrap_or_default();
        return Some(format!(
            "{} ({}, {} by default): {}.\n\n{}{example}\n\nAllow it with `// fuzzc: allow({}) reason` on \
the line before the item, or `--allow {}` on the command line; make it an error with \
`deny({})` or `--deny {}`.\n",
            lint.as_str(),
            lint.name(),
            lint.default_severity().as_str(),
            lint.summary(),
            lint_text(lint),
            lint.as_str(),
            lint.as_str(),
            lint.as_str(),
            lint.as_str()
        ));
    }
    Code::ALL
        .iter()
        .find(|c| super::codes::same_code(c.as_str(), code))
        .map(|c| error_text(*c) + "\n")
}

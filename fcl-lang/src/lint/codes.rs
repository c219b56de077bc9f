//! The lint codes: stable strings, names, default severities and one-line summaries.
//!
//! Codes are `FZW` (warning by default) or `FZN` (note by default) and four digits; the first
//! two digits group them: 01 coverage, 02 terms and partitions, 03 usage, 04 rule relations,
//! 05 rule-base size and tables, 06 operators, 09 the `fuzzc:` comments themselves. A code is
//! never reused for another meaning; the language's own errors have `FZE` codes. The `FZ`
//! prefix keeps them apart from rustc's (`error[E0105]` inside a macro's output read as a
//! compiler error, and `rustc --explain E0105` explains something else); the codes without it
//! (`W0101`), as they were before, are still accepted wherever a code is read.

use crate::diag::Severity;

/// A lint: one kind of questionable but legal construct.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LintCode {
    /// FZW0101: inputs where no rule concluding an output fires.
    CoverageGap,
    /// FZW0102: a rule whose condition is 0 for every input.
    NeverFires,
    /// FZW0103: a conclusion `with 0`, which never contributes.
    ZeroWeight,
    /// FZW0104: a rule whose condition is 1 for every input.
    AlwaysFires,
    /// FZW0105: inputs where an output is decided by rules firing below a threshold.
    WeakDecision,
    /// FZN0106: coverage decided by probing, where the cell analysis cannot be exact.
    CoverageApproximate,
    /// FZN0107: a controller with chained rules the input-space lints cannot analyse.
    ChainNotAnalysed,
    /// FZW0201: points of an input's range where every term is 0.
    PartitionHole,
    /// FZW0202: a term that never reaches full membership inside its variable's range.
    TermOutsideRange,
    /// FZW0203: an output term whose peak is cut off by the output range.
    OutputTermClipped,
    /// FZN0204: an output term whose flank is cut by the output range, so the output never
    /// reaches that end.
    OutputFlankClipped,
    /// FZN0205: memberships of an input far from summing to 1.
    PartitionSum,
    /// FZN0206: neighbouring terms of an input that barely overlap.
    WeakOverlap,
    /// FZN0207: neighbouring terms of an input that are almost the same.
    HeavyOverlap,
    /// FZW0208: tuning bounds that let a term's position leave its variable's range.
    BoundsOutsideRange,
    /// FZW0301: a term no rule uses.
    UnusedTerm,
    /// FZW0302: an input no rule uses.
    UnusedInput,
    /// FZW0303: an output no rule concludes.
    OutputNeverConcluded,
    /// FZW0401: a rule repeating another's condition and conclusion.
    DuplicateRule,
    /// FZW0402: rules with the same condition and different terms for one output.
    ContradictoryRules,
    /// FZW0403: a rule that can never change the result because a more general one exists.
    SubsumedRule,
    /// FZW0501: a rule table with cells that hold no rule.
    TableMissingCells,
    /// FZW0502: a controller with more rules than anyone can review.
    TooManyRules,
    /// FZW0503 (opt-in): a table whose conclusions do not move one way along an ordered input.
    TableNotMonotone,
    /// FZW0601: `resolution` on an output whose defuzzifier ignores it.
    ResolutionIgnored,
    /// FZW0602: `implication` set in a controller whose outputs are all Sugeno.
    ImplicationIgnored,
    /// FZW0901: a `fuzzc: allow(...)` comment without a reason.
    AllowWithoutReason,
    /// FZW0902: a `fuzzc:` comment that is malformed or names an unknown code.
    BadDirective,
    /// FZW0903: a `fuzzc: allow(...)` comment that allows nothing.
    UnusedAllow,
}

/// The rule count above which FZW0502 fires: past it, tables stop fitting on a screen and
/// review by reading stops working (a full 4-input, 6-term table has 1296 rules).
pub const MAX_RULES: usize = 1000;

impl LintCode {
    /// Every lint code, in code order.
    pub const ALL: [LintCode; 29] = [
        LintCode::CoverageGap,
        LintCode::NeverFires,
        LintCode::ZeroWeight,
        LintCode::AlwaysFires,
        LintCode::WeakDecision,
        LintCode::CoverageApproximate,
        LintCode::ChainNotAnalysed,
        LintCode::PartitionHole,
        LintCode::TermOutsideRange,
        LintCode::OutputTermClipped,
        LintCode::OutputFlankClipped,
        LintCode::PartitionSum,
        LintCode::WeakOverlap,
        LintCode::HeavyOverlap,
        LintCode::BoundsOutsideRange,
        LintCode::UnusedTerm,
        LintCode::UnusedInput,
        LintCode::OutputNeverConcluded,
        LintCode::DuplicateRule,
        LintCode::ContradictoryRules,
        LintCode::SubsumedRule,
        LintCode::TableMissingCells,
        LintCode::TooManyRules,
        LintCode::TableNotMonotone,
        LintCode::ResolutionIgnored,
        LintCode::ImplicationIgnored,
        LintCode::AllowWithoutReason,
        LintCode::BadDirective,
        LintCode::UnusedAllow,
    ];

    /// The stable code string, such as `FZW0101`.
    pub fn as_str(self) -> &'static str {
        self.meta().0
    }

    /// The stable kebab-case name, such as `coverage-gap`; accepted wherever a code is.
    pub fn name(self) -> &'static str {
        self.meta().1
    }

    /// The one-line summary shown in `fuzzc explain` lists and SARIF rule descriptions.
    pub fn summary(self) -> &'static str {
        self.meta().2
    }

    /// The severity before any `--deny` or `deny(...)`.
    pub fn default_severity(self) -> Severity {
        if self.as_str().starts_with("FZN") {
            Severity::Note
        } else {
            Severity::Warning
        }
    }

    /// Whether the lint is off unless asked for (`--warn CODE`, `--deny CODE`, or a
    /// `// fuzzc: deny(CODE)` comment): a matter of design rather than a likely mistake.
    pub fn opt_in(self) -> bool {
        matches!(self, LintCode::TableNotMonotone)
    }

    /// The code with this string (`FZW0101` or the older `W0101`, any case) or name
    /// (`coverage-gap`).
    pub fn parse(text: &str) -> Option<LintCode> {
        LintCode::ALL
            .into_iter()
            .find(|c| same_code(c.as_str(), text) || c.name() == text)
    }

    fn meta(self) -> (&'static str, &'static str, &'static str) {
        match self {
            LintCode::CoverageGap => (
                "FZW0101",
                "coverage-gap",
                "inputs where no rule concluding an output fires",
            ),
            LintCode::NeverFires => (
                "FZW0102",
                "never-fires",
                "a rule whose condition is 0 for every input",
            ),
            LintCode::ZeroWeight => (
                "FZW0103",
                "zero-weight",
                "a conclusion with weight 0 never contributes",
            ),
            LintCode::AlwaysFires => (
                "FZW0104",
                "always-fires",
                "a rule whose condition is 1 for every input",
            ),
            LintCode::WeakDecision => (
                "FZW0105",
                "weak-decision",
                "inputs where an output is decided only by rules firing below a threshold",
            ),
            LintCode::CoverageApproximate => (
                "FZN0106",
                "coverage-approximate",
                "an output whose coverage was decided by probing, so a small gap can be missed",
            ),
            LintCode::ChainNotAnalysed => (
                "FZN0107",
                "chain-not-analysed",
                "a controller whose reads of outputs have no equivalent on its inputs, so the input-space lints skip it",
            ),
            LintCode::PartitionHole => (
                "FZW0201",
                "partition-hole",
                "points of an input's range where every term is 0",
            ),
            LintCode::TermOutsideRange => (
                "FZW0202",
                "term-outside-range",
                "a term that never reaches full membership inside its variable's range",
            ),
            LintCode::OutputTermClipped => (
                "FZW0203",
                "output-term-clipped",
                "an output term whose peak lies outside the output range",
            ),
            LintCode::OutputFlankClipped => (
                "FZN0204",
                "output-flank-clipped",
                "an output term cut by the output range, so the output never reaches that end",
            ),
            LintCode::PartitionSum => (
                "FZN0205",
                "partition-sum",
                "memberships of an input far from summing to 1",
            ),
            LintCode::WeakOverlap => (
                "FZN0206",
                "weak-overlap",
                "neighbouring terms of an input that barely overlap",
            ),
            LintCode::HeavyOverlap => (
                "FZN0207",
                "heavy-overlap",
                "neighbouring terms of an input that are almost the same",
            ),
            LintCode::BoundsOutsideRange => (
                "FZW0208",
                "bounds-outside-range",
                "tuning bounds that let a term's position leave its variable's range",
            ),
            LintCode::UnusedTerm => ("FZW0301", "unused-term", "a term no rule uses"),
            LintCode::UnusedInput => ("FZW0302", "unused-input", "an input no rule uses"),
            LintCode::OutputNeverConcluded => (
                "FZW0303",
                "output-never-concluded",
                "an output no rule concludes",
            ),
            LintCode::DuplicateRule => (
                "FZW0401",
                "duplicate-rule",
                "a rule repeating another rule's condition and conclusion",
            ),
            LintCode::ContradictoryRules => (
                "FZW0402",
                "contradictory-rules",
                "rules with the same condition and different terms for one output",
            ),
            LintCode::SubsumedRule => (
                "FZW0403",
                "subsumed-rule",
                "a rule that never changes the result because a more general rule concludes the same",
            ),
            LintCode::TableMissingCells => (
                "FZW0501",
                "table-missing-cells",
                "a rule table with cells that hold no rule",
            ),
            LintCode::TooManyRules => (
                "FZW0502",
                "too-many-rules",
                "a controller with more than 1000 rules",
            ),
            LintCode::TableNotMonotone => (
                "FZW0503",
                "table-not-monotone",
                "a rule table whose conclusions do not move one way along an input (opt-in)",
            ),
            LintCode::ResolutionIgnored => (
                "FZW0601",
                "resolution-ignored",
                "`resolution` on an output whose defuzzifier ignores it",
            ),
            LintCode::ImplicationIgnored => (
                "FZW0602",
                "implication-ignored",
                "`implication` set in a controller whose outputs are all Sugeno",
            ),
            LintCode::AllowWithoutReason => (
                "FZW0901",
                "allow-without-reason",
                "a `fuzzc: allow(...)` comment without a reason",
            ),
            LintCode::BadDirective => (
                "FZW0902",
                "bad-directive",
                "a `fuzzc:` comment that is malformed or names an unknown code",
            ),
            LintCode::UnusedAllow => (
                "FZW0903",
                "unused-allow",
                "a `fuzzc: allow(...)` comment that allows nothing",
            ),
        }
    }
}

/// Whether `text` names `code` (`FZW0101`), with or without the `FZ` prefix, in any case.
pub fn same_code(code: &str, text: &str) -> bool {
    code.eq_ignore_ascii_case(text)
        || code
            .get(2..)
            .is_some_and(|bare| bare.eq_ignore_ascii_case(text))
}

impl std::fmt::Display for LintCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_and_names_are_unique_and_parse_back() {
        let mut codes: Vec<&str> = LintCode::ALL.iter().map(|c| c.as_str()).collect();
        let mut names: Vec<&str> = LintCode::ALL.iter().map(|c| c.name()).collect();
        codes.sort();
        codes.dedup();
        names.sort();
        names.dedup();
        assert_eq!(codes.len(), LintCode::ALL.len());
        assert_eq!(names.len(), LintCode::ALL.len());
        for c in LintCode::ALL {
            assert_eq!(LintCode::parse(c.as_str()), Some(c));
            assert_eq!(LintCode::parse(c.name()), Some(c));
        }
        assert!(LintCode::ALL
            .windows(2)
            .all(|w| w[0].as_str()[3..] < w[1].as_str()[3..]));
        assert_eq!(LintCode::parse("W0101"), Some(LintCode::CoverageGap));
        assert_eq!(LintCode::parse("fzw0101"), Some(LintCode::CoverageGap));
        assert_eq!(LintCode::parse("ZW0101"), None);
    }
}

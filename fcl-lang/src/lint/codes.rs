//! The lint codes: stable strings, names, default severities and one-line summaries.
//!
//! Codes are `W` (warning by default) or `N` (note by default) and four digits; the first two
//! digits group them: 01 coverage, 02 terms and partitions, 03 usage, 04 rule relations,
//! 05 rule-base size and tables, 06 operators, 09 the `fuzzc:` comments themselves. A code is
//! never reused for another meaning; the language's own errors keep their `E` codes.

use crate::diag::Severity;

/// A lint: one kind of questionable but legal construct.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LintCode {
    /// W0101: inputs where no rule concluding an output fires.
    CoverageGap,
    /// W0102: a rule whose condition is 0 for every input.
    NeverFires,
    /// W0103: a conclusion `with 0`, which never contributes.
    ZeroWeight,
    /// W0104: a rule whose condition is 1 for every input.
    AlwaysFires,
    /// W0105: inputs where an output is decided by rules firing below a threshold.
    WeakDecision,
    /// N0106: coverage decided by probing, where the cell analysis cannot be exact.
    CoverageApproximate,
    /// W0201: points of an input's range where every term is 0.
    PartitionHole,
    /// W0202: a term that never reaches full membership inside its variable's range.
    TermOutsideRange,
    /// W0203: an output term whose peak is cut off by the output range.
    OutputTermClipped,
    /// N0204: an output term whose flank is cut by the output range, so the output never
    /// reaches that end.
    OutputFlankClipped,
    /// N0205: memberships of an input far from summing to 1.
    PartitionSum,
    /// N0206: neighbouring terms of an input that barely overlap.
    WeakOverlap,
    /// N0207: neighbouring terms of an input that are almost the same.
    HeavyOverlap,
    /// W0301: a term no rule uses.
    UnusedTerm,
    /// W0302: an input no rule uses.
    UnusedInput,
    /// W0303: an output no rule concludes.
    OutputNeverConcluded,
    /// W0401: a rule repeating another's condition and conclusion.
    DuplicateRule,
    /// W0402: rules with the same condition and different terms for one output.
    ContradictoryRules,
    /// W0403: a rule that can never change the result because a more general one exists.
    SubsumedRule,
    /// W0501: a rule table with cells that hold no rule.
    TableMissingCells,
    /// W0502: a controller with more rules than anyone can review.
    TooManyRules,
    /// W0601: `resolution` on an output whose defuzzifier ignores it.
    ResolutionIgnored,
    /// W0602: `implication` set in a controller whose outputs are all Sugeno.
    ImplicationIgnored,
    /// W0901: a `fuzzc: allow(...)` comment without a reason.
    AllowWithoutReason,
    /// W0902: a `fuzzc:` comment that is malformed or names an unknown code.
    BadDirective,
    /// W0903: a `fuzzc: allow(...)` comment that allows nothing.
    UnusedAllow,
}

/// The rule count above which W0502 fires: past it, tables stop fitting on a screen and
/// review by reading stops working (a full 4-input, 6-term table has 1296 rules).
pub const MAX_RULES: usize = 1000;

impl LintCode {
    /// Every lint code, in code order.
    pub const ALL: [LintCode; 26] = [
        LintCode::CoverageGap,
        LintCode::NeverFires,
        LintCode::ZeroWeight,
        LintCode::AlwaysFires,
        LintCode::WeakDecision,
        LintCode::CoverageApproximate,
        LintCode::PartitionHole,
        LintCode::TermOutsideRange,
        LintCode::OutputTermClipped,
        LintCode::OutputFlankClipped,
        LintCode::PartitionSum,
        LintCode::WeakOverlap,
        LintCode::HeavyOverlap,
        LintCode::UnusedTerm,
        LintCode::UnusedInput,
        LintCode::OutputNeverConcluded,
        LintCode::DuplicateRule,
        LintCode::ContradictoryRules,
        LintCode::SubsumedRule,
        LintCode::TableMissingCells,
        LintCode::TooManyRules,
        LintCode::ResolutionIgnored,
        LintCode::ImplicationIgnored,
        LintCode::AllowWithoutReason,
        LintCode::BadDirective,
        LintCode::UnusedAllow,
    ];

    /// The stable code string, such as `W0101`.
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
        if self.as_str().starts_with('N') {
            Severity::Note
        } else {
            Severity::Warning
        }
    }

    /// The code with this string (`W0101`, any case) or name (`coverage-gap`).
    pub fn parse(text: &str) -> Option<LintCode> {
        LintCode::ALL
            .into_iter()
            .find(|c| c.as_str().eq_ignore_ascii_case(text) || c.name() == text)
    }

    fn meta(self) -> (&'static str, &'static str, &'static str) {
        match self {
            LintCode::CoverageGap => (
                "W0101",
                "coverage-gap",
                "inputs where no rule concluding an output fires",
            ),
            LintCode::NeverFires => (
                "W0102",
                "never-fires",
                "a rule whose condition is 0 for every input",
            ),
            LintCode::ZeroWeight => (
                "W0103",
                "zero-weight",
                "a conclusion with weight 0 never contributes",
            ),
            LintCode::AlwaysFires => (
                "W0104",
                "always-fires",
                "a rule whose condition is 1 for every input",
            ),
            LintCode::WeakDecision => (
                "W0105",
                "weak-decision",
                "inputs where an output is decided only by rules firing below a threshold",
            ),
            LintCode::CoverageApproximate => (
                "N0106",
                "coverage-approximate",
                "an output whose coverage was decided by probing, so a small gap can be missed",
            ),
            LintCode::PartitionHole => (
                "W0201",
                "partition-hole",
                "points of an input's range where every term is 0",
            ),
            LintCode::TermOutsideRange => (
                "W0202",
                "term-outside-range",
                "a term that never reaches full membership inside its variable's range",
            ),
            LintCode::OutputTermClipped => (
                "W0203",
                "output-term-clipped",
                "an output term whose peak lies outside the output range",
            ),
            LintCode::OutputFlankClipped => (
                "N0204",
                "output-flank-clipped",
                "an output term cut by the output range, so the output never reaches that end",
            ),
            LintCode::PartitionSum => (
                "N0205",
                "partition-sum",
                "memberships of an input far from summing to 1",
            ),
            LintCode::WeakOverlap => (
                "N0206",
                "weak-overlap",
                "neighbouring terms of an input that barely overlap",
            ),
            LintCode::HeavyOverlap => (
                "N0207",
                "heavy-overlap",
                "neighbouring terms of an input that are almost the same",
            ),
            LintCode::UnusedTerm => ("W0301", "unused-term", "a term no rule uses"),
            LintCode::UnusedInput => ("W0302", "unused-input", "an input no rule uses"),
            LintCode::OutputNeverConcluded => (
                "W0303",
                "output-never-concluded",
                "an output no rule concludes",
            ),
            LintCode::DuplicateRule => (
                "W0401",
                "duplicate-rule",
                "a rule repeating another rule's condition and conclusion",
            ),
            LintCode::ContradictoryRules => (
                "W0402",
                "contradictory-rules",
                "rules with the same condition and different terms for one output",
            ),
            LintCode::SubsumedRule => (
                "W0403",
                "subsumed-rule",
                "a rule that never changes the result because a more general rule concludes the same",
            ),
            LintCode::TableMissingCells => (
                "W0501",
                "table-missing-cells",
                "a rule table with cells that hold no rule",
            ),
            LintCode::TooManyRules => (
                "W0502",
                "too-many-rules",
                "a controller with more than 1000 rules",
            ),
            LintCode::ResolutionIgnored => (
                "W0601",
                "resolution-ignored",
                "`resolution` on an output whose defuzzifier ignores it",
            ),
            LintCode::ImplicationIgnored => (
                "W0602",
                "implication-ignored",
                "`implication` set in a controller whose outputs are all Sugeno",
            ),
            LintCode::AllowWithoutReason => (
                "W0901",
                "allow-without-reason",
                "a `fuzzc: allow(...)` comment without a reason",
            ),
            LintCode::BadDirective => (
                "W0902",
                "bad-directive",
                "a `fuzzc:` comment that is malformed or names an unknown code",
            ),
            LintCode::UnusedAllow => (
                "W0903",
                "unused-allow",
                "a `fuzzc: allow(...)` comment that allows nothing",
            ),
        }
    }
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
            .all(|w| w[0].as_str()[1..] < w[1].as_str()[1..]));
    }
}

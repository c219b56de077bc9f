//! FZW0101 (inputs where no rule concluding an output fires), FZW0102 (rules that never fire) and
//! FZW0104 (rules that always fire at 1).
//!
//! Both search the product of the inputs' cell groups ([`super::cells`]) depth first. At each
//! node every live rule's condition is evaluated over classes (`Zero`, `Partial`, `One`) with
//! the inputs assigned so far fixed and the others free: a rule that cannot fire in the
//! sub-box is dropped, and a rule certain to fire in all of it covers the sub-box, which ends
//! the branch. A sub-box with no live rule is a gap; that is what keeps a full 4 x 7-term table
//! of 2,401 rules to a few milliseconds. Only t-norms and s-norms whose result depends on the
//! values and not just on the classes (`lukasiewicz`, `nilpotent`, `drastic`, `bounded_sum`,
//! ...) can leave a rule undecided after every input is fixed; such leaves are decided by
//! evaluating the rule at probe points inside the cells.

use std::collections::HashMap;

use super::cells::{
    hedge_classes, negate, strength, Analysis, Cell, ANY, FIRES, ONE, PARTIAL, ZERO,
};
use super::{exact, list, num, Lint, LintCode, RegionPart};
use crate::ir::{Controller, Expr, SNorm, TNorm};

/// At most this many gap regions are reported per output (the rest are counted).
const REGIONS_SHOWN: usize = 3;
/// The search stops collecting gap boxes past this many.
const MAX_BOXES: usize = 20_000;
/// Probe points per cell where classes cannot decide.
const PROBES: usize = 3;

/// What the search found for one output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Coverage {
    /// No rule concludes it (FZW0303's business).
    Unconcluded,
    /// A gap, reported as FZW0101.
    Gap,
    /// No gap, decided by classes alone: exact.
    Covered,
    /// No gap found, but this many boxes were decided by probing a few points.
    Probed(usize),
}

/// FZW0101 for every output, then FZW0102 and FZW0104 for every rule; and per output what the
/// coverage search could decide.
pub(crate) fn lint(c: &Controller, a: &Analysis) -> (Vec<Lint>, Vec<Coverage>) {
    let mut found = Vec::new();
    let mut coverage = Vec::with_capacity(c.outputs.len());
    // Rules whose conditions are written alike fire alike: each search sees one of them.
    let shapes = super::rules::condition_shapes(c);
    let mut seen = vec![false; shapes.iter().max().map_or(0, |&m| m + 1)];
    for (o, output) in c.outputs.iter().enumerate() {
        seen.fill(false);
        let rules: Vec<usize> = c
            .rules
            .iter()
            .enumerate()
            .filter(|&(i, r)| {
                r.consequents
                    .iter()
                    .any(|q| q.output.index() == o && q.weight > 0.0)
                    && !std::mem::replace(&mut seen[shapes[i]], true)
            })
            .map(|(i, _)| i)
            .collect();
        if rules.is_empty() {
            coverage.push(Coverage::Unconcluded);
            continue; // FZW0303 (no rule concludes it) says it better.
        }
        let (gaps, probed) = find_gaps(c, a, &rules);
        coverage.push(match (gaps.is_empty(), probed) {
            (false, _) => Coverage::Gap,
            (true, 0) => Coverage::Covered,
            (true, n) => Coverage::Probed(n),
        });
        let total = gaps.len();
        for (shown, gap) in gaps.iter().take(REGIONS_SHOWN).enumerate() {
            let parts = region_parts(c, a, gap);
            let region = region_text(&parts);
            let witness = gap_witness(c, a, gap);
            let at: Vec<String> = c
                .inputs
                .iter()
                .zip(&witness)
                .map(|(v, x)| format!("{} = {}", v.name, exact(*x)))
                .collect();
            let sampled = gap
                .iter()
                .enumerate()
                .any(|(i, g)| g.is_some() && !a.inputs[i].exact);
            let mut help = format!(
                "no rule fires at {}; add a rule for this region or widen a term, or allow FZW0101 \
                 with a reason if the default is meant",
                list(&at)
            );
            if sampled {
                help.push_str(" (found by sampling the curved terms' inputs)");
            }
            if shown + 1 == REGIONS_SHOWN && total > REGIONS_SHOWN {
                help.push_str(&format!(
                    "; {} more regions not shown",
                    total - REGIONS_SHOWN
                ));
            }
            found.push(
                Lint::new(
                    LintCode::CoverageGap,
                    format!(
                        "no rule concluding `{}` fires where {region}",
                        output.variable.name
                    ),
                    output.variable.name_span,
                )
                .with_primary(falls_back(output))
                .with_help(help)
                .with_witness(
                    c.inputs
                        .iter()
                        .zip(&witness)
                        .map(|(v, x)| (v.name.clone(), *x))
                        .collect(),
                )
                .with_region(parts),
            );
        }
    }
    // Per condition shape: (always 1, can fire), found for its first rule.
    let mut decided: Vec<Option<(bool, bool)>> = vec![None; seen.len()];
    for (i, rule) in c.rules.iter().enumerate() {
        let (one, fires) =
            *decided[shapes[i]].get_or_insert_with(|| (always_one(c, a, i), can_fire(c, a, i)));
        if one {
            found.push(
                Lint::new(
                    LintCode::AlwaysFires,
                    format!(
                        "rule {} always fires at 1: its condition is 1 for every input",
                        i + 1
                    ),
                    rule.antecedent.span(),
                )
                .with_primary("1 everywhere in the inputs' ranges")
                .with_help(
                    "its conclusion is added at full strength to every result, like a constant \
                     bias; check the `not`s and `or`s (`x is not a or x is not b` with a, b \
                     disjoint is always 1), or allow FZW0104 with a reason if a bias is meant",
                ),
            );
        }
        if !fires {
            found.push(
                Lint::new(
                    LintCode::NeverFires,
                    format!(
                        "rule {} never fires: its condition is 0 for every input",
                        i + 1
                    ),
                    rule.antecedent.span(),
                )
                .with_primary("0 everywhere in the inputs' ranges")
                .with_help(
                    "the terms it joins with `and` never overlap, or one of them is 0 across \
                     its whole range; fix the terms or delete the rule",
                ),
            );
        }
    }
    (found, coverage)
}

/// A box of the input space: per input, the groups it may be in (`None`: anywhere).
type GapBox = Vec<Option<Vec<usize>>>;

struct Search<'a> {
    c: &'a Controller,
    a: &'a Analysis,
    /// Inputs in search order (those some rule mentions).
    order: Vec<usize>,
    assign: Vec<Option<usize>>,
    gaps: Vec<Vec<Option<usize>>>,
    /// Leaves that classes could not decide and probes decided.
    probed: usize,
}

/// Every gap of the rules `rules`, merged into boxes, in input order, and how many boxes were
/// decided by probing.
fn find_gaps(c: &Controller, a: &Analysis, rules: &[usize]) -> (Vec<GapBox>, usize) {
    let mut search = Search::over(c, a, rules);
    search.run(0, rules);
    let probed = search.probed;
    let boxes: Vec<GapBox> = search
        .gaps
        .into_iter()
        .map(|g| g.into_iter().map(|x| x.map(|g| vec![g])).collect())
        .collect();
    (merge(a, boxes), probed)
}

/// Marks the inputs a condition names.
pub(crate) fn mark_inputs(e: &Expr, mentioned: &mut [bool]) {
    match e {
        Expr::Is { input, .. } => mentioned[input.index()] = true,
        Expr::Concluded { .. } => {}
        Expr::And(items, _) | Expr::Or(items, _) => {
            items.iter().for_each(|i| mark_inputs(i, mentioned))
        }
        Expr::Not(inner, _) => mark_inputs(inner, mentioned),
    }
}

impl<'a> Search<'a> {
    /// A search over the inputs that the rules `rules` mention, nothing assigned yet.
    fn over(c: &'a Controller, a: &'a Analysis, rules: &[usize]) -> Self {
        let mut mentioned = vec![false; c.inputs.len()];
        for &r in rules {
            mark_inputs(&c.rules[r].antecedent, &mut mentioned);
        }
        Search {
            c,
            a,
            order: (0..c.inputs.len()).filter(|&i| mentioned[i]).collect(),
            assign: vec![None; c.inputs.len()],
            gaps: Vec::new(),
            probed: 0,
        }
    }

    fn run(&mut self, depth: usize, alive: &[usize]) {
        if self.gaps.len() >= MAX_BOXES {
            return;
        }
        let mut next = Vec::with_capacity(alive.len());
        for &r in alive {
            let set = classes(self.c, self.a, &self.assign, &self.c.rules[r].antecedent);
            if set & FIRES == 0 {
                continue;
            }
            if set & ZERO == 0 {
                return; // certain to fire in all of this box
            }
            next.push(r);
        }
        if next.is_empty() {
            self.gaps.push(self.assign.clone());
            return;
        }
        if depth == self.order.len() {
            self.probed += 1;
            if !self.probe_fires(&next) {
                self.gaps.push(self.assign.clone());
            }
            return;
        }
        let input = self.order[depth];
        for g in 0..self.a.inputs[input].groups.len() {
            self.assign[input] = Some(g);
            self.run(depth + 1, &next);
        }
        self.assign[input] = None;
    }

    /// Whether any rule fires at some probe point of the (fully assigned) box.
    fn probe_fires(&self, rules: &[usize]) -> bool {
        let axes: Vec<Vec<f64>> = self
            .assign
            .iter()
            .enumerate()
            .map(|(i, g)| match g {
                Some(g) => probes(&self.a.inputs[i].groups[*g].cells),
                None => vec![self.c.inputs[i].range.lo],
            })
            .collect();
        let mut x: Vec<f64> = axes.iter().map(|a| a[0]).collect();
        let mut index = vec![0usize; axes.len()];
        loop {
            for (i, axis) in axes.iter().enumerate() {
                x[i] = axis[index[i]];
            }
            if rules
                .iter()
                .any(|&r| strength(self.c, &self.c.rules[r].antecedent, &x) > 0.0)
            {
                return true;
            }
            // Odometer over the probe axes.
            let mut d = 0;
            loop {
                if d == axes.len() {
                    return false;
                }
                index[d] += 1;
                if index[d] < axes[d].len() {
                    break;
                }
                index[d] = 0;
                d += 1;
            }
        }
    }
}

fn probes(cells: &[Cell]) -> Vec<f64> {
    cells
        .iter()
        .take(4)
        .flat_map(|c| {
            if c.lo == c.hi {
                vec![c.lo]
            } else {
                c.probes(PROBES).collect()
            }
        })
        .collect()
}

/// The classes an antecedent can take with the assigned inputs fixed and the others free.
pub(crate) fn classes(c: &Controller, a: &Analysis, assign: &[Option<usize>], e: &Expr) -> u8 {
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => {
            let cells = &a.inputs[input.index()];
            let set = match assign[input.index()] {
                Some(g) => cells.groups[g].classes[term.index()],
                None => cells.reachable[term.index()],
            };
            hedge_classes(hedges, set)
        }
        // Not reached (the lints see chained rules flattened); anything is possible.
        Expr::Concluded { .. } => ANY,
        Expr::And(items, _) => fold(c, a, assign, items, |x, y| and_pair(c.operators.and, x, y)),
        Expr::Or(items, _) => fold(c, a, assign, items, |x, y| or_pair(c.operators.or, x, y)),
        Expr::Not(inner, _) => negate(classes(c, a, assign, inner)),
    }
}

fn fold(
    c: &Controller,
    a: &Analysis,
    assign: &[Option<usize>],
    items: &[Expr],
    pair: impl Fn(u8, u8) -> u8,
) -> u8 {
    let mut acc = 0;
    for (i, item) in items.iter().enumerate() {
        let set = classes(c, a, assign, item);
        acc = if i == 0 {
            set
        } else {
            combine(acc, set, &pair)
        };
    }
    acc
}

fn combine(a: u8, b: u8, pair: impl Fn(u8, u8) -> u8) -> u8 {
    let mut out = 0;
    for x in [ZERO, PARTIAL, ONE] {
        if a & x == 0 {
            continue;
        }
        for y in [ZERO, PARTIAL, ONE] {
            if b & y != 0 {
                out |= pair(x, y);
            }
        }
    }
    out
}

/// `T(x, y)` on single classes: 0 absorbs, 1 is the identity; two partial degrees give a
/// partial one for the strict t-norms and may give 0 for the others.
fn and_pair(t: TNorm, x: u8, y: u8) -> u8 {
    if x == ZERO || y == ZERO {
        ZERO
    } else if x == ONE {
        y
    } else if y == ONE {
        x
    } else {
        match t {
            TNorm::Min | TNorm::Prod | TNorm::Einstein | TNorm::Hamacher => PARTIAL,
            TNorm::Lukasiewicz | TNorm::Nilpotent => ZERO | PARTIAL,
            TNorm::Drastic => ZERO,
        }
    }
}

/// `S(x, y)` on single classes: 1 absorbs, 0 is the identity.
fn or_pair(s: SNorm, x: u8, y: u8) -> u8 {
    if x == ONE || y == ONE {
        ONE
    } else if x == ZERO {
        y
    } else if y == ZERO {
        x
    } else {
        match s {
            SNorm::Max | SNorm::ProbSum | SNorm::EinsteinSum | SNorm::HamacherSum => PARTIAL,
            SNorm::BoundedSum | SNorm::NilpotentMax => PARTIAL | ONE,
            SNorm::DrasticSum => ONE,
        }
    }
}

/// Whether rule `r` fires anywhere: the same search with one rule, stopping at the first hit.
fn can_fire(c: &Controller, a: &Analysis, r: usize) -> bool {
    let mut search = Search::over(c, a, &[r]);
    fires_somewhere(&mut search, 0, r)
}

/// Whether rule `r`'s condition is 1 at every input: the same search, failing at the first box
/// where it may be below 1. Only where classes decide it (exact terms, operators whose result
/// classes decide), so a rule this reports is certain to be 1 everywhere.
fn always_one(c: &Controller, a: &Analysis, r: usize) -> bool {
    let mut search = Search::over(c, a, &[r]);
    let exact = search.order.iter().all(|&i| a.inputs[i].exact);
    exact && one_everywhere(&mut search, 0, r)
}

fn one_everywhere(s: &mut Search<'_>, depth: usize, r: usize) -> bool {
    let set = classes(s.c, s.a, &s.assign, &s.c.rules[r].antecedent);
    if set == ONE {
        return true;
    }
    if set & ONE == 0 || depth == s.order.len() {
        return false;
    }
    let input = s.order[depth];
    for g in 0..s.a.inputs[input].groups.len() {
        s.assign[input] = Some(g);
        if !one_everywhere(s, depth + 1, r) {
            s.assign[input] = None;
            return false;
        }
    }
    s.assign[input] = None;
    true
}

fn fires_somewhere(s: &mut Search<'_>, depth: usize, r: usize) -> bool {
    let set = classes(s.c, s.a, &s.assign, &s.c.rules[r].antecedent);
    if set & FIRES == 0 {
        return false;
    }
    if set & ZERO == 0 {
        return true;
    }
    if depth == s.order.len() {
        return s.probe_fires(&[r]);
    }
    let input = s.order[depth];
    for g in 0..s.a.inputs[input].groups.len() {
        s.assign[input] = Some(g);
        if fires_somewhere(s, depth + 1, r) {
            s.assign[input] = None;
            return true;
        }
    }
    s.assign[input] = None;
    false
}

/// Joins boxes that differ in one input only, until nothing changes.
fn merge(a: &Analysis, mut boxes: Vec<GapBox>) -> Vec<GapBox> {
    let n = a.inputs.len();
    loop {
        let before = boxes.len();
        for d in 0..n {
            let mut by_rest: HashMap<GapBox, Vec<usize>> = HashMap::new();
            let mut order: Vec<GapBox> = Vec::new();
            for b in boxes.drain(..) {
                let mut rest = b.clone();
                rest[d] = None;
                let entry = by_rest.entry(rest.clone()).or_insert_with(|| {
                    order.push(rest);
                    Vec::new()
                });
                match &b[d] {
                    Some(groups) => entry.extend(groups),
                    None => entry.extend(0..a.inputs[d].groups.len()),
                }
            }
            for rest in order {
                let mut groups = by_rest.remove(&rest).unwrap_or_default();
                groups.sort_unstable();
                groups.dedup();
                let mut b = rest;
                if groups.len() < a.inputs[d].groups.len() {
                    b[d] = Some(groups);
                }
                boxes.push(b);
            }
        }
        if boxes.len() == before {
            return boxes;
        }
    }
}

/// The box as intervals per input; inputs that may be anything are left out.
fn region_parts(c: &Controller, a: &Analysis, gap: &GapBox) -> Vec<RegionPart> {
    gap.iter()
        .enumerate()
        .filter_map(|(i, groups)| {
            let groups = groups.as_ref()?;
            Some(RegionPart {
                input: c.inputs[i].name.clone(),
                intervals: a.inputs[i].runs(|g| groups.contains(&g)),
            })
        })
        .collect()
}

/// `x in (1, 2], y = 0`: the box's bounds, inputs that may be anything left out.
fn region_text(parts: &[RegionPart]) -> String {
    let texts: Vec<String> = parts
        .iter()
        .map(|part| {
            let runs = &part.intervals;
            let mut texts: Vec<String> = runs.iter().take(3).map(|r| r.text(&part.input)).collect();
            if runs.len() > 3 {
                texts.push(format!("{} more intervals", runs.len() - 3));
            }
            texts.join(" or ")
        })
        .collect();
    if texts.is_empty() {
        "any input".to_string()
    } else {
        texts.join(", ")
    }
}

/// A point of the box: the middle of its widest cell per input, the range's middle elsewhere.
fn gap_witness(c: &Controller, a: &Analysis, gap: &GapBox) -> Vec<f64> {
    gap.iter()
        .enumerate()
        .map(|(i, groups)| match groups {
            None => 0.5 * (c.inputs[i].range.lo + c.inputs[i].range.hi),
            Some(groups) => a.inputs[i]
                .cells
                .iter()
                .filter(|(_, g)| groups.contains(g))
                .map(|(cell, _)| *cell)
                .max_by(|p, q| (p.hi - p.lo).total_cmp(&(q.hi - q.lo)))
                .map_or(c.inputs[i].range.lo, |cell| cell.witness()),
        })
        .collect()
}

/// What an output takes where no rule reaches it, for a gap's label.
pub(super) fn falls_back(output: &crate::ir::Output) -> String {
    let name = &output.variable.name;
    match output.hold {
        true => format!(
            "`{name}` keeps its last value there ({} before it has one)",
            num(output.default)
        ),
        false => format!(
            "`{name}` falls back to its default {} there",
            num(output.default)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::super::cells::{class_of, ANY};
    use super::*;

    /// The classes of the exact result: the analysis follows exact arithmetic, so a rounding
    /// residue (hamacher_sum(0.2, 1) = 1 - 1e-16 in floating point) counts as the exact value.
    fn value_classes(t: TNorm, s: SNorm, a: f64, b: f64) -> (u8, u8) {
        let snap = |v: f64| {
            if v.abs() < 1e-12 {
                0.0
            } else if (v - 1.0).abs() < 1e-12 {
                1.0
            } else {
                v
            }
        };
        (class_of(snap(t.apply(a, b))), class_of(snap(s.apply(a, b))))
    }

    const TNORMS: [TNorm; 7] = TNorm::ALL;
    const SNORMS: [SNorm; 7] = SNorm::ALL;

    /// The class algebra contains every class the real operators produce.
    #[test]
    fn class_algebra_is_sound() {
        let values = [0.0, 0.01, 0.2, 0.5, 0.6, 0.8, 0.99, 1.0];
        for (t, s) in TNORMS.into_iter().zip(SNORMS) {
            for a in values {
                for b in values {
                    let (tc, sc) = value_classes(t, s, a, b);
                    assert_ne!(
                        and_pair(t, class_of(a), class_of(b)) & tc,
                        0,
                        "{t:?} {a} {b}"
                    );
                    assert_ne!(
                        or_pair(s, class_of(a), class_of(b)) & sc,
                        0,
                        "{s:?} {a} {b}"
                    );
                }
            }
        }
        assert_eq!(combine(ANY, ZERO, |x, y| and_pair(TNorm::Min, x, y)), ZERO);
    }
}

//! Cell decomposition of each input's range, and a three-valued view of every term on it.
//!
//! For an input whose terms are all piecewise linear (or singletons), the range is cut at every
//! term's vertices: on each open interval between two cuts every term is linear, and since a
//! membership is never below 0 or above 1, a linear membership that is 0 (or 1) anywhere inside
//! such an interval is 0 (or 1) on all of it. So each term is, on each cell, exactly one of
//! `Zero`, `Partial` (strictly between) or `One`; the cut points are cells of their own. This
//! makes the analysis exact. Inputs with a curved term are sampled instead: every
//! characteristic point plus [`SAMPLES`] evenly spaced points, each a cell of width 0.
//!
//! Cells whose terms are in the same classes behave the same in every rule, so they are grouped;
//! coverage searches over groups, not cells.

use super::Interval;
use crate::ir::{Controller, Expr, Shape, Variable};

/// The class of a degree: 0, strictly between 0 and 1, or 1. Sets of classes are bit masks.
pub(crate) const ZERO: u8 = 1;
/// Strictly between 0 and 1.
pub(crate) const PARTIAL: u8 = 2;
/// Exactly 1.
pub(crate) const ONE: u8 = 4;
/// Any class.
pub(crate) const ANY: u8 = ZERO | PARTIAL | ONE;
/// The classes in which a rule fires.
pub(crate) const FIRES: u8 = PARTIAL | ONE;

/// Evenly spaced sample points for an input with a curved term.
pub(crate) const SAMPLES: usize = 400;

/// The point of the open interval `(lo, hi)` nearest its middle with the fewest decimals
/// (`lo` itself when `lo == hi`).
pub(crate) fn short_inside(lo: f64, hi: f64) -> f64 {
    let middle = 0.5 * (lo + hi);
    if lo >= hi {
        return lo;
    }
    (0..16)
        .map(|d| {
            let scale = 10f64.powi(d);
            (middle * scale).round() / scale
        })
        .find(|x| *x > lo && *x < hi)
        .unwrap_or(middle)
}

/// A piece of an input's range: an open interval `(lo, hi)` or, when `lo == hi`, a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cell {
    /// Left end.
    pub lo: f64,
    /// Right end (equal to `lo` for a point).
    pub hi: f64,
}

impl Cell {
    /// A point inside the cell, with as few decimals as possible so that messages can print it
    /// exactly.
    pub fn witness(self) -> f64 {
        short_inside(self.lo, self.hi)
    }

    /// Points spread inside the cell, for checks that classes cannot decide.
    pub fn probes(self, n: usize) -> impl Iterator<Item = f64> {
        (0..n).map(move |i| self.lo + (self.hi - self.lo) * (i as f64 + 0.5) / n as f64)
    }
}

/// Cells with the same class for every term.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Group {
    /// Class of each term (indexed by term).
    pub classes: Vec<u8>,
    /// The cells, in increasing order.
    pub cells: Vec<Cell>,
}

/// One input's decomposition.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct InputCells {
    /// Every cell in increasing order, with its group.
    pub cells: Vec<(Cell, usize)>,
    /// The groups.
    pub groups: Vec<Group>,
    /// Whether the cells are exact (every term piecewise linear) rather than sampled.
    pub exact: bool,
    /// The classes each term takes somewhere in the range.
    pub reachable: Vec<u8>,
}

/// The classes of the degree `m`.
pub(crate) fn class_of(m: f64) -> u8 {
    if m <= 0.0 {
        ZERO
    } else if m >= 1.0 {
        ONE
    } else {
        PARTIAL
    }
}

fn is_exact_shape(shape: &Shape) -> bool {
    shape.is_piecewise_linear() || matches!(shape, Shape::Singleton { .. })
}

impl InputCells {
    /// Cuts `v`'s range into cells and groups them.
    pub fn new(v: &Variable) -> Self {
        let (lo, hi) = (v.range.lo, v.range.hi);
        let exact = v.terms.iter().all(|t| is_exact_shape(&t.shape));
        let mut cuts: Vec<f64> = vec![lo, hi];
        for t in &v.terms {
            cuts.extend(
                t.shape
                    .breakpoints()
                    .into_iter()
                    .filter(|x| *x > lo && *x < hi),
            );
        }
        if !exact {
            cuts.extend((1..SAMPLES).map(|i| lo + (hi - lo) * i as f64 / SAMPLES as f64));
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut raw: Vec<Cell> = Vec::with_capacity(2 * cuts.len());
        for (i, &x) in cuts.iter().enumerate() {
            raw.push(Cell { lo: x, hi: x });
            if exact {
                if let Some(&next) = cuts.get(i + 1) {
                    raw.push(Cell { lo: x, hi: next });
                }
            }
        }
        let mut groups: Vec<Group> = Vec::new();
        let mut cells = Vec::with_capacity(raw.len());
        for cell in raw {
            let x = cell.witness();
            let classes: Vec<u8> = v
                .terms
                .iter()
                .map(|t| class_of(t.shape.membership(x)))
                .collect();
            let g = match groups.iter().position(|g| g.classes == classes) {
                Some(g) => g,
                None => {
                    groups.push(Group {
                        classes,
                        cells: Vec::new(),
                    });
                    groups.len() - 1
                }
            };
            groups[g].cells.push(cell);
            cells.push((cell, g));
        }
        let reachable = (0..v.terms.len())
            .map(|t| groups.iter().fold(0, |acc, g| acc | g.classes[t]))
            .collect();
        InputCells {
            cells,
            groups,
            exact,
            reachable,
        }
    }

    /// Maximal runs of consecutive cells whose group satisfies `keep`. For sampled inputs a run
    /// of sample points is reported as the closed interval between its first and last sample.
    pub fn runs(&self, keep: impl Fn(usize) -> bool) -> Vec<Interval> {
        let mut out: Vec<Interval> = Vec::new();
        let mut previous_kept = false;
        for &(cell, g) in &self.cells {
            let kept = keep(g);
            if kept {
                let point = cell.lo == cell.hi;
                match out.last_mut() {
                    Some(last) if previous_kept => {
                        last.hi = cell.hi;
                        last.closed_hi = point;
                    }
                    _ => out.push(Interval {
                        lo: cell.lo,
                        hi: cell.hi,
                        closed_lo: point,
                        closed_hi: point,
                    }),
                }
            }
            previous_kept = kept;
        }
        out
    }
}

/// The decomposition of every input of a controller.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Analysis {
    /// One per input.
    pub inputs: Vec<InputCells>,
}

impl Analysis {
    /// Decomposes every input.
    pub fn new(c: &Controller) -> Self {
        Analysis {
            inputs: c.inputs.iter().map(InputCells::new).collect(),
        }
    }
}

/// The classes a hedged degree of class set `set` can be in (`not` swaps 0 and 1; the other
/// hedges map 0 to 0, 1 to 1 and the open interval into itself).
pub(crate) fn hedge_classes(hedges: &[crate::ir::Hedge], set: u8) -> u8 {
    let nots = hedges
        .iter()
        .filter(|h| **h == crate::ir::Hedge::Not)
        .count();
    if nots % 2 == 1 {
        negate(set)
    } else {
        set
    }
}

/// `not`: 0 and 1 swap places.
pub(crate) fn negate(set: u8) -> u8 {
    let mut out = set & PARTIAL;
    if set & ZERO != 0 {
        out |= ONE;
    }
    if set & ONE != 0 {
        out |= ZERO;
    }
    out
}

/// The firing strength of an antecedent at one point, as the engine computes it.
pub(crate) fn strength(c: &Controller, e: &Expr, x: &[f64]) -> f64 {
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => {
            let m = c.inputs[input.index()].terms[term.index()]
                .shape
                .membership(x[input.index()]);
            hedges.iter().rev().fold(m, |m, h| h.apply(m))
        }
        // The lints see chained rules flattened (`chain`); an output read is not reached.
        Expr::Concluded { .. } => 0.0,
        Expr::And(items, _) => items
            .iter()
            .map(|i| strength(c, i, x))
            .reduce(|a, b| c.operators.and.apply(a, b))
            .unwrap_or(0.0),
        Expr::Or(items, _) => items
            .iter()
            .map(|i| strength(c, i, x))
            .reduce(|a, b| c.operators.or.apply(a, b))
            .unwrap_or(0.0),
        Expr::Not(inner, _) => 1.0 - strength(c, inner, x),
    }
}

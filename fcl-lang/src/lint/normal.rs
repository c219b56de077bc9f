//! Canonical forms of conditions: two conditions with the same key have the same degree at
//! every input, whatever the terms' shapes, so FZW0401/FZW0402 find rules equal up to logical
//! equivalence and not only up to spelling.
//!
//! What is used depends on the controller's operators, because each identity holds only for
//! some of them:
//! - always: `and`/`or` chains are flattened and sorted (every t-norm and s-norm is
//!   commutative and associative), and `not not x` is `x` (the negation is `1 - x`);
//! - when `or` is the dual of `and` (`max` of `min`, `probsum` of `prod`, `bounded_sum` of
//!   `lukasiewicz`, ...), De Morgan's laws hold exactly, so `not` is pushed down to the
//!   propositions (negation normal form): `not (e is not p or d is not p)` is `e is p and d is p`;
//! - for `min`/`max` also idempotence, distributivity and absorption (a distributive lattice):
//!   the key is the irredundant disjunctive normal form, up to [`MAX_CLAUSES`] clauses.
//!
//! Propositions are compared as atoms (`e is p` and `e is q` are unrelated), so equal keys
//! mean equivalent conditions, but some equivalent conditions get different keys.

use std::collections::BTreeSet;

use crate::ir::{Controller, Expr, Hedge, SNorm, TNorm};

/// Past this many clauses a min/max condition is keyed by its negation normal form instead.
const MAX_CLAUSES: usize = 256;

/// A condition in negation normal form (or with opaque negations where De Morgan fails).
#[derive(Debug, Clone)]
enum Node {
    /// A proposition with its hedges (outermost first), or an opaque negated sub-condition.
    Atom(String),
    And(Vec<Node>),
    Or(Vec<Node>),
}

/// What the operators allow.
#[derive(Debug, Clone, Copy)]
struct Laws {
    /// De Morgan: `or` is the dual of `and` under `1 - x`.
    de_morgan: bool,
    /// `min` and `max`: idempotent, distributive, absorbing.
    lattice: bool,
}

fn laws(c: &Controller) -> Laws {
    let (and, or) = (c.operators.and, c.operators.or);
    let dual =
        TNorm::ALL.iter().position(|t| *t == and) == SNorm::ALL.iter().position(|s| *s == or);
    Laws {
        de_morgan: dual,
        lattice: and == TNorm::Min && or == SNorm::Max,
    }
}

/// The canonical key of a rule's condition under the controller's operators.
pub(crate) fn key(c: &Controller, e: &Expr) -> String {
    let laws = laws(c);
    let node = nnf(e, false, laws);
    if laws.lattice {
        if let Some(clauses) = dnf(&node) {
            return clauses
                .iter()
                .map(|clause| clause.iter().cloned().collect::<Vec<_>>().join("&"))
                .collect::<Vec<_>>()
                .join("|");
        }
    }
    text(&node, laws)
}

/// The key of a proposition on its own (`None` for anything else).
pub(crate) fn atom(e: &Expr) -> Option<String> {
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => Some(proposition(input.index(), hedges, term.index(), false)),
        _ => None,
    }
}

/// The proposition `input.hedges.term`, with `not` prepended when negated and pairs of
/// adjacent `not`s cancelled.
fn proposition(input: usize, hedges: &[Hedge], term: usize, negated: bool) -> String {
    let mut letters: Vec<String> = Vec::with_capacity(hedges.len() + 1);
    let all = negated
        .then_some(Hedge::Not)
        .into_iter()
        .chain(hedges.iter().copied());
    for h in all {
        let letter = match h {
            Hedge::Not => "n".to_string(),
            Hedge::Very => "v".to_string(),
            Hedge::Somewhat => "s".to_string(),
            Hedge::Extremely => "e".to_string(),
            Hedge::Seldom => "l".to_string(),
            // Bit-exact: `power(2)` is `very` in value but another atom here (no false merge).
            Hedge::Power(p) => format!("p{:x};", p.to_bits()),
        };
        if letter == "n" && letters.last().is_some_and(|l| l == "n") {
            letters.pop();
        } else {
            letters.push(letter);
        }
    }
    format!("{input}.{}.{term}", letters.concat())
}

fn nnf(e: &Expr, negated: bool, laws: Laws) -> Node {
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => Node::Atom(proposition(input.index(), hedges, term.index(), negated)),
        // An output read: an atom of its own, apart from every input's.
        Expr::Concluded {
            output,
            hedges,
            term,
            ..
        } => Node::Atom(format!(
            "out{}",
            proposition(output.index(), hedges, term.index(), negated)
        )),
        Expr::Not(inner, _) => nnf_negated(inner, !negated, laws),
        Expr::And(items, _) => junction(items, negated, true, laws),
        Expr::Or(items, _) => junction(items, negated, false, laws),
    }
}

/// `inner` under an even (`negated == false`) or odd number of `not`s.
fn nnf_negated(inner: &Expr, negated: bool, laws: Laws) -> Node {
    match inner {
        Expr::Is { .. } | Expr::Concluded { .. } | Expr::Not(..) => nnf(inner, negated, laws),
        _ if !negated => nnf(inner, false, laws),
        _ if laws.de_morgan => nnf(inner, true, laws),
        // Without De Morgan a negated junction stays one opaque atom.
        _ => Node::Atom(format!("!({})", text(&nnf(inner, false, laws), laws))),
    }
}

fn junction(items: &[Expr], negated: bool, and: bool, laws: Laws) -> Node {
    if negated && !laws.de_morgan {
        let plain = junction(items, false, and, laws);
        return Node::Atom(format!("!({})", text(&plain, laws)));
    }
    // De Morgan swaps the junction when negated.
    let children: Vec<Node> = items.iter().map(|i| nnf(i, negated, laws)).collect();
    if and != negated {
        Node::And(children)
    } else {
        Node::Or(children)
    }
}

/// The children of a junction with nested junctions of the same kind flattened.
fn flat(children: &[Node], and: bool) -> Vec<&Node> {
    let mut out = Vec::new();
    for child in children {
        match (child, and) {
            (Node::And(inner), true) | (Node::Or(inner), false) => out.extend(flat(inner, and)),
            _ => out.push(child),
        }
    }
    out
}

/// Sorted, flattened text of a node (duplicates dropped only where `x and x` is `x`).
fn text(node: &Node, laws: Laws) -> String {
    let (children, and) = match node {
        Node::Atom(a) => return a.clone(),
        Node::And(c) => (c, true),
        Node::Or(c) => (c, false),
    };
    let mut parts: Vec<String> = flat(children, and)
        .into_iter()
        .map(|n| text(n, laws))
        .collect();
    parts.sort();
    if laws.lattice {
        parts.dedup();
    }
    if parts.len() == 1 {
        return parts.pop().unwrap_or_default();
    }
    format!("{}({})", if and { "&" } else { "|" }, parts.join(","))
}

/// The irredundant disjunctive normal form, clauses sorted; `None` past [`MAX_CLAUSES`].
fn dnf(node: &Node) -> Option<Vec<BTreeSet<String>>> {
    let clauses = match node {
        Node::Atom(a) => vec![BTreeSet::from([a.clone()])],
        Node::Or(children) => {
            let mut all = Vec::new();
            for child in children {
                all.extend(dnf(child)?);
                if all.len() > MAX_CLAUSES {
                    return None;
                }
            }
            all
        }
        Node::And(children) => {
            let mut acc = vec![BTreeSet::new()];
            for child in children {
                let right = dnf(child)?;
                if acc.len() * right.len() > MAX_CLAUSES {
                    return None;
                }
                acc = acc
                    .iter()
                    .flat_map(|l| right.iter().map(move |r| l.union(r).cloned().collect()))
                    .collect();
            }
            acc
        }
    };
    Some(absorb(clauses))
}

/// Drops repeated clauses and every clause that contains another (`a or (a and b)` is `a`).
fn absorb(mut clauses: Vec<BTreeSet<String>>) -> Vec<BTreeSet<String>> {
    clauses.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    clauses.dedup();
    let mut kept: Vec<BTreeSet<String>> = Vec::new();
    for clause in clauses {
        if !kept.iter().any(|k| k.is_subset(&clause)) {
            kept.push(clause);
        }
    }
    kept.sort();
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller(operators: &str, conditions: &[&str]) -> Controller {
        let rules: String = conditions
            .iter()
            .map(|c| format!("if {c} then y is a\n"))
            .collect();
        let text = format!(
            "controller c {{ {operators}
                input e in [0, 1] {{ n = triangle(0, 0, 0.5)  p = triangle(0.5, 1, 1) }}
                input d in [0, 1] {{ n = triangle(0, 0, 0.5)  p = triangle(0.5, 1, 1) }}
                output y in [0, 1] {{ a = triangle(0, 0, 1) }}
                rules {{ {rules} }} }}"
        );
        let mut cs = crate::compile(&crate::SourceFile::new("c.fz", text)).expect("compiles");
        cs.remove(0)
    }

    fn keys(operators: &str, conditions: &[&str]) -> Vec<String> {
        let c = controller(operators, conditions);
        c.rules.iter().map(|r| key(&c, &r.antecedent)).collect()
    }

    #[test]
    fn de_morgan_holds_for_dual_operators_only() {
        let pair = ["not (e is not p or d is not p)", "e is p and d is p"];
        let k = keys("", &pair);
        assert_eq!(k[0], k[1]);
        let k = keys("and = prod  or = probsum", &pair);
        assert_eq!(k[0], k[1]);
        let k = keys("and = prod  or = max", &pair);
        assert_ne!(k[0], k[1]);
    }

    #[test]
    fn lattice_laws_only_for_min_max() {
        let conditions = [
            "e is p and (d is p or d is n)",
            "(e is p and d is n) or (d is p and e is p)",
            "e is p or (e is p and d is n)",
            "e is p and e is p",
            "e is p",
            "not (e is not p)",
            "e is not not p",
        ];
        let k = keys("", &conditions);
        assert_eq!(k[0], k[1]);
        assert!(k[2..].iter().all(|x| *x == k[4]), "{k:?}");
        let k = keys("and = prod  or = probsum", &conditions);
        assert_ne!(k[0], k[1]);
        assert_ne!(k[3], k[4]);
        assert_eq!(k[5], k[4]);
        assert_eq!(k[6], k[4]);
    }

    #[test]
    fn different_conditions_keep_different_keys() {
        let k = keys(
            "",
            &[
                "e is p and d is p",
                "e is p or d is p",
                "e is very p",
                "e is not p",
            ],
        );
        let distinct: BTreeSet<&String> = k.iter().collect();
        assert_eq!(distinct.len(), k.len());
    }
}

//! Settings the chosen defuzzifiers ignore: FZW0601 (`resolution`, `samples`), FZW0602 (`implication`).

use super::{Lint, LintCode};
use crate::ast;
use crate::ir::Controller;

fn setting<'a>(
    settings: impl IntoIterator<Item = &'a ast::Setting>,
    key: &str,
) -> Option<&'a ast::Setting> {
    settings.into_iter().find(|s| s.key.text == key)
}

fn controller_settings(syntax: &ast::Controller) -> impl Iterator<Item = &ast::Setting> {
    syntax.items.iter().filter_map(|i| match i {
        ast::Item::Setting(s) => Some(s),
        _ => None,
    })
}

/// FZW0601 and FZW0602.
pub(crate) fn lint(c: &Controller, syntax: &ast::Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    let variables: Vec<&ast::Variable> = syntax
        .items
        .iter()
        .filter_map(|i| match i {
            ast::Item::Variable(v) if v.kind == ast::VarKind::Output => Some(v),
            _ => None,
        })
        .collect();
    for o in &c.outputs {
        if o.resolution.is_none() || !o.defuzzifier.is_weighted() {
            continue;
        }
        let own = variables
            .iter()
            .find(|v| v.name.text == o.variable.name)
            .and_then(|v| sampling(&v.settings));
        let Some(s) = own.or_else(|| sampling(controller_settings(syntax))) else {
            continue;
        };
        found.push(
            Lint::new(
                LintCode::ResolutionIgnored,
                format!(
                    "`{}` has no effect on `{}`, a weighted (Sugeno) output",
                    s.key.text, o.variable.name
                ),
                s.span,
            )
            .with_primary("ignored")
            .with_label(
                o.variable.name_span,
                "defuzzified by a weighted mean or sum",
            )
            .with_help(
                "resolution and samples only change how area and maximum defuzzifiers sample; delete it",
            ),
        );
    }
    let all_weighted =
        !c.outputs.is_empty() && c.outputs.iter().all(|o| o.defuzzifier.is_weighted());
    if all_weighted {
        if let Some(s) = setting(controller_settings(syntax), "implication") {
            found.push(
                Lint::new(
                    LintCode::ImplicationIgnored,
                    "`implication` has no effect: every output of this controller is weighted (Sugeno)",
                    s.span,
                )
                .with_primary("ignored")
                .with_help(
                    "implication shapes fuzzy output sets, which weighted outputs do not have; \
                     delete it",
                ),
            );
        }
    }
    found
}

/// The `resolution` or `samples` setting among these.
fn sampling<'a>(settings: impl IntoIterator<Item = &'a ast::Setting>) -> Option<&'a ast::Setting> {
    settings
        .into_iter()
        .find(|s| matches!(s.key.text.as_str(), "resolution" | "samples"))
}

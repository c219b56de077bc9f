//! Limits every reader shares (`.fz`, FCL, FLL), so that all of them refuse the same inputs
//! with the same words instead of overflowing the stack or the arithmetic.

use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// How deeply groups may nest inside a condition, in every reader.
///
/// A group is `( ... )`, `not ( ... )` (one level, as in `.fz`), or a `NOT` applied to one
/// operand (FCL), which `.fz` writes as `not ( ... )`. Reading, lowering and writing recurse
/// once per level, so deeper nesting would overflow the stack.
pub const MAX_NESTING: usize = 64;

/// The refusal of a group nested `depth` deep (more than [`MAX_NESTING`]), at the group's opener.
pub fn too_deep(span: Span, depth: usize) -> Diagnostic {
    Diagnostic::new(
        Code::Syntax,
        format!("condition nested {depth} deep; the limit is {MAX_NESTING}"),
        span,
    )
    .with_primary(format!("group nested more than {MAX_NESTING} deep"))
    .with_help(format!(
        "groups `( ... )` and `not ( ... )` (FCL: `NOT`) may nest at most {MAX_NESTING} deep; \
         simplify the condition or split the rule"
    ))
}

/// A counter of open groups for a recursive-descent reader.
#[derive(Debug, Clone, Copy, Default)]
pub struct Nesting {
    depth: usize,
}

impl Nesting {
    /// Opens a group at `span`; `Err` once more than [`MAX_NESTING`] are open.
    pub fn enter(&mut self, span: Span) -> Result<(), Diagnostic> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            Err(too_deep(span, self.depth))
        } else {
            Ok(())
        }
    }

    /// Closes the innermost group.
    pub fn exit(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }
}

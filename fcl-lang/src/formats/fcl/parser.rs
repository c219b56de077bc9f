//! Tokens to a syntax tree of FCL function blocks, by recursive descent.
//!
//! One grammar covers IEC 61131-7 and the dialects of jFuzzyLogic and fuzzylite: keywords in
//! any case, shape functions after `:=` (`TRIAN 0 5 10`, `Triangle 0 5 10`), settings in
//! either block (`ACCU` in `RULEBLOCK` or `DEFUZZIFY`), rules with or without the final `;`.
//! What the settings and shapes mean is decided in [`super::build`]; this file only knows the
//! shape of the text; rules and conditions are parsed in [`super::rules`]. A syntax error
//! stops the parse (one diagnostic, like the `.fz` parser).

use super::lexer::{Kind, Token};
use super::MixedAndOr;
use crate::ast::{self, Name, Number};
use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// `FUNCTION_BLOCK name ... END_FUNCTION_BLOCK`.
#[derive(Debug, Clone)]
pub(crate) struct FunctionBlock {
    pub doc: Vec<String>,
    pub name: Option<Name>,
    /// The `FUNCTION_BLOCK` keyword.
    pub keyword: Span,
    pub span: Span,
    pub vars: Vec<VarDecl>,
    pub blocks: Vec<VarBlock>,
    pub rule_blocks: Vec<RuleBlock>,
    /// `OPTION ... END_OPTION` blocks (manufacturer specific).
    pub options: Vec<Span>,
}

/// `name : REAL;` in `VAR_INPUT` or `VAR_OUTPUT`, with jFuzzyLogic's optional `RANGE`.
#[derive(Debug, Clone)]
pub(crate) struct VarDecl {
    pub doc: Vec<String>,
    pub name: Name,
    pub output: bool,
    pub ty: Name,
    pub unit: Option<String>,
    pub range: Option<RangeDecl>,
}

/// `RANGE := (lo .. hi);`.
#[derive(Debug, Clone)]
pub(crate) struct RangeDecl {
    pub lo: Number,
    pub hi: Number,
    pub span: Span,
}

/// `FUZZIFY name ... END_FUZZIFY` or `DEFUZZIFY name ... END_DEFUZZIFY`.
#[derive(Debug, Clone)]
pub(crate) struct VarBlock {
    pub doc: Vec<String>,
    pub name: Name,
    pub output: bool,
    /// The `FUZZIFY` / `DEFUZZIFY` keyword.
    pub keyword: Span,
    pub terms: Vec<TermDecl>,
    pub ranges: Vec<RangeDecl>,
    pub settings: Vec<Setting>,
}

/// `KEY : value;` or `KEY := value | value;` (`METHOD`, `ACCU`, `DEFAULT`, `AND`, ...).
#[derive(Debug, Clone)]
pub(crate) struct Setting {
    pub key: Name,
    pub values: Vec<Value>,
    pub span: Span,
}

/// A setting's value.
#[derive(Debug, Clone)]
pub(crate) enum Value {
    Word(Name),
    Number(Number),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Word(n) => n.span,
            Value::Number(n) => n.span,
        }
    }
}

/// `TERM name := shape;`.
#[derive(Debug, Clone)]
pub(crate) struct TermDecl {
    pub doc: Vec<String>,
    pub name: Name,
    pub shape: ShapeDecl,
    /// From the first token after `:=` to the last before `;`.
    pub shape_span: Span,
}

/// What follows `TERM name :=`.
#[derive(Debug, Clone)]
pub(crate) enum ShapeDecl {
    /// `(x, y) (x, y) ...`: IEC's piecewise-linear membership.
    Points(Vec<(Number, Number, Span)>),
    /// A number: IEC's singleton (fuzzylite writes its `Constant` this way too).
    Number(Number),
    /// `NAME arg arg ...`: a dialect's shape function.
    Call { function: Name, args: Vec<ShapeArg> },
    /// fuzzylite's `Function formula`: the formula and where it is.
    Formula(String, Span),
}

/// An argument of a shape function.
#[derive(Debug, Clone)]
pub(crate) enum ShapeArg {
    Number(Number),
    /// A point where a number belongs (reported by the builder).
    Point(Span),
}

/// `RULEBLOCK name ... END_RULEBLOCK`.
#[derive(Debug, Clone)]
pub(crate) struct RuleBlock {
    pub keyword: Span,
    pub settings: Vec<Setting>,
    pub rules: Vec<ast::Rule>,
}

/// Parses every function block of a file. Fatal: the first syntax error. Non-fatal (returned
/// beside the tree): conditions mixing `AND` and `OR` without parentheses when `mixed` rejects
/// them.
pub(crate) fn parse(tokens: &[Token], mixed: MixedAndOr) -> Result<Parsed, Diagnostic> {
    let mut p = Parser {
        tokens,
        pos: 0,
        mixed,
        errors: Vec::new(),
        nesting: crate::limits::Nesting::default(),
        notes: Vec::new(),
    };
    let mut blocks = Vec::new();
    while !matches!(p.peek().kind, Kind::End) {
        blocks.push(p.function_block()?);
    }
    if blocks.is_empty() {
        return Err(Diagnostic::new(
            Code::ImportSyntax,
            "no FUNCTION_BLOCK in the file",
            p.peek().span,
        )
        .with_primary("expected `FUNCTION_BLOCK`")
        .with_help("an FCL file holds `FUNCTION_BLOCK name ... END_FUNCTION_BLOCK`"));
    }
    Ok((blocks, p.errors, p.notes))
}

/// The function blocks, the errors found while reading on, and the notes.
pub(crate) type Parsed = (
    Vec<FunctionBlock>,
    Vec<Diagnostic>,
    Vec<crate::formats::Note>,
);

pub(super) struct Parser<'t> {
    tokens: &'t [Token],
    pos: usize,
    pub(super) mixed: MixedAndOr,
    pub(super) errors: Vec<Diagnostic>,
    /// Open groups of the condition being read (`(`, `NOT`), against the shared limit.
    pub(super) nesting: crate::limits::Nesting,
    /// Where the reading follows one tool's meaning of a construct others lack, said once each.
    pub(super) notes: Vec<crate::formats::Note>,
}

/// Words that end or start an item, so never the optional name of a block.
const ITEM_WORDS: &[&str] = &[
    "VAR_INPUT",
    "VAR_OUTPUT",
    "FUZZIFY",
    "DEFUZZIFY",
    "RULEBLOCK",
    "END_FUNCTION_BLOCK",
    "OPTION",
    "AND",
    "OR",
    "ACT",
    "ACCU",
    "RULE",
    "END_RULEBLOCK",
    "ENABLED",
];

impl<'t> Parser<'t> {
    pub(super) fn peek(&self) -> &'t Token {
        &self.tokens[self.pos]
    }

    pub(super) fn peek_at(&self, ahead: usize) -> &'t Token {
        &self.tokens[(self.pos + ahead).min(self.tokens.len() - 1)]
    }

    pub(super) fn bump(&mut self) -> &'t Token {
        let t = &self.tokens[self.pos];
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }

    pub(super) fn prev_end(&self) -> usize {
        self.tokens[self.pos.saturating_sub(1)].span.end
    }

    pub(super) fn error(&self, expected: &str, help: &str) -> Diagnostic {
        let t = self.peek();
        Diagnostic::new(
            Code::ImportSyntax,
            format!("expected {expected}, found {}", t.describe()),
            t.span,
        )
        .with_primary(format!("expected {expected}"))
        .with_help(help)
    }

    pub(super) fn keyword(&mut self, word: &str, help: &str) -> Result<Span, Diagnostic> {
        if self.peek().is_word(word) {
            Ok(self.bump().span)
        } else {
            Err(self.error(&format!("`{word}`"), help))
        }
    }

    pub(super) fn punct(&mut self, p: &str, help: &str) -> Result<Span, Diagnostic> {
        if self.peek().is_punct(p) {
            Ok(self.bump().span)
        } else {
            Err(self.error(&format!("`{p}`"), help))
        }
    }

    pub(super) fn eat_punct(&mut self, p: &str) -> bool {
        let found = self.peek().is_punct(p);
        if found {
            self.bump();
        }
        found
    }

    pub(super) fn name(&mut self, what: &str, help: &str) -> Result<Name, Diagnostic> {
        match &self.peek().kind {
            Kind::Word(w) => {
                let text = w.clone();
                let span = self.bump().span;
                Ok(Name { text, span })
            }
            _ => Err(self.error(what, help)),
        }
    }

    /// A name unless the next word starts an item.
    fn optional_name(&mut self) -> Option<Name> {
        let t = self.peek();
        match &t.kind {
            Kind::Word(w) if !ITEM_WORDS.iter().any(|k| w.eq_ignore_ascii_case(k)) => {
                self.bump();
                Some(Name {
                    text: w.clone(),
                    span: t.span,
                })
            }
            _ => None,
        }
    }

    /// A signed number; `nan` and `inf` (as fuzzylite writes them) are numbers too.
    pub(super) fn number(&mut self, help: &str) -> Result<Number, Diagnostic> {
        let start = self.peek().span.start;
        let sign = if self.eat_punct("-") {
            -1.0
        } else {
            self.eat_punct("+");
            1.0
        };
        let t = self.peek();
        let value = match &t.kind {
            Kind::Number(v) => *v,
            Kind::Word(w) if w.eq_ignore_ascii_case("nan") => f64::NAN,
            Kind::Word(w)
                if w.eq_ignore_ascii_case("inf") || w.eq_ignore_ascii_case("infinity") =>
            {
                f64::INFINITY
            }
            _ => return Err(self.error("a number", help)),
        };
        self.bump();
        Ok(Number::plain(
            sign * value,
            Span::new(start, self.prev_end()),
        ))
    }

    fn starts_number(&self) -> bool {
        let t = self.peek();
        let t = if t.is_punct("-") || t.is_punct("+") {
            self.peek_at(1)
        } else {
            t
        };
        matches!(&t.kind, Kind::Number(_))
            || t.is_word("nan")
            || t.is_word("inf")
            || t.is_word("infinity")
    }

    fn function_block(&mut self) -> Result<FunctionBlock, Diagnostic> {
        let doc = self.peek().doc.clone();
        let keyword = self.keyword(
            "FUNCTION_BLOCK",
            "an FCL file holds `FUNCTION_BLOCK name ... END_FUNCTION_BLOCK`",
        )?;
        let mut fb = FunctionBlock {
            doc,
            name: self.optional_name(),
            keyword,
            span: keyword,
            vars: Vec::new(),
            blocks: Vec::new(),
            rule_blocks: Vec::new(),
            options: Vec::new(),
        };
        loop {
            let t = self.peek();
            if t.is_word("END_FUNCTION_BLOCK") {
                fb.span = keyword.join(self.bump().span);
                return Ok(fb);
            } else if t.is_word("VAR_INPUT") || t.is_word("VAR_OUTPUT") {
                self.var_section(&mut fb.vars)?;
            } else if t.is_word("FUZZIFY") || t.is_word("DEFUZZIFY") {
                fb.blocks.push(self.var_block()?);
            } else if t.is_word("RULEBLOCK") {
                fb.rule_blocks.push(self.rule_block()?);
            } else if t.is_word("OPTION") {
                let start = self.bump().span;
                while !self.peek().is_word("END_OPTION") {
                    if matches!(self.peek().kind, Kind::End) {
                        return Err(self.error("`END_OPTION`", "close the block with `END_OPTION`"));
                    }
                    self.bump();
                }
                fb.options.push(start.join(self.bump().span));
            } else {
                return Err(self.error(
                    "`VAR_INPUT`, `VAR_OUTPUT`, `FUZZIFY`, `DEFUZZIFY`, `RULEBLOCK` or `END_FUNCTION_BLOCK`",
                    "a function block declares its variables, fuzzifies inputs, defuzzifies outputs and holds rule blocks",
                ));
            }
        }
    }

    fn var_section(&mut self, vars: &mut Vec<VarDecl>) -> Result<(), Diagnostic> {
        let output = self.bump().is_word("VAR_OUTPUT");
        while !self.peek().is_word("END_VAR") {
            let doc = self.peek().doc.clone();
            let name = self.name(
                "a variable name or `END_VAR`",
                "declare variables as `name : REAL;` and close the section with `END_VAR`",
            )?;
            self.punct(":", "declare variables as `name : REAL;`")?;
            let ty = self.name("a type", "FCL variables are `REAL`")?;
            self.punct(";", "end the declaration with `;`")?;
            let unit = self.tokens[self.pos - 1].unit.clone();
            let range = if self.peek().is_word("RANGE") {
                Some(self.range()?)
            } else {
                None
            };
            vars.push(VarDecl {
                doc,
                name,
                output,
                ty,
                unit,
                range,
            });
        }
        self.bump();
        Ok(())
    }

    fn range(&mut self) -> Result<RangeDecl, Diagnostic> {
        let help = "write `RANGE := (lo .. hi);`";
        let start = self.keyword("RANGE", help)?;
        self.punct(":=", help)?;
        self.punct("(", help)?;
        let lo = self.number(help)?;
        self.punct("..", help)?;
        let hi = self.number(help)?;
        let close = self.punct(")", help)?;
        self.punct(";", help)?;
        Ok(RangeDecl {
            lo,
            hi,
            span: start.join(close),
        })
    }

    fn var_block(&mut self) -> Result<VarBlock, Diagnostic> {
        let doc = self.peek().doc.clone();
        let first = self.bump();
        let output = first.is_word("DEFUZZIFY");
        let end = if output {
            "END_DEFUZZIFY"
        } else {
            "END_FUZZIFY"
        };
        let name = self.name(
            "a variable name",
            &format!(
                "write `{} name`",
                if output { "DEFUZZIFY" } else { "FUZZIFY" }
            ),
        )?;
        let mut block = VarBlock {
            doc,
            name,
            output,
            keyword: first.span,
            terms: Vec::new(),
            ranges: Vec::new(),
            settings: Vec::new(),
        };
        loop {
            let t = self.peek();
            if t.is_word(end) {
                self.bump();
                return Ok(block);
            } else if t.is_word("TERM") {
                block.terms.push(self.term()?);
            } else if t.is_word("RANGE") {
                block.ranges.push(self.range()?);
            } else if matches!(t.kind, Kind::Word(_))
                && (self.peek_at(1).is_punct(":") || self.peek_at(1).is_punct(":="))
            {
                block.settings.push(self.setting()?);
            } else {
                return Err(self.error(
                    &format!("`TERM`, a setting or `{end}`"),
                    "a block holds `TERM name := ...;`, `RANGE := (lo .. hi);` and settings such as `METHOD : COG;`",
                ));
            }
        }
    }

    /// `KEY : value {, value} ;` or `KEY := value {| value} ;`.
    fn setting(&mut self) -> Result<Setting, Diagnostic> {
        let key = self.name("a setting", "")?;
        self.bump(); // `:` or `:=`, checked by the caller
        let mut values = Vec::new();
        loop {
            if self.starts_number() {
                values.push(Value::Number(self.number("")?));
            } else {
                values.push(Value::Word(
                    self.name("a value", &format!("write `{} : VALUE;`", key.text))?,
                ));
            }
            if !(self.eat_punct(",") || self.eat_punct("|")) {
                break;
            }
        }
        let end = self.punct(";", "end the setting with `;`")?;
        Ok(Setting {
            span: key.span.join(end),
            key,
            values,
        })
    }

    fn term(&mut self) -> Result<TermDecl, Diagnostic> {
        let doc = self.peek().doc.clone();
        self.bump();
        let help = "write `TERM name := (x, y) (x, y) ...;`, `TERM name := value;` or a shape function such as `TRIAN 0 5 10`";
        let name = self.name("a term name", help)?;
        self.punct(":=", help)?;
        let start = self.peek().span.start;
        let shape = if self.peek().is_punct("(") {
            let mut points = Vec::new();
            while self.peek().is_punct("(") {
                points.push(self.point()?);
            }
            ShapeDecl::Points(points)
        } else if self.starts_number() {
            ShapeDecl::Number(self.number(help)?)
        } else if let (true, Kind::Formula(text)) =
            (self.peek().is_word("Function"), &self.peek_at(1).kind)
        {
            let text = text.clone();
            self.bump();
            let span = self.bump().span;
            ShapeDecl::Formula(text, span)
        } else {
            let function = self.name("a membership function", help)?;
            let mut args = Vec::new();
            while !self.peek().is_punct(";") {
                if self.peek().is_punct("(") {
                    let (_, _, span) = self.point()?;
                    args.push(ShapeArg::Point(span));
                } else if self.starts_number() {
                    args.push(ShapeArg::Number(self.number(help)?));
                } else {
                    return Err(self.error("a number, a point or `;`", help));
                }
            }
            ShapeDecl::Call { function, args }
        };
        let shape_span = Span::new(start, self.prev_end().max(start));
        self.punct(";", "end the term with `;`")?;
        Ok(TermDecl {
            doc,
            name,
            shape,
            shape_span,
        })
    }

    fn point(&mut self) -> Result<(Number, Number, Span), Diagnostic> {
        let help = "a point is `(x, y)` with numbers x and y";
        let open = self.punct("(", help)?;
        let x = self.number(help)?;
        self.punct(",", help)?;
        let y = self.number(help)?;
        let close = self.punct(")", help)?;
        Ok((x, y, open.join(close)))
    }

    fn rule_block(&mut self) -> Result<RuleBlock, Diagnostic> {
        let keyword = self.bump().span;
        self.optional_name();
        let mut block = RuleBlock {
            keyword,
            settings: Vec::new(),
            rules: Vec::new(),
        };
        loop {
            let t = self.peek();
            if t.is_word("END_RULEBLOCK") {
                self.bump();
                return Ok(block);
            } else if t.is_word("RULE") {
                let rule = self.rule()?;
                block.rules.extend(self.split_repeated_outputs(rule));
            } else if matches!(t.kind, Kind::Word(_))
                && (self.peek_at(1).is_punct(":") || self.peek_at(1).is_punct(":="))
            {
                block.settings.push(self.setting()?);
            } else {
                return Err(self.error(
                    "`RULE`, a setting or `END_RULEBLOCK`",
                    "a rule block holds `AND : MIN;`, `ACT : MIN;`, `ACCU : MAX;` and `RULE 1 : IF ... THEN ...;`",
                ));
            }
        }
    }
}

//! Formula terms (`function("sin(x) / x")`, fuzzylite's `Function`): parsing, evaluation and
//! writing of the arithmetic expressions they hold.
//!
//! The syntax is fuzzylite's: numbers, names, `pi`, parentheses, the binary operators `^` (also
//! `**`), `*`, `/`, `%`, `+`, `-`, `and`, `or`, the unary `-` (also `.-`, `~`), `+` (`.+`) and
//! `!`, and the functions of pyfuzzylite 8 (`sin(x)`, `pow(a, b)`, `gt(a, b)`, ...). Where
//! fuzzylite 6 and pyfuzzylite 8 differ, this follows pyfuzzylite 8: `%` takes the sign of
//! the divisor (Python's remainder) and `round` rounds halves to even. Operators of equal
//! precedence group from the left, `^` from the right, as pyfuzzylite 8 parses them.

use crate::span::Span;

/// A formula over operands `V`: names as parsed, then the variables they resolve to.
#[derive(Debug, Clone, PartialEq)]
pub enum Formula<V> {
    /// A number.
    Number(f64),
    /// An operand.
    Operand(V),
    /// A unary operator applied to a formula.
    Unary(UnaryOp, Box<Formula<V>>),
    /// A binary operator applied to two formulas.
    Binary(BinaryOp, Box<Formula<V>>, Box<Formula<V>>),
    /// A function of its arguments (as many as [`Func::arity`]).
    Call(Func, Vec<Formula<V>>),
}

/// What a name in a formula stands for, once resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operand {
    /// `x`: the value a membership function is evaluated at.
    X,
    /// An input's value (clamped to its range; NaN stays NaN).
    Input(crate::ir::InputId),
    /// An output's value, computed before the output that reads it.
    Output(crate::ir::OutputId),
}

/// A name as written in a formula.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    /// The text.
    pub text: String,
    /// Where it is, in the file.
    pub span: Span,
}

/// Unary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-a` (`~a`, `.-a`).
    Neg,
    /// `!a`: 1 where `a` is 0, else 0.
    Not,
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    /// `a ^ b`.
    Pow,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// `a % b`: the remainder with the sign of `b`.
    Rem,
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a and b`: 1 where both are not 0.
    And,
    /// `a or b`: 1 where either is not 0.
    Or,
}

impl BinaryOp {
    fn precedence(self) -> u8 {
        match self {
            BinaryOp::Pow => 5,
            BinaryOp::Mul | BinaryOp::Div | BinaryOp::Rem => 4,
            BinaryOp::Add | BinaryOp::Sub => 3,
            BinaryOp::And => 2,
            BinaryOp::Or => 1,
        }
    }

    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Pow => "^",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Rem => "%",
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::And => "and",
            BinaryOp::Or => "or",
        }
    }
}

macro_rules! functions {
    ($($variant:ident $name:literal $arity:literal: $doc:literal),* $(,)?) => {
        /// The functions a formula may call, pyfuzzylite 8's.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Func {
            $(#[doc = $doc] $variant,)*
        }

        impl Func {
            /// Every function.
            pub const ALL: &'static [Func] = &[$(Func::$variant),*];

            /// The function's name.
            pub fn name(self) -> &'static str {
                match self { $(Func::$variant => $name,)* }
            }

            /// Its number of arguments.
            pub fn arity(self) -> usize {
                match self { $(Func::$variant => $arity,)* }
            }
        }
    };
}

functions! {
    Gt "gt" 2: "`gt(a, b)`: 1 where `a > b`, else 0.",
    Ge "ge" 2: "`ge(a, b)`: 1 where `a >= b`, else 0.",
    Eq "eq" 2: "`eq(a, b)`: 1 where `a == b`, else 0.",
    Neq "neq" 2: "`neq(a, b)`: 1 where `a != b`, else 0.",
    Le "le" 2: "`le(a, b)`: 1 where `a <= b`, else 0.",
    Lt "lt" 2: "`lt(a, b)`: 1 where `a < b`, else 0.",
    Min "min" 2: "`min(a, b)`.",
    Max "max" 2: "`max(a, b)`.",
    Acos "acos" 1: "`acos(a)`.",
    Asin "asin" 1: "`asin(a)`.",
    Atan "atan" 1: "`atan(a)`.",
    Ceil "ceil" 1: "`ceil(a)`.",
    Cos "cos" 1: "`cos(a)`.",
    Cosh "cosh" 1: "`cosh(a)`.",
    Exp "exp" 1: "`exp(a)`.",
    Abs "abs" 1: "`abs(a)`.",
    Fabs "fabs" 1: "`fabs(a)`: `abs(a)`.",
    Floor "floor" 1: "`floor(a)`.",
    Log "log" 1: "`log(a)`: the natural logarithm.",
    Log10 "log10" 1: "`log10(a)`.",
    Round "round" 1: "`round(a)`: halves to even.",
    Sin "sin" 1: "`sin(a)`.",
    Sinh "sinh" 1: "`sinh(a)`.",
    Sqrt "sqrt" 1: "`sqrt(a)`.",
    Tan "tan" 1: "`tan(a)`.",
    Tanh "tanh" 1: "`tanh(a)`.",
    Log1p "log1p" 1: "`log1p(a)`: `log(1 + a)`.",
    Acosh "acosh" 1: "`acosh(a)`.",
    Asinh "asinh" 1: "`asinh(a)`.",
    Atanh "atanh" 1: "`atanh(a)`.",
    Pow "pow" 2: "`pow(a, b)`: `a ^ b`.",
    Atan2 "atan2" 2: "`atan2(a, b)`.",
    Fmod "fmod" 2: "`fmod(a, b)`: the remainder with the sign of `a`.",
}

/// A formula that does not parse, with where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// What is wrong.
    pub message: String,
    /// Where, in the file.
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Op(&'static str),
    Open,
    Close,
    Comma,
}

/// The tokens of `text`, with their spans (`offset` is where `text` starts in the file).
fn lex(text: &str, offset: usize) -> Result<Vec<(Token, Span)>, ParseError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let span = |a: usize, b: usize| Span::new(offset + a, offset + b);
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_digit() || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let value = text[start..i].parse::<f64>().map_err(|_| ParseError {
                message: format!("`{}` is not a number", &text[start..i]),
                span: span(start, i),
            })?;
            out.push((Token::Number(value), span(start, i)));
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let word = &text[start..i];
            let token = match word {
                "and" => Token::Op("and"),
                "or" => Token::Op("or"),
                _ => Token::Name(word.to_string()),
            };
            out.push((token, span(start, i)));
            continue;
        }
        let two = text.get(i..i + 2);
        let (token, len) = match (c, two) {
            (_, Some("**")) => (Token::Op("^"), 2),
            (_, Some(".-")) => (Token::Op("-"), 2),
            (_, Some(".+")) => (Token::Op(".+"), 2),
            (b'(', _) => (Token::Open, 1),
            (b')', _) => (Token::Close, 1),
            (b',', _) => (Token::Comma, 1),
            (b'^', _) => (Token::Op("^"), 1),
            (b'*', _) => (Token::Op("*"), 1),
            (b'/', _) => (Token::Op("/"), 1),
            (b'%', _) => (Token::Op("%"), 1),
            (b'+', _) => (Token::Op("+"), 1),
            (b'-', _) => (Token::Op("-"), 1),
            (b'~', _) => (Token::Op("~"), 1),
            (b'!', _) => (Token::Op("!"), 1),
            _ => {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err(ParseError {
                    message: format!("`{ch}` is not part of a formula"),
                    span: span(i, i + ch.len_utf8()),
                });
            }
        };
        out.push((token, span(i, i + len)));
        i += len;
    }
    Ok(out)
}

struct Parser {
    tokens: Vec<(Token, Span)>,
    pos: usize,
    end: Span,
    depth: usize,
}

/// Nesting deeper than this is refused rather than recursed into.
const MAX_DEPTH: usize = 200;

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos).map(|t| &t.0)
    }

    fn here(&self) -> Span {
        self.tokens.get(self.pos).map_or(self.end, |t| t.1)
    }

    fn error<T>(&self, message: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError {
            message: message.into(),
            span: self.here(),
        })
    }

    fn binary_op(&self) -> Option<BinaryOp> {
        Some(match self.peek()? {
            Token::Op("^") => BinaryOp::Pow,
            Token::Op("*") => BinaryOp::Mul,
            Token::Op("/") => BinaryOp::Div,
            Token::Op("%") => BinaryOp::Rem,
            Token::Op("+") => BinaryOp::Add,
            Token::Op("-") => BinaryOp::Sub,
            Token::Op("and") => BinaryOp::And,
            Token::Op("or") => BinaryOp::Or,
            _ => return None,
        })
    }

    /// Operators of at least `min` precedence, grouped from the left.
    fn expr(&mut self, min: u8) -> Result<Formula<Name>, ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.error(format!("the formula nests deeper than {MAX_DEPTH} levels"));
        }
        let mut left = self.unary()?;
        while let Some(op) = self.binary_op() {
            if op.precedence() < min {
                break;
            }
            self.pos += 1;
            // `^` groups from the right, as in both peers; the others from the left.
            let next = match op {
                BinaryOp::Pow => op.precedence(),
                _ => op.precedence() + 1,
            };
            let right = self.expr(next)?;
            left = Formula::Binary(op, Box::new(left), Box::new(right));
        }
        self.depth -= 1;
        Ok(left)
    }

    /// pyfuzzylite 8's precedence: `~` and `!` bind tightest (`~2 ^ 2` is 4); a unary `-`
    /// (`.-`) and `+` stand with `^`, which they let bind first (`-2 ^ 2` is -4).
    fn unary(&mut self) -> Result<Formula<Name>, ParseError> {
        let (op, tight) = match self.peek() {
            Some(Token::Op("~")) => (UnaryOp::Neg, true),
            Some(Token::Op("!")) => (UnaryOp::Not, true),
            Some(Token::Op("-")) => (UnaryOp::Neg, false),
            Some(Token::Op(".+" | "+")) => {
                self.pos += 1;
                return self.expr(BinaryOp::Pow.precedence());
            }
            _ => return self.primary(),
        };
        self.pos += 1;
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.error(format!("the formula nests deeper than {MAX_DEPTH} levels"));
        }
        let inner = match tight {
            true => self.unary()?,
            false => self.expr(BinaryOp::Pow.precedence())?,
        };
        self.depth -= 1;
        Ok(match (op, inner) {
            (UnaryOp::Neg, Formula::Number(n)) => Formula::Number(-n),
            (op, inner) => Formula::Unary(op, Box::new(inner)),
        })
    }

    fn primary(&mut self) -> Result<Formula<Name>, ParseError> {
        let Some((token, span)) = self.tokens.get(self.pos).cloned() else {
            return self.error("the formula ends where a number, a name or `(` should follow");
        };
        self.pos += 1;
        match token {
            Token::Number(n) => Ok(Formula::Number(n)),
            Token::Open => {
                let inner = self.expr(0)?;
                match self.peek() {
                    Some(Token::Close) => {
                        self.pos += 1;
                        Ok(inner)
                    }
                    _ => self.error("expected `)`"),
                }
            }
            Token::Name(name) => {
                let func = Func::ALL.iter().copied().find(|f| f.name() == name);
                let called = matches!(self.peek(), Some(Token::Open));
                // pyfuzzylite 8's `pi` (a function of no arguments) is its value: written back
                // as the number, which fuzzylite 6 (without `pi`) reads too.
                if name == "pi" {
                    if called {
                        self.pos += 1;
                        if !matches!(self.peek(), Some(Token::Close)) {
                            return self.error("`pi` takes no arguments: write `pi`");
                        }
                        self.pos += 1;
                    }
                    return Ok(Formula::Number(std::f64::consts::PI));
                }
                match func {
                    Some(f) if called => {
                        self.pos += 1;
                        let mut args = vec![self.expr(0)?];
                        while matches!(self.peek(), Some(Token::Comma)) {
                            self.pos += 1;
                            args.push(self.expr(0)?);
                        }
                        if !matches!(self.peek(), Some(Token::Close)) {
                            return self.error("expected `,` or `)`");
                        }
                        self.pos += 1;
                        if args.len() != f.arity() {
                            return Err(ParseError {
                                message: format!(
                                    "`{}` takes {} argument{}, found {}",
                                    f.name(),
                                    f.arity(),
                                    if f.arity() == 1 { "" } else { "s" },
                                    args.len()
                                ),
                                span,
                            });
                        }
                        Ok(Formula::Call(f, args))
                    }
                    Some(f) => Err(ParseError {
                        message: format!("`{}` is a function: write `{}(...)`", f.name(), f.name()),
                        span,
                    }),
                    None if called => Err(ParseError {
                        message: format!("`{name}` is not a function of formulas"),
                        span,
                    }),
                    None => Ok(Formula::Operand(Name { text: name, span })),
                }
            }
            Token::Close => Err(ParseError {
                message: "unexpected `)`".into(),
                span,
            }),
            Token::Comma => Err(ParseError {
                message: "unexpected `,`".into(),
                span,
            }),
            Token::Op(op) => Err(ParseError {
                message: format!("`{op}` needs a number or a name before it"),
                span,
            }),
        }
    }
}

/// Parses `text`, which starts at byte `offset` of the file (for the spans).
pub fn parse(text: &str, offset: usize) -> Result<Formula<Name>, ParseError> {
    let tokens = lex(text, offset)?;
    let end = Span::new(offset + text.len(), offset + text.len());
    if tokens.is_empty() {
        return Err(ParseError {
            message: "the formula is empty".into(),
            span: Span::new(offset, offset + text.len()),
        });
    }
    let mut p = Parser {
        tokens,
        pos: 0,
        end,
        depth: 0,
    };
    let formula = p.expr(0)?;
    if p.pos < p.tokens.len() {
        return p.error("expected an operator or the end of the formula");
    }
    Ok(formula)
}

impl<V> Formula<V> {
    /// The formula with each operand mapped by `f`; the first error stops it.
    pub fn resolve<W, E>(&self, f: &mut impl FnMut(&V) -> Result<W, E>) -> Result<Formula<W>, E> {
        Ok(match self {
            Formula::Number(n) => Formula::Number(*n),
            Formula::Operand(v) => Formula::Operand(f(v)?),
            Formula::Unary(op, a) => Formula::Unary(*op, Box::new(a.resolve(f)?)),
            Formula::Binary(op, a, b) => {
                Formula::Binary(*op, Box::new(a.resolve(f)?), Box::new(b.resolve(f)?))
            }
            Formula::Call(func, args) => Formula::Call(
                *func,
                args.iter()
                    .map(|a| a.resolve(f))
                    .collect::<Result<_, _>>()?,
            ),
        })
    }

    /// Every operand, in order of writing.
    pub fn operands(&self) -> Vec<&V> {
        let mut out = Vec::new();
        self.visit(&mut |v| out.push(v));
        out
    }

    fn visit<'a>(&'a self, f: &mut impl FnMut(&'a V)) {
        match self {
            Formula::Number(_) => {}
            Formula::Operand(v) => f(v),
            Formula::Unary(_, a) => a.visit(f),
            Formula::Binary(_, a, b) => {
                a.visit(f);
                b.visit(f);
            }
            Formula::Call(_, args) => args.iter().for_each(|a| a.visit(f)),
        }
    }

    /// The formula as text that fuzzylite and this parser read back the same: parentheses
    /// where precedence needs them, negation as `~` (fuzzylite's `-` is binary only), operands
    /// named by `name`.
    pub fn text(&self, name: &impl Fn(&V) -> String) -> String {
        self.text_in(name, 0)
    }

    /// The text, in parentheses if its own precedence is below `outer`.
    fn text_in(&self, name: &impl Fn(&V) -> String, outer: u8) -> String {
        // `~` and `!` bind tighter than any binary operator.
        const TIGHT: u8 = 6;
        let wrap = |text: String, own: u8| match own < outer {
            true => format!("({text})"),
            false => text,
        };
        match self {
            Formula::Number(n) if *n < 0.0 || (*n == 0.0 && n.is_sign_negative()) => {
                wrap(format!("~{}", crate::display::number(-n)), TIGHT)
            }
            Formula::Number(n) => crate::display::number(*n),
            Formula::Operand(v) => name(v),
            Formula::Unary(op, a) => {
                let symbol = match op {
                    UnaryOp::Neg => "~",
                    UnaryOp::Not => "!",
                };
                wrap(format!("{symbol}{}", a.text_in(name, TIGHT)), TIGHT)
            }
            Formula::Binary(op, a, b) => {
                let p = op.precedence();
                // `^` groups from the right: its left operand needs parentheses at equal
                // precedence, the others' right operand does.
                let (left, right) = match op {
                    BinaryOp::Pow => (p + 1, p),
                    _ => (p, p + 1),
                };
                let text = format!(
                    "{} {} {}",
                    a.text_in(name, left),
                    op.symbol(),
                    b.text_in(name, right)
                );
                wrap(text, p)
            }
            Formula::Call(func, args) => {
                let args: Vec<String> = args.iter().map(|a| a.text_in(name, 0)).collect();
                format!("{}({})", func.name(), args.join(", "))
            }
        }
    }
}

impl Formula<Operand> {
    /// The value with `x` for [`Operand::X`], `inputs` and `outputs` by index.
    pub fn eval(&self, x: f64, inputs: &[f64], outputs: &[f64]) -> f64 {
        let get = |values: &[f64], i: usize| values.get(i).copied().unwrap_or(f64::NAN);
        match self {
            Formula::Number(n) => *n,
            Formula::Operand(Operand::X) => x,
            Formula::Operand(Operand::Input(id)) => get(inputs, id.index()),
            Formula::Operand(Operand::Output(id)) => get(outputs, id.index()),
            Formula::Unary(op, a) => unary(*op, a.eval(x, inputs, outputs)),
            Formula::Binary(op, a, b) => {
                binary(*op, a.eval(x, inputs, outputs), b.eval(x, inputs, outputs))
            }
            Formula::Call(func, args) => {
                let arg = |i: usize| args[i].eval(x, inputs, outputs);
                match func.arity() {
                    1 => call(*func, arg(0), 0.0),
                    _ => call(*func, arg(0), arg(1)),
                }
            }
        }
    }

    /// Whether the formula reads `x`.
    pub fn reads_x(&self) -> bool {
        self.operands().iter().any(|o| **o == Operand::X)
    }
}

/// A unary operator's value.
pub fn unary(op: UnaryOp, a: f64) -> f64 {
    match op {
        UnaryOp::Neg => -a,
        UnaryOp::Not => f64::from(u8::from(a == 0.0)),
    }
}

/// A binary operator's value.
pub fn binary(op: BinaryOp, a: f64, b: f64) -> f64 {
    match op {
        BinaryOp::Pow => a.powf(b),
        BinaryOp::Mul => a * b,
        BinaryOp::Div => a / b,
        BinaryOp::Rem => remainder(a, b),
        BinaryOp::Add => a + b,
        BinaryOp::Sub => a - b,
        BinaryOp::And => f64::from(u8::from(a != 0.0 && b != 0.0)),
        BinaryOp::Or => f64::from(u8::from(a != 0.0 || b != 0.0)),
    }
}

/// Python's (and numpy's) remainder: `fmod` moved onto the divisor's side.
pub fn remainder(a: f64, b: f64) -> f64 {
    let r = a % b;
    if r != 0.0 && (r < 0.0) != (b < 0.0) {
        r + b
    } else {
        r
    }
}

/// A function's value at one or two arguments (`b` unused by one-argument functions).
pub fn call(func: Func, a: f64, b: f64) -> f64 {
    let truth = |t: bool| f64::from(u8::from(t));
    match func {
        Func::Gt => truth(a > b),
        Func::Ge => truth(a >= b),
        Func::Eq => truth(a == b),
        Func::Neq => truth(a != b),
        Func::Le => truth(a <= b),
        Func::Lt => truth(a < b),
        Func::Min => a.min(b),
        Func::Max => a.max(b),
        Func::Acos => a.acos(),
        Func::Asin => a.asin(),
        Func::Atan => a.atan(),
        Func::Ceil => a.ceil(),
        Func::Cos => a.cos(),
        Func::Cosh => a.cosh(),
        Func::Exp => a.exp(),
        Func::Abs | Func::Fabs => a.abs(),
        Func::Floor => a.floor(),
        Func::Log => a.ln(),
        Func::Log10 => a.log10(),
        Func::Round => a.round_ties_even(),
        Func::Sin => a.sin(),
        Func::Sinh => a.sinh(),
        Func::Sqrt => a.sqrt(),
        Func::Tan => a.tan(),
        Func::Tanh => a.tanh(),
        Func::Log1p => a.ln_1p(),
        Func::Acosh => a.acosh(),
        Func::Asinh => a.asinh(),
        Func::Atanh => a.atanh(),
        Func::Pow => a.powf(b),
        Func::Atan2 => a.atan2(b),
        Func::Fmod => a % b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str, x: f64) -> f64 {
        let f = parse(text, 0).unwrap();
        let f = f
            .resolve(&mut |n: &Name| match n.text.as_str() {
                "x" => Ok::<_, ()>(Operand::X),
                _ => Err(()),
            })
            .unwrap();
        f.eval(x, &[], &[])
    }

    #[test]
    fn precedence_and_grouping_follow_fuzzylite() {
        assert_eq!(value("1 + 2 * 3", 0.0), 7.0);
        assert_eq!(value("(1 + 2) * 3", 0.0), 9.0);
        assert_eq!(value("8 / 4 / 2", 0.0), 1.0);
        assert_eq!(value("2 ^ 3 ^ 2", 0.0), 512.0);
        assert_eq!(value("2 ** 3", 0.0), 8.0);
        assert_eq!(value("-x ^ 2", 3.0), -9.0);
        assert_eq!(value("~x ^ 2", 3.0), 9.0);
        assert_eq!(value("~x + .-x", 2.0), -4.0);
        assert_eq!(value("1 - 2 - 3", 0.0), -4.0);
        assert_eq!(value("1 or 0 and 0", 0.0), 1.0);
        assert_eq!(value("!x", 0.0), 1.0);
    }

    #[test]
    fn functions_and_constants() {
        assert_eq!(value("max(x, 2) + min(x, 2)", 5.0), 7.0);
        assert_eq!(value("lt(x, 0.333) + gt(x, 1) + eq(x, 0.5)", 0.5), 1.0);
        assert!((value("sin(pi / 2)", 0.0) - 1.0).abs() < 1e-15);
        assert_eq!(value("pi()", 0.0), std::f64::consts::PI);
        assert_eq!(value("round(2.5) + round(3.5)", 0.0), 6.0);
        assert_eq!(value("-7 % 3", 0.0), 2.0);
        assert_eq!(value("fmod(-7, 3)", 0.0), -1.0);
        assert_eq!(value("fabs(x - 3)", 1.0), 2.0);
        assert_eq!(value("1e-3 * 2E+2", 0.0), 0.2);
    }

    #[test]
    fn errors_name_the_place() {
        let e = parse("sin(x", 10).unwrap_err();
        assert!(e.message.contains("`)`"), "{}", e.message);
        assert_eq!(e.span, Span::new(15, 15));
        let e = parse("pow(x)", 0).unwrap_err();
        assert!(e.message.contains("takes 2 arguments"), "{}", e.message);
        let e = parse("x $ 2", 0).unwrap_err();
        assert_eq!(e.span, Span::new(2, 3));
        assert!(parse("", 0).is_err());
        assert!(parse("foo(1)", 0)
            .unwrap_err()
            .message
            .contains("not a function"));
        let deep = format!("{}x{}", "(".repeat(500), ")".repeat(500));
        assert!(parse(&deep, 0)
            .unwrap_err()
            .message
            .contains("nests deeper"));
    }

    #[test]
    fn text_reads_back_the_same() {
        for source in [
            "sin(x) / x",
            "-x ^ 2 + 3 % -2",
            "lt(x, 0.333) * (x - 0) / 0.333",
            "pi * !x or 2",
        ] {
            let f = parse(source, 0).unwrap();
            let text = f.text(&|n: &Name| n.text.clone());
            let again = parse(&text, 0).unwrap();
            assert_eq!(again.text(&|n: &Name| n.text.clone()), text, "{source}");
            for x in [-1.5, 0.0, 0.25, 2.0] {
                let strip = |f: &Formula<Name>| {
                    f.resolve(&mut |_: &Name| Ok::<_, ()>(Operand::X))
                        .unwrap()
                        .eval(x, &[], &[])
                };
                let (a, b) = (strip(&f), strip(&again));
                assert!(
                    a == b || (a.is_nan() && b.is_nan()),
                    "{source} at {x}: {a} vs {b}"
                );
            }
        }
    }
}

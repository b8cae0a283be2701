//! The expression grammar of `kind = "equations"` plants, parsed into a flat syntax tree.
//!
//! ```text
//! expression := sum [ ("<" | "<=" | ">" | ">=" | "==" | "!=") sum ]     (1 if true, else 0)
//! sum        := product { ("+" | "-") product }
//! product    := unary { ("*" | "/") unary }
//! unary      := ("-" | "+") unary | power
//! power      := atom [ "^" unary ]                       (right-associative: 2^-x, -x^2 = -(x^2))
//! atom       := number | name | name "(" expression { "," expression } ")" | "(" expression ")"
//! ```
//! Numbers are TOML's floats (`1`, `0.5`, `1e-3`, `1_000.0`; no `.5`, `1.`, leading zeros,
//! `inf` or `nan`). Comparisons do not chain (`a < b < c` is refused; write `if(a < b, ...)`).
//!
//! Decisions:
//! - **A flat tree.** Nodes live in one `Vec` and name their children by index; a child is
//!   always pushed before its parent, so the compiler walks the vector once in order, and no
//!   pass (compiling, dropping) recurses over a tree whose depth a long sum `a + b + c + …`
//!   would make arbitrary. Only the parser recurses, and only into brackets, calls, signs and
//!   powers, at most [`MAX_NESTING`] levels: 10 000 nested brackets are an error, not a stack
//!   overflow.
//! - **Hand-written.** The grammar is twenty lines; the parser crates of the ecosystem
//!   (`meval`, `evalexpr`, `fasteval`) evaluate `f64` trees or dynamic values, none gives the
//!   flat, column-carrying form the generic compiled program is made from, and a parser
//!   combinator crate would not be shorter than this file.

/// How deep brackets, calls, signs and powers may nest.
pub const MAX_NESTING: usize = 200;

/// The longest expression, in bytes (a 6-joint robot's equations from a computer algebra
/// system are tens of kilobytes).
pub const MAX_LENGTH: usize = 262_144;

/// A syntax error: where (1-based character column) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    /// 1-based character column.
    pub column: usize,
    /// Why, and what would be valid.
    pub message: String,
}

fn error<T>(column: usize, message: impl Into<String>) -> Result<T, SyntaxError> {
    Err(SyntaxError {
        column,
        message: message.into(),
    })
}

/// A function of the grammar (see [`FUNCTIONS`]).
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Function {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Sqrt,
    Abs,
    Sign,
    Sat,
    Sig,
    Min,
    Max,
    Clamp,
    If,
}

/// Every function: its name, its arity and a one-line meaning (for `slidemode list`).
pub const FUNCTIONS: &[(&str, Function, usize, &str)] = &[
    ("sin", Function::Sin, 1, "sine [rad]"),
    ("cos", Function::Cos, 1, "cosine [rad]"),
    ("tan", Function::Tan, 1, "tangent [rad]"),
    ("asin", Function::Asin, 1, "arc sine, in [-pi/2, pi/2]"),
    ("acos", Function::Acos, 1, "arc cosine, in [0, pi]"),
    ("atan", Function::Atan, 1, "arc tangent"),
    ("atan2", Function::Atan2, 2, "atan2(y, x), in (-pi, pi]"),
    ("sinh", Function::Sinh, 1, "hyperbolic sine"),
    ("cosh", Function::Cosh, 1, "hyperbolic cosine"),
    ("tanh", Function::Tanh, 1, "hyperbolic tangent"),
    ("exp", Function::Exp, 1, "e^x"),
    ("ln", Function::Ln, 1, "natural logarithm"),
    ("log10", Function::Log10, 1, "decimal logarithm"),
    ("sqrt", Function::Sqrt, 1, "square root (IEEE)"),
    ("abs", Function::Abs, 1, "|x|"),
    ("sign", Function::Sign, 1, "sign(x), sign(0) = 0"),
    ("sat", Function::Sat, 1, "x clipped to [-1, 1]"),
    ("sig", Function::Sig, 2, "sig(x, p) = |x|^p sign(x)"),
    ("min", Function::Min, 2, "the smaller of two"),
    ("max", Function::Max, 2, "the larger of two"),
    ("clamp", Function::Clamp, 3, "clamp(x, lo, hi) = min(max(x, lo), hi)"),
    ("if", Function::If, 3, "if(cond, a, b): a where cond is true (non-zero), else b"),
];

/// The names a scenario may not give to a state, input, disturbance or parameter.
pub fn reserved(name: &str) -> bool {
    name == "pi" || name == "t" || FUNCTIONS.iter().any(|f| f.0 == name)
}

/// Whether `name` is a valid symbol name: a letter or `_`, then letters, digits, `_`.
pub fn is_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A binary operator (each named after what it computes).
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Binary {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

/// What a node is.
#[derive(Debug, Clone, PartialEq)]
pub enum NodeKind {
    /// A finite literal.
    Number(f64),
    /// A name (resolved by the compiler: a state, input, disturbance, parameter, `t`, `pi`).
    Name(String),
    /// `-a`.
    Neg(usize),
    /// `a op b`.
    Binary(Binary, usize, usize),
    /// `f(args…)`.
    Call(Function, Vec<usize>),
}

/// A node and the column it starts at (the operator's column for operators).
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// What it is.
    pub kind: NodeKind,
    /// 1-based character column of the node in its expression.
    pub column: usize,
}

/// A parsed expression: its nodes, children before parents; the last node is the root.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree {
    /// The nodes.
    pub nodes: Vec<Node>,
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

/// The tokens of `text`, each with its 1-based column.
fn tokens(text: &str) -> Result<Vec<(Token, usize)>, SyntaxError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let column = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            let digits = |i: &mut usize| {
                while *i < chars.len() && (chars[*i].is_ascii_digit() || chars[*i] == '_') {
                    *i += 1;
                }
            };
            digits(&mut i);
            if chars.get(i) == Some(&'.') {
                i += 1;
                digits(&mut i);
            }
            if matches!(chars.get(i), Some('e' | 'E')) {
                i += 1;
                if matches!(chars.get(i), Some('+' | '-')) {
                    i += 1;
                }
                digits(&mut i);
            }
            if chars
                .get(i)
                .is_some_and(|c| c.is_ascii_alphanumeric() || *c == '.' || *c == '_')
            {
                return error(
                    i + 1,
                    "a number runs into a name or another `.`; write a product as 2*x",
                );
            }
            let literal: String = chars[start..i].iter().collect();
            out.push((Token::Number(number(&literal, column)?), column));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Token::Name(chars[start..i].iter().collect()), column));
        } else {
            let next = chars.get(i + 1).copied();
            let (token, width) = match (c, next) {
                ('<', Some('=')) => (Token::Op("<="), 2),
                ('>', Some('=')) => (Token::Op(">="), 2),
                ('=', Some('=')) => (Token::Op("=="), 2),
                ('!', Some('=')) => (Token::Op("!="), 2),
                ('<', _) => (Token::Op("<"), 1),
                ('>', _) => (Token::Op(">"), 1),
                ('+', _) => (Token::Op("+"), 1),
                ('-', _) => (Token::Op("-"), 1),
                ('*', Some('*')) => {
                    return error(column, "`**` is not an operator here; write `^` for powers")
                }
                ('*', _) => (Token::Op("*"), 1),
                ('/', _) => (Token::Op("/"), 1),
                ('^', _) => (Token::Op("^"), 1),
                ('(', _) => (Token::Open, 1),
                (')', _) => (Token::Close, 1),
                (',', _) => (Token::Comma, 1),
                ('=', _) => return error(column, "`=` is not an operator; write `==` to compare"),
                _ => {
                    return error(
                        column,
                        format!(
                            "unexpected character {c:?}; expressions use numbers, names, \
                             + - * / ^, comparisons, brackets and commas"
                        ),
                    )
                }
            };
            out.push((token, column));
            i += width;
        }
    }
    Ok(out)
}

/// A TOML float literal (`1`, `0.5`, `1e-3`, `1_000.0`) as a finite `f64`.
fn number(literal: &str, column: usize) -> Result<f64, SyntaxError> {
    let bad = |why: &str| error(column, format!("`{literal}` is not a number: {why}"));
    let (mantissa, exponent) = match literal.find(['e', 'E']) {
        Some(k) => (&literal[..k], Some(&literal[k + 1..])),
        None => (literal, None),
    };
    let (integer, fraction) = match mantissa.split_once('.') {
        Some((i, f)) => (i, Some(f)),
        None => (mantissa, None),
    };
    let digits = |part: &str| {
        !part.is_empty()
            && part.split('_').all(|g| !g.is_empty() && g.chars().all(|c| c.is_ascii_digit()))
    };
    if !digits(integer) {
        return bad("TOML numbers start with a digit and have digits before a `.` (write 0.5)");
    }
    if integer.len() > 1 && integer.starts_with('0') {
        return bad("leading zeros are not allowed");
    }
    if let Some(f) = fraction {
        if !digits(f) {
            return bad("a `.` needs digits after it (write 1.0)");
        }
    }
    if let Some(e) = exponent {
        let e = e.strip_prefix(['+', '-']).unwrap_or(e);
        if !digits(e) {
            return bad("an exponent needs digits (1e-3)");
        }
    }
    let value: f64 = literal
        .replace('_', "")
        .parse()
        .or_else(|_| bad("expected a float such as 1, 0.5, 1e-3"))?;
    if !value.is_finite() {
        return bad("it overflows f64");
    }
    Ok(value)
}

struct Parser {
    tokens: Vec<(Token, usize)>,
    at: usize,
    end_column: usize,
    nodes: Vec<Node>,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at).map(|t| &t.0)
    }

    fn column(&self) -> usize {
        self.tokens.get(self.at).map_or(self.end_column, |t| t.1)
    }

    fn push(&mut self, kind: NodeKind, column: usize) -> usize {
        self.nodes.push(Node { kind, column });
        self.nodes.len() - 1
    }

    fn eat_op(&mut self, ops: &[&'static str]) -> Option<(&'static str, usize)> {
        match self.peek() {
            Some(Token::Op(op)) if ops.contains(op) => {
                let found = (*op, self.column());
                self.at += 1;
                Some(found)
            }
            _ => None,
        }
    }

    fn nest(&mut self) -> Result<(), SyntaxError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return error(
                self.column(),
                format!("nested more than {MAX_NESTING} levels deep (brackets, calls, signs, powers)"),
            );
        }
        Ok(())
    }

    fn expression(&mut self) -> Result<usize, SyntaxError> {
        const COMPARISONS: [&str; 6] = ["<", "<=", ">", ">=", "==", "!="];
        let left = self.sum()?;
        let Some((op, column)) = self.eat_op(&COMPARISONS) else {
            return Ok(left);
        };
        let right = self.sum()?;
        if let Some((_, again)) = self.eat_op(&COMPARISONS) {
            return error(again, "comparisons do not chain; combine them with if(...)");
        }
        let op = match op {
            "<" => Binary::Lt,
            "<=" => Binary::Le,
            ">" => Binary::Gt,
            ">=" => Binary::Ge,
            "==" => Binary::Eq,
            _ => Binary::Ne,
        };
        Ok(self.push(NodeKind::Binary(op, left, right), column))
    }

    fn sum(&mut self) -> Result<usize, SyntaxError> {
        let mut left = self.product()?;
        while let Some((op, column)) = self.eat_op(&["+", "-"]) {
            let right = self.product()?;
            let op = if op == "+" { Binary::Add } else { Binary::Sub };
            left = self.push(NodeKind::Binary(op, left, right), column);
        }
        Ok(left)
    }

    fn product(&mut self) -> Result<usize, SyntaxError> {
        let mut left = self.unary()?;
        while let Some((op, column)) = self.eat_op(&["*", "/"]) {
            let right = self.unary()?;
            let op = if op == "*" { Binary::Mul } else { Binary::Div };
            left = self.push(NodeKind::Binary(op, left, right), column);
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<usize, SyntaxError> {
        if let Some((op, column)) = self.eat_op(&["-", "+"]) {
            self.nest()?;
            let operand = self.unary()?;
            self.depth -= 1;
            return Ok(if op == "-" {
                self.push(NodeKind::Neg(operand), column)
            } else {
                operand
            });
        }
        self.power()
    }

    fn power(&mut self) -> Result<usize, SyntaxError> {
        let base = self.atom()?;
        let Some((_, column)) = self.eat_op(&["^"]) else {
            return Ok(base);
        };
        self.nest()?;
        let exponent = self.unary()?;
        self.depth -= 1;
        Ok(self.push(NodeKind::Binary(Binary::Pow, base, exponent), column))
    }

    fn close(&mut self, opened: usize) -> Result<(), SyntaxError> {
        if self.peek() == Some(&Token::Close) {
            self.at += 1;
            Ok(())
        } else {
            error(
                self.column(),
                format!("expected `)` to close the `(` at column {opened}"),
            )
        }
    }

    fn atom(&mut self) -> Result<usize, SyntaxError> {
        let column = self.column();
        let token = self.tokens.get(self.at).map(|t| t.0.clone());
        self.at += 1;
        match token {
            Some(Token::Number(v)) => Ok(self.push(NodeKind::Number(v), column)),
            Some(Token::Open) => {
                self.nest()?;
                let inner = self.expression()?;
                self.close(column)?;
                self.depth -= 1;
                Ok(inner)
            }
            Some(Token::Name(name)) if self.peek() == Some(&Token::Open) => {
                let open = self.column();
                self.at += 1;
                let Some(&(_, function, arity, _)) = FUNCTIONS.iter().find(|f| f.0 == name)
                else {
                    let known: Vec<&str> = FUNCTIONS.iter().map(|f| f.0).collect();
                    return error(
                        column,
                        format!("unknown function '{name}'; known: {}", known.join(", ")),
                    );
                };
                self.nest()?;
                let mut args = vec![self.expression()?];
                while self.peek() == Some(&Token::Comma) {
                    self.at += 1;
                    args.push(self.expression()?);
                }
                self.close(open)?;
                self.depth -= 1;
                if args.len() != arity {
                    return error(
                        column,
                        format!(
                            "{name} takes {arity} argument{}, got {}",
                            if arity == 1 { "" } else { "s" },
                            args.len()
                        ),
                    );
                }
                Ok(self.push(NodeKind::Call(function, args), column))
            }
            Some(Token::Name(name)) => {
                if name == "inf" || name == "nan" || name == "NaN" {
                    return error(
                        column,
                        format!("`{name}` is not allowed: the expressions take finite numbers only"),
                    );
                }
                if FUNCTIONS.iter().any(|f| f.0 == name) {
                    return error(column, format!("{name} is a function: write {name}(...)"));
                }
                Ok(self.push(NodeKind::Name(name), column))
            }
            Some(Token::Op(op)) => error(column, format!("expected a value, found `{op}`")),
            Some(Token::Close) => error(column, "expected a value, found `)`"),
            Some(Token::Comma) => error(column, "expected a value, found `,`"),
            None => error(column, "the expression ends where a value is expected"),
        }
    }
}

/// Parses one expression.
pub fn parse(text: &str) -> Result<Tree, SyntaxError> {
    if text.len() > MAX_LENGTH {
        return error(
            1,
            format!(
                "the expression is {} bytes long; at most {MAX_LENGTH} (split it with \
                 intermediate states or parameters)",
                text.len()
            ),
        );
    }
    let tokens = tokens(text)?;
    if tokens.is_empty() {
        return error(1, "the expression is empty");
    }
    let mut parser = Parser {
        tokens,
        at: 0,
        end_column: text.chars().count() + 1,
        nodes: Vec::new(),
        depth: 0,
    };
    let root = parser.expression()?;
    if let Some(token) = parser.peek() {
        let what = match token {
            Token::Close => "`)` without a matching `(`".to_string(),
            Token::Comma => "`,` outside a function call".to_string(),
            _ => "an operator between two values is missing".to_string(),
        };
        return error(parser.column(), format!("unexpected token: {what}"));
    }
    debug_assert_eq!(root, parser.nodes.len() - 1);
    Ok(Tree {
        nodes: parser.nodes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fails(text: &str) -> SyntaxError {
        parse(text).expect_err(text)
    }

    #[test]
    fn precedence_and_associativity_follow_the_grammar() {
        let t = parse("-x^2").unwrap();
        assert!(matches!(t.nodes.last().unwrap().kind, NodeKind::Neg(_)));
        let t = parse("a - b - c").unwrap();
        // ((a - b) - c): the root's left child is a subtraction.
        let NodeKind::Binary(Binary::Sub, l, _) = t.nodes.last().unwrap().kind else {
            panic!()
        };
        assert!(matches!(t.nodes[l].kind, NodeKind::Binary(Binary::Sub, _, _)));
        let t = parse("2^3^2").unwrap();
        let NodeKind::Binary(Binary::Pow, _, r) = t.nodes.last().unwrap().kind else {
            panic!()
        };
        assert!(matches!(t.nodes[r].kind, NodeKind::Binary(Binary::Pow, _, _)));
        assert_eq!(parse("1_000.5e-1").unwrap().nodes[0].kind, NodeKind::Number(100.05));
        assert_eq!(parse("2E+3").unwrap().nodes[0].kind, NodeKind::Number(2000.0));
    }

    #[test]
    fn errors_name_the_column() {
        assert_eq!(fails("x + * y").column, 5);
        assert_eq!(fails("(x + y").column, 7);
        assert_eq!(fails("foo(x)").column, 1);
        assert_eq!(fails("sin(x, y)").column, 1);
        assert_eq!(fails("1 < x < 2").column, 7);
        assert_eq!(fails("x $ y").column, 3);
        assert!(fails(".5").message.contains("0.5"));
        assert!(fails("1.").message.contains("1.0"));
        assert!(fails("x ** 2").message.contains("^"));
        assert!(fails("nan").message.contains("finite"));
        assert!(fails("1e999").message.contains("overflows"));
    }

    #[test]
    fn deep_nesting_and_huge_inputs_are_errors_not_overflows() {
        let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(fails(&deep).message.contains("nested"));
        let signs = format!("{}x", "-".repeat(10_000));
        assert!(fails(&signs).message.contains("nested"));
        let long = "x+".repeat(600_000) + "x";
        assert!(fails(&long).message.contains("bytes"));
        // A long flat sum is fine: the parser loops, it does not recurse.
        let sum = "x+".repeat(50_000) + "x";
        assert_eq!(parse(&sum).unwrap().nodes.len(), 100_001);
    }
}

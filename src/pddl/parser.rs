//! The token-level parser shared by domains, problems and plans: a cursor over the
//! tokens of [`crate::pddl::lexer`] with the PDDL building blocks (names, typed lists,
//! terms, atoms, conditions, effects, numeric expressions).
//!
//! Keywords match case-insensitively. Nesting is bounded ([`MAX_DEPTH`]) so no input can
//! exhaust the stack. Constructs that are read but not planned with (numeric conditions and
//! assignments, non-deterministic effects, preferences) are [`Error::Unsupported`] at their
//! keyword, not a syntax error somewhere inside them.

use crate::pddl::ast::{
    AssignOp, Atom, BinaryOp, Condition, Effect, FunctionTerm, Name, NumericExpr, Span, Term, Type,
    TypedName,
};
use crate::pddl::error::{Error, Location};
use crate::pddl::lexer::{tokenize, LineIndex, Token, TokenKind};

/// How deeply conditions, effects and expressions may nest.
pub const MAX_DEPTH: usize = 200;

/// Why a numeric comparison is refused.
const NUMERIC_CONDITION: &str =
    "numeric fluents are read as action costs only (`increase`/`decrease` effects and a `:metric`), never tested by a condition";
/// Why a numeric assignment is refused.
const NUMERIC_EFFECT: &str =
    "numeric fluents change only by `increase` and `decrease` (action costs)";
/// Why a non-deterministic effect is refused.
const ONE_OUTCOME: &str =
    "every action has one outcome here (non-deterministic and probabilistic planning are not)";
/// Why a preference is refused.
const PREFERENCE: &str =
    "goals and preconditions are hard conditions here (PDDL 3 soft goals are not)";

/// A cursor over the tokens of one source text.
pub(crate) struct Parser<'a> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    index: LineIndex<'a>,
    file: &'a str,
    text_len: usize,
    depth: usize,
}

pub(crate) type PResult<T> = Result<T, Error>;

impl<'a> Parser<'a> {
    pub(crate) fn new(text: &'a str, file: &'a str) -> Self {
        Parser {
            tokens: tokenize(text),
            pos: 0,
            index: LineIndex::new(text),
            file,
            text_len: text.len(),
            depth: 0,
        }
    }

    // ---- cursor -------------------------------------------------------------------

    pub(crate) fn peek(&self) -> Option<Token<'a>> {
        self.tokens.get(self.pos).copied()
    }

    pub(crate) fn peek_at(&self, ahead: usize) -> Option<Token<'a>> {
        self.tokens.get(self.pos + ahead).copied()
    }

    pub(crate) fn at_end(&self) -> bool {
        self.pos >= self.tokens.len()
    }

    fn bump(&mut self) {
        self.pos += 1;
    }

    /// The span of the next token (or of the end of the input).
    pub(crate) fn span(&self) -> Span {
        let offset = self.peek().map_or(self.text_len, |t| t.offset);
        let (line, col) = self.index.line_col(offset);
        Span::new(line, col)
    }

    /// An error at the next token: `expected` something, found that token.
    pub(crate) fn error(&self, expected: impl Into<String>) -> Error {
        let found = match self.peek() {
            None => "end of input".to_string(),
            Some(t) => format!("`{}`", shorten(t.text)),
        };
        self.error_found(expected, found)
    }

    /// An error at the next token, the keyword of a construct read but not planned with.
    pub(crate) fn unsupported(&self, construct: impl Into<String>, reason: &'static str) -> Error {
        let (span, source_line) = self.here();
        Error::Unsupported {
            at: Location::new(self.file, span),
            construct: construct.into(),
            reason,
            source_line,
        }
    }

    pub(crate) fn error_found(&self, expected: impl Into<String>, found: String) -> Error {
        let (span, source_line) = self.here();
        Error::Parse {
            file: self.file.to_string(),
            line: span.line,
            col: span.col,
            expected: expected.into(),
            found,
            source_line,
        }
    }

    /// The next token's span and the text of its line (empty at the end of the input).
    fn here(&self) -> (Span, String) {
        let span = self.span();
        let source_line = if self.at_end() {
            String::new()
        } else {
            self.index.line_text(span.line).to_string()
        };
        (span, source_line)
    }

    pub(crate) fn is_open(&self) -> bool {
        matches!(self.peek(), Some(t) if t.kind == TokenKind::Open)
    }

    pub(crate) fn is_close(&self) -> bool {
        matches!(self.peek(), Some(t) if t.kind == TokenKind::Close)
    }

    /// True when the next token is the word `kw` (any case).
    pub(crate) fn is_word(&self, kw: &str) -> bool {
        matches!(self.peek(), Some(t) if t.kind == TokenKind::Word && t.text.eq_ignore_ascii_case(kw))
    }

    /// True when the next tokens are `(` and the word `kw`.
    pub(crate) fn is_form(&self, kw: &str) -> bool {
        self.is_open()
            && matches!(self.peek_at(1), Some(t) if t.kind == TokenKind::Word && t.text.eq_ignore_ascii_case(kw))
    }

    pub(crate) fn open(&mut self) -> PResult<()> {
        if self.is_open() {
            self.bump();
            Ok(())
        } else {
            Err(self.error("`(`"))
        }
    }

    pub(crate) fn close(&mut self) -> PResult<()> {
        if self.is_close() {
            self.bump();
            Ok(())
        } else {
            Err(self.error("`)`"))
        }
    }

    /// Consumes the keyword `kw` (any case).
    pub(crate) fn keyword(&mut self, kw: &str) -> PResult<()> {
        if self.is_word(kw) {
            self.bump();
            Ok(())
        } else {
            Err(self.error(format!("`{kw}`")))
        }
    }

    /// Consumes any word.
    pub(crate) fn word(&mut self, expected: &str) -> PResult<&'a str> {
        match self.peek() {
            Some(t) if t.kind == TokenKind::Word => {
                self.bump();
                Ok(t.text)
            }
            _ => Err(self.error(expected)),
        }
    }

    /// Consumes a name: a word that is not a variable, keyword or number.
    pub(crate) fn name(&mut self, expected: &str) -> PResult<Name> {
        match self.peek() {
            Some(t) if t.kind == TokenKind::Word && is_plain_name(t.text) => {
                self.bump();
                Ok(Name::new(t.text))
            }
            _ => Err(self.error(expected)),
        }
    }

    /// Consumes a variable `?x`, returning its name without `?`.
    pub(crate) fn variable(&mut self) -> PResult<Name> {
        match self.peek() {
            Some(t) if t.kind == TokenKind::Word && is_variable(t.text) => {
                self.bump();
                Ok(Name::new(&t.text[1..]))
            }
            _ => Err(self.error("a variable `?name`")),
        }
    }

    /// Consumes a requirement flag `:name`, returning it without `:`; an unknown flag is an
    /// [`Error::UnknownRequirement`].
    pub(crate) fn requirement(&mut self) -> PResult<Name> {
        match self.peek() {
            Some(t) if t.kind == TokenKind::Word && t.text.len() > 1 && t.text.starts_with(':') => {
                let flag = &t.text[1..];
                // The extensions of the uncertain-planning tracks, named for what they are.
                if ["non-deterministic", "probabilistic-effects"]
                    .iter()
                    .any(|k| flag.eq_ignore_ascii_case(k))
                {
                    return Err(self.unsupported(format!("requirement `:{flag}`"), ONE_OUTCOME));
                }
                if !crate::pddl::check::is_known_requirement(flag) {
                    let span = self.span();
                    return Err(Error::UnknownRequirement {
                        at: Location::new(self.file, span),
                        name: flag.to_string(),
                    });
                }
                self.bump();
                Ok(Name::new(flag))
            }
            _ => Err(self.error("a requirement `:name` or `)`")),
        }
    }

    /// Fails unless all tokens are consumed.
    pub(crate) fn expect_end(&self) -> PResult<()> {
        if self.at_end() {
            Ok(())
        } else {
            Err(self.error("end of input"))
        }
    }

    fn enter(&mut self) -> PResult<()> {
        if self.depth >= MAX_DEPTH {
            return Err(self.error_found(
                format!("nesting at most {MAX_DEPTH} deep"),
                "deeper nesting".into(),
            ));
        }
        self.depth += 1;
        Ok(())
    }

    fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    // ---- typed lists ----------------------------------------------------------------

    /// `a b - t c - (either u v) d` up to (not including) `)`; names are variables when
    /// `variables` is true. Untyped trailing names stay `Type::Untyped`.
    pub(crate) fn typed_list(&mut self, variables: bool) -> PResult<Vec<TypedName>> {
        let mut out: Vec<TypedName> = Vec::new();
        let mut pending = 0usize; // names at the end of `out` still waiting for a type
        loop {
            if self.is_close() || self.at_end() {
                break;
            }
            if self.is_word("-") {
                if pending == 0 {
                    return Err(self.error(if variables {
                        "a variable `?name`"
                    } else {
                        "a name"
                    }));
                }
                self.bump();
                let ty = self.type_spec()?;
                let n = out.len();
                for item in &mut out[n - pending..] {
                    item.ty = ty.clone();
                }
                pending = 0;
                continue;
            }
            let span = self.span();
            let name = if variables {
                self.variable()?
            } else {
                self.name("a name, `-` or `)`")?
            };
            out.push(TypedName {
                name,
                ty: Type::Untyped,
                span,
            });
            pending += 1;
        }
        Ok(out)
    }

    /// `t` or `(either t ...)`.
    pub(crate) fn type_spec(&mut self) -> PResult<Type> {
        if self.is_form("either") {
            self.bump();
            self.bump();
            let mut names = Vec::new();
            while !self.is_close() {
                names.push(self.name("a type name or `)`")?);
            }
            self.close()?;
            Ok(Type::Either(names))
        } else {
            Ok(Type::Named(self.name("a type name or `(either ...)`")?))
        }
    }

    /// `(typed variable list)`.
    pub(crate) fn parameters(&mut self) -> PResult<Vec<TypedName>> {
        self.open()?;
        let params = self.typed_list(true)?;
        self.close()?;
        Ok(params)
    }

    // ---- terms, atoms ---------------------------------------------------------------

    pub(crate) fn term(&mut self) -> PResult<Term> {
        match self.peek() {
            Some(t) if t.kind == TokenKind::Word && is_variable(t.text) => {
                self.bump();
                Ok(Term::Var(Name::new(&t.text[1..])))
            }
            Some(t) if t.kind == TokenKind::Word && is_plain_name(t.text) => {
                self.bump();
                Ok(Term::Const(Name::new(t.text)))
            }
            _ => Err(self.error("a term (variable or object)")),
        }
    }

    /// Terms up to `)` (not consumed).
    fn terms(&mut self) -> PResult<Vec<Term>> {
        let mut args = Vec::new();
        while !self.is_close() {
            args.push(self.term()?);
        }
        Ok(args)
    }

    /// The inside of `(p t ...)` after `(`: predicate and terms, then `)`.
    fn atom_body(&mut self, span: Span) -> PResult<Atom> {
        let predicate = self.name("a predicate name")?;
        let args = self.terms()?;
        self.close()?;
        Ok(Atom {
            predicate,
            args,
            span,
        })
    }

    /// `(p t ...)`.
    pub(crate) fn atom(&mut self) -> PResult<Atom> {
        let span = self.span();
        self.open()?;
        self.atom_body(span)
    }

    /// `(f t ...)`.
    pub(crate) fn function_term(&mut self) -> PResult<FunctionTerm> {
        let span = self.span();
        self.open()?;
        let function = self.name("a function name")?;
        let args = self.terms()?;
        self.close()?;
        Ok(FunctionTerm {
            function,
            args,
            span,
        })
    }

    // ---- conditions -----------------------------------------------------------------

    /// A goal description. `()` is the empty conjunction.
    pub(crate) fn condition(&mut self) -> PResult<Condition> {
        self.enter()?;
        let result = self.condition_inner();
        self.leave();
        result
    }

    fn condition_inner(&mut self) -> PResult<Condition> {
        let span = self.span();
        self.open()?;
        let Some(head) = self.peek() else {
            return Err(self.error("a condition"));
        };
        if head.kind == TokenKind::Close {
            self.bump();
            return Ok(Condition::And(Vec::new()));
        }
        if head.kind != TokenKind::Word {
            return Err(
                self.error("a predicate or `and`, `or`, `not`, `imply`, `exists`, `forall`, `=`")
            );
        }
        let kw = head.text;
        if kw.eq_ignore_ascii_case("and") || kw.eq_ignore_ascii_case("or") {
            self.bump();
            let mut parts = Vec::new();
            while !self.is_close() {
                parts.push(self.condition()?);
            }
            self.close()?;
            return Ok(if kw.eq_ignore_ascii_case("and") {
                Condition::And(parts)
            } else {
                Condition::Or(parts)
            });
        }
        if kw.eq_ignore_ascii_case("not") {
            self.bump();
            let inner = self.condition()?;
            self.close()?;
            return Ok(Condition::Not(Box::new(inner)));
        }
        if kw.eq_ignore_ascii_case("imply") {
            self.bump();
            let a = self.condition()?;
            let b = self.condition()?;
            self.close()?;
            return Ok(Condition::Imply(Box::new(a), Box::new(b)));
        }
        if kw.eq_ignore_ascii_case("exists") || kw.eq_ignore_ascii_case("forall") {
            self.bump();
            let params = self.parameters()?;
            let body = self.condition()?;
            self.close()?;
            return Ok(if kw.eq_ignore_ascii_case("exists") {
                Condition::Exists(params, Box::new(body))
            } else {
                Condition::Forall(params, Box::new(body))
            });
        }
        let compares_numbers = matches!(kw, "<" | "<=" | ">" | ">=")
            || (kw == "=" && self.peek_at(1).is_some_and(|t| t.kind == TokenKind::Open));
        if compares_numbers {
            return Err(self.unsupported(format!("numeric comparison `{kw}`"), NUMERIC_CONDITION));
        }
        if kw.eq_ignore_ascii_case("preference") {
            return Err(self.unsupported("`preference`", PREFERENCE));
        }
        if kw == "=" {
            self.bump();
            let a = self.term()?;
            let b = self.term()?;
            self.close()?;
            return Ok(Condition::Equal(a, b, span));
        }
        Ok(Condition::Atom(self.atom_body(span)?))
    }

    // ---- effects --------------------------------------------------------------------

    /// An effect. `()` is the empty conjunction.
    pub(crate) fn effect(&mut self) -> PResult<Effect> {
        self.enter()?;
        let result = self.effect_inner();
        self.leave();
        result
    }

    fn effect_inner(&mut self) -> PResult<Effect> {
        let span = self.span();
        self.open()?;
        let Some(head) = self.peek() else {
            return Err(self.error("an effect"));
        };
        if head.kind == TokenKind::Close {
            self.bump();
            return Ok(Effect::And(Vec::new()));
        }
        if head.kind != TokenKind::Word {
            return Err(
                self.error("a predicate or `and`, `not`, `forall`, `when`, `increase`, `decrease`")
            );
        }
        let kw = head.text;
        if kw.eq_ignore_ascii_case("and") {
            self.bump();
            let mut parts = Vec::new();
            while !self.is_close() {
                parts.push(self.effect()?);
            }
            self.close()?;
            return Ok(Effect::And(parts));
        }
        if kw.eq_ignore_ascii_case("not") {
            self.bump();
            let atom = self.atom()?;
            self.close()?;
            return Ok(Effect::Delete(atom));
        }
        if kw.eq_ignore_ascii_case("forall") {
            self.bump();
            let params = self.parameters()?;
            let body = self.effect()?;
            self.close()?;
            return Ok(Effect::Forall(params, Box::new(body)));
        }
        if kw.eq_ignore_ascii_case("when") {
            self.bump();
            let cond = self.condition()?;
            let body = self.effect()?;
            self.close()?;
            return Ok(Effect::When(cond, Box::new(body)));
        }
        if kw.eq_ignore_ascii_case("increase") || kw.eq_ignore_ascii_case("decrease") {
            self.bump();
            let op = if kw.eq_ignore_ascii_case("increase") {
                AssignOp::Increase
            } else {
                AssignOp::Decrease
            };
            let target = self.function_term()?;
            let value = self.numeric_expr()?;
            self.close()?;
            return Ok(Effect::Assign(op, target, value));
        }
        if ["assign", "scale-up", "scale-down"]
            .iter()
            .any(|k| kw.eq_ignore_ascii_case(k))
        {
            return Err(self.unsupported(format!("numeric assignment `{kw}`"), NUMERIC_EFFECT));
        }
        if kw.eq_ignore_ascii_case("oneof") || kw.eq_ignore_ascii_case("probabilistic") {
            return Err(self.unsupported(format!("non-deterministic effect `{kw}`"), ONE_OUTCOME));
        }
        Ok(Effect::Add(self.atom_body(span)?))
    }

    // ---- numeric expressions --------------------------------------------------------

    /// A number, `(f t ...)`, `(op a b)` or `(- a)`. A bare name is a 0-ary function.
    pub(crate) fn numeric_expr(&mut self) -> PResult<NumericExpr> {
        self.enter()?;
        let result = self.numeric_inner();
        self.leave();
        result
    }

    fn numeric_inner(&mut self) -> PResult<NumericExpr> {
        let span = self.span();
        match self.peek() {
            Some(t) if t.kind == TokenKind::Word => {
                if let Some(x) = parse_number(t.text) {
                    self.bump();
                    return Ok(NumericExpr::Number(x));
                }
                if is_plain_name(t.text) && !matches!(t.text, "+" | "*" | "/") {
                    self.bump();
                    return Ok(NumericExpr::Function(FunctionTerm {
                        function: Name::new(t.text),
                        args: Vec::new(),
                        span,
                    }));
                }
                Err(self.error("a number or numeric expression"))
            }
            Some(t) if t.kind == TokenKind::Open => {
                let op = self.peek_at(1).and_then(|t| {
                    if t.kind != TokenKind::Word {
                        return None;
                    }
                    match t.text {
                        "+" => Some(BinaryOp::Add),
                        "-" => Some(BinaryOp::Sub),
                        "*" => Some(BinaryOp::Mul),
                        "/" => Some(BinaryOp::Div),
                        _ => None,
                    }
                });
                let Some(op) = op else {
                    return Ok(NumericExpr::Function(self.function_term()?));
                };
                self.bump();
                self.bump();
                let first = self.numeric_expr()?;
                if self.is_close() {
                    self.bump();
                    return match op {
                        BinaryOp::Sub => Ok(NumericExpr::Negate(Box::new(first))),
                        _ => Err(self.error_found("a second operand", "`)`".into())),
                    };
                }
                let mut acc = first;
                // n-ary `+` and `*` fold to the left.
                loop {
                    let next = self.numeric_expr()?;
                    acc = NumericExpr::Binary(op, Box::new(acc), Box::new(next));
                    if self.is_close() {
                        break;
                    }
                    if !matches!(op, BinaryOp::Add | BinaryOp::Mul) {
                        return Err(self.error("`)`"));
                    }
                }
                self.close()?;
                Ok(acc)
            }
            _ => Err(self.error("a number or numeric expression")),
        }
    }
}

/// True for `?x`.
pub(crate) fn is_variable(text: &str) -> bool {
    text.len() > 1 && text.starts_with('?')
}

/// True for a word usable as a name: not a variable, keyword, or a lone `-`.
pub(crate) fn is_plain_name(text: &str) -> bool {
    !(text.starts_with('?') || text.starts_with(':') || text == "-")
}

/// A PDDL number: digits with an optional sign and fraction (`3`, `-2`, `0.5`, `.5`).
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let digits = text.strip_prefix(['-', '+']).unwrap_or(text);
    let first = digits.chars().next()?;
    if !(first.is_ascii_digit() || first == '.') {
        return None;
    }
    if !digits
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'))
    {
        return None;
    }
    let x: f64 = text.parse().ok()?;
    x.is_finite().then_some(x)
}

/// At most 40 characters of a token for messages.
fn shorten(text: &str) -> String {
    if text.chars().count() <= 40 {
        text.to_string()
    } else {
        let head: String = text.chars().take(40).collect();
        format!("{head}...")
    }
}

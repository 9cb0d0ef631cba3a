//! The PDDL lexer: text to a flat list of tokens (`(`, `)` and words), written with nom.
//!
//! Whitespace and `;` comments (to the end of the line) are skipped wherever they appear.
//! A word is any run of characters other than whitespace, parentheses and `;`: names,
//! `?variables`, `:keywords`, numbers and operators alike. A `?` inside a word starts a
//! new one, so `(aircraft?a)` (as in IPC's zenotravel) reads as `(aircraft ?a)`. The parser gives words their
//! meaning; the lexer never fails.
//!
//! ```
//! use roblm::pddl::lexer::{tokenize, TokenKind};
//! let tokens = tokenize("(at ?x) ; comment\n(:init)");
//! assert_eq!(tokens.len(), 7);
//! assert_eq!(tokens[1].kind, TokenKind::Word);
//! assert_eq!(tokens[1].text, "at");
//! ```

use nom::bytes::complete::{take_till, take_while, take_while_m_n};
use nom::character::complete::char;
use nom::{IResult, Parser};

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TokenKind {
    /// `(`
    Open,
    /// `)`
    Close,
    /// Anything else: a name, variable, keyword, number or operator.
    Word,
}

/// A token and where it starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token<'a> {
    /// Its kind.
    pub kind: TokenKind,
    /// Its text, as written.
    pub text: &'a str,
    /// Byte offset of its first character in the source.
    pub offset: usize,
}

fn is_space(c: char) -> bool {
    c.is_whitespace()
}

fn is_word_char(c: char) -> bool {
    !(c.is_whitespace() || c == '(' || c == ')' || c == ';')
}

/// Skips whitespace and comments.
fn trivia(mut input: &str) -> &str {
    loop {
        let spaced: IResult<&str, &str> = take_while(is_space).parse(input);
        if let Ok((rest, _)) = spaced {
            input = rest;
        }
        let comment: IResult<&str, (char, &str)> =
            (char(';'), take_till(|c| c == '\n')).parse(input);
        match comment {
            Ok((rest, _)) => input = rest,
            Err(_) => return input,
        }
    }
}

/// One token at the start of `input` (which starts with no trivia).
fn token(input: &str) -> IResult<&str, (TokenKind, &str)> {
    let open = char('(').map(|_| (TokenKind::Open, "("));
    let close = char(')').map(|_| (TokenKind::Close, ")"));
    let word = (
        take_while_m_n(1, 1, is_word_char),
        take_while(|c| is_word_char(c) && c != '?'),
    )
        .map(|(first, rest): (&str, &str)| (TokenKind::Word, &input[..first.len() + rest.len()]));
    nom::branch::alt((open, close, word)).parse(input)
}

/// Splits `text` into tokens. Never fails: every character is trivia or part of a token.
pub fn tokenize(text: &str) -> Vec<Token<'_>> {
    // About one token per six bytes in real PDDL.
    let mut tokens = Vec::with_capacity(text.len() / 6 + 1);
    let mut rest = trivia(text);
    while !rest.is_empty() {
        let offset = text.len() - rest.len();
        match token(rest) {
            Ok((after, (kind, tok))) => {
                tokens.push(Token {
                    kind,
                    text: tok,
                    offset,
                });
                rest = trivia(after);
            }
            // Unreachable by construction (a non-trivia character always starts a token);
            // stopping keeps the lexer total.
            Err(_) => break,
        }
    }
    tokens
}

/// Maps byte offsets to 1-based line and column (in characters).
#[derive(Debug, Clone)]
pub struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
    ascii: bool,
}

impl<'a> LineIndex<'a> {
    /// Indexes the line starts of `text`.
    pub fn new(text: &'a str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex {
            text,
            starts,
            ascii: text.is_ascii(),
        }
    }

    /// Line and column of the byte `offset` (clamped to the text).
    pub fn line_col(&self, offset: usize) -> (u32, u32) {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1) - 1;
        let start = self.starts[line];
        let col = if self.ascii {
            offset - start
        } else {
            self.text
                .get(start..offset)
                .map_or(offset - start, |s| s.chars().count())
        };
        (to_u32(line + 1), to_u32(col + 1))
    }

    /// The text of the 1-based `line`, without its line break.
    pub fn line_text(&self, line: u32) -> &'a str {
        let i = (line as usize).saturating_sub(1);
        let Some(&start) = self.starts.get(i) else {
            return "";
        };
        let end = self.starts.get(i + 1).copied().unwrap_or(self.text.len());
        self.text
            .get(start..end)
            .unwrap_or("")
            .trim_end_matches(['\n', '\r'])
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_and_whitespace_are_skipped() {
        let t = tokenize(" ;c\n(a;x)\n b)\t");
        let split: Vec<_> = tokenize("p?a?b").iter().map(|t| t.text).collect();
        assert_eq!(split, ["p", "?a", "?b"]);
        let texts: Vec<_> = t.iter().map(|t| t.text).collect();
        assert_eq!(texts, ["(", "a", "b", ")"]);
        assert_eq!(t[1].offset, 5);
    }

    #[test]
    fn line_and_column() {
        let text = "ab\ncd\n\u{e9}f";
        let idx = LineIndex::new(text);
        assert_eq!(idx.line_col(0), (1, 1));
        assert_eq!(idx.line_col(4), (2, 2));
        assert_eq!(idx.line_col(8), (3, 2));
        assert_eq!(idx.line_text(2), "cd");
        assert_eq!(idx.line_text(9), "");
    }
}

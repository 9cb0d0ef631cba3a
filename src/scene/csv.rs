//! A small RFC 4180 reader for the knowledge table: comma-separated fields, fields in
//! double quotes may hold commas, line breaks and doubled quotes (`""`).
//!
//! Each record remembers the line it starts on so errors can point at it.

use super::Error;

/// One record: its fields and the 1-based line where it starts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Record {
    /// 1-based line of the record's first character.
    pub line: usize,
    /// The unquoted field values.
    pub fields: Vec<String>,
}

/// Splits `text` into records. Blank lines between records are skipped.
pub(crate) fn read_records(text: &str, source: &str) -> Result<Vec<Record>, Error> {
    let mut records = Vec::new();
    let mut chars = text.chars().peekable();
    let mut line = 1usize;
    let mut col = 1usize;
    let bad = |line: usize, column: usize, message: &str| Error::Csv {
        file: source.to_owned(),
        line,
        column,
        message: message.to_owned(),
    };
    loop {
        // Skip blank lines between records.
        while let Some(&c) = chars.peek() {
            if c == '\n' {
                chars.next();
                line += 1;
                col = 1;
            } else if c == '\r' {
                chars.next();
                col += 1;
            } else {
                break;
            }
        }
        if chars.peek().is_none() {
            break;
        }
        let start_line = line;
        let mut fields = Vec::new();
        let mut field = String::new();
        let mut at_field_start = true;
        loop {
            let Some(c) = chars.next() else {
                fields.push(std::mem::take(&mut field));
                break;
            };
            match c {
                '"' if at_field_start => {
                    let (open_line, open_col) = (line, col);
                    col += 1;
                    loop {
                        match chars.next() {
                            None => {
                                return Err(bad(open_line, open_col, "unterminated quoted field"))
                            }
                            Some('"') => {
                                col += 1;
                                if chars.peek() == Some(&'"') {
                                    chars.next();
                                    col += 1;
                                    field.push('"');
                                } else {
                                    break;
                                }
                            }
                            Some('\n') => {
                                field.push('\n');
                                line += 1;
                                col = 1;
                            }
                            Some(other) => {
                                field.push(other);
                                col += 1;
                            }
                        }
                    }
                    match chars.peek() {
                        None | Some(',') | Some('\n') | Some('\r') => {}
                        Some(_) => {
                            return Err(bad(
                                line,
                                col,
                                "expected `,` or a line end after a quoted field",
                            ))
                        }
                    }
                    at_field_start = false;
                }
                ',' => {
                    fields.push(std::mem::take(&mut field));
                    at_field_start = true;
                    col += 1;
                }
                '\r' => col += 1,
                '\n' => {
                    fields.push(std::mem::take(&mut field));
                    line += 1;
                    col = 1;
                    break;
                }
                '"' => return Err(bad(line, col, "a quote inside an unquoted field")),
                other => {
                    field.push(other);
                    at_field_start = false;
                    col += 1;
                }
            }
        }
        records.push(Record {
            line: start_line,
            fields,
        });
    }
    Ok(records)
}

/// Quotes `value` for a CSV field when it needs it.
pub(crate) fn quote(value: &str) -> String {
    if value.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", value.replace('"', "\"\""))
    } else {
        value.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(text: &str) -> Vec<Vec<String>> {
        match read_records(text, "t") {
            Ok(r) => r.into_iter().map(|r| r.fields).collect(),
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn quoted_fields_span_lines_and_hold_commas() {
        let got = fields("a,\"b, c\nd\",\"say \"\"hi\"\"\"\nx,,\n");
        assert_eq!(
            got,
            vec![vec!["a", "b, c\nd", "say \"hi\""], vec!["x", "", ""]]
        );
    }

    #[test]
    fn records_remember_their_first_line() {
        let r = read_records("h\n\"1\n2\"\nnext\r\n", "t").unwrap_or_default();
        assert_eq!(r.iter().map(|r| r.line).collect::<Vec<_>>(), vec![1, 2, 4]);
        assert_eq!(r[2].fields, vec!["next"]);
    }

    #[test]
    fn unterminated_quote_points_at_its_opening() {
        let e = read_records("a,b\nc,\"open\n", "f.csv").err();
        assert_eq!(
            e.map(|e| e.to_string()),
            Some("f.csv:2:3: unterminated quoted field".to_owned())
        );
    }

    #[test]
    fn text_after_closing_quote_is_an_error() {
        assert!(read_records("\"a\"b\n", "t").is_err());
        assert!(read_records("a\"b\n", "t").is_err());
    }

    #[test]
    fn quote_round_trips() {
        let v = "x, \"y\"\nz";
        assert_eq!(fields(&format!("{}\n", quote(v))), vec![vec![v]]);
        assert_eq!(quote("plain"), "plain");
    }
}

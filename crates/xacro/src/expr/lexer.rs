//! Tokenizer for the Python expression subset used inside `${...}`.

use super::EvalError;

/// One token of a Python expression.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Tok {
    /// An identifier or keyword (`and`, `if`, `None`, ...).
    Name(String),
    /// An integer literal.
    Int(i64),
    /// A float literal.
    Float(f64),
    /// A string literal (escapes already processed; adjacent literals are
    /// concatenated by the parser).
    Str(String),
    /// An operator or delimiter, e.g. `**`, `//`, `(`, `,`.
    Op(&'static str),
}

const OPS: [&str; 33] = [
    "**", "//", "==", "!=", "<=", ">=", "<<", ">>", "->", ":=", "+", "-", "*", "/", "%", "@", "<",
    ">", "(", ")", "[", "]", "{", "}", ",", ":", ".", "~", "&", "|", "^", "=", ";",
];

/// Splits `src` into tokens.
pub(crate) fn tokenize(src: &str) -> Result<Vec<Tok>, EvalError> {
    let chars: Vec<char> = src.chars().collect();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() || c == '\\' && chars.get(i + 1) == Some(&'\n') {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()) {
            let (tok, next) = lex_number(&chars, i)?;
            toks.push(tok);
            i = next;
            continue;
        }
        if c == '_' || c.is_alphabetic() {
            let start = i;
            while i < chars.len() && (chars[i] == '_' || chars[i].is_alphanumeric()) {
                i += 1;
            }
            let word: String = chars[start..i].iter().collect();
            let lower = word.to_ascii_lowercase();
            let is_prefix = matches!(lower.as_str(), "r" | "b" | "u" | "rb" | "br" | "f" | "rf");
            if is_prefix && matches!(chars.get(i), Some('\'') | Some('"')) {
                if lower.contains('f') {
                    return Err(EvalError::Syntax("f-strings are not supported".into()));
                }
                let (s, next) = lex_string(&chars, i, lower.contains('r'))?;
                toks.push(Tok::Str(s));
                i = next;
            } else {
                toks.push(Tok::Name(word));
            }
            continue;
        }
        if c == '\'' || c == '"' {
            let (s, next) = lex_string(&chars, i, false)?;
            toks.push(Tok::Str(s));
            i = next;
            continue;
        }
        let rest: String = chars[i..chars.len().min(i + 2)].iter().collect();
        match OPS.iter().find(|op| rest.starts_with(**op)) {
            Some(op) => {
                toks.push(Tok::Op(op));
                i += op.chars().count();
            }
            None => return Err(EvalError::Syntax(format!("unexpected character '{c}'"))),
        }
    }
    Ok(toks)
}

fn lex_number(chars: &[char], start: usize) -> Result<(Tok, usize), EvalError> {
    let mut i = start;
    let radix = if chars[i] == '0' {
        match chars.get(i + 1).map(|c| c.to_ascii_lowercase()) {
            Some('x') => 16,
            Some('o') => 8,
            Some('b') => 2,
            _ => 10,
        }
    } else {
        10
    };
    if radix != 10 {
        i += 2;
        let begin = i;
        while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
            i += 1;
        }
        let digits: String = chars[begin..i].iter().filter(|c| **c != '_').collect();
        return i64::from_str_radix(&digits, radix)
            .map(|v| (Tok::Int(v), i))
            .map_err(|_| EvalError::Syntax(format!("invalid number literal '{digits}'")));
    }
    let mut is_float = false;
    while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '_') {
        i += 1;
    }
    if chars.get(i) == Some(&'.') {
        is_float = true;
        i += 1;
        while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '_') {
            i += 1;
        }
    }
    if matches!(chars.get(i), Some('e') | Some('E')) {
        let mut j = i + 1;
        if matches!(chars.get(j), Some('+') | Some('-')) {
            j += 1;
        }
        if chars.get(j).is_some_and(|c| c.is_ascii_digit()) {
            is_float = true;
            i = j;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '_') {
                i += 1;
            }
        }
    }
    if chars
        .get(i)
        .is_some_and(|c| c.is_alphanumeric() || *c == '_')
    {
        return Err(EvalError::Syntax("invalid number literal".into()));
    }
    let text: String = chars[start..i].iter().filter(|c| **c != '_').collect();
    if is_float {
        text.parse::<f64>()
            .map(|v| (Tok::Float(v), i))
            .map_err(|_| EvalError::Syntax(format!("invalid number literal '{text}'")))
    } else if text.len() > 1 && text.starts_with('0') && text.chars().any(|c| c != '0') {
        Err(EvalError::Syntax(format!(
            "leading zeros in decimal integer literals are not permitted: '{text}'"
        )))
    } else {
        match text.parse::<i64>() {
            Ok(v) => Ok((Tok::Int(v), i)),
            Err(_) => Err(EvalError::Value(format!(
                "integer literal too large: {text}"
            ))),
        }
    }
}

fn lex_string(chars: &[char], start: usize, raw: bool) -> Result<(String, usize), EvalError> {
    let quote = chars[start];
    let triple = chars.get(start + 1) == Some(&quote) && chars.get(start + 2) == Some(&quote);
    let mut i = start + if triple { 3 } else { 1 };
    let mut out = String::new();
    loop {
        let Some(&c) = chars.get(i) else {
            return Err(EvalError::Syntax("unterminated string literal".into()));
        };
        if c == quote {
            if !triple {
                return Ok((out, i + 1));
            }
            if chars.get(i + 1) == Some(&quote) && chars.get(i + 2) == Some(&quote) {
                return Ok((out, i + 3));
            }
        }
        if c == '\n' && !triple {
            return Err(EvalError::Syntax("unterminated string literal".into()));
        }
        if c == '\\' {
            let Some(&n) = chars.get(i + 1) else {
                return Err(EvalError::Syntax("unterminated string literal".into()));
            };
            if raw {
                out.push('\\');
                out.push(n);
                i += 2;
                continue;
            }
            i += 2;
            match n {
                'n' => out.push('\n'),
                't' => out.push('\t'),
                'r' => out.push('\r'),
                '0' => out.push('\0'),
                'a' => out.push('\u{7}'),
                'b' => out.push('\u{8}'),
                'f' => out.push('\u{c}'),
                'v' => out.push('\u{b}'),
                '\n' => {}
                '\\' | '\'' | '"' => out.push(n),
                'x' | 'u' | 'U' => {
                    let len = match n {
                        'x' => 2,
                        'u' => 4,
                        _ => 8,
                    };
                    let hex: String = chars.iter().skip(i).take(len).collect();
                    let code = u32::from_str_radix(&hex, 16)
                        .ok()
                        .filter(|_| hex.len() == len)
                        .and_then(char::from_u32)
                        .ok_or_else(|| EvalError::Syntax("invalid escape in string".into()))?;
                    out.push(code);
                    i += len;
                }
                other => {
                    out.push('\\');
                    out.push(other);
                }
            }
            continue;
        }
        out.push(c);
        i += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexes_numbers_strings_and_ops() {
        let toks = tokenize("1 + 2.5e-3 * 'a\\'b' // 0x10 ** .5").unwrap();
        assert_eq!(
            toks,
            vec![
                Tok::Int(1),
                Tok::Op("+"),
                Tok::Float(2.5e-3),
                Tok::Op("*"),
                Tok::Str("a'b".into()),
                Tok::Op("//"),
                Tok::Int(16),
                Tok::Op("**"),
                Tok::Float(0.5),
            ]
        );
    }

    #[test]
    fn rejects_bad_input_without_panicking() {
        for src in ["'abc", "1e", "0x", "$", "\"\\x4\"", "09", "1abc", "'\\"] {
            let _ = tokenize(src);
        }
        assert!(tokenize("'abc").is_err());
        assert!(tokenize("09").is_err());
        assert!(!tokenize("1e").unwrap_err().to_string().is_empty());
    }
}

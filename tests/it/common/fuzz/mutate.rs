//! Text mutations shared by the URDF and the config fuzzing: tokens worth inserting, positions
//! chosen when an edit is applied, and character edits.

use proptest::prelude::*;

/// Tokens worth inserting into XML or YAML text.
pub(crate) const SPECIAL_TOKENS: &[&str] = &[
    "\"",
    "'",
    "<",
    ">",
    "/>",
    "</",
    "<joint",
    "</joint>",
    "<link",
    "</robot>",
    "&",
    "&amp;",
    "&#0;",
    "&#x41;",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<?xml",
    "=",
    " ",
    "  ",
    "\n",
    "\r\n",
    "\t",
    "0",
    "1",
    "9",
    "-",
    "+",
    ".",
    "e",
    "E",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "-1e309",
    "1e309",
    "1e308",
    "-1e308",
    "1e300",
    "1e-320",
    "5e-324",
    "0 0 0",
    "1 0 0 0",
    "\u{0}",
    "\u{feff}",
    "\u{7f}",
    "é",
    "µ",
    "\u{1F600}",
    "\u{202e}",
    ":",
    "- ",
    "[",
    "]",
    "{",
    "}",
    "#",
    ",",
    "&a ",
    "*a",
    "!!str ",
    "!!float ",
    "~",
    "null",
    ".nan",
    ".inf",
    "-.inf",
    "mm",
    "deg",
    "%",
    "\\",
    "$",
    "${x}",
    "<xacro:",
];

/// Tokens for a number, or a list of three, in an attribute or a YAML value.
pub(crate) const NUMBER_TOKENS: &[&str] = &[
    "0",
    "1",
    "-1",
    "0.5",
    "-0",
    "1e-3",
    "2",
    "10",
    "1e6",
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "1e309",
    "-1e309",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e300",
    "1e150",
    "1e-150",
    "1e-320",
    "5e-324",
    "1e",
    "e5",
    "0x1",
    "1,0",
    "1.2.3",
    "abc",
    "",
    " ",
    "3.14159265358979",
    "6.283185307179586",
    "1e-12",
    "-1e-12",
    "123456789012345678901234567890",
];

pub(crate) fn number_token() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::sample::select(NUMBER_TOKENS).prop_map(str::to_string),
        2 => (-10.0f64..10.0).prop_map(|v| format!("{v}")),
        1 => (-400i32..400).prop_map(|e| format!("1e{e}")),
    ]
}

/// A random attribute value: a number, a list of numbers (sometimes of the wrong length or with
/// junk), or a special token.
pub(crate) fn attribute_token() -> impl Strategy<Value = String> {
    prop_oneof![
        2 => number_token(),
        4 => prop::collection::vec(number_token(), 1..=4).prop_map(|v| v.join(" ")),
        1 => prop::sample::select(SPECIAL_TOKENS).prop_map(str::to_string),
        1 => "[ -~]{0,12}",
    ]
}

pub(crate) fn insert_token() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(SPECIAL_TOKENS).prop_map(str::to_string),
        2 => number_token(),
        1 => any::<char>().prop_map(|c| c.to_string()),
        1 => "[0-9]{1,6}",
    ]
}

/// A choice among a list that is only known when the edit is applied: the position modulo the
/// list's length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pick(pub usize);

impl Pick {
    pub(crate) fn index(self, len: usize) -> usize {
        if len == 0 { 0 } else { self.0 % len }
    }
}

pub(crate) fn pick() -> impl Strategy<Value = Pick> {
    any::<usize>().prop_map(Pick)
}

/// A character-level edit; positions are taken modulo the text's length.
#[derive(Debug, Clone)]
pub(crate) enum CharEdit {
    Delete(Pick, usize),
    Duplicate(Pick, usize),
    Swap(Pick, Pick),
    Insert(Pick, String),
    Truncate(Pick),
}

pub(crate) fn char_edit() -> impl Strategy<Value = CharEdit> {
    let len = prop_oneof![4 => 1usize..8, 2 => 8usize..80, 1 => 80usize..2000];
    prop_oneof![
        3 => (pick(), len.clone()).prop_map(|(i, n)| CharEdit::Delete(i, n)),
        2 => (pick(), len).prop_map(|(i, n)| CharEdit::Duplicate(i, n)),
        2 => (pick(), pick()).prop_map(|(a, b)| CharEdit::Swap(a, b)),
        5 => (pick(), insert_token()).prop_map(|(i, t)| CharEdit::Insert(i, t)),
        1 => pick().prop_map(CharEdit::Truncate),
    ]
}

pub(crate) fn apply_char_edit(text: &str, e: &CharEdit) -> String {
    let mut c: Vec<char> = text.chars().collect();
    let len = c.len();
    if len == 0 {
        if let CharEdit::Insert(_, t) = e {
            return t.clone();
        }
        return String::new();
    }
    match e {
        CharEdit::Delete(i, n) => {
            let a = i.index(len);
            c.drain(a..(a + n).min(len));
        }
        CharEdit::Duplicate(i, n) => {
            let a = i.index(len);
            let b = (a + n).min(len);
            let copy: Vec<char> = c[a..b].to_vec();
            c.splice(b..b, copy);
        }
        CharEdit::Swap(i, j) => c.swap(i.index(len), j.index(len)),
        CharEdit::Insert(i, t) => {
            let a = i.index(len + 1);
            c.splice(a..a, t.chars());
        }
        CharEdit::Truncate(i) => c.truncate(i.index(len)),
    }
    c.into_iter().collect()
}

//! The markup of the HTML pages: [`escape`] for text and attribute values, table cells (text
//! left-aligned, numbers right-aligned, an optional class), tables with a header row and a class
//! per row, and inlined figures. The topic files of `report/` write their HTML with these.

use crate::report::plot::Rendered;
use std::fmt::Write as _;

/// Escapes text for HTML element content and attribute values: `& < > " '`.
///
/// # Example
/// ```
/// use chainacc::report::html::escape;
/// assert_eq!(escape(r#"a < b && "c" > 'd'"#), "a &lt; b &amp;&amp; &quot;c&quot; &gt; &#39;d&#39;");
/// ```
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A table cell: text, and whether it is left-aligned text (else a right-aligned number).
pub(super) struct Cell {
    text: String,
    left: bool,
    class: Option<&'static str>,
}

pub(super) fn num(s: impl Into<String>) -> Cell {
    Cell {
        text: s.into(),
        left: false,
        class: None,
    }
}

pub(super) fn txt(s: impl Into<String>) -> Cell {
    Cell {
        text: s.into(),
        left: true,
        class: None,
    }
}

/// A table: one header row, then rows each with an optional class (`chosen`, `outside`).
pub(super) fn table(out: &mut String, header: &[String], rows: &[(Option<&str>, Vec<Cell>)]) {
    out.push_str("<table>\n<thead><tr>");
    for (i, h) in header.iter().enumerate() {
        let class = if i == 0 { " class=\"text\"" } else { "" };
        let _ = write!(out, "<th{class}>{}</th>", escape(h));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for (class, cells) in rows {
        match class {
            Some(c) => {
                let _ = write!(out, "<tr class=\"{c}\">");
            }
            None => out.push_str("<tr>"),
        }
        for c in cells {
            let mut classes = Vec::new();
            if c.left {
                classes.push("text");
            }
            if let Some(k) = c.class {
                classes.push(k);
            }
            if classes.is_empty() {
                let _ = write!(out, "<td>{}</td>", escape(&c.text));
            } else {
                let _ = write!(
                    out,
                    "<td class=\"{}\">{}</td>",
                    classes.join(" "),
                    escape(&c.text)
                );
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

/// Cells of a row of strings: the first is text, the others numbers.
pub(super) fn cells(row: &[String]) -> Vec<Cell> {
    row.iter()
        .enumerate()
        .map(|(c, s)| {
            if c == 0 {
                txt(s.clone())
            } else {
                num(s.clone())
            }
        })
        .collect()
}

/// A left-aligned cell of class `flag` (the verdict of a corner).
pub(super) fn flag(s: impl Into<String>) -> Cell {
    Cell {
        text: s.into(),
        left: true,
        class: Some("flag"),
    }
}

/// The SVG of a figure for inlining, labelled for screen readers.
pub(crate) fn inline_svg(r: &Rendered, out: &mut String) {
    let label = format!("<svg role=\"img\" aria-label=\"{}\" ", escape(&r.title));
    let svg = r.svg.trim().replacen("<svg ", &label, 1);
    // The title is drawn in the figure and given to screen readers; no caption repeats it.
    let _ = writeln!(out, "<figure>\n{svg}\n</figure>");
}

/// Rows of strings (first row = header, first column = text) as a table; `class_of(i)` is the
/// class of body row `i`.
pub(crate) fn rows_table(
    out: &mut String,
    rows: &[Vec<String>],
    class_of: impl Fn(usize) -> Option<&'static str>,
) {
    let Some((header, body)) = rows.split_first() else {
        return;
    };
    let body: Vec<(Option<&str>, Vec<Cell>)> = body
        .iter()
        .enumerate()
        .map(|(i, r)| (class_of(i), cells(r)))
        .collect();
    table(out, header, &body);
}

#[cfg(test)]
mod tests {
    use crate::report::html::markup::escape;

    #[test]
    fn escapes_the_five_characters() {
        assert_eq!(
            escape(r#"a & b < c > d "e" 'f'"#),
            "a &amp; b &lt; c &gt; d &quot;e&quot; &#39;f&#39;"
        );
    }
}

//! A minimal CSV writer (RFC 4180 quoting) for result tables. Written by hand because the
//! tables are flat and the `csv` crate would add a dependency for a dozen lines.

pub mod budget;

use std::borrow::Cow;

use budget::TextBuffer;

/// Builds CSV text row by row, in a buffer bounded by the run's text budget when one is set
/// ([`budget::within`]).
pub struct CsvTable {
    text: TextBuffer,
}

impl CsvTable {
    pub fn with_header(columns: &[&str]) -> Self {
        let mut t = Self {
            text: TextBuffer::default(),
        };
        t.push_row(columns.iter().map(|c| c.to_string()));
        t
    }

    pub fn push_row(&mut self, cells: impl IntoIterator<Item = String>) {
        for (i, cell) in cells.into_iter().enumerate() {
            if i > 0 {
                self.text.push(',');
            }
            self.text.push_str(&field(&cell));
        }
        self.text.push('\n');
    }

    pub fn finish(self) -> String {
        self.text.finish()
    }
}

/// One CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180); and a
/// text a spreadsheet would run as a formula (led by `=`, `+`, `-`, `@`, a tab or a carriage
/// return, and not a number) led by a single quote, as OWASP's advice on CSV injection has
/// it: mode and design-variable names are the client's text, and a result's CSV is opened in
/// spreadsheets.
pub fn field(text: &str) -> Cow<'_, str> {
    let formula =
        text.starts_with(['=', '+', '-', '@', '\t', '\r']) && text.parse::<f64>().is_err();
    let text: Cow<'_, str> = if formula {
        Cow::Owned(format!("'{text}"))
    } else {
        Cow::Borrowed(text)
    };
    if text.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", text.replace('"', "\"\"")))
    } else {
        text
    }
}

/// A number for a CSV cell: shortest round-trip form, empty for a missing value.
pub fn number(value: Option<f64>) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v}"),
        Some(v) => format!("{v}").to_lowercase(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_cells_that_need_it() {
        let mut t = CsvTable::with_header(&["a", "b"]);
        t.push_row(["x,y".to_string(), "say \"hi\"".to_string()]);
        t.push_row([number(Some(0.5)), number(None)]);
        assert_eq!(t.finish(), "a,b\n\"x,y\",\"say \"\"hi\"\"\"\n0.5,\n");
    }

    #[test]
    fn a_text_a_spreadsheet_would_run_is_led_by_a_quote_and_numbers_are_kept() {
        assert_eq!(field("=cmd|x,\"y\""), "\"'=cmd|x,\"\"y\"\"\"");
        assert_eq!(field("@SUM(A1)"), "'@SUM(A1)");
        assert_eq!(field("+F1"), "'+F1");
        assert_eq!(field("-1.5e-3"), "-1.5e-3");
        assert_eq!(field("-inf"), "-inf");
        assert_eq!(field("F1-T1"), "F1-T1");
    }
}

//! A minimal CSV writer (RFC 4180 quoting) for result tables. Written by hand because the
//! tables are flat and the `csv` crate would add a dependency for a dozen lines.

pub mod budget;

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
            if cell.contains([',', '"', '\n', '\r']) {
                self.text.push('"');
                self.text.push_str(&cell.replace('"', "\"\""));
                self.text.push('"');
            } else {
                self.text.push_str(&cell);
            }
        }
        self.text.push('\n');
    }

    pub fn finish(self) -> String {
        self.text.finish()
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
}

//! A minimal SVG writer: elements, attributes, text, polyline paths.
//!
//! Hand-written rather than a crate: the plots use half a dozen element kinds, and what a writer
//! must get right is small and testable here — escaping of text and attribute values, numbers
//! that are always finite and short, elements that are always closed. The crates that build an
//! SVG document tree (`svg`, for one) add an object model and a dependency for what is string
//! concatenation, and still leave non-finite coordinates to the caller.

use std::fmt::Write;

use crate::analysis::csv::budget::TextBuffer;

/// Escapes text content and attribute values (`&`, `<`, `>`, `"`, `'`) and drops the characters
/// that XML 1.0 does not allow at all (most C0 controls), so any user string stays well-formed.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

/// A coordinate or length with two decimals (a hundredth of a pixel is below what any renderer
/// shows), trailing zeros trimmed; a non-finite number becomes 0 so that no element is malformed
/// (callers skip non-finite data before it gets here: see [`path_data`]).
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return "0".to_string();
    }
    let s = format!("{:.2}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Path data of a polyline through `points` (pixel coordinates); a non-finite point ends the
/// current sub-path, so a gap in the data is a gap in the line. Empty when nothing is drawable.
pub fn path_data(points: impl IntoIterator<Item = (f64, f64)>) -> String {
    let mut d = String::new();
    let mut pen_down = false;
    for (x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            pen_down = false;
            continue;
        }
        let command = if pen_down { 'L' } else { 'M' };
        if !d.is_empty() {
            d.push(' ');
        }
        let _ = write!(d, "{command}{} {}", num(x), num(y));
        pen_down = true;
    }
    d
}

/// An attribute value: text (escaped on output) or a number (formatted by [`num`]).
pub enum Value<'a> {
    Text(&'a str),
    Owned(String),
    Number(f64),
}

impl<'a> From<&'a str> for Value<'a> {
    fn from(s: &'a str) -> Self {
        Value::Text(s)
    }
}

impl From<String> for Value<'_> {
    fn from(s: String) -> Self {
        Value::Owned(s)
    }
}

impl From<f64> for Value<'_> {
    fn from(x: f64) -> Self {
        Value::Number(x)
    }
}

/// An SVG document being written. Elements opened with [`Svg::open`] are closed by
/// [`Svg::close`] or, at the latest, by [`Svg::finish`].
pub struct Svg {
    /// Bounded by the run's text budget when one is set ([`crate::analysis::csv::budget`]).
    out: TextBuffer,
    open: Vec<&'static str>,
}

impl Svg {
    /// A document of `width` × `height` pixels with a white background and the shared styles.
    pub fn new(width: f64, height: f64) -> Self {
        let mut svg = Self {
            out: TextBuffer::with_capacity(64 * 1024),
            open: Vec::new(),
        };
        let _ = write!(
            svg.out,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
             width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans, \
             Helvetica, Arial, sans-serif\" font-size=\"12\">\n",
            w = num(width),
            h = num(height)
        );
        svg.open.push("svg");
        svg.element(
            "rect",
            attrs!["width" => width, "height" => height, "fill" => "#ffffff"],
        );
        svg
    }

    fn write_attrs(&mut self, attrs: &[(&str, Value)]) {
        for (name, value) in attrs {
            let text = match value {
                Value::Text(s) => escape(s),
                Value::Owned(s) => escape(s),
                Value::Number(x) => num(*x),
            };
            let _ = write!(self.out, " {name}=\"{text}\"");
        }
    }

    /// Opens `<tag …>`; its children follow until [`Svg::close`].
    pub fn open(&mut self, tag: &'static str, attrs: &[(&str, Value)]) {
        self.out.push('<');
        self.out.push_str(tag);
        self.write_attrs(attrs);
        self.out.push_str(">\n");
        self.open.push(tag);
    }

    /// Closes the innermost open element (never the root: that is [`Svg::finish`]'s).
    pub fn close(&mut self) {
        if self.open.len() > 1
            && let Some(tag) = self.open.pop()
        {
            let _ = writeln!(self.out, "</{tag}>");
        }
    }

    /// An empty element `<tag …/>`.
    pub fn element(&mut self, tag: &str, attrs: &[(&str, Value)]) {
        self.out.push('<');
        self.out.push_str(tag);
        self.write_attrs(attrs);
        self.out.push_str("/>\n");
    }

    /// A `<text>` element with escaped content.
    pub fn text(&mut self, x: f64, y: f64, content: &str, attrs: &[(&str, Value)]) {
        let _ = write!(self.out, "<text x=\"{}\" y=\"{}\"", num(x), num(y));
        self.write_attrs(attrs);
        let _ = writeln!(self.out, ">{}</text>", escape(content));
    }

    /// A `<title>` child (a tooltip in browsers; also what a screen reader reads).
    pub fn title(&mut self, content: &str) {
        let _ = writeln!(self.out, "<title>{}</title>", escape(content));
    }

    /// A polyline `<path>`, unfilled unless `attrs` give a fill; nothing is written when no
    /// point is drawable.
    pub fn polyline(
        &mut self,
        points: impl IntoIterator<Item = (f64, f64)>,
        attrs: &[(&str, Value)],
    ) {
        let d = path_data(points);
        if d.is_empty() {
            return;
        }
        let _ = write!(self.out, "<path d=\"{d}\"");
        // A line is not filled unless the caller fills it (a marker); one attribute, once.
        if !attrs.iter().any(|(name, _)| *name == "fill") {
            self.out.push_str(" fill=\"none\"");
        }
        self.write_attrs(attrs);
        self.out.push_str("/>\n");
    }

    /// Closes every open element and returns the document.
    pub fn finish(mut self) -> String {
        while let Some(tag) = self.open.pop() {
            let _ = writeln!(self.out, "</{tag}>");
        }
        self.out.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup_and_drops_forbidden_controls() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>\u{1}e"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;e"
        );
    }

    #[test]
    fn numbers_are_short_and_always_finite() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.239), "1.24");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(f64::NAN), "0");
        assert_eq!(num(-12.5), "-12.5");
    }

    #[test]
    fn a_non_finite_point_breaks_the_line() {
        let d = path_data([
            (0.0, 0.0),
            (1.0, 1.0),
            (f64::NAN, 2.0),
            (3.0, 3.0),
            (4.0, 4.0),
        ]);
        assert_eq!(d, "M0 0 L1 1 M3 3 L4 4");
        assert!(path_data([(f64::INFINITY, 0.0)]).is_empty());
    }

    #[test]
    fn finish_closes_what_is_open() {
        let mut svg = Svg::new(10.0, 10.0);
        svg.open("g", attrs!["id" => "a"]);
        svg.text(1.0, 2.0, "x < y", attrs![]);
        let s = svg.finish();
        assert!(s.ends_with("</g>\n</svg>\n"), "{s}");
        assert!(s.contains(">x &lt; y</text>"));
    }
}

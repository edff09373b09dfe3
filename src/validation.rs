//! Validation of user input: every offending field is reported at once, by JSON pointer
//! (RFC 6901), with a message a person can act on.

use std::fmt;

use serde::Serialize;

/// The most problems an answer lists (the API's `errors`, with `error_count` giving them all).
pub const MAX_LISTED_ERRORS: usize = 100;

/// The most problems the one-line [`Display`](fmt::Display) of [`ValidationErrors`] spells
/// out; the rest are counted ("... and 12345 more").
pub const MAX_DISPLAYED_ERRORS: usize = 10;

/// The longest name a user may give a mode (a modal blade's `modes[].name`), in characters.
/// The output copies a mode's name into every record of that mode (each sweep point's mode
/// record and CSV row, the least-damped root, every onset's participation lists and work
/// pairs), so the admission estimate counts the names' lengths (crate::analysis::cost) and
/// this bound keeps each copy small.
pub const MAX_MODE_NAME_CHARS: usize = 32;

/// The largest magnitude a quantity may have, by the unit its name ends with (names carry
/// their SI units): every number the validators take as positive or non-negative is also
/// bounded above by its unit, and a positive one below by [`SMALLEST_FRACTION`] of that, so
/// that no admitted input overflows or underflows the computation (an airspeed or a semichord
/// of 1e150 gives no finite result). Longer suffixes come first. The contract states the same
/// bounds (`src/service/openapi/bounds.rs`); docs/SERVICE.md, "Bounds", lists them.
pub const UNIT_MAXIMA: &[(&str, f64, &str)] = &[
    ("_n_m_s_rad", 1e10, "a damper (N·m·s/rad)"),
    ("_n_m_rad", 1e11, "a spring (N·m/rad)"),
    ("_n_m2", 1e11, "a stiffness (N·m²)"),
    ("_kg_m3", 1e4, "a density (kg/m³)"),
    ("_kg_m", 1e4, "a mass or inertia per length (kg/m, kg·m)"),
    ("_kg", 1e6, "a mass (kg)"),
    ("_rad_s", 1e5, "an angular speed or frequency (rad/s)"),
    ("_rpm", 1e6, "a rotor speed (rpm)"),
    ("_m_s", 1e4, "a speed (m/s)"),
    ("_per_rad", 100.0, "a lift slope (1/rad)"),
    ("_m", 1e3, "a length (m)"),
    ("_s", 1e6, "a time (s)"),
];

/// The largest magnitude of a number whose name carries no unit (a mass ratio, a sweep's ends,
/// a reduced frequency).
pub const DIMENSIONLESS_MAXIMUM: f64 = 1e6;

/// The smallest positive value of a quantity, as a fraction of its maximum.
pub const SMALLEST_FRACTION: f64 = 1e-15;

/// The range `[smallest positive, largest]` of the quantity named `name` (a field's name; see
/// [`UNIT_MAXIMA`]).
pub fn physical_range(name: &str) -> (f64, f64) {
    let max = UNIT_MAXIMA
        .iter()
        .find(|(suffix, _, _)| name.ends_with(suffix))
        .map_or(DIMENSIONLESS_MAXIMUM, |(_, max, _)| *max);
    // divided by the fraction's reciprocal, an exact 10¹⁵, so that the bound is the decimal
    // it reads as (1e4 × 1e-15 is 1.0000000000000001e-11, which refused an airspeed of 1e-11)
    (max / SMALLEST_FRACTION.recip().round(), max)
}

/// One offending field.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct FieldError {
    /// JSON pointer into the submitted document, e.g. `/blade/stations/3/chord_m`.
    pub pointer: String,
    pub message: String,
}

/// All offending fields of one document.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct ValidationErrors(pub Vec<FieldError>);

impl ValidationErrors {
    pub fn single(pointer: impl Into<String>, message: impl Into<String>) -> Self {
        Self(vec![FieldError {
            pointer: pointer.into(),
            message: message.into(),
        }])
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for ValidationErrors {
    /// The first [`MAX_DISPLAYED_ERRORS`] problems and the count of the rest: this line goes
    /// into answers, logs and the stored error of an analysis, which must stay small.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().take(MAX_DISPLAYED_ERRORS).enumerate() {
            if i > 0 {
                write!(f, "; ")?;
            }
            write!(
                f,
                "{}: {}",
                if e.pointer.is_empty() {
                    "/"
                } else {
                    &e.pointer
                },
                e.message
            )?;
        }
        if self.0.len() > MAX_DISPLAYED_ERRORS {
            write!(f, "; ... and {} more", self.0.len() - MAX_DISPLAYED_ERRORS)?;
        }
        Ok(())
    }
}

impl std::error::Error for ValidationErrors {}

/// Escapes one reference token of a JSON pointer (RFC 6901 §3).
pub fn escape_token(token: &str) -> String {
    token.replace('~', "~0").replace('/', "~1")
}

/// JSON pointer of a serde path (`stations[3].chord_m` → `/stations/3/chord_m`).
pub fn pointer_of(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut pointer = String::new();
    for segment in path.iter() {
        let token = match segment {
            Segment::Seq { index } => index.to_string(),
            Segment::Map { key } => key.clone(),
            Segment::Enum { variant } => variant.clone(),
            Segment::Unknown => continue,
        };
        pointer.push('/');
        pointer.push_str(&escape_token(&token));
    }
    pointer
}

/// The pointer and message of a serde error at `path` (a JSON pointer that names the field).
///
/// serde buffers the content of an internally tagged enum, so an error inside a `"type"`-tagged
/// definition would be reported at the definition itself (`/rotor/blade` for a bad chord of
/// station 2). The tagged definitions read their bodies themselves ([`tagged_body`],
/// [`body_as`]) and carry the pointer inside the body at the head of the message,
/// `` at `/stations/2/chord_m`: invalid type… ``, which is joined here to the outer one. A
/// missing field is reported by serde at the object that lacks it, the field named in the
/// message only (``missing field `section` ``): the pointer names it too.
pub fn located(path: &serde_path_to_error::Path, message: String) -> (String, String) {
    let mut pointer = pointer_of(path);
    // A nested pointer is complete (its own missing field is already in it).
    if let Some((inner, rest)) = message
        .strip_prefix(NESTED_HEAD)
        .and_then(|m| m.split_once(NESTED_TAIL))
    {
        pointer.push_str(inner);
        return (pointer, rest.to_string());
    }
    if let Some(name) = message
        .strip_prefix("missing field `")
        .and_then(|rest| rest.split('`').next())
    {
        pointer.push('/');
        pointer.push_str(&escape_token(name));
    }
    (pointer, message)
}

const NESTED_HEAD: &str = "at `";
const NESTED_TAIL: &str = "`: ";

/// A deserialisation error at `pointer` inside a tagged definition (see [`located`]).
fn nested<E: serde::de::Error>(pointer: &str, message: impl fmt::Display) -> E {
    E::custom(format_args!("{NESTED_HEAD}{pointer}{NESTED_TAIL}{message}"))
}

/// The kind named by the `"type"` tag of a tagged definition and the definition without its
/// tag, read from `deserializer`; `kinds` are the tag's names.
pub fn tagged_body<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
    kinds: &'static [&'static str],
) -> Result<(&'static str, serde_json::Value), D::Error> {
    use serde::Deserialize;
    use serde::de::Error;
    let mut value = serde_json::Value::deserialize(deserializer)?;
    let Some(map) = value.as_object_mut() else {
        return Err(D::Error::custom(format_args!(
            "invalid type: {}, expected an object with a \"type\", one of {}",
            json_kind(&value),
            names(kinds)
        )));
    };
    let tag = match map.remove("type") {
        Some(serde_json::Value::String(tag)) => tag,
        Some(_) => return Err(nested("/type", "must be a string: the kind's name")),
        None => return Err(D::Error::missing_field("type")),
    };
    match kinds.iter().find(|k| **k == tag) {
        Some(kind) => Ok((kind, value)),
        None => Err(nested(
            "/type",
            format_args!("unknown variant `{tag}`, expected one of {}", names(kinds)),
        )),
    }
}

/// A tagged definition's body (from [`tagged_body`]) as `T`; an error carries its pointer
/// inside the body.
pub fn body_as<T: serde::de::DeserializeOwned, E: serde::de::Error>(
    body: serde_json::Value,
) -> Result<T, E> {
    serde_path_to_error::deserialize(body).map_err(|e| {
        let (pointer, message) = located(e.path(), e.inner().to_string());
        nested(&pointer, message)
    })
}

fn names(kinds: &[&str]) -> String {
    kinds
        .iter()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn json_kind(value: &serde_json::Value) -> &'static str {
    match value {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "boolean",
        serde_json::Value::Number(_) => "number",
        serde_json::Value::String(_) => "string",
        serde_json::Value::Array(_) => "sequence",
        serde_json::Value::Object(_) => "map",
    }
}

/// Collects field errors while walking a document; `at` builds nested pointers.
#[derive(Debug, Default)]
pub struct Validator {
    prefix: String,
    errors: Vec<FieldError>,
}

impl Validator {
    pub fn new() -> Self {
        Self::default()
    }

    /// A validator for the sub-document at `prefix` (a JSON pointer, "" for the root).
    pub fn at_root(prefix: &str) -> Self {
        Self {
            prefix: prefix.to_string(),
            errors: Vec::new(),
        }
    }

    /// Runs `f` with the pointer prefix extended by `token` (a field name or an index).
    pub fn at<T: fmt::Display>(&mut self, token: T, f: impl FnOnce(&mut Self)) {
        let saved = self.prefix.len();
        self.prefix.push('/');
        self.prefix.push_str(&escape_token(&token.to_string()));
        f(self);
        self.prefix.truncate(saved);
    }

    pub fn pointer(&self, field: &str) -> String {
        if field.is_empty() {
            self.prefix.clone()
        } else {
            format!("{}/{}", self.prefix, escape_token(field))
        }
    }

    /// Records an error at `field` (relative to the current prefix; "" for the prefix itself).
    pub fn error(&mut self, field: &str, message: impl Into<String>) {
        let pointer = self.pointer(field);
        self.errors.push(FieldError {
            pointer,
            message: message.into(),
        });
    }

    /// The errors recorded so far (a check that needs valid fields runs only when none was
    /// added since it began).
    pub fn error_count(&self) -> usize {
        self.errors.len()
    }

    /// Requires a finite number; returns whether it was.
    fn finite_only(&mut self, field: &str, value: f64) -> bool {
        if value.is_finite() {
            true
        } else {
            self.error(field, "must be a finite number");
            false
        }
    }

    /// Requires a finite number of at most the largest magnitude of its unit
    /// ([`physical_range`]); returns whether it was.
    pub fn finite(&mut self, field: &str, value: f64) -> bool {
        if !self.finite_only(field, value) {
            return false;
        }
        let (_, largest) = physical_range(self.quantity(field));
        if value.abs() > largest {
            self.error(
                field,
                format!(
                    "must lie in [-{largest:e}, {largest:e}], its physical range (got {value:e})"
                ),
            );
            return false;
        }
        true
    }

    /// The quantity `field` stands for: its name, or for an element of an array (an index) the
    /// array's name.
    fn quantity<'a>(&'a self, field: &'a str) -> &'a str {
        let is_index = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
        if !is_index(field) {
            return field;
        }
        self.prefix
            .rsplit('/')
            .find(|t| !is_index(t))
            .unwrap_or(field)
    }

    /// Requires a finite number > 0, within the physical range of its unit
    /// ([`physical_range`]).
    pub fn positive(&mut self, field: &str, value: f64) {
        if !self.finite_only(field, value) {
            return;
        }
        let (smallest, largest) = physical_range(self.quantity(field));
        if value <= 0.0 {
            self.error(field, format!("must be greater than zero (got {value})"));
        } else if !(smallest..=largest).contains(&value) {
            self.error(
                field,
                format!(
                    "must lie in [{smallest:e}, {largest:e}], its physical range (got {value:e})"
                ),
            );
        }
    }

    /// Requires a finite number >= 0, at most the largest of its unit ([`physical_range`]).
    pub fn non_negative(&mut self, field: &str, value: f64) {
        if !self.finite_only(field, value) {
            return;
        }
        let (_, largest) = physical_range(self.quantity(field));
        if value < 0.0 {
            self.error(field, format!("must not be negative (got {value})"));
        } else if value > largest {
            self.error(
                field,
                format!("must be at most {largest:e}, its physical range (got {value:e})"),
            );
        }
    }

    /// Requires `lo <= value <= hi`.
    pub fn in_range(&mut self, field: &str, value: f64, lo: f64, hi: f64) {
        if self.finite_only(field, value) && !(lo..=hi).contains(&value) {
            self.error(field, format!("must lie in [{lo}, {hi}] (got {value})"));
        }
    }

    /// Merges errors found by another validator.
    pub fn extend(&mut self, other: ValidationErrors) {
        self.errors.extend(other.0);
    }

    /// A user's name that the output copies: at most `max_chars` characters and no control
    /// character (each would be escaped to six bytes in the JSON).
    pub fn short_name(&mut self, field: &str, name: &str, max_chars: usize) {
        if name.chars().count() > max_chars {
            self.error(field, format!("must have at most {max_chars} characters"));
        } else if name.chars().any(|c| {
            // and the bidirectional embeddings, overrides and isolates, which reorder the
            // text shown after them (a name that reads as another)
            c.is_control() || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
        }) {
            self.error(
                field,
                "must not contain control characters or bidirectional overrides",
            );
        }
    }

    pub fn finish(self) -> Result<(), ValidationErrors> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(ValidationErrors(self.errors))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_smallest_positive_value_is_the_decimal_it_reads_as() {
        assert_eq!(physical_range("airspeed_m_s").0, 1e-11);
        for (suffix, max, _) in UNIT_MAXIMA {
            let field = format!("x{suffix}");
            let (smallest, largest) = physical_range(&field);
            assert_eq!(largest, *max);
            // printed shortest-round-trip: 1 or 5 times a power of ten, no other digits
            let printed = format!("{smallest:e}");
            assert!(
                printed.starts_with("1e") || printed.starts_with("5e"),
                "{suffix}: {printed}"
            );
            // the bound as a client reads and sends it back is admitted
            let mut v = Validator::new();
            v.positive(&field, printed.parse().unwrap());
            assert!(v.finish().is_ok(), "{suffix}: {printed}");
        }
    }

    #[test]
    fn nested_pointers_are_escaped_and_all_errors_kept() {
        let mut v = Validator::new();
        v.at("blade", |v| {
            v.at("stations", |v| {
                v.at(3, |v| v.positive("chord_m", -1.0));
            });
            v.positive("a/b", f64::NAN);
        });
        let errors = v.finish().unwrap_err();
        assert_eq!(errors.0.len(), 2);
        assert_eq!(errors.0[0].pointer, "/blade/stations/3/chord_m");
        assert_eq!(errors.0[1].pointer, "/blade/a~1b");
    }

    #[test]
    fn the_display_names_the_first_ten_and_counts_the_rest() {
        let errors = ValidationErrors(
            (0..25)
                .map(|i| FieldError {
                    pointer: format!("/aero_models/{i}"),
                    message: "duplicate".into(),
                })
                .collect(),
        );
        let line = errors.to_string();
        assert!(line.contains("/aero_models/9: duplicate"), "{line}");
        assert!(!line.contains("/aero_models/10:"), "{line}");
        assert!(line.ends_with("; ... and 15 more"), "{line}");
        let few = ValidationErrors::single("/a", "bad");
        assert_eq!(few.to_string(), "/a: bad");
    }
}

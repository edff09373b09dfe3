//! [`CoreEngine`]: the [`Engine`] that calls [`crate::analysis`].

use std::sync::atomic::AtomicBool;

use serde_json::Value;

use super::engine::{Accepted, Definition, Engine, Finished, Progress, TextBudget};
use crate::analysis::cost;
use crate::analysis::{AnalysisDocument, ReferenceKind, RunControl, resolve_references};
use crate::error::AnalysisError;
use crate::validation::ValidationErrors;

/// The production engine: the crate's analysis documents.
#[derive(Debug, Clone, Copy, Default)]
pub struct CoreEngine;

impl Engine for CoreEngine {
    fn resolve(
        &self,
        document: &mut Value,
        lookup: &dyn Fn(Definition, &str) -> Option<Value>,
    ) -> Result<(), ValidationErrors> {
        resolve_references(document, &|kind, id| {
            lookup(
                match kind {
                    ReferenceKind::Blade => Definition::Blade,
                    ReferenceKind::Rotor => Definition::Rotor,
                },
                id,
            )
        })
    }

    fn accept(&self, document: &Value) -> Result<Accepted, ValidationErrors> {
        let parsed = AnalysisDocument::from_value(document.clone())?;
        let estimate = cost::estimate(&parsed);
        Ok(Accepted {
            kind: parsed.kind().to_string(),
            point_count: parsed.point_count(),
            memory: Some(cost::memory(&parsed, &estimate)),
            estimate: Some(estimate),
        })
    }

    fn validate_definition(
        &self,
        kind: Definition,
        definition: &Value,
    ) -> Result<(), ValidationErrors> {
        definitions::validate(kind, definition)
    }

    fn run(
        &self,
        document: &Value,
        progress: Progress<'_>,
        cancel: &AtomicBool,
        texts: TextBudget,
    ) -> Result<Finished, AnalysisError> {
        let parsed = AnalysisDocument::from_value(document.clone())?;
        let output = parsed.run(&RunControl::new(progress, cancel))?;
        // serde_json writes a non-finite number as null: a succeeded result must have none
        finite::check(&output).map_err(|e| AnalysisError::numerical(e.to_string()))?;
        let mut left = texts.bytes;
        let json = fallible::json_text("JSON", &output, &mut left)?;
        let onsets = match output.onsets() {
            Some(onsets) => Some(fallible::json_text("onsets listing", &onsets, &mut left)?),
            None => None,
        };
        // the CSV and the picture are written by the output's own writers, whose buffers take
        // their capacity from what is left of the budget before they reserve it
        let csv = fallible::written("CSV", &mut left, texts, || output.to_csv())?;
        let svg = fallible::written("SVG", &mut left, texts, || crate::plot::render_svg(&output))?;
        Ok(Finished {
            json,
            csv,
            onsets,
            svg,
        })
    }
}

/// The result's JSON, its largest single allocation (tens of MB at the result limit), grown by
/// fallible reservations: a result whose text cannot get its memory fails its analysis alone,
/// with that reason, instead of aborting the process and every other run with it.
mod fallible {
    use std::collections::TryReserveError;
    use std::io;

    use serde::Serialize;

    use crate::error::AnalysisError;

    /// A byte buffer whose every growth is a `try_reserve` (amortised as `Vec`'s own growth),
    /// and which never holds more than `limit` bytes.
    pub(super) struct Buffer {
        pub(super) bytes: Vec<u8>,
        pub(super) limit: usize,
    }

    impl Buffer {
        pub(super) fn reserve(&mut self, additional: usize) -> Result<(), TryReserveError> {
            self.bytes.try_reserve(additional)
        }
    }

    impl io::Write for Buffer {
        fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
            if self.bytes.len().saturating_add(bytes.len()) > self.limit {
                return Err(io::Error::new(
                    io::ErrorKind::OutOfMemory,
                    format!("beyond the run's {} bytes for its texts", self.limit),
                ));
            }
            self.reserve(bytes.len())
                .map_err(|e| io::Error::new(io::ErrorKind::OutOfMemory, e))?;
            self.bytes.extend_from_slice(bytes);
            Ok(bytes.len())
        }

        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    /// The compact JSON of `value` within the `left` bytes of the run's budget (which it
    /// takes from them), or the failure that names the memory it could not get.
    pub(super) fn json_text(
        what: &str,
        value: &impl Serialize,
        left: &mut usize,
    ) -> Result<String, AnalysisError> {
        let mut buffer = Buffer {
            bytes: Vec::new(),
            limit: *left,
        };
        serde_json::to_writer(&mut buffer, value).map_err(|e| {
            let written = buffer.bytes.len();
            if e.is_io() {
                AnalysisError::numerical(format!(
                    "the result's {what} could not get its memory after {written} bytes ({e}); \
                     ask for fewer points, modes or models"
                ))
            } else {
                AnalysisError::numerical(format!("the result cannot be written: {e}"))
            }
        })?;
        *left -= buffer.bytes.len();
        // serde_json writes UTF-8 only
        String::from_utf8(buffer.bytes)
            .map_err(|e| AnalysisError::numerical(format!("the result is not UTF-8: {e}")))
    }

    /// The text `write` builds in [`TextBuffer`](crate::analysis::csv::budget::TextBuffer)s
    /// within the `left` bytes of the run's budget (which it takes from them): a text that would
    /// need more, or whose memory the allocator refuses, stops growing there and fails the run,
    /// naming the text, before the memory is taken.
    pub(super) fn written(
        what: &str,
        left: &mut usize,
        budget: crate::service::engine::TextBudget,
        write: impl FnOnce() -> String,
    ) -> Result<String, AnalysisError> {
        let (text, outcome) = crate::analysis::csv::budget::within(*left, write);
        match outcome {
            Ok(taken) => {
                *left -= taken.min(*left);
                Ok(text)
            }
            Err(refused) => Err(AnalysisError::numerical(format!(
                "the result's {what} could not get its memory: its writer {refused}, the rest \
                 of the run's {} bytes for its texts (its share of --max-memory-mib); ask for \
                 fewer points, modes or models",
                budget.bytes
            ))),
        }
    }

    #[cfg(test)]
    mod tests {
        #[test]
        fn the_text_is_serde_jsons_compact_form() {
            let value = serde_json::json!({"a": [1.5, "ψ"], "b": null});
            let mut left = usize::MAX;
            assert_eq!(
                super::json_text("JSON", &value, &mut left).unwrap(),
                serde_json::to_string(&value).unwrap()
            );
            // beyond the budget: the error names the text and how far it got
            let mut left = 8;
            let refused = super::json_text("JSON", &value, &mut left).unwrap_err();
            assert!(
                refused
                    .to_string()
                    .contains("JSON could not get its memory"),
                "{refused}"
            );
            assert_eq!(left, 8);
        }
    }
}

/// Validation of stored definitions by the core's validators.
mod definitions {
    use serde_json::Value;

    use crate::analysis::definitions::{validate_blade, validate_rotor};
    use crate::service::engine::Definition;
    use crate::validation::ValidationErrors;

    pub fn validate(kind: Definition, definition: &Value) -> Result<(), ValidationErrors> {
        match kind {
            Definition::Blade => validate_blade(definition).map(drop),
            // a rotor may name its blade by id; the lookup happened before (see `resolve`)
            Definition::Rotor => validate_rotor(definition).map(drop),
        }
    }
}

/// The check that a result holds only finite numbers, on the value before it is written (in
/// the JSON a NaN and an absent value would both be null): the first non-finite number is
/// named by its JSON pointer, whose first token is the part of the result (the stage) and whose
/// last the quantity.
mod finite {
    use std::fmt;

    use serde::ser::{self, Serialize};

    use crate::validation::escape_token;

    /// A non-finite number at `pointer`, or a failure of the value's own serialisation.
    #[derive(Debug)]
    pub struct NonFinite(String);

    impl fmt::Display for NonFinite {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str(&self.0)
        }
    }

    impl std::error::Error for NonFinite {}

    impl ser::Error for NonFinite {
        fn custom<T: fmt::Display>(msg: T) -> Self {
            Self(format!("the result cannot be written: {msg}"))
        }
    }

    /// Ok when every number of `value` is finite.
    pub fn check<T: Serialize + ?Sized>(value: &T) -> Result<(), NonFinite> {
        let mut path = Vec::new();
        value.serialize(Check { path: &mut path })
    }

    struct Check<'a> {
        path: &'a mut Vec<String>,
    }

    impl Check<'_> {
        fn number(self, value: f64) -> Result<(), NonFinite> {
            if value.is_finite() {
                return Ok(());
            }
            let pointer: String = self.path.iter().map(|t| format!("/{t}")).collect();
            let (stage, quantity) = (
                self.path.first().map_or("the result", String::as_str),
                self.path.last().map_or("a value", String::as_str),
            );
            Err(NonFinite(format!(
                "the computation gave a non-finite {quantity} ({value}) in {stage}, at {pointer}; \
                 the input is outside the range the model can compute"
            )))
        }
    }

    /// A sequence, tuple, map or struct being checked: its elements extend the path.
    struct Compound<'a> {
        path: &'a mut Vec<String>,
        index: usize,
        key: Option<String>,
    }

    impl Compound<'_> {
        fn element<T: Serialize + ?Sized>(
            &mut self,
            token: String,
            value: &T,
        ) -> Result<(), NonFinite> {
            self.path.push(token);
            let checked = value.serialize(Check {
                path: &mut *self.path,
            });
            self.path.pop();
            checked
        }

        fn next_index(&mut self) -> String {
            self.index += 1;
            (self.index - 1).to_string()
        }
    }

    impl<'a> ser::Serializer for Check<'a> {
        type Ok = ();
        type Error = NonFinite;
        type SerializeSeq = Compound<'a>;
        type SerializeTuple = Compound<'a>;
        type SerializeTupleStruct = Compound<'a>;
        type SerializeTupleVariant = Compound<'a>;
        type SerializeMap = Compound<'a>;
        type SerializeStruct = Compound<'a>;
        type SerializeStructVariant = Compound<'a>;

        fn serialize_bool(self, _: bool) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_i8(self, _: i8) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_i16(self, _: i16) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_i32(self, _: i32) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_i64(self, _: i64) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_u8(self, _: u8) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_u16(self, _: u16) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_u32(self, _: u32) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_u64(self, _: u64) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_f32(self, v: f32) -> Result<(), NonFinite> {
            self.number(f64::from(v))
        }
        fn serialize_f64(self, v: f64) -> Result<(), NonFinite> {
            self.number(v)
        }
        fn serialize_char(self, _: char) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_str(self, _: &str) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_bytes(self, _: &[u8]) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_none(self) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), NonFinite> {
            value.serialize(self)
        }
        fn serialize_unit(self) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_unit_struct(self, _: &'static str) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_unit_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
        ) -> Result<(), NonFinite> {
            Ok(())
        }
        fn serialize_newtype_struct<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            value: &T,
        ) -> Result<(), NonFinite> {
            value.serialize(self)
        }
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: u32,
            variant: &'static str,
            value: &T,
        ) -> Result<(), NonFinite> {
            self.compound().element(escape_token(variant), value)
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
        fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
        fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Compound<'a>, NonFinite> {
            Ok(self.compound())
        }
    }

    impl<'a> Check<'a> {
        fn compound(self) -> Compound<'a> {
            Compound {
                path: self.path,
                index: 0,
                key: None,
            }
        }
    }

    /// The positional compounds: each element extends the path by its index.
    macro_rules! positional {
        ($($trait:ident :: $method:ident),* $(,)?) => {$(
            impl ser::$trait for Compound<'_> {
                type Ok = ();
                type Error = NonFinite;
                fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
                    let token = self.next_index();
                    self.element(token, value)
                }
                fn end(self) -> Result<(), NonFinite> {
                    Ok(())
                }
            }
        )*};
    }

    positional!(
        SerializeSeq::serialize_element,
        SerializeTuple::serialize_element,
        SerializeTupleStruct::serialize_field,
        SerializeTupleVariant::serialize_field,
    );

    impl ser::SerializeMap for Compound<'_> {
        type Ok = ();
        type Error = NonFinite;
        fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), NonFinite> {
            // a key is a string or a number in JSON; its text names the entry
            let text = serde_json::to_value(key)
                .ok()
                .map(|k| match k {
                    serde_json::Value::String(s) => s,
                    other => other.to_string(),
                })
                .unwrap_or_default();
            self.key = Some(escape_token(&text));
            Ok(())
        }
        fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
            let token = self.key.take().unwrap_or_else(|| self.next_index());
            self.element(token, value)
        }
        fn end(self) -> Result<(), NonFinite> {
            Ok(())
        }
    }

    /// The named compounds: each field extends the path by its name.
    macro_rules! named {
        ($($trait:ident),* $(,)?) => {$(
            impl ser::$trait for Compound<'_> {
                type Ok = ();
                type Error = NonFinite;
                fn serialize_field<T: Serialize + ?Sized>(
                    &mut self,
                    key: &'static str,
                    value: &T,
                ) -> Result<(), NonFinite> {
                    self.element(escape_token(key), value)
                }
                fn end(self) -> Result<(), NonFinite> {
                    Ok(())
                }
            }
        )*};
    }

    named!(SerializeStruct, SerializeStructVariant);

    #[cfg(test)]
    mod tests {
        use serde::Serialize;

        #[derive(Serialize)]
        struct Point {
            speed_m_s: f64,
            damping: Option<f64>,
        }

        #[derive(Serialize)]
        struct Output {
            results: Vec<Point>,
        }

        #[test]
        fn an_absent_value_passes_and_a_nan_is_named_by_its_pointer() {
            let fine = Output {
                results: vec![Point {
                    speed_m_s: 1.0,
                    damping: None,
                }],
            };
            assert!(super::check(&fine).is_ok());
            let bad = Output {
                results: vec![
                    fine.results[0].clone_finite(),
                    Point {
                        speed_m_s: 2.0,
                        damping: Some(f64::NAN),
                    },
                ],
            };
            let error = super::check(&bad).unwrap_err().to_string();
            assert!(error.contains("/results/1/damping"), "{error}");
            assert!(error.contains("non-finite damping"), "{error}");
        }

        impl Point {
            fn clone_finite(&self) -> Self {
                Self {
                    speed_m_s: self.speed_m_s,
                    damping: self.damping,
                }
            }
        }
    }
}

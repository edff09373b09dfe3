//! Extractors whose rejections are problem+json: axum's own `Json` and `Query` answer plain
//! text, so the handlers use these instead.

use axum::body::Bytes;
use axum::extract::{FromRequest, FromRequestParts, Query, Request};
use axum::http::{StatusCode, header, request::Parts};
use serde::de::DeserializeOwned;
use serde_json::Value;

use super::problem::{Kind, Problem};

/// A request body that must be JSON; parsed into a [`Value`] (validation comes after, field by
/// field, from the core).
pub struct JsonBody(pub Value);

fn is_json_media_type(value: &str) -> bool {
    let essence = value
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    essence == "application/json"
        || (essence.starts_with("application/") && essence.ends_with("+json"))
}

impl<S: Send + Sync> FromRequest<S> for JsonBody {
    type Rejection = Problem;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        if let Some(ct) = req.headers().get(header::CONTENT_TYPE) {
            let ok = ct.to_str().is_ok_and(is_json_media_type);
            if !ok {
                return Err(Problem::new(
                    Kind::UnsupportedMediaType,
                    format!(
                        "the body was sent as {:?}; send it as application/json",
                        String::from_utf8_lossy(ct.as_bytes())
                            .chars()
                            .take(200)
                            .collect::<String>()
                    ),
                ));
            }
        }
        // a coded body would be read as JSON and refused as malformed, or (the header wrong,
        // the body plain) read as if the header were absent: neither says what happened
        if let Some(coding) = req.headers().get(header::CONTENT_ENCODING)
            && !coding
                .to_str()
                .is_ok_and(|c| c.trim().eq_ignore_ascii_case("identity"))
        {
            return Err(Problem::new(
                Kind::UnsupportedMediaType,
                format!(
                    "the body was sent with Content-Encoding {:?}; request bodies are read \
                     without a content coding: send it uncompressed",
                    String::from_utf8_lossy(coding.as_bytes())
                        .chars()
                        .take(64)
                        .collect::<String>()
                ),
            ));
        }
        let bytes = Bytes::from_request(req, state).await.map_err(|e| {
            if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
                Problem::new(
                    Kind::PayloadTooLarge,
                    "the request body exceeds the configured limit",
                )
            } else {
                Problem::new(
                    Kind::BadRequest,
                    format!("cannot read the request body: {e}"),
                )
            }
        })?;
        // RFC 8259 §8.1: a parser may ignore a byte order mark, and a client's editor may add one
        let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
        parse_strict(text).map(JsonBody).map_err(|e| {
            let (kind, error) = match e {
                StrictError::Syntax(e) => (Kind::MalformedJson, e),
                StrictError::DuplicateKey(e) => (Kind::DuplicateKey, e),
                StrictError::OutOfRange { pointer, .. } => {
                    return Problem::validation(crate::validation::ValidationErrors::single(
                        pointer,
                        "must lie in the double-precision range, |x| ≤ 1.7976931348623157e308 \
                         (got a number beyond it)",
                    ));
                }
            };
            Problem::new(
                kind,
                format!(
                    "line {}, column {}: {}",
                    error.line(),
                    error.column(),
                    strip_position(&error.to_string())
                ),
            )
        })
    }
}

/// Why a body is not acceptable JSON.
#[derive(Debug)]
pub enum StrictError {
    Syntax(serde_json::Error),
    /// An object has a key twice; the message names it by JSON pointer.
    DuplicateKey(serde_json::Error),
    /// A number beyond the range of an f64 (valid JSON, which serde_json refuses), at `pointer`.
    OutOfRange {
        pointer: String,
        error: serde_json::Error,
    },
}

/// Parses JSON into a [`Value`], refusing an object that has a key twice: `serde_json` keeps the
/// last silently, so that `{"count": 10, "count": 100000}` would be read as the client may not
/// have meant (RFC 8259 §4 leaves duplicate names to the receiver).
pub fn parse_strict(bytes: &[u8]) -> Result<Value, StrictError> {
    use serde::de::DeserializeSeed;
    let duplicate = std::cell::Cell::new(false);
    let failed_at = std::cell::RefCell::new(None);
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let parsed = Strict {
        pointer: String::new(),
        duplicate: &duplicate,
        failed_at: &failed_at,
    }
    .deserialize(&mut de)
    .and_then(|v| de.end().map(|()| v));
    parsed.map_err(|e| {
        if duplicate.get() {
            StrictError::DuplicateKey(e)
        } else if e.to_string().starts_with("number out of range") {
            match failed_at.into_inner() {
                Some(pointer) => StrictError::OutOfRange { pointer, error: e },
                None => StrictError::Syntax(e),
            }
        } else {
            StrictError::Syntax(e)
        }
    })
}

/// A JSON value at `pointer`, read with duplicate keys refused.
struct Strict<'a> {
    pointer: String,
    duplicate: &'a std::cell::Cell<bool>,
    /// The innermost value whose reading failed (a number out of range is named there).
    failed_at: &'a std::cell::RefCell<Option<String>>,
}

impl Strict<'_> {
    fn at(&self, token: &str) -> Self {
        Strict {
            pointer: format!(
                "{}/{}",
                self.pointer,
                crate::validation::escape_token(token)
            ),
            duplicate: self.duplicate,
            failed_at: self.failed_at,
        }
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        let (pointer, failed_at) = (self.pointer.clone(), self.failed_at);
        d.deserialize_any(self).inspect_err(|_| {
            failed_at.borrow_mut().get_or_insert(pointer);
        })
    }
}

impl<'de> serde::de::Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        // as serde_json's own Value (JSON has no NaN or infinity)
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element_seed(self.at(&items.len().to_string()))? {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut object = serde_json::Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if object.contains_key(&key) {
                self.duplicate.set(true);
                let pointer = self.at(&key).pointer;
                return Err(serde::de::Error::custom(format!(
                    "duplicate key {key:?} (at {pointer}): each key may appear once in an object"
                )));
            }
            let value = map.next_value_seed(self.at(&key))?;
            object.insert(key, value);
        }
        Ok(Value::Object(object))
    }
}

/// serde_json appends " at line L column C" to its messages; the detail names them once.
fn strip_position(message: &str) -> &str {
    message
        .rfind(" at line ")
        .map_or(message, |i| &message[..i])
}

/// Query parameters, deserialised into `T`; a bad parameter is a 400 problem.
pub struct QueryParams<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequestParts<S> for QueryParams<T> {
    type Rejection = Problem;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, Self::Rejection> {
        Query::<T>::try_from_uri(&parts.uri)
            .map(|Query(t)| QueryParams(t))
            .map_err(|e| Problem::new(Kind::BadRequest, e.body_text()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_media_types() {
        assert!(is_json_media_type("application/json"));
        assert!(is_json_media_type("Application/JSON; charset=utf-8"));
        assert!(is_json_media_type("application/merge-patch+json"));
        assert!(!is_json_media_type("text/plain"));
        assert!(!is_json_media_type("application/x-www-form-urlencoded"));
    }

    #[test]
    fn duplicate_keys_are_refused_by_pointer_and_values_parse_as_serde_json_does() {
        let text = br#"{"a": [1, {"b": 2, "c/d": {"e": 1, "e": 2}}]}"#;
        let Err(StrictError::DuplicateKey(e)) = parse_strict(text) else {
            panic!("a duplicate key must be refused");
        };
        assert!(e.to_string().contains("/a/1/c~1d/e"), "{e}");
        assert!(matches!(
            parse_strict(br#"{"a": 1,}"#),
            Err(StrictError::Syntax(_))
        ));
        assert!(matches!(parse_strict(b"{} x"), Err(StrictError::Syntax(_))));
        let text = br#"{"x": [1, -2, 3.5, 1e300, "s\u00e9", null, true, {}], "y": {"x": 1}}"#;
        assert_eq!(
            parse_strict(text).unwrap(),
            serde_json::from_slice::<Value>(text).unwrap()
        );
    }

    #[test]
    fn position_is_stripped_once() {
        assert_eq!(
            strip_position("expected value at line 1 column 2"),
            "expected value"
        );
        assert_eq!(strip_position("EOF"), "EOF");
    }
}

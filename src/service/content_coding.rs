//! `Accept-Encoding` decided before the handler runs (RFC 9110 §12.5.3). The service answers
//! in gzip (tower-http's `CompressionLayer`, for bodies worth compressing) or without a content
//! coding. tower-http answers a request that admits neither by overwriting the status of the
//! handler's finished answer with `406`, its body and headers kept: a success body (or a `404`
//! problem) under a `406`, and a submission committed while the client is told it was refused.
//! This layer, outside the compression, decides first: a request that admits neither coding is
//! a `406 not-acceptable` problem before anything runs; otherwise the header is rewritten to the
//! coding chosen (`gzip`, or none at all for identity), so that the compression cannot reach
//! its own `406`.
//!
//! The reading: a coding's `q` is that of its own entry (`gzip` or `x-gzip`, `identity`, case
//! insensitive), else that of `*`; gzip is refused when neither names it, identity is admitted
//! unless `identity;q=0`, or `*;q=0` without an `identity` entry, excludes it. An entry whose
//! `q` is not a qvalue (RFC 9110 §12.4.2) is ignored, as tower-http ignores it. Of the two
//! admitted, the higher `q` wins, gzip on a tie.

use axum::extract::Request;
use axum::http::{HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::problem::{Kind, Problem};

/// The coding an answer may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coding {
    Gzip,
    Identity,
}

/// A qvalue (RFC 9110 §12.4.2: `0`, `0.` and up to three digits, `1`, `1.` and up to three
/// zeros) in thousandths; None when `text` is not one.
fn qvalue(text: &str) -> Option<u16> {
    let value = text
        .strip_prefix("q=")
        .or_else(|| text.strip_prefix("Q="))?;
    let (whole, fraction) = value.split_once('.').unwrap_or((value, ""));
    if fraction.len() > 3 || !fraction.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let thousandths = format!("{fraction:0<3}").parse::<u16>().ok()?;
    match whole {
        "0" => Some(thousandths),
        "1" if thousandths == 0 => Some(1000),
        _ => None,
    }
}

/// The coding `values` (the request's `Accept-Encoding` fields) admit for an answer; None when
/// they admit neither (module documentation).
pub fn chosen<'a>(values: impl IntoIterator<Item = &'a str>) -> Option<Coding> {
    let (mut gzip, mut identity, mut any) = (None, None, None);
    let mut present = false;
    for entry in values.into_iter().flat_map(|v| v.split(',')) {
        let mut parts = entry.splitn(2, ';');
        let name = parts.next().unwrap_or("").trim();
        if name.is_empty() {
            continue;
        }
        present = true;
        let q = match parts.next() {
            Some(q) => match qvalue(q.trim()) {
                Some(q) => q,
                None => continue,
            },
            None => 1000,
        };
        let slot = if name.eq_ignore_ascii_case("gzip") || name.eq_ignore_ascii_case("x-gzip") {
            &mut gzip
        } else if name.eq_ignore_ascii_case("identity") {
            &mut identity
        } else if name == "*" {
            &mut any
        } else {
            continue;
        };
        slot.get_or_insert(q);
    }
    if !present {
        return Some(Coding::Identity);
    }
    let gzip = gzip.or(any).unwrap_or(0);
    let identity = identity.or(any).unwrap_or(1000);
    match (gzip, identity) {
        (0, 0) => None,
        (g, i) if g >= i => Some(Coding::Gzip),
        _ => Some(Coding::Identity),
    }
}

/// The layer (outside tower-http's compression): see the module documentation.
pub async fn decide(mut request: Request, next: Next) -> Response {
    let values: Vec<String> = request
        .headers()
        .get_all(header::ACCEPT_ENCODING)
        .iter()
        .filter_map(|v| v.to_str().ok().map(str::to_string))
        .collect();
    if values.is_empty() {
        return next.run(request).await;
    }
    let headers = request.headers_mut();
    match chosen(values.iter().map(String::as_str)) {
        Some(Coding::Gzip) => {
            headers.insert(header::ACCEPT_ENCODING, HeaderValue::from_static("gzip"));
        }
        Some(Coding::Identity) => {
            headers.remove(header::ACCEPT_ENCODING);
        }
        None => {
            return Problem::new(
                Kind::NotAcceptable,
                format!(
                    "answers are sent in gzip or without a content coding, which the request's \
                     Accept-Encoding ({:?}) does not admit",
                    values.join(", ").chars().take(200).collect::<String>()
                ),
            )
            .into_response();
        }
    }
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::{Coding, chosen};

    #[test]
    fn the_coding_admitted_follows_rfc_9110_and_neither_is_none() {
        for (header, expected) in [
            ("", Some(Coding::Identity)),
            ("gzip", Some(Coding::Gzip)),
            ("GZIP, deflate, br", Some(Coding::Gzip)),
            ("x-gzip", Some(Coding::Gzip)),
            ("br", Some(Coding::Identity)),
            ("gzip;q=0", Some(Coding::Identity)),
            ("gzip;q=0.5, identity", Some(Coding::Identity)),
            ("gzip, identity;q=0.5", Some(Coding::Gzip)),
            ("identity;q=0", None),
            ("identity;q=0, gzip", Some(Coding::Gzip)),
            ("gzip;q=0, identity;q=0", None),
            ("*;q=0", None),
            ("*;q=0, identity", Some(Coding::Identity)),
            ("*", Some(Coding::Gzip)),
            ("*;q=0.2, identity;q=0.5", Some(Coding::Identity)),
            // a q that is no qvalue is ignored, as the entry were absent
            ("identity;q=2", Some(Coding::Identity)),
            ("identity;q=0.0000", Some(Coding::Identity)),
            ("identity;q=0.000", None),
            ("identity;Q=0", None),
        ] {
            assert_eq!(chosen([header]), expected, "{header:?}");
        }
        assert_eq!(chosen(["identity;q=0", "gzip"]), Some(Coding::Gzip));
    }
}

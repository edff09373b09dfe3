//! Content negotiation on every route (RFC 9110 §12.5.1): a success whose media type the
//! request's `Accept` does not admit is answered `406 not-acceptable` instead, naming what the
//! operation serves. The routes that serve more than one type (`/results`: JSON or CSV) choose
//! by the same reading of `Accept` ([`choose`]), so that this layer never refuses what the
//! route chose; it refuses what no route could have chosen, so that a client that asked for
//! XML is not handed an SVG or a CSV as if it had asked for it.
//!
//! A media range admits a type when it is the type, `type/*` or `*/*`; the most specific
//! range that matches decides, and a `q` of 0 there refuses (`image/*;q=0, */*` refuses the
//! SVG and admits the rest). No `Accept`, or one that names no range at all, admits everything.
//! Of several types admitted, the one with the higher `q` is preferred, then the one decided
//! by the more specific range, then the one listed first (`application/json;q=0, */*` is a
//! CSV; `text/csv, application/json` too; `*/*` the default, JSON).

use axum::extract::{MatchedPath, Request, State};
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::operations::Operations;
use super::problem::{Kind, Problem};

/// How `accept` (the header's value) ranks `media` (a type's essence, lower case): the range
/// that decides for it (the most specific that matches, the first of equals) with its `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preference {
    /// The deciding range's `q` (1 when it states none); 0 refuses.
    pub q: f32,
    /// 3 for the type itself, 2 for `type/*`, 1 for `*/*`; 0 when no range is named at all.
    pub specificity: u8,
    /// The deciding range's position in the header.
    pub position: usize,
}

impl Preference {
    /// Whether the media type is admitted (a NaN `q` is not).
    pub fn admits(self) -> bool {
        self.q > 0.0
    }

    /// Whether this is preferred to `other`: a higher `q`, then a more specific range, then
    /// one listed earlier.
    pub fn is_preferred_to(self, other: Self) -> bool {
        (self.q, self.specificity) > (other.q, other.specificity)
            || (self.q == other.q
                && self.specificity == other.specificity
                && self.position < other.position)
    }
}

/// `accept`'s ranking of `media` ([`Preference`]); None when ranges are named and none matches.
/// No `Accept`, or one that names no range at all, admits everything (`q` 1).
pub fn preference(accept: &str, media: &str) -> Option<Preference> {
    let (kind, _) = media.split_once('/').unwrap_or((media, ""));
    let mut decided: Option<Preference> = None;
    let mut any_range = false;
    for (position, range) in accept.split(',').enumerate() {
        let mut parts = range.split(';');
        let name = parts.next().unwrap_or("").trim().to_ascii_lowercase();
        if name.is_empty() {
            continue;
        }
        any_range = true;
        let q = parts
            .filter_map(|p| p.trim().strip_prefix("q="))
            .find_map(|q| q.trim().parse::<f32>().ok())
            .unwrap_or(1.0);
        let specificity = if name == media {
            3
        } else if name.strip_suffix("/*") == Some(kind) {
            2
        } else if name == "*/*" {
            1
        } else {
            continue;
        };
        if decided.is_none_or(|d| specificity > d.specificity) {
            decided = Some(Preference {
                q,
                specificity,
                position,
            });
        }
    }
    if any_range {
        decided
    } else {
        Some(Preference {
            q: 1.0,
            specificity: 0,
            position: 0,
        })
    }
}

/// Whether `accept` (the header's value) admits `media` (a type's essence, lower case).
pub fn admits(accept: &str, media: &str) -> bool {
    preference(accept, media).is_some_and(Preference::admits)
}

/// Of `offered` (media types, lower case, the default first), the one `accept` prefers
/// ([`Preference::is_preferred_to`]; the earlier offered of equals); None when it admits none.
pub fn choose<'a>(accept: &str, offered: &[&'a str]) -> Option<&'a str> {
    let mut best: Option<(Preference, &'a str)> = None;
    for &media in offered {
        let Some(p) = preference(accept, media).filter(|p| p.admits()) else {
            continue;
        };
        if best.is_none_or(|(b, _)| p.is_preferred_to(b)) {
            best = Some((p, media));
        }
    }
    best.map(|(_, media)| media)
}

/// The `406` of a request whose `accept` admits none of `served`.
fn not_acceptable(served: &[String], accept: &str) -> Response {
    Problem::new(
        Kind::NotAcceptable,
        format!(
            "this operation answers {}, which the request's Accept ({:?}) does not admit",
            served.join(" or "),
            accept.chars().take(200).collect::<String>()
        ),
    )
    .into_response()
}

/// The layer (on the router, where the matched route is known): a request whose `Accept`
/// admits none of the types its operation answers (as the contract states them) is a `406`
/// before its handler runs, so that nothing is stored, queued or cancelled for a client that
/// is told it was refused; and a `2xx` answer with a body type the request's `Accept` does not
/// admit becomes a `406` too (a handler that answered what its contract does not state).
pub async fn enforce(
    State(operations): State<Operations>,
    request: Request,
    next: Next,
) -> Response {
    let accept = request
        .headers()
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .map(str::to_string);
    let Some(accept) = accept else {
        return next.run(request).await;
    };
    let operation = request
        .extensions()
        .get::<MatchedPath>()
        .and_then(|path| operations.of(request.method(), path.as_str()));
    if let Some(operation) = operation
        && !operation.serves.is_empty()
        && !operation.serves.iter().any(|media| admits(&accept, media))
    {
        return not_acceptable(&operation.serves, &accept);
    }
    let response = next.run(request).await;
    if !response.status().is_success() {
        return response;
    }
    let Some(media) = response
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .map(|t| {
            t.split(';')
                .next()
                .unwrap_or("")
                .trim()
                .to_ascii_lowercase()
        })
    else {
        return response;
    };
    if admits(&accept, &media) {
        return response;
    }
    not_acceptable(&[media], &accept)
}

#[cfg(test)]
mod tests {
    use super::{admits, choose};

    #[test]
    fn the_most_specific_range_decides_and_q_zero_refuses() {
        for (accept, media, expected) in [
            ("*/*", "image/svg+xml", true),
            ("application/json", "application/json", true),
            ("application/json", "text/csv", false),
            ("application/xml, text/html", "image/svg+xml", false),
            ("*/*;q=0", "application/json", false),
            ("image/*;q=0, */*", "image/svg+xml", false),
            ("image/*;q=0, */*", "text/csv", true),
            ("text/*", "text/csv", true),
            ("Text/CSV;q=0.5", "text/csv", true),
            (
                "application/json, image/svg+xml;q=0",
                "image/svg+xml",
                false,
            ),
            ("", "text/csv", true),
            (" , ", "text/csv", true),
        ] {
            assert_eq!(admits(accept, media), expected, "{accept:?} for {media}");
        }
    }

    #[test]
    fn the_preferred_of_the_offered_types_by_q_then_specificity_then_order() {
        let offered = ["application/json", "text/csv"];
        for (accept, expected) in [
            ("", Some("application/json")),
            ("*/*", Some("application/json")),
            ("text/csv", Some("text/csv")),
            ("text/csv, application/json", Some("text/csv")),
            ("application/json, text/csv", Some("application/json")),
            ("text/*, */*", Some("text/csv")),
            ("text/*, application/*;q=0.1", Some("text/csv")),
            ("application/json;q=0, */*", Some("text/csv")),
            ("text/csv;q=0, text/*", None),
            ("application/json;q=0.5, text/csv;q=0.8", Some("text/csv")),
            ("image/svg+xml", None),
            ("*/*;q=0", None),
        ] {
            assert_eq!(choose(accept, &offered), expected, "{accept:?}");
        }
    }
}

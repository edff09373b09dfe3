//! Content negotiation on every route (RFC 9110 §12.5.1): a success whose media type the
//! request's `Accept` does not admit is answered `406 not-acceptable` instead, naming what the
//! operation serves. The routes that serve more than one type (`/results`: JSON or CSV) choose
//! by `Accept` themselves; this layer only refuses what no route could have chosen, so that a
//! client that asked for XML is not handed an SVG or a CSV as if it had asked for it.
//!
//! A media range admits a type when it is the type, `type/*` or `*/*`; the most specific
//! range that matches decides, and a `q` of 0 there refuses (`image/*;q=0, */*` refuses the
//! SVG and admits the rest). No `Accept`, or one that names no range at all, admits everything.

use axum::extract::Request;
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::problem::{Kind, Problem};

/// Whether `accept` (the header's value) admits `media` (a type's essence, lower case).
pub fn admits(accept: &str, media: &str) -> bool {
    let (kind, _) = media.split_once('/').unwrap_or((media, ""));
    // (specificity, q) of the most specific range that matches
    let mut decided: Option<(u8, f32)> = None;
    let mut any_range = false;
    for range in accept.split(',') {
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
        if decided.is_none_or(|(s, _)| specificity > s) {
            decided = Some((specificity, q));
        }
    }
    !any_range || decided.is_some_and(|(_, q)| q > 0.0)
}

/// The layer: a `2xx` answer with a body type the request's `Accept` does not admit becomes a
/// `406`.
pub async fn enforce(request: Request, next: Next) -> Response {
    let accept = request
        .headers()
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .map(str::to_string);
    let response = next.run(request).await;
    let Some(accept) = accept else {
        return response;
    };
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
    Problem::new(
        Kind::NotAcceptable,
        format!(
            "this operation answers {media}, which the request's Accept ({:?}) does not admit",
            accept.chars().take(200).collect::<String>()
        ),
    )
    .into_response()
}

#[cfg(test)]
mod tests {
    use super::admits;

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
}

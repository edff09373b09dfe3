//! The HTTP handlers: each translates a request into a core call or a database row and back.

pub mod analyses;
pub mod blades;
mod definitions;
pub mod health;
pub mod idempotency;
pub mod openapi;
pub mod rotors;
pub mod studies;

use serde::Deserialize;
use serde_json::{Value, json};

use super::problem::{Kind, Problem};

/// `?limit=&before=` of the list endpoints: newest first, keyset pagination by id.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PageParams {
    pub limit: Option<i64>,
    pub before: Option<String>,
}

pub const DEFAULT_PAGE: i64 = 20;
pub const MAX_PAGE: i64 = 100;

/// The most bytes of items one page of a list carries (at least one item): a page ends at
/// `limit` items or at this size, whichever comes first, and `next` continues after it.
pub const MAX_PAGE_BYTES: usize = 256 * 1024;

impl PageParams {
    pub fn limit(&self) -> Result<i64, Problem> {
        match self.limit {
            None => Ok(DEFAULT_PAGE),
            Some(n) if (1..=MAX_PAGE).contains(&n) => Ok(n),
            Some(n) => Err(Problem::new(
                Kind::BadRequest,
                format!("limit must lie in [1, {MAX_PAGE}] (got {n})"),
            )),
        }
    }

    /// The cursor: the id of the previous page's last item, as its `next` link gives it
    /// (hyphenated lower case, the form ids are stored in). Anything else is a 400: compared
    /// as text, it would silently answer some other page (the first, for most strings).
    pub fn before(&self) -> Result<Option<String>, Problem> {
        self.before
            .as_deref()
            .map(|b| {
                uuid::Uuid::parse_str(b)
                    .map(|u| u.hyphenated().to_string())
                    .map_err(|_| {
                        Problem::new(
                            Kind::BadRequest,
                            format!(
                                "before must be the id of the previous page's last item, as \
                                 its next link gives it (got {:?})",
                                b.chars().take(64).collect::<String>()
                            ),
                        )
                    })
            })
            .transpose()
    }

    /// The link to the page after one whose last id is `last`, when the page was full.
    pub fn next(&self, base: &str, limit: i64, count: usize, last: Option<&str>) -> Option<String> {
        match last {
            Some(last) if i64::try_from(count).is_ok_and(|c| c == limit) => {
                Some(format!("{base}?limit={limit}&before={last}"))
            }
            _ => None,
        }
    }
}

impl PageParams {
    /// `{"items": ..., "next": ...}` of `items` (each with its id), newest first: at most
    /// `limit` items and [`MAX_PAGE_BYTES`] bytes of them; `next` when the page is full by count
    /// or by size.
    pub fn page<'a>(
        &self,
        base: &str,
        limit: i64,
        items: impl Iterator<Item = (&'a str, Value)>,
    ) -> Value {
        let mut kept = Vec::new();
        let mut bytes = 0usize;
        let mut last = None;
        let mut full = false;
        for (id, item) in items.take(usize::try_from(limit).unwrap_or(usize::MAX)) {
            let size = serde_json::to_vec(&item).map_or(0, |v| v.len());
            if !kept.is_empty() && bytes + size > MAX_PAGE_BYTES {
                full = true;
                break;
            }
            bytes += size;
            kept.push(item);
            last = Some(id);
        }
        full |= i64::try_from(kept.len()).is_ok_and(|n| n == limit);
        let next = match last {
            Some(last) if full => Some(format!("{base}?limit={limit}&before={last}")),
            _ => None,
        };
        json!({ "items": kept, "next": next })
    }
}

/// Ids are UUIDs; anything else names no resource.
pub fn parse_id(what: &str, id: &str) -> Result<String, Problem> {
    uuid::Uuid::parse_str(id)
        .map(|u| u.hyphenated().to_string())
        .map_err(|_| Problem::not_found(what, id))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_page_ends_at_its_count_or_its_size_and_then_has_a_next() {
        let page = PageParams {
            limit: None,
            before: None,
        };
        let ids: Vec<String> = (0..10).map(|i| format!("id{i}")).collect();
        // 10 items of 100 KiB: a page carries 2 of them (256 KiB), and continues after the 2nd
        let big = || json!({ "padding": "x".repeat(100 * 1024) });
        let out = page.page("/v1/x", 20, ids.iter().map(|id| (id.as_str(), big())));
        assert_eq!(out["items"].as_array().unwrap().len(), 2);
        assert_eq!(out["next"], "/v1/x?limit=20&before=id1");
        // one item above the size is still served, alone
        let huge = json!({ "padding": "x".repeat(MAX_PAGE_BYTES + 1) });
        let out = page.page("/v1/x", 20, std::iter::once(("a", huge)));
        assert_eq!(out["items"].as_array().unwrap().len(), 1);
        assert!(out["next"].is_null());
        // small items: the count decides
        let out = page.page("/v1/x", 3, ids.iter().map(|id| (id.as_str(), json!({}))));
        assert_eq!(out["items"].as_array().unwrap().len(), 3);
        assert_eq!(out["next"], "/v1/x?limit=3&before=id2");
    }
}

//! What each operation of the OpenAPI contract takes and answers, read once from the contract
//! so that the layers that enforce it (crate::service::query_params, crate::service::negotiate)
//! and the document cannot disagree.

use std::collections::HashMap;
use std::sync::Arc;

use axum::http::Method;
use serde_json::Value;

/// One operation as the contract states it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Operation {
    /// The names of its `in: query` parameters.
    pub query: Vec<String>,
    /// The media types of its `2xx` bodies (lower case); empty when no success has a body.
    pub serves: Vec<String>,
}

/// Every operation of the contract: method → path template → [`Operation`] (looked up by
/// the request's method and matched path without building a key).
#[derive(Debug, Clone, Default)]
pub struct Operations(Arc<HashMap<Method, HashMap<String, Operation>>>);

impl Operations {
    /// The operations of `contract` (the OpenAPI document as JSON).
    pub fn from_contract(contract: &Value) -> Self {
        let mut operations: HashMap<Method, HashMap<String, Operation>> = HashMap::new();
        let paths = contract.get("paths").and_then(Value::as_object);
        for (path, item) in paths.into_iter().flatten() {
            let Some(item) = item.as_object() else {
                continue;
            };
            for (method, operation) in item {
                let Ok(method) = Method::from_bytes(method.to_ascii_uppercase().as_bytes()) else {
                    continue;
                };
                let query = operation
                    .get("parameters")
                    .and_then(Value::as_array)
                    .into_iter()
                    .flatten()
                    .filter(|p| p.get("in").and_then(Value::as_str) == Some("query"))
                    .filter_map(|p| p.get("name").and_then(Value::as_str))
                    .map(str::to_string)
                    .collect();
                let mut serves: Vec<String> = operation
                    .get("responses")
                    .and_then(Value::as_object)
                    .into_iter()
                    .flatten()
                    .filter(|(status, _)| status.starts_with('2'))
                    .filter_map(|(_, r)| r.get("content").and_then(Value::as_object))
                    .flat_map(|content| content.keys())
                    .map(|media| media.to_ascii_lowercase())
                    .collect();
                serves.dedup();
                operations
                    .entry(method)
                    .or_default()
                    .insert(path.clone(), Operation { query, serves });
            }
        }
        Self(Arc::new(operations))
    }

    /// `method` on `path` (a route's template); None for an operation the contract does not
    /// have (the router answers those itself: 404, 405). HEAD is GET's, as axum serves it.
    pub fn of(&self, method: &Method, path: &str) -> Option<&Operation> {
        let method = if method == Method::HEAD {
            &Method::GET
        } else {
            method
        };
        self.0.get(method)?.get(path)
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    #[test]
    fn query_parameters_and_success_media_types_are_read_per_operation() {
        let operations = Operations::from_contract(&json!({
            "paths": {
                "/v1/analyses/{id}/results": {
                    "get": {
                        "parameters": [{ "name": "id", "in": "path" }],
                        "responses": {
                            "200": { "content": {
                                "application/json": {}, "text/csv": {}
                            }},
                            "404": { "content": { "application/problem+json": {} } },
                        }
                    },
                    "delete": { "responses": { "204": {} } },
                }
            }
        }));
        let results = operations
            .of(&Method::HEAD, "/v1/analyses/{id}/results")
            .unwrap();
        assert!(results.query.is_empty());
        assert_eq!(results.serves, ["application/json", "text/csv"]);
        let deleted = operations
            .of(&Method::DELETE, "/v1/analyses/{id}/results")
            .unwrap();
        assert!(deleted.serves.is_empty());
        assert!(
            operations
                .of(&Method::POST, "/v1/analyses/{id}/results")
                .is_none()
        );
    }
}

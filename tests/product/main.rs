//! The product's integration tests outside the HTTP service suite (tests/api): the admission
//! estimate against measured runs, the committed OpenAPI contract, random documents, the Python
//! clients, the pictures and the load test of the binary. One binary instead of one per file,
//! because each test binary links the whole dependency graph.

#[path = "../common/mod.rs"]
mod common;
#[path = "../api/spawn.rs"]
mod spawn;

mod calibration;
mod cost_estimate;
mod load;
mod openapi_drift;
mod proptest_documents;
mod python_clients;

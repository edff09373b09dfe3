//! Integration tests of the service: the real server over real HTTP, each test with its own
//! temporary database; `process`, `bounded` and the hardening tests run the compiled binary
//! through `spawn` (`ROTORFLUTTER_TEST_BIN` runs them against another build).

mod auth;
mod bounded;
mod calibration;
mod cancel;
mod counted;
mod csv;
mod definitions;
mod descriptors;
mod docs;
mod errors;
mod fake;
mod helpers;
mod idempotency;
mod instances;
mod layers;
mod leases;
mod lifecycle;
mod long_poll;
mod memory;
mod negotiation;
mod numbers;
mod onsets;
mod openapi;
mod parallel;
mod postgres;
mod process;
mod queue_db;
mod queue_full;
mod read_only;
mod spawn;
mod stalled_readers;
mod streamed;
mod studies;
mod timeouts;
mod validation;
// slow clients, disks, integrity and retention (README.md, the section of that name): on the
// binary
mod bounded_answers;
mod integrity;
mod retention;
mod slow_clients;
mod storage;

//! An engine that misbehaves on request, for the paths the real core should never take: a panic
//! inside a run, a numerical failure. `{"analysis": "fake", "points": N, "point_ms": M,
//! "panic_at": K, "fail_at": K, "fail_message_bytes": B, "pad": P}` (`pad`: P times a run of one- to four-byte UTF-8
//! characters in the JSON and the SVG, to make them large).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use rotorflutter::error::AnalysisError;
use rotorflutter::service::engine::{Accepted, Definition, Engine, Finished, Progress, TextBudget};
use rotorflutter::validation::{ValidationErrors, Validator};
use serde_json::Value;

pub struct FakeEngine;

fn field(document: &Value, name: &str) -> Option<u64> {
    document.get(name).and_then(Value::as_u64)
}

impl Engine for FakeEngine {
    fn resolve(
        &self,
        _document: &mut Value,
        _lookup: &dyn Fn(Definition, &str) -> Option<Value>,
    ) -> Result<(), ValidationErrors> {
        Ok(())
    }

    fn accept(&self, document: &Value) -> Result<Accepted, ValidationErrors> {
        let mut v = Validator::new();
        if document.get("analysis").and_then(Value::as_str) != Some("fake") {
            v.error("analysis", "must be \"fake\"");
        }
        let points = field(document, "points").unwrap_or(0);
        if points == 0 {
            v.error("points", "must be a positive integer");
        }
        v.finish()?;
        Ok(Accepted {
            kind: "fake".into(),
            point_count: points,
            estimate: None,
            memory: None,
        })
    }

    fn validate_definition(&self, _: Definition, _: &Value) -> Result<(), ValidationErrors> {
        Ok(())
    }

    fn run(
        &self,
        document: &Value,
        progress: Progress<'_>,
        cancel: &AtomicBool,
        _texts: TextBudget,
    ) -> Result<Finished, AnalysisError> {
        let points = field(document, "points").unwrap_or(1);
        let pause = Duration::from_millis(field(document, "point_ms").unwrap_or(0));
        for i in 0..points {
            if cancel.load(Ordering::SeqCst) {
                return Err(AnalysisError::Cancelled);
            }
            if field(document, "panic_at") == Some(i) {
                panic!("fake engine panics at point {i}");
            }
            if field(document, "fail_at") == Some(i) {
                // `fail_message_bytes`: a message as long as one quoting a large input
                let quoted = "q".repeat(
                    usize::try_from(field(document, "fail_message_bytes").unwrap_or(0)).unwrap(),
                );
                return Err(AnalysisError::numerical(format!(
                    "singular matrix at point {i}{quoted}"
                )));
            }
            std::thread::sleep(pause);
            progress(i + 1, points);
        }
        let pad = "aé€𝄞".repeat(usize::try_from(field(document, "pad").unwrap_or(0)).unwrap());
        let json = match pad.is_empty() {
            true => format!("{{\"points\":{points}}}"),
            false => format!("{{\"pad\":\"{pad}\",\"points\":{points}}}"),
        };
        Ok(Finished {
            json,
            csv: format!(
                "point\n{}\n",
                (0..points)
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join("\n")
            ),
            onsets: None,
            svg: format!(
                "<svg xmlns=\"http://www.w3.org/2000/svg\"><title>{points} points</title>{pad}</svg>"
            ),
        })
    }
}

/// A study of `members` fake analyses whose patches each carry a note of `note_bytes`, which
/// every member's view and every row of the study's table repeat.
pub fn padded_study(members: usize, note_bytes: usize) -> Value {
    let note = "n".repeat(note_bytes);
    let variants: Vec<_> = (1..=members)
        .map(|k| serde_json::json!({ "points": k, "note": note }))
        .collect();
    serde_json::json!({ "base": { "analysis": "fake", "points": 1 }, "variants": variants })
}

//! The buffer the result's CSV and SVG texts are written into ([`TextBuffer`]), and the budget
//! a service run sets around their writers ([`within`]).
//!
//! The writers (the outputs' `to_csv`, [`crate::plot::render_svg`]) return plain strings and
//! are called by the command line as well as by the service; the service needs them bounded by
//! the run's text budget (crate::service::engine::TextBudget) without a different signature
//! for every output kind. So the budget is set for the current thread by [`within`], and every
//! [`TextBuffer`] created inside it takes its capacity from that budget before it reserves it,
//! with `try_reserve`: a text that would exceed the budget, or whose memory the allocator
//! refuses, stops growing there, and [`within`] answers with the refusal instead of the text.
//! Outside [`within`] a buffer is an ordinary `String` (the command line's behaviour).

use std::cell::RefCell;
use std::collections::TryReserveError;
use std::fmt;

/// What a budget left after its writer, or why a text could not be written within it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refused {
    /// Capacity the refused text held when it stopped [bytes]: never more than the budget.
    pub held_bytes: usize,
    /// The capacity it asked for beyond that [bytes].
    pub asked_bytes: usize,
    /// The budget given to [`within`] [bytes].
    pub budget_bytes: usize,
    /// Why: beyond the budget, or the allocator's refusal.
    pub reason: String,
}

impl fmt::Display for Refused {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "refused {} more bytes at {} bytes held, of a budget of {} bytes ({})",
            self.asked_bytes, self.held_bytes, self.budget_bytes, self.reason
        )
    }
}

/// The current thread's budget, while a [`within`] runs.
struct Budget {
    budget_bytes: usize,
    left_bytes: usize,
    refused: Option<Refused>,
}

thread_local! {
    static BUDGET: RefCell<Option<Budget>> = const { RefCell::new(None) };
}

/// Runs `write` with every [`TextBuffer`] it creates taking its capacity from `budget_bytes`
/// (shared by them all). Returns what `write` returned and the capacity taken [bytes], or the
/// first refusal, in which case the returned text is incomplete and must be dropped.
pub fn within<R>(budget_bytes: usize, write: impl FnOnce() -> R) -> (R, Result<usize, Refused>) {
    let outer = BUDGET.with(|b| {
        b.replace(Some(Budget {
            budget_bytes,
            left_bytes: budget_bytes,
            refused: None,
        }))
    });
    let written = write();
    let outcome = match BUDGET.with(|b| b.replace(outer)) {
        Some(Budget {
            refused: Some(refused),
            ..
        }) => Err(refused),
        Some(budget) => Ok(budget.budget_bytes - budget.left_bytes),
        // set above on this thread; a nested `within` puts back the budget it found
        None => Ok(0),
    };
    (written, outcome)
}

/// A text that grows only by capacity its thread's budget grants ([`within`]); once refused
/// it takes no more text (and no more memory).
#[derive(Debug, Default)]
pub struct TextBuffer {
    text: String,
    refused: bool,
}

impl TextBuffer {
    /// An empty buffer that reserves `capacity` bytes now (within the budget, if there is one;
    /// less if the budget has less left).
    pub fn with_capacity(capacity: usize) -> Self {
        let mut buffer = Self::default();
        let granted = BUDGET.with(|b| match b.borrow().as_ref() {
            Some(budget) => capacity.min(budget.left_bytes),
            None => capacity,
        });
        buffer.grow_to(granted);
        buffer
    }

    pub fn push(&mut self, c: char) {
        let mut utf8 = [0; 4];
        self.push_str(c.encode_utf8(&mut utf8));
    }

    pub fn push_str(&mut self, s: &str) {
        if self.refused {
            return;
        }
        let needed = self.text.len().saturating_add(s.len());
        if needed > self.text.capacity() {
            // amortised doubling, as String's own, but no further than the budget allows
            let doubled = self.text.capacity().saturating_mul(2).max(64);
            let ceiling = BUDGET.with(|b| match b.borrow().as_ref() {
                Some(budget) => self.text.capacity().saturating_add(budget.left_bytes),
                None => usize::MAX,
            });
            if !self.grow_to(doubled.min(ceiling).max(needed)) {
                return;
            }
        }
        self.text.push_str(s);
    }

    /// Grows the capacity to `capacity` bytes when the budget (if any) grants the difference
    /// and the allocator gives it; otherwise records the refusal and answers false.
    fn grow_to(&mut self, capacity: usize) -> bool {
        let asked = capacity.saturating_sub(self.text.capacity());
        if asked == 0 {
            return true;
        }
        let held = self.text.capacity();
        let refusal = BUDGET.with(|b| {
            let mut b = b.borrow_mut();
            let Some(budget) = b.as_mut() else {
                // no budget: an ordinary String, whose growth aborts when memory is refused
                self.text.reserve_exact(capacity - self.text.len());
                return None;
            };
            let reason = if asked > budget.left_bytes {
                Some("beyond the budget".to_string())
            } else {
                let granted_before = self.text.capacity();
                match reserve(&mut self.text, capacity) {
                    Ok(()) => {
                        // the allocator may round up: what is held is what is counted
                        let taken = self.text.capacity() - granted_before;
                        budget.left_bytes = budget.left_bytes.saturating_sub(taken);
                        None
                    }
                    Err(e) => Some(format!("the allocator refused it: {e}")),
                }
            };
            reason.map(|reason| {
                let refused = Refused {
                    held_bytes: held,
                    asked_bytes: asked,
                    budget_bytes: budget.budget_bytes,
                    reason,
                };
                budget.refused.get_or_insert(refused.clone());
                refused
            })
        });
        if refusal.is_some() {
            self.refused = true;
        }
        refusal.is_none()
    }

    pub fn len(&self) -> usize {
        self.text.len()
    }

    pub fn is_empty(&self) -> bool {
        self.text.is_empty()
    }

    /// The text, its capacity cut to its length; that stays counted against the budget it was
    /// taken from, the rest is given back.
    pub fn finish(mut self) -> String {
        let before = self.text.capacity();
        self.text.shrink_to_fit();
        give_back(before - self.text.capacity());
        std::mem::take(&mut self.text)
    }
}

fn reserve(text: &mut String, capacity: usize) -> Result<(), TryReserveError> {
    text.try_reserve_exact(capacity - text.len())
}

/// Capacity released by a buffer, back to the current budget (if any).
fn give_back(bytes: usize) {
    if bytes == 0 {
        return;
    }
    let _ = BUDGET.try_with(|b| {
        if let Some(budget) = b.borrow_mut().as_mut() {
            budget.left_bytes = budget
                .left_bytes
                .saturating_add(bytes)
                .min(budget.budget_bytes);
        }
    });
}

impl Drop for TextBuffer {
    /// A buffer dropped unfinished gives its capacity back to the budget it came from.
    fn drop(&mut self) {
        give_back(self.text.capacity());
    }
}

impl fmt::Write for TextBuffer {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.push_str(s);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::fmt::Write;

    use super::*;

    #[test]
    fn outside_a_budget_it_is_a_string() {
        let mut t = TextBuffer::with_capacity(4);
        t.push_str("abcdef");
        let _ = write!(t, "{}", 7);
        assert_eq!(t.finish(), "abcdef7");
    }

    #[test]
    fn within_a_budget_the_capacity_never_exceeds_it() {
        let (text, taken) = within(1000, || {
            let mut t = TextBuffer::with_capacity(10);
            for _ in 0..100 {
                t.push_str("0123456789");
            }
            t.finish()
        });
        assert_eq!(text.len(), 1000);
        assert!(
            text.capacity() <= 1000 && taken == Ok(text.capacity()),
            "{taken:?}"
        );
        let (text, refused) = within(1000, || {
            let mut t = TextBuffer::with_capacity(10);
            for _ in 0..101 {
                t.push_str("0123456789");
            }
            t.finish()
        });
        let refused = refused.unwrap_err();
        assert!(text.capacity() <= 1000, "{}", text.capacity());
        assert!(
            refused.held_bytes <= 1000 && refused.budget_bytes == 1000,
            "{refused}"
        );
        assert!(
            refused.to_string().contains("beyond the budget"),
            "{refused}"
        );
    }

    #[test]
    fn buffers_share_the_budget_and_a_dropped_one_gives_its_part_back() {
        let (_, taken) = within(100, || {
            drop(TextBuffer::with_capacity(80));
            let a = TextBuffer::with_capacity(60);
            let b = TextBuffer::with_capacity(60);
            (a.finish(), b.finish())
        });
        // each, finished empty, gave its capacity back
        assert_eq!(taken, Ok(0));
        let (_, outcome) = within(100, || {
            let mut a = TextBuffer::with_capacity(60);
            let mut b = TextBuffer::with_capacity(30);
            a.push_str(&"x".repeat(60));
            b.push_str(&"y".repeat(41));
            (a.finish(), b.finish())
        });
        assert!(outcome.is_err());
        // and the budget is gone once `within` returns
        let mut t = TextBuffer::with_capacity(0);
        t.push_str(&"z".repeat(500));
        assert_eq!(t.len(), 500);
    }
}

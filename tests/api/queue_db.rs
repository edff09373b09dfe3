//! The queue table itself: claim order (shortest estimate first, aged by waiting time), the
//! reserved worker's threshold, leases (a live lease is never taken, an expired one is), the
//! attempt limit that stops an analysis which takes its process down from crashing it forever,
//! and writes guarded by the lease owner.

use rotorflutter::service::db;
use rotorflutter::service::db::Pool as SqlitePool;
use rotorflutter::service::queue::{
    self, Lease, MAX_ATTEMPTS, NewAnalysis, Status, StoredResult, SubmitOutcome,
};

use crate::helpers::{connect, test_database};

fn new(id: &str, created_at: i64, estimated_ms: i64) -> NewAnalysis {
    NewAnalysis {
        id: id.to_string(),
        kind: "frequency_response".into(),
        document: "{}".into(),
        input_hash: format!("hash-{id}"),
        points_total: 10,
        created_at,
        estimated_ms,
    }
}

/// A lease of `instance` that lasts `ttl_ms` (negative: already expired when taken).
fn lease(instance: &str, ttl_ms: i64) -> Lease<'_> {
    Lease {
        instance,
        worker: instance,
        ttl_ms,
    }
}

async fn claim_id(pool: &SqlitePool, lease: Lease<'_>, max: Option<i64>) -> Option<String> {
    queue::claim(pool, lease, max).await.unwrap().map(|c| c.id)
}

async fn submit_all(pool: &SqlitePool, rows: &[(&str, i64, i64)]) {
    for &(id, at, estimate) in rows {
        let outcome = queue::submit(pool, new(id, at, estimate), None, 10)
            .await
            .unwrap();
        assert!(matches!(outcome, SubmitOutcome::Created(_)));
    }
}

#[tokio::test]
async fn claims_take_the_shortest_estimate_first_aged_by_waiting_time() {
    let dir = tempfile::tempdir().unwrap();
    let pool = connect(&test_database(dir.path().join("a").join("q.db"))).await;
    // keys created_at + estimated_ms: a 1 + 5000, b 2 + 0, c 3 + 100 000, d 4000 + 2000
    submit_all(
        &pool,
        &[
            ("a", 1, 5000),
            ("b", 2, 0),
            ("c", 3, 100_000),
            ("d", 4000, 2000),
        ],
    )
    .await;
    let live = lease("p1", 60_000);
    // the reserved worker takes only estimates up to its threshold
    assert_eq!(
        claim_id(&pool, live, Some(1000)).await.as_deref(),
        Some("b")
    );
    assert_eq!(claim_id(&pool, live, Some(1000)).await, None);
    // a (key 5001) before d (key 6000) although d is smaller: a has waited its difference
    assert_eq!(claim_id(&pool, live, None).await.as_deref(), Some("a"));
    assert_eq!(claim_id(&pool, live, None).await.as_deref(), Some("d"));
    assert_eq!(claim_id(&pool, live, None).await.as_deref(), Some("c"));
    assert_eq!(claim_id(&pool, live, None).await, None);
}

#[tokio::test]
async fn a_live_lease_is_never_taken_and_an_expired_one_is() {
    let dir = tempfile::tempdir().unwrap();
    let pool = connect(&test_database(dir.path().join("q.db"))).await;
    submit_all(&pool, &[("a", 1, 0)]).await;
    assert_eq!(
        claim_id(&pool, lease("p1", 60_000), None).await.as_deref(),
        Some("a")
    );
    // p1 is alive (its lease runs): p2 finds nothing to do
    assert_eq!(claim_id(&pool, lease("p2", 60_000), None).await, None);
    // p1's heartbeat renews what it holds
    let held = queue::renew(&pool, "p1", 10, 60_000).await.unwrap();
    assert_eq!(held.len(), 1);
    assert_eq!(held[0].id, "a");
    assert!(
        queue::renew(&pool, "p2", 10, 60_000)
            .await
            .unwrap()
            .is_empty()
    );

    // p1 stops renewing: once its lease has expired p2 takes the row over
    queue::renew(&pool, "p1", 0, -1).await.unwrap();
    assert_eq!(
        claim_id(&pool, lease("p2", 60_000), None).await.as_deref(),
        Some("a")
    );
    // p1, late, cannot overwrite p2's run: neither a result nor a failure nor a requeue
    let result = StoredResult {
        kind: "frequency_response",
        json: "{}",
        csv: "x\n",
        onsets: None,
        svg: "<svg/>",
    };
    queue::succeed(&pool, "a", "p1", "hash-a", result.clone(), 20)
        .await
        .unwrap();
    queue::finish_unsuccessfully(&pool, "a", "p1", Status::Failed, Some("late"), 20, (0, 0))
        .await
        .unwrap();
    queue::requeue(&pool, "a", "p1").await.unwrap();
    let row = queue::get(&pool, "a").await.unwrap().unwrap();
    assert_eq!(row.status, Status::Running);
    assert_eq!(row.attempts, 2);
    assert!(
        queue::renew(&pool, "p1", 30, 60_000)
            .await
            .unwrap()
            .is_empty()
    );
    // p2, the owner, can
    queue::succeed(&pool, "a", "p2", "hash-a", result, 40)
        .await
        .unwrap();
    assert_eq!(
        queue::get(&pool, "a").await.unwrap().unwrap().status,
        Status::Succeeded
    );
}

#[tokio::test]
async fn owners_that_keep_dying_give_the_analysis_up_and_shutdowns_do_not_count() {
    let dir = tempfile::tempdir().unwrap();
    let pool = connect(&test_database(dir.path().join("q.db"))).await;
    submit_all(&pool, &[("a", 1, 0), ("b", 2, 0)]).await;
    // MAX_ATTEMPTS claims of "a", each by an owner that died (its lease expired at once)
    for attempt in 1..=MAX_ATTEMPTS {
        assert_eq!(
            claim_id(&pool, lease(&format!("dead{attempt}"), -1), None)
                .await
                .as_deref(),
            Some("a"),
            "attempt {attempt}"
        );
        if attempt == 1 {
            // a shutdown gives it back without counting the attempt
            queue::requeue(&pool, "a", "dead1").await.unwrap();
            assert_eq!(queue::get(&pool, "a").await.unwrap().unwrap().attempts, 0);
            assert_eq!(
                claim_id(&pool, lease("dead1", -1), None).await.as_deref(),
                Some("a")
            );
        }
    }
    assert_eq!(
        queue::get(&pool, "a").await.unwrap().unwrap().attempts,
        MAX_ATTEMPTS
    );
    // the next claim quarantines "a" and takes "b"
    assert_eq!(
        claim_id(&pool, lease("live", 60_000), None)
            .await
            .as_deref(),
        Some("b")
    );
    let a = queue::get(&pool, "a").await.unwrap().unwrap();
    assert_eq!(a.status, Status::Failed);
    assert!(a.error.unwrap().contains("quarantined"));
}

#[tokio::test]
async fn at_start_the_lock_holder_expires_orphaned_leases_and_shutdown_requeues_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let pool = connect(&test_database(dir.path().join("q.db"))).await;
    submit_all(&pool, &[("a", 1, 0), ("b", 2, 0)]).await;
    assert!(
        claim_id(&pool, lease("old", 3_600_000), None)
            .await
            .is_some()
    );
    assert!(
        claim_id(&pool, lease("new", 3_600_000), None)
            .await
            .is_some()
    );
    // "new" shuts down after its grace period: what it holds goes back, "old"'s stays
    assert_eq!(queue::requeue_all(&pool, "new").await.unwrap(), 1);
    assert_eq!(
        claim_id(&pool, lease("next", 3_600_000), None)
            .await
            .as_deref(),
        Some("b")
    );
    // "old" died; the next process to hold the file lock frees its row at once
    assert_eq!(queue::expire_orphaned_leases(&pool).await.unwrap(), 2);
    assert_eq!(
        claim_id(&pool, lease("next2", 60_000), None)
            .await
            .as_deref(),
        Some("a")
    );
}

#[test]
fn a_second_lock_on_the_same_database_is_refused_and_released_with_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d").join("q.db");
    let first = db::lock(&path).unwrap();
    let second = db::lock(&path).unwrap_err();
    assert!(matches!(second, db::DbError::Locked { .. }), "{second}");
    assert!(
        second
            .to_string()
            .contains("in use by another rotorflutter process")
    );
    drop(first);
    assert!(db::lock(&path).is_ok());
}

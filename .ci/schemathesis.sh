#!/usr/bin/env bash
# schemathesis against the live server and openapi/openapi.yaml: every documented operation is
# fuzzed (examples, coverage, fuzzing and stateful phases) with positive data (conforming
# requests, which must be accepted) and negative data (which must be refused) and every check,
# bounded in time. Conforming analysis documents are accepted and queued: the server runs one
# worker, a short queue (a full queue answers the documented 503 with Retry-After), a low
# admission bound on the estimated cost (a bigger document is a 422) and a short long-poll, so
# that the analyses it computes meanwhile stay small.
# Every check is on by default in schemathesis 4; `--checks all` is not given because it would
# override the per-operation settings of .ci/schemathesis.toml (which explains each one).
# Traffic goes to 127.0.0.1 only; the server runs on a free port with a temporary database.
set -euo pipefail
cd "$(dirname "$0")/.."

python3 -m pip install --quiet --disable-pip-version-check schemathesis
schemathesis --version

# The binary as `cargo test` builds it for the service tests: the same features as the test
# run before this in .ci/run (a plain `cargo build --bin` unifies features without the
# dev-dependencies and recompiles axum, sqlx and tower-http, 2.5 minutes on 2 cores).
cargo test --locked --no-run --test api
bin="${CARGO_TARGET_DIR:-target}/debug/rotorflutter"

work="$(mktemp -d)"
pid=""
cleanup() {
    if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null || true
        for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -rf "$work"
}
trap cleanup EXIT

port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
url="http://127.0.0.1:${port}"
env -u ROTORFLUTTER_AUTH_TOKEN -u ROTORFLUTTER_AUTH_TOKEN_FILE RUST_LOG=warn \
    "$bin" serve --bind "127.0.0.1:${port}" --database "${work}/schemathesis.db" \
    --workers 1 --queue-capacity 16 --max-estimated-s 2 --max-wait-s 2 --time-limit-s 60 \
    2>"${work}/server.log" &
pid=$!

for _ in $(seq 1 100); do
    if curl --silent --fail --max-time 1 "${url}/healthz" >/dev/null; then break; fi
    kill -0 "$pid" 2>/dev/null || { cat "${work}/server.log"; exit 1; }
    sleep 0.1
done
curl --silent --fail --max-time 1 "${url}/readyz" >/dev/null

status=0
timeout 600 schemathesis --config-file .ci/schemathesis.toml run openapi/openapi.yaml \
    --url "$url" \
    --mode all \
    --max-examples 30 \
    --workers 1 \
    --request-timeout 30 \
    --seed 6 \
    --no-color || status=$?

if grep -q panicked "${work}/server.log"; then
    echo "the server panicked:" >&2
    grep -B2 -A5 panicked "${work}/server.log" >&2
    status=1
fi
exit "$status"

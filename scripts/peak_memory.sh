#!/usr/bin/env bash
# The peak resident memory of single runs, against which the admission's peak-memory estimate
# (src/analysis/cost.rs, docs/OPERATIONS.md "Peak memory") is calibrated: for each document a
# fresh server with one worker runs it alone; the script prints the server's VmHWM before the
# submission and once the run has succeeded (from /proc/PID/status), and the stored sizes of
# the result's JSON, CSV, SVG and onsets. Everything runs on 127.0.0.1 and stops by itself.
#
#   scripts/peak_memory.sh DOC.json...       # BIN=target/release/rotorflutter by default
#   BIN=target/debug/rotorflutter scripts/peak_memory.sh examples/hingeless-rotor-flutter.json
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BIN:-target/release/rotorflutter}"
[[ -x "$bin" ]] || { echo "no $bin: cargo build --release --bin rotorflutter" >&2; exit 1; }
[[ $# -gt 0 ]] || { echo "usage: $0 DOC.json..." >&2; exit 2; }

for document in "$@"; do
    dir="$(mktemp -d -t rotorflutter-peak.XXXXXX)"
    port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
    # the allocator settings of the container (Dockerfile): freed large blocks are returned,
    # so that the resident size follows the live memory
    MALLOC_ARENA_MAX=2 MALLOC_MMAP_THRESHOLD_=131072 "$bin" serve \
        --bind "127.0.0.1:$port" --database "$dir/rotorflutter.db" --workers 1 \
        --max-memory-mib 65536 --max-estimated-s 100000 >"$dir/server.log" 2>&1 &
    server=$!
    python3 - "$port" "$server" "$document" <<'PY' || true
import json, sys, time, urllib.request

port, pid, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
base = f"http://127.0.0.1:{port}"

def call(method, route, body=None, timeout=600):
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(base + route, data=data, method=method,
                                     headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()

def hwm_kib():
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    raise RuntimeError("VmHWM")

deadline = time.time() + 30
while True:
    try:
        call("GET", "/healthz", timeout=2)
        break
    except Exception:
        if time.time() > deadline:
            sys.exit("the server did not start")
        time.sleep(0.2)

idle = hwm_kib()
code, body = call("POST", "/v1/analyses", json.load(open(path)))
if code != 202:
    sys.exit(f"{path}: {code} {body[:400]!r}")
analysis = json.loads(body)["id"]
started = time.time()
while True:
    _, body = call("GET", f"/v1/analyses/{analysis}?wait=60")
    status = json.loads(body)["status"]
    if status in ("succeeded", "failed", "cancelled"):
        break
elapsed = time.time() - started
peak = hwm_kib()
sizes = {}
for form, route in [("json", "results"), ("csv", "results.csv"), ("svg", "plot.svg"),
                    ("onsets", "onsets")]:
    code, body = call("GET", f"/v1/analyses/{analysis}/{route}")
    sizes[form] = len(body) if code == 200 else 0
print(f"{path}: {status} in {elapsed:.1f} s; VmHWM idle {idle} KiB, after the run {peak} KiB "
      f"(+{(peak - idle) / 1024:.1f} MiB); stored JSON {sizes['json']}, CSV {sizes['csv']}, "
      f"SVG {sizes['svg']}, onsets {sizes['onsets']} bytes "
      f"({sum(sizes.values()) / 2**20:.1f} MiB)")
PY
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
    rm -rf "$dir"
done

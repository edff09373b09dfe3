#!/usr/bin/env bash
# Thirty clients that request the largest stored result and never read it, against the release
# binary under an address-space limit of the stated memory bound plus a margin
# (docs/OPERATIONS.md, "Thirty stalled readers on the release binary"): prints the server's
# resident memory (VmRSS, VmHWM from /proc/PID/status) before and while they stall, against the
# readers' bound and the process's, and what the other clients got meanwhile: health checks,
# and submissions each polled until it finished. Everything runs on 127.0.0.1 and stops by
# itself; it exits non-zero when a bound is exceeded or another client was not answered.
#
#   scripts/stalled_readers.sh     # BIN=target/release/rotorflutter, 30 readers, 512 MiB runs
#   BIN=... READERS=30 CLIENTS=4 MAX_MEMORY_MIB=512 AS_MIB=... scripts/stalled_readers.sh
#
# Build the binary first: cargo build --release --bin rotorflutter
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BIN:-target/release/rotorflutter}"
readers="${READERS:-30}"
# normal clients, each submitting and polling its analysis until it finished, meanwhile
clients="${CLIENTS:-4}"
# the stated bound (docs/OPERATIONS.md, "Peak memory"): the idle server (18 MiB), the runs'
# shares (--max-memory-mib), the chunks' budget (64 MiB), one whole form SQLite reads to answer
# a chunk's query (at most --max-result-mib, 64 MiB), and 32 MiB for the socket buffers and the
# allocator; the address space gets 256 MiB more for code, thread stacks and arenas' reserve
max_memory_mib="${MAX_MEMORY_MIB:-512}"
bound_mib=$((18 + max_memory_mib + 64 + 64 + 32))
as_mib="${AS_MIB:-$((bound_mib + 256))}"
[[ -x "$bin" ]] || { echo "no $bin: cargo build --release --bin rotorflutter" >&2; exit 1; }

dir="$(mktemp -d -t rotorflutter-stalled.XXXXXX)"
port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
server=""
cleanup() {
    if [[ -n "$server" ]]; then
        kill "$server" 2>/dev/null || true
        wait "$server" 2>/dev/null || true
    fi
    rm -rf "$dir"
}
trap cleanup EXIT

# two malloc arenas: glibc reserves 64 MiB of address space for each arena of each thread,
# which the address-space limit would count although no page of it is used; a fixed mmap
# threshold: blocks above 128 KiB are returned when freed, so that the resident size follows
# the live memory instead of the allocator's retention (docs/OPERATIONS.md)
MALLOC_ARENA_MAX=2 MALLOC_MMAP_THRESHOLD_=131072 prlimit --as=$((as_mib << 20)) -- "$bin" serve \
    --bind "127.0.0.1:$port" --database "$dir/rotorflutter.db" --workers 1 \
    --max-memory-mib "$max_memory_mib" --write-timeout-s 120 >"$dir/server.log" 2>&1 &
server=$!

python3 - "$port" "$server" "$readers" "$as_mib" "$bound_mib" "$clients" <<'PY'
import json, socket, sys, threading, time, urllib.request

port, pid, readers, as_mib, bound_mib, client_count = (int(a) for a in sys.argv[1:7])
base = f"http://127.0.0.1:{port}"

def call(method, path, body=None, timeout=120):
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(base + path, data=data, method=method,
                                     headers={"content-type": "application/json"})
    with urllib.request.urlopen(request, timeout=timeout) as response:
        return response.status, response.headers, response.read()

def status_kib(field):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(field)

deadline = time.time() + 30
while True:
    try:
        call("GET", "/healthz", timeout=2)
        break
    except Exception:
        if time.time() > deadline:
            sys.exit("the server did not start")
        time.sleep(0.2)

# The largest result the default bounds admit quickly: 10 000 frequencies (the contract's
# most) of the rotor strip under eight models, estimated just under the 64 MiB limit.
document = {
    "analysis": "frequency_response",
    "section": {"semichord_m": 0.05, "elastic_axis_a_h": 0.0},
    "rotor_strip": {"blade_count": 4, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 62.83,
                    "radial_station_m": 1.0},
    "trim": {"thrust_coefficient": 0.008263},
    "motion": "pitch",
    "aero_models": ["wagner_inflow_periodic"] * 8,
    "frequencies": {"axis": "per_rev", "from": 0.5, "to": 10.0, "count": 10000},
}
_, _, body = call("POST", "/v1/analyses", document)
analysis = json.loads(body)["id"]
while True:
    _, _, body = call("GET", f"/v1/analyses/{analysis}?wait=60")
    status = json.loads(body)["status"]
    if status in ("succeeded", "failed", "cancelled"):
        break
if status != "succeeded":
    sys.exit(f"the large analysis {status}: {body[:500]!r}")
request = urllib.request.Request(base + f"/v1/analyses/{analysis}/results", method="GET")
with urllib.request.urlopen(request, timeout=60) as response:
    length = int(response.headers["content-length"])
chunk = min(max(64 * 1024, -(-length // 16)), 4 << 20)
print(f"stored result: JSON {length} bytes; one chunk {chunk} bytes")
rss_before, hwm_before = status_kib("VmRSS"), status_kib("VmHWM")
print(f"before the readers: VmRSS {rss_before} KiB, VmHWM {hwm_before} KiB (the run's peak)")

sockets = []
for _ in range(readers):
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.connect(("127.0.0.1", port))
    s.sendall(f"GET /v1/analyses/{analysis}/results HTTP/1.1\r\nHost: x\r\n\r\n".encode())
    sockets.append(s)
time.sleep(3)

rss_max = 0
health_s, submit_s, finished_s, failures = [], [], [], []
started = time.time()

def client(n):
    # a normal client: submits, then polls its analysis until it has finished
    k = 0
    while time.time() - started < 15:
        quick = {"analysis": "frequency_response",
                 "section": {"semichord_m": 0.5, "elastic_axis_a_h": -0.5},
                 "airspeed_m_s": 50.0 + n + k * 1e-3, "motion": "pitch",
                 "aero_models": ["wagner"],
                 "frequencies": {"axis": "reduced_frequency", "from": 0.01, "to": 1.0,
                                 "count": 20}}
        k += 1
        try:
            t = time.time()
            code, _, body = call("POST", "/v1/analyses", quick, timeout=10)
            submit_s.append(time.time() - t)
            analysis = json.loads(body)["id"]
            while True:
                _, _, body = call("GET", f"/v1/analyses/{analysis}?wait=5", timeout=20)
                status = json.loads(body)["status"]
                if status in ("succeeded", "failed", "cancelled"):
                    break
            if status != "succeeded":
                failures.append(f"analysis {analysis} {status}")
            finished_s.append(time.time() - t)
        except Exception as e:
            failures.append(repr(e))

clients = [threading.Thread(target=client, args=(n,)) for n in range(client_count)]
for c in clients:
    c.start()
parts_at_max = ""
while time.time() - started < 15:
    rss = status_kib("VmRSS")
    if rss > rss_max:
        rss_max = rss
        # anonymous (the heap) against file-backed and shared (mapped files) resident pages
        parts_at_max = ", ".join(f"{f} {status_kib(f)} KiB" for f in ("RssAnon", "RssFile", "RssShmem"))
    t = time.time()
    try:
        call("GET", "/healthz", timeout=10)
        health_s.append(time.time() - t)
    except Exception as e:
        failures.append(f"health check: {e!r}")
    time.sleep(0.5)
for c in clients:
    c.join()
hwm = status_kib("VmHWM")
for s in sockets:
    s.close()
grown = rss_max - rss_before
# the stated bound (src/service/result_stream.rs): the chunks' budget, 64 MiB, for every stream
# together, plus the one whole form SQLite reads to answer a chunk's query, plus 32 MiB of slack
# for the allocator and the connections' own buffers
bound = 64 * 1024 + length // 1024 + 32 * 1024
print(f"{readers} stalled readers: VmRSS at most {rss_max} KiB ({grown:+} KiB; bound {bound} KiB "
      f"= 64 MiB of chunks + one whole form + 32 MiB), VmHWM {hwm} KiB, "
      f"address-space limit {as_mib} MiB; at the most: {parts_at_max}")
print(f"meanwhile: {len(health_s)} health checks, slowest {max(health_s) * 1e3:.1f} ms; "
      f"{len(submit_s)} submissions (202), slowest {max(submit_s, default=0) * 1e3:.1f} ms; "
      f"{len(finished_s)} polled until succeeded, slowest {max(finished_s, default=0) * 1e3:.1f} ms "
      f"from submission; {len(failures)} not answered")
print(f"the process's peak: VmHWM {hwm} KiB = {hwm / 1024:.1f} MiB against the stated bound of "
      f"{bound_mib} MiB (18 MiB idle + --max-memory-mib + 64 MiB of chunks + one 64 MiB form "
      f"+ 32 MiB)")
if failures:
    sys.exit(f"other clients were not answered: {failures[:5]}")
if grown > bound:
    sys.exit(f"the readers held {grown} KiB, more than the bound of {bound} KiB")
if hwm > bound_mib * 1024:
    sys.exit(f"the process's peak {hwm} KiB is above the stated bound of {bound_mib} MiB")
PY

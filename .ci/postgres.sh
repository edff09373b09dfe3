#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests; meant to be sourced (`. .ci/postgres.sh`).
#
# Installs Debian's `postgresql` package if its binaries are missing, creates a cluster in a
# temporary directory owned by the `postgres` user (initdb refuses to run as root; as another
# user it runs as that user), starts it on a free loopback port with trust authentication on
# 127.0.0.1 only, and exports
#     ROTORFLUTTER_TEST_DATABASE_URL=postgres://postgres@127.0.0.1:PORT/postgres
# A trap on EXIT stops the server and removes the directory; `pg_cluster_stop` does the same
# earlier. The caller's own EXIT trap, if any, must call `pg_cluster_stop`.
pg_bin="${PG_BIN:-/usr/lib/postgresql/15/bin}"
if [[ ! -x "$pg_bin/initdb" ]]; then
    found="$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1 || true)"
    if [[ -n "$found" && -x "$found/initdb" ]]; then
        pg_bin="$found"
    else
        echo "postgres.sh: installing Debian's postgresql package" >&2
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null
        pg_bin="$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -n 1)"
    fi
fi

pg_dir="$(mktemp -d -t rotorflutter-pg.XXXXXX)"
if [[ "$(id -u)" == 0 ]]; then
    chown postgres: "$pg_dir"
    as_pg=(runuser -u postgres --)
else
    as_pg=()
fi
pg_port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"

pg_cluster_stop() {
    if [[ -n "${pg_dir:-}" && -d "$pg_dir" ]]; then
        "${as_pg[@]}" "$pg_bin/pg_ctl" -D "$pg_dir/data" -m fast -w stop >/dev/null 2>&1 || true
        rm -rf "$pg_dir"
    fi
    pg_dir=""
}
trap pg_cluster_stop EXIT

"${as_pg[@]}" "$pg_bin/initdb" -D "$pg_dir/data" -U postgres -A trust -E UTF8 --no-locale >"$pg_dir/initdb.log" 2>&1 \
    || { cat "$pg_dir/initdb.log" >&2; exit 1; }
# 200 connections: each service instance pools up to 8, and the suite runs tests in parallel.
# No fsync, no synchronous commit, no full-page writes: the cluster is thrown away at exit and
# no test crashes PostgreSQL itself (the multi-instance test SIGKILLs a service instance, whose
# committed rows stay visible to the others), so durability across a server crash is never
# exercised, while every test's CREATE DATABASE and every committed transaction otherwise waits
# for the disk.
"${as_pg[@]}" "$pg_bin/pg_ctl" -D "$pg_dir/data" -l "$pg_dir/server.log" -w -t 60 \
    -o "-h 127.0.0.1 -p $pg_port -k $pg_dir -c max_connections=200 -c fsync=off -c synchronous_commit=off -c full_page_writes=off" \
    start >/dev/null \
    || { cat "$pg_dir/server.log" >&2; exit 1; }
export ROTORFLUTTER_TEST_DATABASE_URL="postgres://postgres@127.0.0.1:${pg_port}/postgres"
echo "postgres.sh: PostgreSQL $("$pg_bin/postgres" --version | awk '{print $3}') on 127.0.0.1:$pg_port ($pg_dir)" >&2

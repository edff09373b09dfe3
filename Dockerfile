# syntax=docker/dockerfile:1
#
# rotorflutter as a container: `docker build -t rotorflutter .` then
#   docker run -p 8080:8080 -v rotorflutter-data:/data rotorflutter
# Configuration is by the ROTORFLUTTER_* environment variables of `rotorflutter serve --help`
# (README: Configuration); flags after the image name are passed to `rotorflutter serve`.

ARG RUST_VERSION=1.94
ARG DEBIAN_RELEASE=bookworm

# cargo-chef splits the build so that the dependencies (most of the build time: faer, sqlx,
# axum) are a layer of their own, rebuilt only when Cargo.toml or Cargo.lock change.
FROM rust:${RUST_VERSION}-slim-${DEBIAN_RELEASE} AS chef
RUN cargo install cargo-chef --locked --version 0.1.78
WORKDIR /build

FROM chef AS planner
COPY . .
RUN cargo chef prepare --recipe-path recipe.json

FROM chef AS builder
COPY --from=planner /build/recipe.json recipe.json
RUN cargo chef cook --release --locked --recipe-path recipe.json --bin rotorflutter
COPY . .
RUN cargo build --release --locked --bin rotorflutter \
    && cp target/release/rotorflutter /usr/local/bin/rotorflutter

FROM debian:${DEBIAN_RELEASE}-slim AS runtime
# curl serves the HEALTHCHECK only. Its version is left to the Debian release's security
# updates rather than pinned: a pinned point release disappears from the archive and breaks the
# build.
# hadolint ignore=DL3008
RUN apt-get update \
    && apt-get install -y --no-install-recommends ca-certificates curl \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system --gid 10001 rotorflutter \
    && useradd --system --uid 10001 --gid 10001 --home-dir /data --shell /usr/sbin/nologin rotorflutter \
    && mkdir -p /data \
    && chown rotorflutter:rotorflutter /data
COPY --from=builder /usr/local/bin/rotorflutter /usr/local/bin/rotorflutter

# Listen on every interface inside the container (the default 127.0.0.1 would be unreachable
# through a published port); the SQLite database, its WAL and the queue live on the volume.
# glibc returns freed blocks above 128 KiB to the system and keeps two arenas, so that the
# resident size of streamed results stays within the stated memory bound (docs/OPERATIONS.md,
# "Thirty stalled readers": +76 MB with these, about +200 MB of retained free memory without).
ENV ROTORFLUTTER_BIND=0.0.0.0:8080 \
    ROTORFLUTTER_DATABASE=/data/rotorflutter.db \
    MALLOC_MMAP_THRESHOLD_=131072 \
    MALLOC_ARENA_MAX=2
VOLUME /data
WORKDIR /data
USER 10001:10001
EXPOSE 8080

# Liveness on the port that ROTORFLUTTER_BIND names (so a changed port keeps a working check).
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["sh", "-c", "curl --fail --silent --show-error --max-time 4 \"http://127.0.0.1:${ROTORFLUTTER_BIND##*:}/healthz\" || exit 1"]

# SIGTERM (docker stop) is a graceful shutdown: running analyses go back to the queue.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/rotorflutter", "serve"]

#!/usr/bin/env bash
# A PostgreSQL server of the tests' own (tests/CMakeLists.txt runs it as the ctest fixture
# pg_server; tests/support/pg_scratch.cpp when a test runs by itself):
#   pg_server.sh start STATE   initdb in a new temporary directory and start a server there,
#                              on 127.0.0.1 and a free port, as an unprivileged user; write
#                              STATE/location (the location tests use) and STATE/data (its
#                              directory). Without a server binary: write the reason to
#                              STATE/skip and succeed (the tests then skip, printing it).
#   pg_server.sh restart STATE stop and start it again (same port and data)
#   pg_server.sh stop STATE    stop it and remove its directory and STATE
# Roles: `sbcorla` (superuser, trusted on 127.0.0.1) and whatever the tests create; a role
# named `sbcorla_pw` must give its password (scram-sha-256), to test how errors hide it.
set -euo pipefail
cmd=${1:?start, restart or stop}
state=${2:?a state directory}

find_bin() {
  local found
  found=$(command -v "$1" 2>/dev/null || true)
  [ -n "$found" ] || found=$(ls -d /usr/lib/postgresql/*/bin/"$1" 2>/dev/null | sort -V | tail -n 1 || true)
  printf '%s' "$found"
}

# PostgreSQL refuses to run as root: as root, run it as the `postgres` user (Debian's
# package makes it), or else `nobody`.
as_server_user() {
  if [ "$(id -u)" -ne 0 ]; then
    "$@"
  else
    local user=postgres
    id -u postgres >/dev/null 2>&1 || user=nobody
    runuser -u "$user" -- "$@"
  fi
}

server_user() {
  if [ "$(id -u)" -ne 0 ]; then id -un; elif id -u postgres >/dev/null 2>&1; then echo postgres; else echo nobody; fi
}

start_server() {  # data port
  as_server_user "$pg_ctl" -D "$1/data" -l "$1/log" -w -t 60 \
    -o "-p $2 -c listen_addresses=127.0.0.1 -c unix_socket_directories=$1" start >/dev/null
}

case $cmd in
start)
  rm -rf "$state"
  mkdir -p "$state"
  initdb=$(find_bin initdb)
  pg_ctl=$(find_bin pg_ctl)
  if [ -z "$initdb" ] || [ -z "$pg_ctl" ]; then
    echo "no PostgreSQL server binary (initdb, pg_ctl) on PATH or in /usr/lib/postgresql/*/bin" \
      "(Debian: postgresql; scripts/setup.sh installs it)" >"$state/skip"
    echo "pg_server: $(cat "$state/skip")"
    exit 0
  fi
  data=$(mktemp -d "${TMPDIR:-/tmp}/sbcorla-pg.XXXXXX")
  chmod 755 "$data"
  [ "$(id -u)" -ne 0 ] || chown "$(server_user)" "$data"
  echo "$data" >"$state/data"
  as_server_user "$initdb" -D "$data/data" -U sbcorla -A trust -E UTF8 --locale=C --no-sync >"$state/initdb.log" 2>&1 || {
    cat "$state/initdb.log" >&2
    exit 1
  }
  cat >"$data/data/pg_hba.conf" <<'HBA'
local all all trust
host all sbcorla_pw 127.0.0.1/32 scram-sha-256
host all all 127.0.0.1/32 trust
HBA
  # A throwaway cluster: durability is not tested here (a client killed mid-transaction is).
  cat >>"$data/data/postgresql.conf" <<'CONF'
fsync = off
synchronous_commit = off
full_page_writes = off
max_connections = 200
shared_buffers = 64MB
CONF
  for attempt in 1 2 3 4 5 6 7 8; do
    port=$((20000 + (RANDOM * 32768 + RANDOM) % 40000))
    if start_server "$data" "$port" 2>>"$state/start.log"; then
      echo "$port" >"$state/port"
      echo "postgresql://sbcorla@127.0.0.1:$port/postgres" >"$state/location"
      echo "pg_server: PostgreSQL at 127.0.0.1:$port (data in $data)"
      exit 0
    fi
    grep -q "could not bind\|already in use" "$data/log" 2>/dev/null || { cat "$data/log" >&2; exit 1; }
  done
  echo "pg_server: no free port found" >&2
  exit 1
  ;;
restart)
  data=$(cat "$state/data")
  pg_ctl=$(find_bin pg_ctl)
  as_server_user "$pg_ctl" -D "$data/data" -m fast -w stop >/dev/null
  start_server "$data" "$(cat "$state/port")"
  ;;
stop)
  if [ -f "$state/data" ]; then
    data=$(cat "$state/data")
    pg_ctl=$(find_bin pg_ctl)
    [ -z "$pg_ctl" ] || as_server_user "$pg_ctl" -D "$data/data" -m fast -w stop >/dev/null 2>&1 || true
    rm -rf "$data"
  fi
  rm -rf "$state"
  ;;
*)
  echo "pg_server.sh: start, restart or stop, not $cmd" >&2
  exit 2
  ;;
esac

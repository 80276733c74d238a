#!/usr/bin/env bash
# A throw-away PostgreSQL server for tests and the cluster smoke run: its data and its socket in
# one folder, no TCP port, trust authentication, gone when the folder is removed.
#   scripts/pg_throwaway.sh start DIR   # prints the address: postgresql:///reuleaux?host=DIR&port=…&user=…
#   scripts/pg_throwaway.sh stop DIR
# As root the server runs as the `postgres` user (PostgreSQL refuses to run as root).
set -euo pipefail
action=${1:?start or stop}
dir=$(realpath -m "${2:?folder}")
bin=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)
if [[ -z "$bin" || ! -x "$bin/pg_ctl" ]]; then
  echo "pg_throwaway: no PostgreSQL server here (apt install postgresql)" >&2
  exit 1
fi
as=()
user=$(id -un)
if [[ "$(id -u)" == 0 ]]; then
  as=(runuser -u postgres --)
  user=postgres
fi
port=${PG_THROWAWAY_PORT:-55432}
case "$action" in
  start)
    mkdir -p "$dir"
    [[ "$(id -u)" == 0 ]] && chown postgres "$dir"
    if [[ ! -f "$dir/data/PG_VERSION" ]]; then
      "${as[@]}" "$bin/initdb" -D "$dir/data" -U "$user" --auth=trust -E UTF8 --locale=C.UTF-8 >"$dir/initdb.log" 2>&1 ||
        { cat "$dir/initdb.log" >&2; exit 1; }
    fi
    "${as[@]}" "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
      -o "-c listen_addresses='' -k $dir -p $port -c fsync=on -c max_connections=100" start >/dev/null ||
      { cat "$dir/server.log" >&2; exit 1; }
    "${as[@]}" "$bin/createdb" -h "$dir" -p "$port" -U "$user" reuleaux 2>/dev/null || true
    echo "postgresql:///reuleaux?host=$dir&port=$port&user=$user"
    ;;
  stop)
    [[ -f "$dir/data/postmaster.pid" ]] && "${as[@]}" "$bin/pg_ctl" -D "$dir/data" -m fast -w stop >/dev/null
    ;;
  *) echo "pg_throwaway: start or stop" >&2; exit 2 ;;
esac

#!/usr/bin/env bash
# A local Valhalla routing engine from the pyvalhalla wheel (PyPI), for
# evplan's engine tests and for planning on real roads (README, "Real roads").
#
#   scripts/valhalla.sh install            venv with pyvalhalla in .tools/valhalla
#   scripts/valhalla.sh tiles DIR [PBF]    config + tiles of an .osm.pbf in DIR
#                                          (default: ../shared/data/osm/monaco-2016-03-05.osm.pbf)
#   scripts/valhalla.sh start DIR [PORT]   valhalla_service on 127.0.0.1 (a free port
#                                          unless given); prints its URL; pid in DIR/service.pid
#   scripts/valhalla.sh stop DIR           stops that service by its pid
#
# The wheel needs CPython >= 3.12: taken from pyenv ($(pyenv root)/versions/3.12+),
# else python3.12/python3.13/python3 on PATH if new enough.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
VENV="${EVPLAN_VALHALLA_VENV:-$ROOT/.tools/valhalla}"
PBF_DEFAULT="$ROOT/../shared/data/osm/monaco-2016-03-05.osm.pbf"

die() { echo "valhalla.sh: $*" >&2; exit 1; }

python_312() {
    local cands=()
    if command -v pyenv >/dev/null 2>&1; then
        local r; r="$(pyenv root)"
        for v in "$r"/versions/3.1[2-9]*/bin/python3; do [ -x "$v" ] && cands+=("$v"); done
    fi
    for p in python3.13 python3.12 python3; do
        command -v "$p" >/dev/null 2>&1 && cands+=("$(command -v "$p")")
    done
    for p in "${cands[@]}"; do
        if "$p" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 12) else 1)' 2>/dev/null; then
            echo "$p"; return 0
        fi
    done
    return 1
}

install() {
    if [ -x "$VENV/bin/valhalla_service" ] && [ -x "$VENV/bin/valhalla_build_tiles" ]; then
        return 0
    fi
    local py
    py="$(python_312)" || die "no CPython >= 3.12 found (pyvalhalla has wheels only for 3.12+): install one, e.g. 'pyenv install 3.12', and run again"
    echo "valhalla.sh: installing pyvalhalla into $VENV with $py" >&2
    rm -rf "$VENV"
    "$py" -m venv "$VENV"
    "$VENV/bin/pip" install -q pyvalhalla || die "pip could not install pyvalhalla (is PyPI reachable?)"
    [ -x "$VENV/bin/valhalla_service" ] || die "pyvalhalla installed but has no valhalla_service"
}

tiles() {
    local dir="${1:?usage: tiles DIR [PBF]}" pbf="${2:-$PBF_DEFAULT}"
    [ -f "$pbf" ] || die "no OSM extract at $pbf"
    install
    export PATH="$VENV/bin:$PATH"   # the wrapper scripts look themselves up on PATH
    mkdir -p "$dir"
    dir="$(cd "$dir" && pwd)"
    valhalla_build_config --mjolnir-tile-dir "$dir/tiles" --mjolnir-tile-extract "$dir/tiles.tar" \
        --mjolnir-timezone "$dir/tz.sqlite" --mjolnir-admin "$dir/admins.sqlite" \
        --httpd-service-listen tcp://127.0.0.1:8002 \
        --httpd-service-loopback "ipc://$dir/loopback" \
        --httpd-service-interrupt "ipc://$dir/interrupt" > "$dir/valhalla.json"
    valhalla_build_tiles -c "$dir/valhalla.json" "$pbf" > "$dir/build.log" 2>&1 \
        || die "valhalla_build_tiles failed, see $dir/build.log"
    echo "$dir/valhalla.json"
}

# The service binary itself (the venv's valhalla_service is a Python wrapper
# that runs it as a child: its pid would not stop the server).
service_bin() {
    local b
    for b in "$VENV"/lib/python3*/site-packages/valhalla/bin/valhalla_service; do
        [ -x "$b" ] && { echo "$b"; return 0; }
    done
    die "no valhalla_service binary under $VENV: run '$0 install'"
}

free_port() {
    python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()'
}

start() {
    local dir="${1:?usage: start DIR [PORT]}" port="${2:-}"
    [ -f "$dir/valhalla.json" ] || die "no $dir/valhalla.json: run 'tiles $dir' first"
    [ -n "$port" ] || port="$(free_port)"
    export PATH="$VENV/bin:$PATH"
    # Bind to loopback only, on the chosen port.
    python3 - "$dir/valhalla.json" "$port" <<'PY'
import json, sys
path, port = sys.argv[1], sys.argv[2]
c = json.load(open(path))
c["httpd"]["service"]["listen"] = f"tcp://127.0.0.1:{port}"
c["httpd"]["service"]["drain_seconds"] = 0      # stop at once on SIGTERM
c["httpd"]["service"]["shutdown_seconds"] = 0
json.dump(c, open(path, "w"), indent=1)
PY
    local bin; bin="$(service_bin)"
    "$bin" "$dir/valhalla.json" 1 > "$dir/service.log" 2>&1 &
    echo $! > "$dir/service.pid"
    for _ in $(seq 1 100); do
        if python3 -c "import urllib.request,sys; urllib.request.urlopen('http://127.0.0.1:$port/status', timeout=1)" 2>/dev/null; then
            echo "http://127.0.0.1:$port"; return 0
        fi
        kill -0 "$(cat "$dir/service.pid")" 2>/dev/null || die "valhalla_service exited, see $dir/service.log"
        sleep 0.1
    done
    stop "$dir"; die "valhalla_service did not answer on port $port within 10 s"
}

stop() {
    local dir="${1:?usage: stop DIR}"
    [ -f "$dir/service.pid" ] || return 0
    local pid; pid="$(cat "$dir/service.pid")"
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 1 30); do
        kill -0 "$pid" 2>/dev/null || { rm -f "$dir/service.pid"; return 0; }
        sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/service.pid"
}

case "${1:-}" in
    install) install ;;
    service-bin) service_bin ;;
    tiles) shift; tiles "$@" ;;
    start) shift; start "$@" ;;
    stop) shift; stop "$@" ;;
    *) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac

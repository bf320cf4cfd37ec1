#!/usr/bin/env bash
# Matrix fetch time from a local Valhalla on the Monaco extract, for N
# locations (named points of the extract), cold and from the cache.
#   scripts/bench-matrix.sh [EVPLAN_BINARY] [N...]     (default: target/debug/evplan 50 200)
# Needs osmium (Debian's osmium-tool) to list the extract's named points.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${1:-$ROOT/target/debug/evplan}"; shift || true
SIZES=("${@:-50 200}"); SIZES=(${SIZES[@]})
PBF="$ROOT/../shared/data/osm/monaco-2016-03-05.osm.pbf"
W="$(mktemp -d)"
trap '"$ROOT/scripts/valhalla.sh" stop "$W/v"; rm -rf "$W"' EXIT
"$ROOT/scripts/valhalla.sh" tiles "$W/v" "$PBF" >/dev/null
URL="$("$ROOT/scripts/valhalla.sh" start "$W/v")"
osmium tags-filter -o "$W/poi.osm.pbf" "$PBF" n/shop n/amenity n/tourism >/dev/null
osmium export -f geojsonseq "$W/poi.osm.pbf" -o "$W/poi.geojsonseq" 2>/dev/null
server_ticks() { awk '{print $14 + $15}' "/proc/$(cat "$W/v/service.pid")/stat"; }
for N in "${SIZES[@]}"; do
    python3 - "$W/poi.geojsonseq" "$N" "$URL" > "$W/trip-$N.toml" <<'PY'
import json, sys
path, n, url = sys.argv[1], int(sys.argv[2]), sys.argv[3]
pts = []
for line in open(path):
    f = json.loads(line.strip().lstrip("\x1e"))
    if f["geometry"]["type"] == "Point" and "name" in f["properties"]:
        lon, lat = f["geometry"]["coordinates"]
        # Monaco and its neighbours, where the extract has roads
        if 43.72 < lat < 43.76 and 7.40 < lon < 7.44:
            pts.append((lat, lon))
import urllib.request
pts = sorted(set(pts))
def table(src, dst):
    body = json.dumps({"sources": [{"lat": a, "lon": b} for a, b in src],
                       "targets": [{"lat": a, "lon": b} for a, b in dst],
                       "costing": "auto", "units": "kilometers"}).encode()
    r = urllib.request.urlopen(urllib.request.Request(url + "/sources_to_targets", body,
                               {"Content-Type": "application/json"}))
    return json.load(r)["sources_to_targets"]
# Keep the points that can be driven to and from the first one (some snap
# to roads cut off from the rest, e.g. inside car parks).
home = pts[0]
out_ = table([home], pts[1:])[0]
in_ = [row[0] for row in table(pts[1:], [home])]
pts = [home] + [p for p, a, b in zip(pts[1:], out_, in_)
                if a.get("time") is not None and b.get("time") is not None]
pts = pts[:n]
assert len(pts) == n, f"only {len(pts)} points"
print(f'''format = 1
name = "bench {n}"
[vehicle]
range_km = 300
max_range_km = 300
reserve_km = 20
consumption_kwh_per_100km = 16
max_dc_kw = 50
max_ac_kw = 11
plugs = ["CCS"]
[[place]]
id = "home"
lat = {pts[0][0]}
lon = {pts[0][1]}
[start]
place = "home"
at = 2026-12-14T08:00:00''')
for i, (lat, lon) in enumerate(pts[1:]):
    print(f'''[[event]]
kind = "flexible"
id = "e{i}"
duration = "10m"
lat = {lat}
lon = {lon}''')
print(f'''[travel]
engine = "valhalla"
url = "{url}"''')
PY
    for run in cold cached; do
        [ "$run" = cold ] && rm -rf "$W/cache"
        echo "== $N locations, $run"
        before=$(server_ticks)
        EVPLAN_CACHE_DIR="$W/cache" /usr/bin/time -f "evplan: wall %e s, user %U s, sys %S s" \
            "$BIN" matrix "$W/trip-$N.toml" -o "$W/out-$N.toml"
        echo "valhalla_service: user+sys $(( ($(server_ticks) - before) * 1000 / $(getconf CLK_TCK) )) ms"
    done
    echo "cache: $(find "$W/cache" -name '*.row' | wc -l) row files, $(du -sk "$W/cache" | cut -f1) KiB"
done
uptime

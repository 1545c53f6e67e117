#!/bin/sh
# Writes the runtime data of scenarios/real-finland.yaml from the shared Finnish data
# (../shared/data/SOURCES.md): the corridor Helsinki-Vantaa - Oulu cut from the 9 arc-second
# mosaic, and the restricted areas whose box meets the corridor.
#
#     sh scenarios/tools/make_real_finland_data.sh [SHARED_DATA_DIR]   # default ../shared/data
#
# The crop is lossless: gdal_translate -projwin on the mosaic's own pixel grid, no resampling,
# int16 samples unchanged, so every sample equals the one of its 1-degree tile. The GeoJSON is
# the shared file with only the features kept whose bounding box meets the crop, each
# feature byte-for-byte the same object (properties, coordinates). Deterministic.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
shared=${1:-$here/../../../shared/data}
out=$here/../data
# West, north, east, south (degrees): the map of real-finland.yaml plus a margin of at least
# 4 km; 26 E is the east edge of the tiles N64E025 and N65E025 (N64E026 and N65E026 are missing).
W=24.3 N=65.2 E=26.0 S=60.1
gdal_translate -q -projwin $W $N $E $S -co COMPRESS=DEFLATE -co PREDICTOR=2 -co ZLEVEL=9 \
  "$shared/dem/finland-9s/finland-9s.vrt" "$out/finland-corridor-9s.tif"
python3 - "$shared/nofly/finland_rajoitukset_restricted.geojson" "$out/finland-corridor-restricted.geojson" \
  $W $N $E $S <<'PY'
import json, sys
src, dst, w, n, e, s = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:])
d = json.load(open(src))
def meets(f):
    ring = f["geometry"]["coordinates"][0]
    lon = [p[0] for p in ring]; lat = [p[1] for p in ring]
    return min(lon) <= e and max(lon) >= w and min(lat) <= n and max(lat) >= s
d["features"] = [f for f in d["features"] if meets(f)]
with open(dst, "w") as o:
    json.dump(d, o, separators=(",", ":"))
    o.write("\n")
print(len(d["features"]), "features kept")
PY

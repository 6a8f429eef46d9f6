#!/usr/bin/env bash
# Render a report page with a headless browser and save a PNG of it (the acceptance check that
# `ancf report --fast --out r` writes a page that opens with every figure present):
#
#   bash scripts/report_screenshot.sh [r/index.html] [r/screenshot.png] [HEIGHT]
#
# Needs chromium (Debian: apt-get install -y chromium) or google-chrome on PATH. The page is
# self-contained (figures as base64), so no server is needed. HEIGHT (px, default 20000) should
# cover the whole page (one long column); the blank part below it is trimmed when Pillow is there.
set -euo pipefail
page="${1:-r/index.html}"
png="${2:-$(dirname "$page")/screenshot.png}"
height="${3:-20000}"
browser="$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)"
if [ -z "$browser" ]; then
    echo "report_screenshot: no chromium / google-chrome on PATH (apt-get install -y chromium)" >&2
    exit 2
fi
[ -f "$page" ] || { echo "report_screenshot: no page $page (run: ancf report --fast --out r)" >&2; exit 2; }
url="file://$(cd "$(dirname "$page")" && pwd)/$(basename "$page")"
# --no-sandbox: containers run as root, where chromium refuses its sandbox
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --window-size="1280,${height}" --screenshot="$png" "$url" 2>/dev/null
# trim the blank bottom (Pillow comes with matplotlib; without it the PNG stays full height)
python3 - "$png" <<'PY' 2>/dev/null || true
import sys
from PIL import Image, ImageChops
im = Image.open(sys.argv[1]).convert("RGB")
box = ImageChops.difference(im, Image.new("RGB", im.size, (255, 255, 255))).getbbox()
if box:
    im.crop((0, 0, im.width, min(im.height, box[3] + 20))).save(sys.argv[1])
PY
echo "wrote $png"

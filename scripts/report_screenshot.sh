#!/usr/bin/env bash
# Render a report page with a headless browser and save a PNG of it (the acceptance check that
# `ancf report --fast --out r` writes a page that opens with every figure present):
#
#   bash scripts/report_screenshot.sh [r/index.html] [r/screenshot.png] [HEIGHT]
#
# Needs chromium (Debian: apt-get install -y chromium) or google-chrome on PATH. The page is
# self-contained (figures as base64), so no server is needed. HEIGHT (px, default 9000) should
# cover the whole page: the report is one long column.
set -euo pipefail
page="${1:-r/index.html}"
png="${2:-$(dirname "$page")/screenshot.png}"
height="${3:-9000}"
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
echo "wrote $png"

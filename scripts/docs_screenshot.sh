#!/usr/bin/env bash
# Headless-browser screenshots of the built documentation site (the visual check of issue 23):
# the front page, a gallery page and the scene file reference, as PNGs in docs/screenshots/.
#
#   bash scripts/docs_screenshot.sh [BUILD_DIR] [OUT_DIR]
#
# Build the site first (ANCF_DOCS_FAST=1 python -m sphinx -W --keep-going -b html docs
# docs/_build/html, as scripts/test.sh does). Needs chromium (Debian: apt-get update &&
# apt-get install -y chromium) or google-chrome on PATH; scripts/report_screenshot.sh takes each
# picture (file:// URLs, no server) and trims the blank bottom.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-docs/_build/html}"
out="${2:-docs/screenshots}"
mkdir -p "$out"
for page in index.html auto_examples/plot_pendulum.html reference/scene_file.html; do
    [ -f "$build/$page" ] || { echo "docs_screenshot: no $build/$page (build the site first)" >&2; exit 2; }
    name="$(echo "${page%.html}" | tr '/' '_')"
    bash scripts/report_screenshot.sh "$build/$page" "$out/$name.png" 2400
done

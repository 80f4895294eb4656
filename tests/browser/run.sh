#!/usr/bin/env bash
# The replay page in headless Chromium: installs what the test needs when it is missing
# (Debian's chromium, playwright-core from package-lock.json), then checks PAGE and keeps the
# screenshots in SHOTS.
#
#   tests/browser/run.sh PAGE [SHOTS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
page="$(realpath "$1")"
shots="$(realpath -m "${2:-target/browser}")"

chromium_bin="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium_bin" ]; then
  echo "installing Debian's chromium (for the browser test)"
  sudo_cmd=""
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq chromium >/dev/null
fi
if ! command -v node >/dev/null 2>&1; then
  echo "the browser test needs Node.js (node and npm)" >&2
  exit 1
fi
cd "$here"
if [ ! -d node_modules/playwright-core ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
CHROMIUM="$chromium_bin" node replay.test.mjs "$page" "$shots"

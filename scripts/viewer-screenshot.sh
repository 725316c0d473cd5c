#!/usr/bin/env bash
# Opens `mocapsim view` on a fixture under Xvfb, lets it simulate, saves the window's own
# screenshot and a capture of the X screen, and checks neither is blank.
#
#   scripts/viewer-screenshot.sh [OUT_DIR]      (default: target/screenshots)
#
# OUT_DIR gets viewer.png (the window, via --screenshot-out) and viewer-xvfb.png (the X root
# window, via ImageMagick's import); logs go to target/screenshots. `scripts/viewer-screenshot.sh
# docs` refreshes docs/viewer.png.
#
# Environment: SECS (default 4) = seconds after the window opens before the screenshot (the
# viewer also waits for the first simulation); MIN_COLOURS (default 200) = distinct colours
# required; CAPTURE (default fixtures/bvh/141_02.bvh); NO_APT=1 skips installing packages
# (they must be there already). The install step needs Debian (apt-get) and root.
# Exits 0 when both screenshots are fine, 77 when no X server can be started, 1 otherwise.
set -euo pipefail

cd "$(dirname "$0")/.."
OUT_DIR=${1:-target/screenshots}
SECS=${SECS:-4}
MIN_COLOURS=${MIN_COLOURS:-200}
CAPTURE=${CAPTURE:-fixtures/bvh/141_02.bvh}
LOG_DIR=target/screenshots
mkdir -p "$OUT_DIR" "$LOG_DIR"
OUT_DIR=$(cd "$OUT_DIR" && pwd)
LOG_DIR=$(cd "$LOG_DIR" && pwd)

# Kept in step with .ci/viewer-packages.txt.
PACKAGES=(
  xvfb x11-utils imagemagick                       # X server; xdpyinfo, xwininfo; import, identify
  mesa-vulkan-drivers libvulkan1                   # lavapipe: software Vulkan for wgpu
  libegl1 libgl1-mesa-dri                          # software OpenGL (wgpu's GL fallback)
  libx11-6 libx11-xcb1 libxcursor1 libxrandr2 libxi6 libxkbcommon0 libxkbcommon-x11-0  # winit on X11
)
if [[ "${NO_APT:-0}" != 1 ]]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
fi

echo "building mocapsim"
cargo build -q --bin mocapsim
MOCAPSIM=${CARGO_TARGET_DIR:-target}/debug/mocapsim

DISPLAY_NUM=${DISPLAY_NUM:-99}
export DISPLAY=":$DISPLAY_NUM"
Xvfb "$DISPLAY" -screen 0 1280x800x24 -nolisten tcp >"$LOG_DIR/xvfb.log" 2>&1 &
XVFB_PID=$!
VIEW_PID=
cleanup() {
  if [[ -n "$VIEW_PID" ]]; then kill "$VIEW_PID" 2>/dev/null || true; fi
  kill "$XVFB_PID" 2>/dev/null || true
}
trap cleanup EXIT
for _ in $(seq 50); do xdpyinfo >/dev/null 2>&1 && break; sleep 0.2; done
# Exit code 77: this environment cannot run the check at all (.ci/run reports it as not run).
xdpyinfo >/dev/null 2>&1 || { echo "Xvfb did not start; see $LOG_DIR/xvfb.log" >&2; exit 77; }

# Only X11 under Xvfb (no Wayland).
unset WAYLAND_DISPLAY
export RUST_LOG=${RUST_LOG:-warn}
APP_SHOT="$OUT_DIR/viewer.png"
X_SHOT="$OUT_DIR/viewer-xvfb.png"
rm -f "$X_SHOT"
started=$(date +%s)
"$MOCAPSIM" view "$CAPTURE" --screenshot-after "$SECS" --screenshot-out "$APP_SHOT" --force >"$LOG_DIR/view.log" 2>&1 &
VIEW_PID=$!

echo "waiting for the window"
for _ in $(seq 300); do
  xwininfo -root -tree 2>/dev/null | grep -q '"mocapsim' && break
  kill -0 "$VIEW_PID" 2>/dev/null || break
  sleep 0.2
done
if ! xwininfo -root -tree 2>/dev/null | grep -q '"mocapsim'; then
  echo "the viewer window never appeared; log:" >&2
  cat "$LOG_DIR/view.log" >&2
  exit 1
fi
# What the X server shows while the app runs (the in-app screenshot closes the window): two
# captures a second apart, which differ only if the window is playing.
X_EARLY="$LOG_DIR/viewer-xvfb-early.png"
rm -f "$X_EARLY"
sleep $(( SECS > 3 ? SECS - 2 : 1 ))
import -window root "$X_EARLY" || echo "warning: import could not capture the X screen" >&2
sleep 1
import -window root "$X_SHOT" || echo "warning: import could not capture the X screen" >&2

status=0
wait "$VIEW_PID" || status=$?
VIEW_PID=
if ((status != 0)); then
  echo "mocapsim view exited with status $status; log:" >&2
  cat "$LOG_DIR/view.log" >&2
  exit 1
fi
echo "viewer ran for $(( $(date +%s) - started )) s"

check() {
  local file=$1
  [[ -s "$file" ]] || { echo "missing screenshot $file" >&2; return 1; }
  local colours size
  colours=$(identify -format '%k' "$file")
  size=$(identify -format '%wx%h' "$file")
  echo "$file: $size, $colours distinct colours"
  if ((colours < MIN_COLOURS)); then
    echo "screenshot $file looks blank (< $MIN_COLOURS colours)" >&2
    return 1
  fi
}
check "$APP_SHOT"
if [[ -s "$X_SHOT" ]]; then check "$X_SHOT"; fi
if [[ -s "$X_SHOT" && -s "$X_EARLY" ]]; then
  # ImageMagick's compare exits 1 when the images differ; its count goes to stderr.
  changed=$(compare -metric AE "$X_EARLY" "$X_SHOT" null: 2>&1 >/dev/null || true)
  changed=${changed%% *}  # newer ImageMagick appends the normalised value
  echo "pixels changed in one second of playback: $changed"
  if [[ ! "$changed" =~ ^[0-9]+$ ]] || ((changed < 100)); then
    echo "the window did not change in a second: it is not playing" >&2
    exit 1
  fi
fi
echo "ok: screenshots in $OUT_DIR"

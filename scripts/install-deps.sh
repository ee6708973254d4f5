#!/usr/bin/env bash
# Installs exactly the Debian packages hybridnav needs that are missing. Idempotent: when everything
# is present it changes nothing and runs no `apt-get update`. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libeigen3-dev libosmesa6-dev libyaml-cpp-dev catch2 libpng-dev zlib1g-dev
  libgmp-dev libcli11-dev nlohmann-json3-dev libfreetype-dev fonts-dejavu-core
  libbenchmark-dev parallel ffmpeg
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  clang lld libclang-rt-14-dev clang-format
  python3-cvxopt python3-venv python3-pip python3-setuptools python3-wheel
  libcpp-httplib-dev chromium
)
# The browser view's npm packages (below) need node and npm; Debian's unless some node is there.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm, exactly as locked in view/web/package-lock.json: uPlot (its dist files are built into the
# program: the page needs no network) and playwright-core (the browser tests drive Debian's chromium).
web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/view/web"
if [ -f "$web/node_modules/.package-lock.json" ] && [ "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ]; then
  echo "install-deps: npm packages of view/web present"
else
  echo "install-deps: npm ci in view/web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
fi

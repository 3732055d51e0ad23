#!/usr/bin/env bash
# Installs what kine needs to build and test on Debian 12, and nothing that is already there.
# Idempotent; runs as root (no sudo). apt-get update runs only when something is missing.
# chromium and python3 run kine view's browser test (headless, from file:// and a static server).
# slurmctld, slurmd, slurm-client and munge: kine batch's test starts a single-node Slurm of its own.
# With --fuzz: only what make fuzz adds (clang 14 and its libFuzzer/sanitizer runtimes).
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libglm-dev libeigen3-dev libopenmesh-dev libtinygltf-dev libstb-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev libfcl-dev libassimp-dev
  libcairo2-dev fonts-dejavu-core librsvg2-bin
  chromium python3
  libqhull-dev
  slurmctld slurmd slurm-client munge
)
fuzz=0
if [ "${1:-}" = "--fuzz" ]; then
  fuzz=1
  packages=(clang-14 libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js runs the Khronos glTF-Validator in the tests; take Debian's unless one is on PATH.
if [ $fuzz -eq 0 ] && ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  for p in nodejs npm; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: missing packages and not root; install them with: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The glTF-Validator (npm package gltf-validator), pinned by tools/gltf-validator/package-lock.json.
here=$(cd "$(dirname "$0")/.." && pwd)
if [ $fuzz -eq 0 ] && [ ! -f "$here/tools/gltf-validator/node_modules/gltf-validator/package.json" ]; then
  echo "install-deps: installing the glTF-Validator (npm)"
  npm ci --prefix "$here/tools/gltf-validator" --no-audit --no-fund --loglevel=error
fi

# kine view's page (three.js, bundled by esbuild at build time) and its browser test
# (playwright-core on Debian's chromium), pinned by tools/view/package-lock.json.
if [ $fuzz -eq 0 ]; then
  for p in three esbuild playwright-core; do
    if [ ! -f "$here/tools/view/node_modules/$p/package.json" ]; then
      echo "install-deps: installing kine view's npm packages (three, esbuild, playwright-core)"
      npm ci --prefix "$here/tools/view" --no-audit --no-fund --loglevel=error
      break
    fi
  done
fi

#!/usr/bin/env bash
# Installs what kine needs on Debian 12, and nothing that is already there. Idempotent; runs
# as root (no sudo). apt-get update runs only when something is missing.
#   scripts/install-deps.sh demo   what build/kine needs to build and run: the compiler and
#                                  libraries, cairo and DejaVu for the pictures, Qhull for
#                                  fitting boxes to meshes, Node.js with three.js and esbuild
#                                  to bundle kine view's page (make demo)
#   scripts/install-deps.sh test   the demo's set and what the tests and benchmarks add
#                                  (default; make test, make sanitize): GoogleTest, Google
#                                  Benchmark, FCL, librsvg, the glTF-Validator (npm);
#                                  chromium and python3 for kine view's browser test; slurmctld,
#                                  slurmd, slurm-client and munge for kine batch's own Slurm
#   scripts/install-deps.sh fuzz   only what make fuzz adds (clang 14, libFuzzer, sanitizers)
set -euo pipefail

set_name=${1:-test}
[ "$set_name" = "--fuzz" ] && set_name=fuzz  # the older spelling
demo=(
  cmake g++ make pkg-config
  libglm-dev libeigen3-dev libopenmesh-dev libtinygltf-dev libstb-dev nlohmann-json3-dev libcli11-dev libassimp-dev
  libcairo2-dev fonts-dejavu-core libqhull-dev
)
case "$set_name" in
  demo) packages=("${demo[@]}") ;;
  test) packages=("${demo[@]}" libgtest-dev libgmock-dev libbenchmark-dev libfcl-dev librsvg2-bin chromium python3
                  slurmctld slurmd slurm-client munge) ;;
  fuzz) packages=(clang-14 libclang-rt-14-dev) ;;
  *) echo "install-deps: expected demo, test or fuzz, got '$set_name'" >&2; exit 2 ;;
esac

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done

# Node.js bundles kine view's page at build time and runs the glTF-Validator in the tests;
# Debian's, unless one is on PATH.
if [ "$set_name" != fuzz ] && { ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; }; then
  for p in nodejs npm; do
    installed "$p" || missing+=("$p")
  done
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps ($set_name): installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: missing packages and not root; install them with: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

here=$(cd "$(dirname "$0")/.." && pwd)
# kine view's page (three.js, bundled by esbuild at build time) and its browser test
# (playwright-core on Debian's chromium), pinned by tools/view/package-lock.json.
if [ "$set_name" != fuzz ]; then
  for p in three esbuild playwright-core; do
    if [ ! -f "$here/tools/view/node_modules/$p/package.json" ]; then
      echo "install-deps: installing kine view's npm packages (three, esbuild, playwright-core)"
      npm ci --prefix "$here/tools/view" --no-audit --no-fund --loglevel=error
      break
    fi
  done
fi

# The glTF-Validator (npm package gltf-validator), pinned by tools/gltf-validator/package-lock.json.
if [ "$set_name" = test ] && [ ! -f "$here/tools/gltf-validator/node_modules/gltf-validator/package.json" ]; then
  echo "install-deps: installing the glTF-Validator (npm)"
  npm ci --prefix "$here/tools/gltf-validator" --no-audit --no-fund --loglevel=error
fi

#!/usr/bin/env bash
# Installs what seer needs from Debian bookworm's archive; does nothing when all is present.
# Also selects the OpenMP build of OpenBLAS as the system BLAS (DESIGN §4): torch and OpenBLAS
# then share one OpenMP pool, and threads=2 is never slower than threads=1.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libtorch-dev libopenblas0-openmp gnuplot-nox
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libpng-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libqhull-dev libosmesa6-dev libwebp-dev
  libsqlite3-dev libcpp-httplib-dev chromium
  libhdf5-dev hdf5-tools python3-h5py python3-numpy
  git procps
)

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: run as root (or install sudo)" >&2; exit 1; }
  sudo="sudo"
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The OpenMP OpenBLAS as libblas.so.3 / liblapack.so.3 (never the 27x slower reference BLAS).
arch_dir=/usr/lib/$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)
for lib in libblas.so.3 liblapack.so.3; do
  target="$arch_dir/openblas-openmp/$lib"
  name="$lib-$(basename "$arch_dir")"
  if [ -e "$target" ] && [ "$(readlink -f "$arch_dir/$lib")" != "$(readlink -f "$target")" ]; then
    $sudo update-alternatives --set "$name" "$target"
  fi
done

# The label page's browser test (tests/browser): playwright-core, pinned by package-lock.json,
# drives Debian's /usr/bin/chromium (installed above); no browser is ever downloaded. Uses the
# machine's node and npm; Debian's nodejs only when node is missing (its npm conflicts with a
# preinstalled Node). Reinstalls only when the lock file changed.
if ! command -v node >/dev/null; then
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends nodejs npm
fi
browser_dir="$(dirname "$0")/../tests/browser"
if ! cmp -s "$browser_dir/package-lock.json" "$browser_dir/node_modules/.seer-lock"; then
  echo "setup: npm ci in tests/browser"
  (cd "$browser_dir" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 PUPPETEER_SKIP_DOWNLOAD=1 \
     npm ci --no-audit --no-fund --loglevel=error)
  cp "$browser_dir/package-lock.json" "$browser_dir/node_modules/.seer-lock"
fi

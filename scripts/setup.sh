#!/usr/bin/env bash
# Installs the Debian 12 packages sbcorla needs (only those missing; apt-get as root, or
# through sudo) and the web page's npm packages (web/, from its package-lock.json), and builds
# in build/: everything (the library, the `sbcorla` command, the web page, the tests and the
# benchmarks), or only the targets named.
#   scripts/setup.sh                 install + build everything (RelWithDebInfo)
#   scripts/setup.sh sbcorla_cli     install + build the library and the command only
#   SBCORLA_NO_BUILD=1 ...           install only
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config          # compiler and build
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev   # library and CLI
  libsqlite3-dev                            # the chunk repository
  libpqxx-dev                               # its PostgreSQL backend (postgresql:// locations)
  postgresql                                # the server the PostgreSQL tests start for themselves
  libcpp-httplib-dev                        # the planning server (sbcorla serve)
  coinor-libcbc-dev                         # CBC, the MILP solver behind --algo exact
  libopenmpi-dev openmpi-bin                # studies and EL's islands over MPI ranks (mpirun)
  libgtest-dev libgmock-dev libbenchmark-dev                   # tests and benchmarks
  clang libclang-rt-14-dev                  # libFuzzer targets
  clang-format clang-tidy                   # scripts/format.sh, scripts/tidy.sh
  graphviz                                  # SVG drawings of solutions
  python3-matplotlib                        # plots of benchmarks and EL traces (Debian python3)
  pybind11-dev python3-dev                  # the Python module (python/, docs/python.md)
  python3-pytest python3-networkx python3-pip  # its tests and drawings; pip install --no-build-isolation .
  chromium                                  # the web page's browser tests (tests/browser), headless
)
# Node.js for the web page (web/, bundled by esbuild): Debian's nodejs and npm only when no
# node is installed (a node from elsewhere brings its own npm, which Debian's npm conflicts with).
command -v node >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The web page's packages, from web/package-lock.json, when missing or older than the lock.
if [ ! -d web/node_modules ] || [ web/package-lock.json -nt web/node_modules ]; then
  echo "setup: npm ci in web/" >&2
  (cd web && npm ci --no-audit --no-fund --loglevel=error >/dev/null && touch node_modules)
fi

[ -n "${SBCORLA_NO_BUILD:-}" ] && exit 0
jobs=$(nproc 2>/dev/null || echo 2)
# Debian's python3 for the Python module, whatever python3 comes first on PATH.
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j"$jobs" "${targets[@]}"

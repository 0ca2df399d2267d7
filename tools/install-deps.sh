#!/usr/bin/env bash
# Installs the Debian 12 packages Learn2Drive needs (non-interactive, idempotent: packages already
# present are left alone and nothing is fetched when all are there). Run as root.
#   L2D_WITH_TORCH=0 tools/install-deps.sh   skips libtorch-dev (only the training tool needs it)
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  sumo sumo-tools               # libsumocpp/libtracicpp, netconvert, sumo-gui, SUMO's CMake config
  libeigen3-dev                 # LSTM inference
  libboost-program-options-dev  # command line and --config files
  zlib1g-dev                    # gzipped SUMO inputs (.net.xml.gz), read as SUMO reads them
  libgtest-dev libgmock-dev     # tests
  libbenchmark-dev              # bench/
  python3 python3-matplotlib    # tools/plot
  python3-scipy                 # bench/smoothing_bound (banded Cholesky); already pulled in by matplotlib's fonttools
  pybind11-dev python3-pybind11 python3-dev  # the Python module learn2drive (python/); its tests use sumo-tools' traci
  parallel                      # learn2drive sweep --emit parallel
  clang-14 libfuzzer-14-dev     # tests/fuzz: libFuzzer targets with AddressSanitizer + UBSan (tools/fuzz.sh)
  slurmctld slurmd slurm-client munge  # learn2drive sweep --emit slurm; one-node cluster test (tests/sweep)
)
if [ "${L2D_WITH_TORCH:-1}" != "0" ]; then
  packages+=(libtorch-dev)      # tools/train only
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages (${missing[*]}); run as root to install them" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"

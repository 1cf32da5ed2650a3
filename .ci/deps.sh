#!/usr/bin/env bash
# Installs every Debian 12 package ringtune needs to build, test and plot. Run as root.
# The README's quick start and .ci/run both call this script, so the list lives here only.
set -euo pipefail

PACKAGES=(
  build-essential cmake git pkg-config
  libeigen3-dev          # core: linear algebra
  libnlopt-cxx-dev       # tuner: NLopt driver
  libceres-dev           # tuner: Ceres driver
  nlohmann-json3-dev     # tuner: configs and reports
  libcli11-dev           # tuner: command line
  libfmt-dev             # tuner: formatting
  libgtest-dev           # tests
  libbenchmark-dev       # bench
  python3 python3-matplotlib  # ringtune plot (tuner/cli/plot/ringtune_plot.py)
  python3-jsonschema     # tests: every output validated against schemas/ (tests/validate_json.py)
  python3-optuna python3-numpy  # bench/peer_hv.py: search quality against Optuna's NSGA-II
  libpagmo-dev           # bench/peer_pagmo (optional target): pagmo2's maco and ihs, peers of bench/peer_hv.py
  python3-dev pybind11-dev python3-pytest  # python/: the ringtune Python package and its tests
  clang libclang-rt-14-dev libomp-dev  # fuzz: clang, libFuzzer, LLVM OpenMP (tests/fuzz)
  libopenmpi-dev openmpi-bin  # ringtune-mpi (tuner/mpi/) and its tests, mpirun
  doxygen                # docs target: the C++ API reference (docs/Doxyfile.in)
  nodejs                 # ringtune html: npm installs the pinned plotly.js and d3 (tuner/cli/html/)
  chromium chromium-driver python3-selenium  # tests (label browser): the html page in a real browser
)
# A nodejs that bundles npm (and so conflicts with Debian's npm package) is kept as it is.
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${PACKAGES[@]}"

# The charting libraries `ringtune html` inlines into its pages, at the versions of the lockfile.
# The build embeds it and refuses to configure without it.
(cd "$(dirname "$0")/../tuner/cli/html" && npm ci --no-audit --no-fund --loglevel=error)

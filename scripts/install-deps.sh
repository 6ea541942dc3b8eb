#!/usr/bin/env bash
# Installs the Debian 12 packages rayform builds and tests with, when they are missing (run as root).
set -euo pipefail

packages=(
  cmake ninja-build g++
  libeigen3-dev                                   # the kernel's only dependency
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev # the exact reference
  nlohmann-json3-dev libcli11-dev libfmt-dev      # the rayform tool
  catch2 librapidcheck-dev libbenchmark-dev       # tests, properties, benchmarks
  libtbb-dev
  libembree-dev                                   # Embree 3, the peer in the report and bench
  gnuplot-nox                                     # the report's plots
  clang-14 libclang-rt-14-dev llvm-14             # the asan-ubsan preset: sanitizers, libFuzzer, symbolizer
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi

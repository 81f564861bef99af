#!/usr/bin/env bash
# Installs the Debian 12 packages pickline needs to build, test and cross-build.
# Idempotent and non-interactive; needs root (or sudo). Usage:
#   tools/setup/install-deps.sh [host] [aarch64] [train] [bench]
# With no argument it installs host and aarch64 (what the tests need); bench adds the peers of
# tools/bench/run-peers.sh (scikit-image, Open3D, OpenCV's Python module, PCL).
set -euo pipefail

want_host=0 want_arm=0 want_train=0 want_bench=0
[ $# -eq 0 ] && set -- host aarch64
for a in "$@"; do
  case "$a" in
    host) want_host=1 ;;
    aarch64) want_arm=1 ;;
    train) want_train=1 ;;
    bench) want_bench=1 ;;
    *) echo "install-deps: unknown part '$a' (host, aarch64, train, bench)" >&2; exit 2 ;;
  esac
done

host_pkgs=(cmake ninja-build g++ pkg-config file socat
  libeigen3-dev libopencv-core-dev libopencv-imgproc-dev libopencv-dnn-dev
  libgpiod-dev libcamera-dev libtomlplusplus-dev nlohmann-json3-dev libspng-dev
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  libopencv-contrib-dev
  python3-can python3-canmatrix
  python3-sklearn
  libpcl-dev)
arm_pkgs=(g++-aarch64-linux-gnu crossbuild-essential-arm64 qemu-user
  libopencv-core-dev:arm64 libopencv-imgproc-dev:arm64 libopencv-dnn-dev:arm64
  libgpiod-dev:arm64 libtomlplusplus-dev:arm64 libspng-dev:arm64
  libgtest-dev:arm64 libgmock-dev:arm64 libbenchmark-dev:arm64)
bench_pkgs=(python3-numpy python3-sklearn python3-skimage python3-open3d python3-opencv libpcl-dev)
train_pkgs=(python3-torch python3-onnx python3-numpy python3-opencv python3-sklearn)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing() {
  local out=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || out+=("$p")
  done
  echo "${out[@]:-}"
}

pkgs=()
[ $want_host = 1 ] && pkgs+=("${host_pkgs[@]}")
if [ $want_arm = 1 ]; then
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    $SUDO dpkg --add-architecture arm64
    need_update=1
  fi
  pkgs+=("${arm_pkgs[@]}")
fi
[ $want_train = 1 ] && pkgs+=("${train_pkgs[@]}")
[ $want_bench = 1 ] && pkgs+=("${bench_pkgs[@]}")

todo=$(missing "${pkgs[@]}")
if [ -z "$todo" ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing $todo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $todo

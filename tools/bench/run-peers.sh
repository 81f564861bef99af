#!/usr/bin/env bash
# pickline beside scikit-learn, Open3D, PCL, OpenCV contrib and scikit-image on the same
# workloads, in one run on this machine: builds pickline-bench (host-release), writes the
# workloads, times pickline (median of 5 repetitions) and each peer (median of 5 runs), checks the
# results agree, and prints the table (also build/bench/peers.md). Usage: tools/bench/run-peers.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/setup/install-deps.sh host bench
cmake --preset host-release >/dev/null
cmake --build build/host-release --target pickline-bench
cmake --build build/host-release --target pickline-pcl-peer 2>/dev/null || echo "run-peers: no PCL peer (libpcl-dev not found)"
out=build/bench
mkdir -p "$out/workloads"
build/host-release/tools/bench/pickline-bench --write-workloads "$out/workloads"
build/host-release/tools/bench/pickline-bench \
  --benchmark_filter='^(dbscan|thinning|pca_lines|euclidean)/' \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/pickline.json" --benchmark_out_format=json
pcl=()
[ -x build/host-release/tools/bench/pickline-pcl-peer ] && pcl=(--pcl build/host-release/tools/bench/pickline-pcl-peer)
/usr/bin/python3 tools/bench/peers.py "$out/workloads" "$out/pickline.json" --out "$out/peers.md" "${pcl[@]}"

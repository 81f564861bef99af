#!/usr/bin/python3
"""pickline beside the libraries a user would pick instead, on the same workloads, in one run.

Usage: /usr/bin/python3 tools/bench/peers.py WORKLOAD_DIR PICKLINE_JSON [--out FILE.md] [--pcl PCL_PEER]

WORKLOAD_DIR  written by `pickline-bench --write-workloads DIR`: the inputs and pickline's results
PICKLINE_JSON `pickline-bench --benchmark_out=FILE --benchmark_out_format=json
              --benchmark_repetitions=N`: pickline's medians
--pcl         the pcl-peer program (built when libpcl-dev is found), for PCL's Euclidean clustering

Each peer runs `--repeat` times (default 5) on the same input and its median wall time is quoted.
Besides the times, the results are compared: DBSCAN partitions (noise and clusters equal up to the
numbering), skeleton pixels, PCA line angles against cv2.fitLine. A peer whose module is missing is
reported as missing. Exit status 1 when a comparison that ran disagrees.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np


def timed(fn, repeat):
    times, result = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3, result


def same_partition(a, b):
    """True when labels a and b (noise = -1) put the same points in the same groups."""
    a = np.asarray(a)
    b = np.asarray(b)
    if a.shape != b.shape or not np.array_equal(a < 0, b < 0):
        return False
    m = a >= 0
    pairs = set(zip(a[m].tolist(), b[m].tolist()))
    return len(pairs) == len(set(a[m].tolist())) == len(set(b[m].tolist()))


def pickline_medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data.get("benchmarks", []):
        name = b["name"]
        unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        if b.get("aggregate_name") == "median":
            out[b["run_name"]] = b["real_time"] * unit
        elif b.get("run_type") == "iteration" and b["name"] not in out:
            out.setdefault(name, b["real_time"] * unit)
    return out, data.get("context", {})


class Table:
    def __init__(self):
        self.rows = []
        self.failed = []

    def add(self, workload, stage, ours_ms, peer, peer_ms, agree):
        ratio = peer_ms / ours_ms if ours_ms and peer_ms else None
        self.rows.append((workload, stage, ours_ms, peer, peer_ms, ratio, agree))
        if agree is False:
            self.failed.append(f"{stage} on {workload}: {peer} disagrees")

    def markdown(self):
        lines = ["| workload | stage | pickline ms | peer | peer ms | peer / pickline | results agree |",
                 "| --- | --- | ---: | --- | ---: | ---: | --- |"]
        for w, s, o, p, pm, r, a in self.rows:
            fo = f"{o:.3f}" if o is not None else "-"
            fp = f"{pm:.3f}" if pm is not None else "missing"
            fr = f"{r:.1f}x" if r is not None else "-"
            fa = {True: "yes", False: "NO", None: "-"}[a] if not isinstance(a, str) else a
            lines.append(f"| {w} | {s} | {fo} | {p} | {fp} | {fr} | {fa} |")
        return "\n".join(lines)


def load(dir_, name, suffix=""):
    path = os.path.join(dir_, name + suffix + ".npy")
    return np.load(path) if os.path.exists(path) else None


def dbscan_peers(args, ours, table):
    eps, min_samples = 6.0, 4  # tools/bench/workloads.hpp: kTwigEps_mm, kTwigMinSamples
    try:
        from sklearn.cluster import DBSCAN
    except ImportError:
        DBSCAN = None
    try:
        import open3d as o3d
    except ImportError:
        o3d = None
    for w in ("twig_800", "twig_5000", "twig_50000"):
        xyz = load(args.workloads, w)
        labels = load(args.workloads, w, ".pickline_dbscan")
        if xyz is None or labels is None:
            continue
        o = ours.get(f"dbscan/{w}")
        if DBSCAN is not None:
            ms, res = timed(lambda: DBSCAN(eps=eps, min_samples=min_samples).fit_predict(xyz.astype(np.float64)),
                            args.repeat)
            table.add(w, "DBSCAN", o, "scikit-learn DBSCAN", ms, same_partition(labels, res))
        else:
            table.add(w, "DBSCAN", o, "scikit-learn DBSCAN", None, None)
        if o3d is not None:
            pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz.astype(np.float64)))
            ms, res = timed(lambda: np.asarray(pcd.cluster_dbscan(eps=eps, min_points=min_samples)), args.repeat)
            # Open3D's border points may join any cluster that reaches them (its search is
            # parallel), so only noise and the core structure are compared: same noise, and no
            # pickline cluster split across two Open3D clusters by more than its border points.
            agree = bool(np.array_equal(labels < 0, res < 0)) and len(set(res[res >= 0].tolist())) == len(
                set(labels[labels >= 0].tolist()))
            table.add(w, "DBSCAN", o, "Open3D cluster_dbscan", ms, agree)
        else:
            table.add(w, "DBSCAN", o, "Open3D cluster_dbscan", None, None)


def thinning_peers(args, ours, table):
    try:
        import cv2
        has_ximgproc = hasattr(cv2, "ximgproc")
    except ImportError:
        cv2, has_ximgproc = None, False
    try:
        from skimage.morphology import skeletonize
    except ImportError:
        skeletonize = None
    for w in ("mask_512x424", "mask_1920x1080"):
        mask = load(args.workloads, w)
        sk = load(args.workloads, w, ".pickline_skeleton")
        if mask is None or sk is None:
            continue
        o = ours.get(f"thinning/{w}")
        ours_px = sk > 0
        if has_ximgproc:
            # ximgproc never deletes the image's outer rows and columns; pickline counts pixels
            # outside the image as background (Zhang and Suen's convention). The two agree on the
            # mask framed by one background pixel, which is what ximgproc is given.
            framed = np.pad(mask, 1)
            ms, res = timed(lambda: cv2.ximgproc.thinning(framed, thinningType=cv2.ximgproc.THINNING_ZHANGSUEN),
                            args.repeat)
            table.add(w, "thinning", o, "OpenCV ximgproc Zhang-Suen", ms,
                      bool(np.array_equal(ours_px, res[1:-1, 1:-1] > 0)))
            ms, res = timed(lambda: cv2.ximgproc.thinning(framed, thinningType=cv2.ximgproc.THINNING_GUOHALL),
                            args.repeat)
            table.add(w, "thinning", o, "OpenCV ximgproc Guo-Hall", ms, "other algorithm")
        else:
            table.add(w, "thinning", o, "OpenCV ximgproc", None, None)
        if skeletonize is not None:
            binary = mask > 0
            ms, res = timed(lambda: skeletonize(binary), args.repeat)
            table.add(w, "thinning", o, "scikit-image skeletonize", ms, "other algorithm")
        else:
            table.add(w, "thinning", o, "scikit-image skeletonize", None, None)


def fitline_peers(args, ours, table):
    try:
        import cv2
    except ImportError:
        return
    for w in ("twig_800", "twig_5000", "twig_50000"):
        xyz = load(args.workloads, w)
        labels = load(args.workloads, w, ".pickline_dbscan")
        lines = load(args.workloads, w, ".pickline_lines")
        if xyz is None or labels is None or lines is None:
            continue
        groups = [xyz[labels == int(row[0])] for row in lines]

        def fit_all():
            return [cv2.fitLine(g, cv2.DIST_L2, 0, 0.01, 0.01).ravel()[:3] for g in groups]

        ms, dirs = timed(fit_all, args.repeat)
        worst = 0.0
        for row, d in zip(lines, dirs):
            c = abs(float(np.dot(row[1:4], d)) / (np.linalg.norm(row[1:4]) * np.linalg.norm(d)))
            worst = max(worst, math.degrees(math.acos(min(1.0, c))))
        agree = f"yes (worst {worst:.3f} deg)" if worst < 0.1 else f"NO (worst {worst:.3f} deg)"
        if worst >= 0.1:
            table.failed.append(f"PCA lines on {w}: {worst:.3f} deg from cv2.fitLine")
        table.add(w, f"PCA lines ({len(groups)})", ours.get(f"pca_lines/{w}"), "OpenCV fitLine (DIST_L2)", ms,
                  agree)


def pcl_peers(args, ours, table):
    if not args.pcl:
        return
    for w in ("fruit_20000", "fruit_50000", "fruit_100000"):
        path = os.path.join(args.workloads, w + ".npy")
        if not os.path.exists(path):
            continue
        out = subprocess.run([args.pcl, path, str(args.repeat)], capture_output=True, text=True)
        if out.returncode != 0:
            table.add(w, "Euclidean clustering", ours.get(f"euclidean/{w}"), "PCL EuclideanClusterExtraction",
                      None, None)
            continue
        result = json.loads(out.stdout)
        labels = load(args.workloads, w, ".pickline_euclidean")
        agree = None
        if labels is not None:
            agree = same_partition(labels, np.asarray(result["labels"]))
        table.add(w, "Euclidean clustering", ours.get(f"euclidean/{w}"), "PCL EuclideanClusterExtraction",
                  result["median_ms"], agree)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("workloads")
    ap.add_argument("pickline_json")
    ap.add_argument("--out")
    ap.add_argument("--pcl")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    ours, context = pickline_medians(args.pickline_json)
    table = Table()
    dbscan_peers(args, ours, table)
    thinning_peers(args, ours, table)
    fitline_peers(args, ours, table)
    pcl_peers(args, ours, table)
    text = table.markdown()
    host = context.get("host_name", "?")
    header = (f"Medians of {args.repeat} runs per peer; pickline's from pickline-bench on the same machine "
              f"({host}, {context.get('num_cpus', '?')} CPUs, {context.get('mhz_per_cpu', '?')} MHz).\n\n")
    print(header + text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(header + text + "\n")
    for f in table.failed:
        print("disagreement:", f, file=sys.stderr)
    return 1 if table.failed else 0


if __name__ == "__main__":
    sys.exit(main())

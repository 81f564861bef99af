#!/usr/bin/python3
"""Trains the citrus paper's false-positive filter (Sec. 2.2.4.2): an RBF-kernel SVM on the
366-value cluster features (mean RGB, HOG, viewpoint histograms) that pickline-citrus-features
writes, with 10-fold cross-validation and a grid search over C and gamma (Hsu, Chang & Lin), as
the paper does. Exports the plain text model that algorithms/pipelines/citrus_fruit/rbf_svm.hpp
reads (standard scaling, support vectors in scaled units, dual coefficients, intercept), and a
check fixture: feature vectors with scikit-learn's decision values, which a test compares with
the firmware's.

Labels come from each frame's truth.json: a cluster is a fruit when the centre the pipeline
localises for it lies within the radius of a visible true fruit's centre (the evaluator's gate)
and it is the largest such cluster of that fruit (a second cluster on one fruit is a duplicate, so
a negative). Clusters near only hidden fruit are left out.

  build/host-release/tools/citrus/pickline-citrus-features --config board/host-replay/citrus.toml --no-svm \\
      --replay /tmp/train-a --replay /tmp/train-b --out /tmp/features.txt
  /usr/bin/python3 tools/citrus/train_svm.py /tmp/features.txt --out models/citrus/citrus-svm.txt \\
      --check tests/algorithms/pipelines/fixtures/citrus_svm_check.txt
"""
import argparse
import json
import os
import sys

import numpy as np

FEATURES = 366


def truth_of(folder, cache={}):
    if folder not in cache:
        with open(os.path.join(folder, "manifest.json")) as f:
            manifest = json.load(f)
        frames = {}
        for fr in manifest["frames"]:
            if "truth" not in fr:
                continue
            with open(os.path.join(folder, fr["truth"])) as f:
                objects = json.load(f)["objects"]
            frames[fr["index"]] = [(np.array(o["centre_mm"]), o["radius_mm"], o["visible_px"] > 0, o["id"])
                                   for o in objects if o["kind"] == "fruit"]
        cache[folder] = frames
    return cache[folder]


def load(path):
    rows, x = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            # folder, frame, localised centre, points
            rows.append((w[0], int(w[1]), np.array([float(v) for v in w[8:11]]), int(w[5])))
            x.append([float(v) for v in w[12:12 + FEATURES]])
    return rows, np.array(x)


def labels_for(rows):
    y = np.full(len(rows), -1)
    best = {}
    for k, (folder, frame, centre, points) in enumerate(rows):
        fruits = truth_of(folder).get(frame, [])
        near = [(np.linalg.norm(centre - c), vis, fid) for c, r, vis, fid in fruits
                if np.linalg.norm(centre - c) <= r]
        if not near:
            y[k] = 0
            continue
        _, vis, fid = min(near)
        if not vis:
            continue  # hidden fruit: neither
        key = (folder, frame, fid)
        y[k] = 0
        if key not in best or rows[best[key]][3] < points:
            best[key] = k
    for k in best.values():
        y[k] = 1
    return y


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("features", nargs="+", help="pickline-citrus-features outputs")
    ap.add_argument("--out", required=True)
    ap.add_argument("--check", help="write the decision-value fixture here")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--folds", type=int, default=10, help="cross-validation folds (paper: 10)")
    args = ap.parse_args()
    try:
        from sklearn.model_selection import GridSearchCV, StratifiedKFold, cross_val_predict
        from sklearn.preprocessing import StandardScaler
        from sklearn.svm import SVC
        from sklearn.metrics import f1_score, precision_score, recall_score
    except ImportError:
        print("train_svm: scikit-learn (python3-sklearn) is not installed")
        return 77
    rows, x = [], []
    for path in args.features:
        r, xx = load(path)
        rows += r
        x.append(xx)
    x = np.concatenate(x)
    y = labels_for(rows)
    keep = y >= 0
    x, y = x[keep], y[keep]
    print("%d clusters: %d fruit, %d not fruit (%d left out near hidden fruit)" %
          (len(y), int(y.sum()), int((y == 0).sum()), int((~keep).sum())))
    scaler = StandardScaler().fit(x)
    z = scaler.transform(x)
    folds = StratifiedKFold(n_splits=args.folds, shuffle=True, random_state=args.seed)
    grid = {"C": [0.1, 1, 10, 100, 1000], "gamma": [1e-4, 3e-4, 1e-3, 3e-3, 1e-2]}
    search = GridSearchCV(SVC(kernel="rbf"), grid, scoring="f1", cv=folds).fit(z, y)
    best = search.best_params_
    pred = cross_val_predict(SVC(kernel="rbf", **best), z, y, cv=folds)
    cv = "10-fold CV at C %g gamma %g: F1 %.4f precision %.4f recall %.4f (grid best mean F1 %.4f)" % (
        best["C"], best["gamma"], f1_score(y, pred), precision_score(y, pred), recall_score(y, pred),
        search.best_score_)
    print(cv)
    svm = SVC(kernel="rbf", **best).fit(z, y)
    sv = svm.support_vectors_
    coef = svm.dual_coef_[0]
    with open(args.out, "w") as f:
        f.write("# RBF SVM for citrus clusters (citrus paper Sec. 2.2.4), trained by tools/citrus/train_svm.py\n")
        f.write("# on %s (seed %d)\n" % (" ".join(os.path.basename(p) for p in args.features), args.seed))
        f.write("# %d clusters, %d fruit; %s\n" % (len(y), int(y.sum()), cv))
        f.write("pickline-svm 1\nfeatures %d\ngamma %.17g\nintercept %.17g\n" % (FEATURES, best["gamma"], svm.intercept_[0]))
        f.write("mean " + " ".join("%.17g" % v for v in scaler.mean_) + "\n")
        f.write("scale " + " ".join("%.17g" % v for v in scaler.scale_) + "\n")
        f.write("support_vectors %d\n" % len(coef))
        for c, s in zip(coef, sv):
            f.write("sv %.17g " % c + " ".join("%.7g" % v for v in s) + "\n")
    print("wrote %s: %d support vectors" % (args.out, len(coef)))
    if args.check:
        # The decision values of the model as written (support vectors rounded to 7 digits).
        with open(args.out) as f:
            lines = [l.split() for l in f if l.strip() and not l.startswith("#")]
        sv8 = np.array([[float(v) for v in l[2:]] for l in lines if l[0] == "sv"])
        c8 = np.array([float(l[1]) for l in lines if l[0] == "sv"])
        rng = np.random.default_rng(args.seed)
        pick = rng.choice(len(y), size=min(12, len(y)), replace=False)
        zz = scaler.transform(x[pick])
        d = np.array([np.sum(c8 * np.exp(-best["gamma"] * np.sum((sv8 - v) ** 2, 1))) + svm.intercept_[0] for v in zz])
        d_sklearn = svm.decision_function(zz)
        with open(args.check, "w") as f:
            f.write("# citrus_svm_check: feature vectors and scikit-learn's SVC.decision_function for\n")
            f.write("# models/citrus/citrus-svm.txt (written by tools/citrus/train_svm.py --check). Each line:\n")
            f.write("# <sklearn decision> <decision of the written model> <366 features>\n")
            for k, i in enumerate(pick):
                f.write("%.17g %.17g " % (d_sklearn[k], d[k]) + " ".join("%.9g" % v for v in x[i]) + "\n")
        print("wrote %s: largest |written - sklearn| decision %.2e" % (args.check, np.max(np.abs(d - d_sklearn))))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Trains the citrus paper's GMM-Bayes colour classifier (Sec. 2.2.2) on replay folders.

Foreground = truth label fruit (1); background = every other label. Each class gets a Gaussian
mixture on RGB fitted by EM (scikit-learn GaussianMixture, full covariances, 5 components each as
in the paper); the foreground prior is the share of fruit pixels in the training frames. Writes the
plain text file that algorithms/segmentation/gmm/gmm_model.hpp reads.

With --held-out DIR it also reports, on the pixels of those folders: per-class IoU and mIoU of the
exact classifier, and how many pixels change class when the posterior is evaluated through the
firmware's lookup table (at the centre of each quantisation bin) for 4..8 bits per channel.

  /usr/bin/python3 tools/gmm/train_gmm.py --out models/gmm/citrus.gmm --crop citrus \
      /tmp/gmm-train-a /tmp/gmm-train-b --held-out /tmp/gmm-held
"""
import argparse
import json
import os
import sys

import numpy as np
from PIL import Image
from sklearn.mixture import GaussianMixture


def frames_of(folder):
    with open(os.path.join(folder, "manifest.json")) as f:
        manifest = json.load(f)
    for fr in manifest["frames"]:
        if "labels" not in fr:
            continue
        colour = np.asarray(Image.open(os.path.join(folder, fr["colour"])).convert("RGB"))
        labels = np.asarray(Image.open(os.path.join(folder, fr["labels"])))
        yield colour.reshape(-1, 3), labels.reshape(-1)


def sample(folders, per_frame, rng):
    fg, bg = [], []
    n_fg = n_all = 0
    for folder in folders:
        for colour, labels in frames_of(folder):
            is_fg = labels == 1
            n_fg += int(is_fg.sum())
            n_all += labels.size
            for mask, out in ((is_fg, fg), (~is_fg, bg)):
                idx = np.flatnonzero(mask)
                if idx.size > per_frame:
                    idx = rng.choice(idx, per_frame, replace=False)
                out.append(colour[idx].astype(np.float64))
    return np.concatenate(fg), np.concatenate(bg), n_fg / n_all


def fit(x, components, seed):
    gmm = GaussianMixture(n_components=components, covariance_type="full", max_iter=500,
                          n_init=2, reg_covar=1e-2, random_state=seed)
    gmm.fit(x)
    return gmm


def write_model(path, crop, prior, fg, bg, note):
    with open(path, "w") as f:
        f.write("# GMM-Bayes colour classifier (citrus paper Sec. 2.2.2), RGB 0..255.\n")
        for line in note:
            f.write("# " + line + "\n")
        f.write("pickline-gmm 1\n")
        f.write("crop %s\n" % crop)
        f.write("prior_foreground %.9g\n" % prior)
        for name, g in (("foreground", fg), ("background", bg)):
            f.write("%s %d\n" % (name, g.n_components))
            w = g.weights_ / g.weights_.sum()
            for j in range(g.n_components):
                cov = (g.covariances_[j] + g.covariances_[j].T) / 2.0
                vals = [w[j]] + list(g.means_[j]) + list(cov.reshape(-1))
                f.write("component " + " ".join("%.12g" % v for v in vals) + "\n")


def posterior(fg, bg, prior, x):
    lf = fg.score_samples(x) + np.log(prior)
    lb = bg.score_samples(x) + np.log(1.0 - prior)
    return 1.0 / (1.0 + np.exp(lb - lf))


def held_out_report(folders, fg, bg, prior, threshold):
    # Exact posterior for every distinct colour, then per-bit table decisions from bin centres.
    conf = np.zeros((2, 2), dtype=np.int64)
    lut_changed = {b: 0 for b in range(4, 9)}
    lut_conf = {b: np.zeros((2, 2), dtype=np.int64) for b in range(4, 9)}
    tables = {}
    for b in range(4, 8):
        step = 1 << (8 - b)
        levels = np.arange(1 << b) * step + (step - 1) / 2.0
        grid = np.stack(np.meshgrid(levels, levels, levels, indexing="ij"), -1).reshape(-1, 3)
        tables[b] = posterior(fg, bg, prior, grid) >= threshold
    total = 0
    for folder in folders:
        for colour, labels in frames_of(folder):
            codes = (colour[:, 0].astype(np.int64) << 16) | (colour[:, 1].astype(np.int64) << 8) | colour[:, 2]
            uniq, inv = np.unique(codes, return_inverse=True)
            uc = np.stack([uniq >> 16, (uniq >> 8) & 255, uniq & 255], -1)
            exact = (posterior(fg, bg, prior, uc.astype(np.float64)) >= threshold)[inv]
            truth = labels == 1
            total += labels.size
            for t in (0, 1):
                for p in (0, 1):
                    conf[t, p] += int(np.sum((truth == t) & (exact == p)))
            for b in range(4, 9):
                if b == 8:
                    pred = exact
                else:
                    s = 8 - b
                    idx = ((colour[:, 0] >> s).astype(np.int64) << (2 * b)) | \
                          ((colour[:, 1] >> s).astype(np.int64) << b) | (colour[:, 2] >> s)
                    pred = tables[b][idx]
                lut_changed[b] += int(np.sum(pred != exact))
                for t in (0, 1):
                    for p in (0, 1):
                        lut_conf[b][t, p] += int(np.sum((truth == t) & (pred == p)))

    def ious(c):
        iou_bg = c[0, 0] / (c[0, 0] + c[0, 1] + c[1, 0])
        iou_fg = c[1, 1] / (c[1, 1] + c[0, 1] + c[1, 0])
        return iou_bg, iou_fg, (iou_bg + iou_fg) / 2.0

    lines = []
    ib, i_f, m = ious(conf)
    lines.append("held-out pixels %d: exact classifier IoU background %.4f fruit %.4f mIoU %.4f" %
                 (total, ib, i_f, m))
    for b in range(4, 9):
        ib, i_f, m = ious(lut_conf[b])
        lines.append("  %d-bit table: %.5f %% of pixels differ from exact; IoU fruit %.4f mIoU %.4f" %
                     (b, 100.0 * lut_changed[b] / total, i_f, m))
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folders", nargs="+", help="training replay folders with truth labels")
    ap.add_argument("--out", required=True)
    ap.add_argument("--crop", required=True)
    ap.add_argument("--components", type=int, default=5, help="per class (paper: 5)")
    ap.add_argument("--per-frame", type=int, default=4000, help="pixels sampled per class and frame")
    ap.add_argument("--threshold", type=float, default=0.2, help="posterior threshold (paper: 0.2)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--held-out", nargs="*", default=[])
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    xf, xb, prior = sample(args.folders, args.per_frame, rng)
    fg = fit(xf, args.components, args.seed)
    bg = fit(xb, args.components, args.seed)
    note = ["trained by tools/gmm/train_gmm.py on %s" % " ".join(os.path.basename(f.rstrip("/")) for f in args.folders),
            "samples: %d foreground, %d background pixels; prior from all pixels" % (len(xf), len(xb))]
    if args.held_out:
        report = held_out_report(args.held_out, fg, bg, prior, args.threshold)
        note += ["held out: %s, threshold %.2f" % (" ".join(os.path.basename(f.rstrip("/")) for f in args.held_out),
                                                  args.threshold)] + report
        print("\n".join(report))
    write_model(args.out, args.crop, prior, fg, bg, note)
    print("wrote %s (prior %.4f)" % (args.out, prior))
    return 0


if __name__ == "__main__":
    sys.exit(main())

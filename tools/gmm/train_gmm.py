#!/usr/bin/python3
"""Trains the citrus paper's GMM-Bayes colour classifier (Sec. 2.2.2) on replay folders.

Foreground = truth label fruit (1); background = every other label. Each class gets a Gaussian
mixture on RGB (full covariances, 5 components each as in the paper) fitted by this tool's own EM
(k-means++ start from the seed, then EM until the mean log-likelihood changes by less than
--tol); the foreground prior is the share of fruit pixels in the training frames. Writes the
plain text file that algorithms/segmentation/gmm/gmm_model.hpp reads.

--check-sklearn runs scikit-learn's GaussianMixture from the same start with the same
regularisation and tolerance on each class and fails when a weight, mean or covariance differs
by more than 1e-6 (relative) or the log-likelihood by more than 1e-9 (tests/tools/gmm runs it).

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

import cv2
import numpy as np


def frames_of(folder):
    with open(os.path.join(folder, "manifest.json")) as f:
        manifest = json.load(f)
    for fr in manifest["frames"]:
        if "labels" not in fr:
            continue
        colour = cv2.imread(os.path.join(folder, fr["colour"]), cv2.IMREAD_COLOR)[:, :, ::-1]
        labels = cv2.imread(os.path.join(folder, fr["labels"]), cv2.IMREAD_UNCHANGED)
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


class Mixture:
    """Weights (k), means (k x 3), covariances (k x 3 x 3) of a full-covariance Gaussian mixture."""

    def __init__(self, weights, means, covariances):
        self.weights_ = weights
        self.means_ = means
        self.covariances_ = covariances
        self.n_components = len(weights)

    def log_components(self, x):
        # log(w_j N(x | mu_j, S_j)) for every sample and component, through the Cholesky factor.
        out = np.empty((x.shape[0], self.n_components))
        for j in range(self.n_components):
            chol = np.linalg.cholesky(self.covariances_[j])
            z = np.linalg.solve(chol, (x - self.means_[j]).T)
            log_det = 2.0 * np.sum(np.log(np.diag(chol)))
            out[:, j] = np.log(self.weights_[j]) - 0.5 * (3 * np.log(2 * np.pi) + log_det + np.sum(z * z, 0))
        return out

    def score_samples(self, x):
        lc = self.log_components(x)
        top = lc.max(1)
        return top + np.log(np.exp(lc - top[:, None]).sum(1))


def m_step(x, resp, reg):
    nk = resp.sum(0) + 10 * np.finfo(float).eps
    means = resp.T @ x / nk[:, None]
    covs = np.empty((len(nk), 3, 3))
    for j in range(len(nk)):
        d = x - means[j]
        covs[j] = (resp[:, j, None] * d).T @ d / nk[j] + reg * np.eye(3)
    return Mixture(nk / x.shape[0], means, covs)


def kmeans_start(x, k, rng, iterations=10):
    # k-means++ seeding, a few Lloyd steps, hard responsibilities.
    centres = [x[rng.integers(x.shape[0])]]
    for _ in range(1, k):
        d2 = np.min([np.sum((x - c) ** 2, 1) for c in centres], 0)
        centres.append(x[rng.choice(x.shape[0], p=d2 / d2.sum())])
    centres = np.array(centres)
    for _ in range(iterations):
        label = np.argmin(((x[:, None, :] - centres[None]) ** 2).sum(2), 1)
        for j in range(k):
            if np.any(label == j):
                centres[j] = x[label == j].mean(0)
    resp = np.zeros((x.shape[0], k))
    resp[np.arange(x.shape[0]), label] = 1.0
    return resp


def em(x, start, reg, tol, max_iter):
    """EM from the mixture `start`; returns the mixture, the last mean log-likelihood, iterations."""
    mix, prev = start, -np.inf
    for it in range(1, max_iter + 1):
        lc = mix.log_components(x)
        top = lc.max(1)
        log_norm = top + np.log(np.exp(lc - top[:, None]).sum(1))
        ll = float(log_norm.mean())
        mix = m_step(x, np.exp(lc - log_norm[:, None]), reg)
        if abs(ll - prev) < tol:
            return mix, ll, it
        prev = ll
    return mix, ll, max_iter


def fit(x, components, seed, reg, tol, max_iter, check):
    rng = np.random.default_rng(seed)
    start = m_step(x, kmeans_start(x, components, rng), reg)
    mix, ll, iters = em(x, start, reg, tol, max_iter)
    if check:
        try:
            from sklearn.mixture import GaussianMixture
        except ImportError:
            print("train_gmm: scikit-learn (python3-sklearn) is not installed: check skipped")
            sys.exit(77)
        ref = GaussianMixture(n_components=components, covariance_type="full", reg_covar=reg, tol=tol,
                              max_iter=max_iter, weights_init=start.weights_, means_init=start.means_,
                              precisions_init=np.linalg.inv(start.covariances_))
        ref.fit(x)
        worst = max(np.max(np.abs(a - b) / (np.abs(b) + 1e-3)) for a, b in
                    ((mix.weights_, ref.weights_), (mix.means_, ref.means_), (mix.covariances_, ref.covariances_)))
        ll_ref = float(ref.score(x))
        ll_own = float(mix.score_samples(x).mean())
        print("sklearn check: %d samples, %d iterations (sklearn %d), largest relative parameter "
              "difference %.2e, log-likelihood %.9f vs sklearn %.9f" %
              (x.shape[0], iters, ref.n_iter_, worst, ll_own, ll_ref))
        if iters != ref.n_iter_ or worst > 1e-6 or abs(ll_own - ll_ref) > 1e-9:
            raise SystemExit("train_gmm: EM differs from scikit-learn's GaussianMixture")
    return mix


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
    with np.errstate(over="ignore"):  # exp overflow is a posterior of 0, as intended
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
    ap.add_argument("--reg", type=float, default=1.0,
                    help="added to each covariance's diagonal (1: colours are integers, a lone "
                         "saturated colour must not become a zero-width component)")
    ap.add_argument("--tol", type=float, default=1e-4, help="EM stops when the mean log-likelihood changes less")
    ap.add_argument("--max-iter", type=int, default=300)
    ap.add_argument("--check-sklearn", action="store_true", help="compare the EM with scikit-learn's")
    ap.add_argument("--held-out", nargs="*", default=[])
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    xf, xb, prior = sample(args.folders, args.per_frame, rng)
    fg = fit(xf, args.components, args.seed, args.reg, args.tol, args.max_iter, args.check_sklearn)
    bg = fit(xb, args.components, args.seed + 1, args.reg, args.tol, args.max_iter, args.check_sklearn)
    note = ["trained by tools/gmm/train_gmm.py (seed %d, %d components per class, reg %g, tol %g) on %s" % (args.seed, args.components, args.reg, args.tol, " ".join(os.path.basename(f.rstrip("/")) for f in args.folders)),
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

#!/usr/bin/python3
"""Trains, exports, scores and times the demo far-range litchi detector that the bunch_survey
profile runs through OpenCV dnn (models/det/README.md).

  generate   renders the training and evaluation far views with pickline-scenegen (D435i,
             1280x720, three lights; seeds listed by `generate --list`)
  train      trains on far-view replay folders, checkpointing every epoch, then exports ONNX,
             checks OpenCV dnn against PyTorch and writes the card
  score      AP (eq. 8), precision and recall at the card's confidence, on replay folders,
             through OpenCV dnn with the firmware's preprocessing, decoding and NMS
  time       OpenCV dnn forward time on one thread (median of --runs)
  survey     runs `pickline --profile bunch_survey` on replay folders and scores its bunches
             against the truth bunches (survey.py: precision, recall, fruit count, approach
             point, separation against the gap)

  /usr/bin/python3 tools/dettrain/dettrain.py generate --scenegen build/host-release/tools/scenegen/pickline-scenegen --out /tmp/dettrain
  /usr/bin/python3 tools/dettrain/dettrain.py train --train /tmp/dettrain/train-* --out models/det/demo-det.onnx
  /usr/bin/python3 tools/dettrain/dettrain.py score --model models/det/demo-det.onnx /tmp/dettrain/eval-*
  /usr/bin/python3 tools/dettrain/dettrain.py survey --pickline build/host-release/firmware/app/pickline \
      --config board/host-replay/bunch_survey.toml --out /tmp/dettrain/survey /tmp/dettrain/eval-*
"""
import argparse
import os
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(1, os.path.join(HERE, "..", "segtrain"))  # its ONNX export for OpenCV 4.6

import cv2  # noqa: E402
import numpy as np  # noqa: E402

import boxes  # noqa: E402
import detcard  # noqa: E402

LIGHTS = ("overcast", "sunny", "backlit")
# Far views, D435i. Seeds no test and no other model uses (tests and models use 1-303, 2024,
# 5101-5302, 6000-6212, 7001, 7101, 7500-7712, 31337): training 8101-8106, evaluation 8601-8603,
# lights rotating over the sequences.
SPLITS = {"train": (8101, 6), "eval": (8601, 3)}


def split_folders(root, split):
    first, count = SPLITS[split]
    return [(os.path.join(root, "%s-s%d-%s" % (split, first + i, LIGHTS[i % 3])), first + i, LIGHTS[i % 3])
            for i in range(count)]


def cmd_generate(args):
    frames = {"train": args.train_frames, "eval": args.eval_frames}
    for split in SPLITS:
        for folder, seed, light in split_folders(args.out, split):
            cmd = [args.scenegen, "--crop", "litchi", "--view", "far", "--sensor", "d435i", "--light", light,
                   "--seed", str(seed), "--frames", str(frames[split]), "--out", folder, "--quiet"]
            print(" ".join(cmd), flush=True)
            if not args.list and not os.path.exists(os.path.join(folder, "manifest.json")):
                subprocess.run(cmd, check=True)
    return 0


# ---------------------------------------------------------------------------------------------
# Training data: network-size images and stride-4 target grids


def frame_targets(truth_boxes, ignored, card, colour_w, colour_h, stride):
    """Grids of the network's cells: obj (1 positive, 0 negative, -1 ignored) and the box of each
    positive cell (centre offset from the cell centre, width, height; input px). A fruit is
    assigned to the cell holding its box centre; two in one cell: the larger box wins."""
    inp = card["input"]
    ny, nx = inp["height"] // stride, inp["width"] // stride
    sx, sy, ox, oy = boxes.box_mapping(colour_w, colour_h, card)
    obj = np.zeros((ny, nx), np.int8)
    box = np.zeros((ny, nx, 4), np.float32)
    area = np.zeros((ny, nx), np.float32)

    def cells(b):
        x0, y0, x1, y1 = b[:, 0] / sx + ox, b[:, 1] / sy + oy, b[:, 2] / sx + ox, b[:, 3] / sy + oy
        cx, cy, w, h = 0.5 * (x0 + x1), 0.5 * (y0 + y1), x1 - x0, y1 - y0
        gx = np.clip((cx // stride).astype(int), 0, nx - 1)
        gy = np.clip((cy // stride).astype(int), 0, ny - 1)
        return cx, cy, w, h, gx, gy

    cx, cy, w, h, gx, gy = cells(ignored)
    obj[gy, gx] = -1
    cx, cy, w, h, gx, gy = cells(truth_boxes)
    for i in range(len(truth_boxes)):
        if w[i] * h[i] > area[gy[i], gx[i]]:
            area[gy[i], gx[i]] = w[i] * h[i]
            obj[gy[i], gx[i]] = 1
            box[gy[i], gx[i]] = (cx[i] - (gx[i] + 0.5) * stride, cy[i] - (gy[i] + 0.5) * stride, w[i], h[i])
    return obj, box


def load_set(folders, card, stride, floor):
    images, objs, bxs, names = [], [], [], []
    for folder in folders:
        for name, colour, truth, inst in boxes.far_frames(folder):
            keep, ignore = boxes.fruit_boxes(truth, inst, floor)
            h, w = colour.shape[:2]
            obj, box = frame_targets(keep, ignore, card, w, h, stride)
            images.append(boxes.network_image(colour, card))
            objs.append(obj)
            bxs.append(box)
            names.append(name)
    if not images:
        raise SystemExit("dettrain: no far-view truth frames in %s" % " ".join(folders))
    return np.stack(images), np.stack(objs), np.stack(bxs), names


def random_windows(images, objs, bxs, frames, size, stride, rng):
    """One size x size window per listed frame, at a multiple of 8 px (the backbone's coarsest
    stride, so features and cells line up as in the whole frame), with a random horizontal flip."""
    _, h, w, _ = images.shape
    ys = rng.integers(0, (h - size) // 8 + 1, len(frames)) * 8
    xs = rng.integers(0, (w - size) // 8 + 1, len(frames)) * 8
    c = size // stride
    xb = np.stack([images[f, y:y + size, x:x + size] for f, y, x in zip(frames, ys, xs)])
    ob = np.stack([objs[f, y // stride:y // stride + c, x // stride:x // stride + c] for f, y, x in zip(frames, ys, xs)])
    bb = np.stack([bxs[f, y // stride:y // stride + c, x // stride:x // stride + c] for f, y, x in zip(frames, ys, xs)])
    flip = rng.random(len(frames)) < 0.5
    xb[flip] = xb[flip, :, ::-1]
    ob[flip] = ob[flip, :, ::-1]
    bb[flip] = bb[flip, :, ::-1]
    bb[flip, :, :, 0] *= -1.0
    return xb, ob, bb


def colour_jitter(images, rng):
    """A mild gain per channel and offset per image (as tools/segtrain): orchard light varies more
    than the three generated lights."""
    x = images.astype(np.float32)
    gain = rng.uniform(0.8, 1.2, (len(x), 1, 1, 3)) * rng.uniform(0.85, 1.15, (len(x), 1, 1, 1))
    offset = rng.uniform(-15.0, 15.0, (len(x), 1, 1, 1))
    return np.round(np.clip(x * gain + offset, 0.0, 255.0)).astype(np.uint8)


# ---------------------------------------------------------------------------------------------
# Training


def diou(torch, pred, target):
    """Distance-IoU of boxes (cx, cy, w, h) [n, 4]: IoU minus the squared centre distance over the
    squared diagonal of the enclosing box (Zheng et al. 2020), which gives a gradient to boxes that
    do not overlap yet."""
    p0, p1 = pred[:, :2] - pred[:, 2:] / 2, pred[:, :2] + pred[:, 2:] / 2
    t0, t1 = target[:, :2] - target[:, 2:] / 2, target[:, :2] + target[:, 2:] / 2
    inter = (torch.min(p1, t1) - torch.max(p0, t0)).clamp(min=0).prod(1)
    union = pred[:, 2:].prod(1) + target[:, 2:].prod(1) - inter + 1e-7
    diag = ((torch.max(p1, t1) - torch.min(p0, t0)) ** 2).sum(1) + 1e-7
    return inter / union - ((pred[:, :2] - target[:, :2]) ** 2).sum(1) / diag


def loss_fn(torch, logits, obj_t, box_t, stride, weights):
    """Objectness BCE over the positive and negative cells, summed and divided by the positives
    (RetinaNet's normalisation); (1 - DIoU) of the positive cells' boxes; class BCE on positives
    (one class: it learns to say litchi where there is an object)."""
    from detnet import decode_logits
    pred, obj_logit, cls_logit = decode_logits(logits)
    pos = obj_t == 1
    valid = obj_t >= 0
    npos = max(int(pos.sum()), 1)
    obj_loss = torch.nn.functional.binary_cross_entropy_with_logits(
        obj_logit[valid], pos[valid].float(), reduction="sum") / npos
    if int(pos.sum()) == 0:
        return obj_loss, float(obj_loss), 0.0
    ny, nx = obj_t.shape[1:]
    yv, xv = torch.meshgrid(torch.arange(ny), torch.arange(nx), indexing="ij")
    centre = torch.stack([(xv + 0.5) * stride, (yv + 0.5) * stride], -1).float()
    target = box_t.clone()
    target[..., 0:2] = target[..., 0:2] + centre
    box_loss = (1.0 - diou(torch, pred[pos], target[pos])).mean()
    cls_loss = torch.nn.functional.binary_cross_entropy_with_logits(cls_logit[pos], torch.ones_like(cls_logit[pos]))
    total = obj_loss + weights[0] * box_loss + weights[1] * cls_loss
    return total, float(obj_loss), float(box_loss)


def cmd_train(args):
    import torch
    import net as segnet
    from detnet import STRIDE, DetNet, parameter_count

    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    torch.set_num_threads(args.threads)
    cv2.setNumThreads(1)
    card = detcard.card_dict(rows=(args.width // STRIDE) * (args.height // STRIDE), width=args.width,
                             height=args.height)
    t0 = time.time()
    images, objs, bxs, names = load_set(args.train, card, STRIDE, args.floor)
    print("training frames %d, %d fruits of >= %d visible px (%.0f s to load)" %
          (len(images), int((objs == 1).sum()), args.floor, time.time() - t0), flush=True)
    val = None
    if args.val:
        val = [f for f in boxes.far_frames(args.val[0])][:args.val_frames]

    model = DetNet(args.width, args.height, tuple(int(v) for v in args.widths.split(",")))
    print("parameters %d" % parameter_count(model), flush=True)
    total = args.epochs * args.steps_per_epoch
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=total, pct_start=0.1)
    epoch = 0
    if args.checkpoint and os.path.exists(args.checkpoint):
        state = torch.load(args.checkpoint)
        if state["argv"] != sys.argv[1:]:
            raise SystemExit("dettrain: %s was written by another command line:\n  %s" %
                             (args.checkpoint, state["argv"]))
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["opt"])
        sched.load_state_dict(state["sched"])
        torch.set_rng_state(state["torch_rng"])
        rng.bit_generator.state = state["numpy_rng"]
        epoch = state["epoch"]
        print("resumed from %s after epoch %d" % (args.checkpoint, epoch), flush=True)

    start = time.time()
    model.train()
    while epoch < args.epochs:
        t0 = time.time()
        order = rng.permutation(np.resize(np.arange(len(images)), args.steps_per_epoch * args.batch))
        sums = np.zeros(3)
        for step in range(args.steps_per_epoch):
            frames = order[step * args.batch:(step + 1) * args.batch]
            xb, ob, bb = random_windows(images, objs, bxs, frames, args.crop, STRIDE, rng)
            x = torch.from_numpy(boxes.blob(colour_jitter(xb, rng), card))
            loss, lo, lb = loss_fn(torch, model(x), torch.from_numpy(ob.astype(np.int64)),
                                   torch.from_numpy(np.ascontiguousarray(bb)), STRIDE, (args.box_weight, 0.25))
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            sums += (float(loss), lo, lb)
        epoch += 1
        line = "epoch %d/%d loss %.4f (objectness %.4f, 1 - DIoU %.4f) lr %.2e %.0f s" % (
            epoch, args.epochs, *(sums / args.steps_per_epoch), sched.get_last_lr()[0], time.time() - t0)
        if val is not None and (epoch % args.val_every == 0 or epoch == args.epochs):
            line += "; validation AP %.4f" % torch_ap(torch, model, val, card, args.floor)
        print(line, flush=True)
        if args.checkpoint:
            tmp = args.checkpoint + ".tmp"
            torch.save({"argv": sys.argv[1:], "epoch": epoch, "model": model.state_dict(), "opt": opt.state_dict(),
                        "sched": sched.state_dict(), "torch_rng": torch.get_rng_state(),
                        "numpy_rng": rng.bit_generator.state}, tmp)
            os.replace(tmp, args.checkpoint)
    print("training %.0f s in this run" % (time.time() - start), flush=True)

    model.eval()
    segnet.export_onnx(model, args.width, args.height, args.out, opset=args.opset, output_name="output0")
    check = boxes.blob(images[len(images) // 2][None], card)
    with torch.no_grad():
        ref = model(torch.from_numpy(check)).numpy()
    net = cv2.dnn.readNetFromONNX(args.out)
    net.setInput(check)
    got = net.forward()
    diff_box = float(np.max(np.abs(got[..., :4] - ref[..., :4])))
    diff_score = float(np.max(np.abs(got[..., 4:] - ref[..., 4:])))
    print("OpenCV dnn against PyTorch on one input: largest |difference| %.3g px (boxes), %.3g (scores); shape %s" %
          (diff_box, diff_score, "x".join(map(str, got.shape))), flush=True)
    if got.shape != ref.shape or diff_box > args.tolerance_px or diff_score > args.tolerance:
        raise SystemExit("dettrain: OpenCV dnn differs from PyTorch by more than the tolerance")
    provenance = {"trained_on": "%d far-view frames (pickline-scenegen --crop litchi --view far --sensor d435i): %s; "
                                "truth boxes of fruits with >= %d visible px" %
                                (len(images), ", ".join(os.path.basename(f.rstrip("/")) for f in args.train),
                                 args.floor),
                  "command": "/usr/bin/python3 tools/dettrain/dettrain.py " + " ".join(shlex.quote(a) for a in sys.argv[1:]),
                  "seed": args.seed}
    path = detcard.write_card(args.out, card, provenance)
    print("wrote %s (%d bytes) and %s" % (args.out, os.path.getsize(args.out), path), flush=True)
    return 0


def torch_ap(torch, model, frames, card, floor):
    model.eval()
    scored = []
    with torch.no_grad():
        for _, colour, truth, inst in frames:
            x = boxes.blob(boxes.network_image(colour, card)[None], card)
            rows = model(torch.from_numpy(x)).numpy()[0]
            scored.append(score_frame(rows, colour.shape[1], colour.shape[0], card, truth, inst, floor))
    model.train()
    return pooled(scored)[0]


# ---------------------------------------------------------------------------------------------
# Scoring


CURVE_CONFIDENCE = 0.001  # YOLOv5 val.py's conf_thres: the curve runs down to this score


def score_frame(rows, colour_w, colour_h, card, truth, instances, floor):
    det = boxes.decode(rows, colour_w, colour_h, card, confidence=CURVE_CONFIDENCE)
    keep, ignore = boxes.fruit_boxes(truth, instances, floor)
    return boxes.match_frame(det, keep, ignore, 0.5)


def pooled(scored):
    scores = np.concatenate([s for s, _, _ in scored]) if scored else np.zeros(0)
    tp = np.concatenate([t for _, t, _ in scored]) if scored else np.zeros(0, bool)
    n = sum(k for _, _, k in scored)
    return boxes.average_precision(scores, tp, n), scores, tp, n


def cmd_score(args):
    cv2.setNumThreads(args.threads)
    card = detcard.read_card(args.model)
    net = cv2.dnn.readNetFromONNX(args.model)
    scored, frames = [], 0
    for folder in args.folders:
        for name, colour, truth, inst in boxes.far_frames(folder):
            net.setInput(boxes.blob(boxes.network_image(colour, card)[None], card))
            rows = net.forward()[0]
            scored.append(score_frame(rows, colour.shape[1], colour.shape[0], card, truth, inst, args.floor))
            frames += 1
    ap, scores, tp, n = pooled(scored)
    conf = card["output"]["confidence"]
    p, r, ntp, nfp = boxes.precision_recall_at(scores, tp, n, conf)
    print("%d frames, %d truth fruits (visible px >= %d), IoU 0.5" % (frames, n, args.floor))
    print("AP (eq. 8, all-point interpolation, detections down to score %g): %.4f" % (CURVE_CONFIDENCE, ap))
    print("at the card's confidence %g: precision %.4f recall %.4f (%d true, %d false positives, %d missed)" %
          (conf, p, r, ntp, nfp, n - ntp))
    return 0


def cmd_time(args):
    cv2.setNumThreads(1)
    card = detcard.read_card(args.model)
    net = cv2.dnn.readNetFromONNX(args.model)
    colour = np.random.default_rng(1).integers(0, 256, (args.colour_height, args.colour_width, 3), dtype=np.uint8)
    x = boxes.blob(boxes.network_image(colour, card)[None], card)
    load = os.getloadavg()[0]
    net.setInput(x)
    for _ in range(args.warmup):
        net.forward()
    wall, cpu = [], []
    for _ in range(args.runs):
        t, c = time.perf_counter(), time.process_time()
        net.setInput(x)
        net.forward()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    ms = lambda v: "median %.2f ms, min %.2f, max %.2f" % (1e3 * np.median(v), 1e3 * min(v), 1e3 * max(v))
    print("OpenCV %s dnn, 1 thread, input %dx%d, %d runs after %d warm-up; load average %.2f before, %.2f after" %
          (cv2.__version__, card["input"]["width"], card["input"]["height"], args.runs, args.warmup, load,
           os.getloadavg()[0]))
    print("  setInput + forward: wall %s; CPU %s" % (ms(wall), ms(cpu)))
    return 0


def cmd_survey(args):
    import survey
    os.makedirs(args.out, exist_ok=True)
    runs = []
    for folder in args.folders:
        targets = os.path.join(args.out, os.path.basename(folder.rstrip("/")) + ".targets.jsonl")
        if args.rerun or not os.path.exists(targets):
            cmd = [args.pickline, "--config", args.config, "--profile", "bunch_survey", "--replay", folder,
                   "--targets-out", targets, "--profile-out", targets.replace(".targets.jsonl", ".profile.json")]
            print(" ".join(cmd), flush=True)
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        runs.append((folder, targets))
    score = survey.score_run(runs, share=args.share, floor=args.floor)
    print("\n".join(score.lines()))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)

    g = sub.add_parser("generate", help="render the far-view replay folders")
    g.add_argument("--scenegen", required=True, help="the pickline-scenegen executable")
    g.add_argument("--out", required=True, help="folder for the replay folders (e.g. under /tmp)")
    g.add_argument("--train-frames", type=int, default=40)
    g.add_argument("--eval-frames", type=int, default=40)
    g.add_argument("--list", action="store_true", help="print the commands only")

    t = sub.add_parser("train", help="train, export, check, write the card")
    t.add_argument("--train", nargs="+", required=True, help="far-view replay folders with truth")
    t.add_argument("--val", nargs="*", default=[], help="a replay folder for monitoring (AP every --val-every)")
    t.add_argument("--val-frames", type=int, default=8)
    t.add_argument("--val-every", type=int, default=5)
    t.add_argument("--out", required=True, help="the ONNX file; its card is written beside it")
    t.add_argument("--checkpoint", help="saved after every epoch; an existing one is resumed")
    t.add_argument("--width", type=int, default=detcard.WIDTH, help="network input width (multiple of 8)")
    t.add_argument("--height", type=int, default=detcard.HEIGHT, help="network input height (multiple of 8)")
    t.add_argument("--floor", type=int, default=boxes.VISIBLE_FLOOR, help="visible px of a truth fruit")
    t.add_argument("--widths", default="12,24,48", help="channels at strides 2, 4 and 8")
    t.add_argument("--epochs", type=int, default=32)
    t.add_argument("--steps-per-epoch", type=int, default=100)
    t.add_argument("--batch", type=int, default=12, help="windows per step")
    t.add_argument("--crop", type=int, default=160, help="window side (multiple of 8)")
    t.add_argument("--lr", type=float, default=6e-3, help="peak of the one-cycle schedule")
    t.add_argument("--weight-decay", type=float, default=1e-4)
    t.add_argument("--box-weight", type=float, default=2.0, help="weight of (1 - DIoU)")
    t.add_argument("--seed", type=int, default=1)
    t.add_argument("--threads", type=int, default=1, help="torch threads")
    t.add_argument("--opset", type=int, default=11)
    t.add_argument("--tolerance", type=float, default=1e-4, help="OpenCV dnn against PyTorch, scores")
    t.add_argument("--tolerance-px", type=float, default=1e-2, help="OpenCV dnn against PyTorch, boxes (px)")

    s = sub.add_parser("score", help="AP, precision and recall on far-view replay folders")
    s.add_argument("--model", required=True)
    s.add_argument("folders", nargs="+")
    s.add_argument("--floor", type=int, default=boxes.VISIBLE_FLOOR, help="visible px of a truth fruit")
    s.add_argument("--threads", type=int, default=1)

    m = sub.add_parser("time", help="OpenCV dnn time per frame on one thread")
    m.add_argument("--model", required=True)
    m.add_argument("--runs", type=int, default=50)
    m.add_argument("--warmup", type=int, default=5)
    m.add_argument("--colour-width", type=int, default=1280)
    m.add_argument("--colour-height", type=int, default=720)

    v = sub.add_parser("survey", help="pickline --profile bunch_survey on replay folders, bunches scored")
    v.add_argument("--pickline", required=True, help="the pickline executable")
    v.add_argument("--config", required=True, help="its configuration (with [bunch_survey] detector_model)")
    v.add_argument("--out", required=True, help="folder for the targets files (an existing one is reused)")
    v.add_argument("--rerun", action="store_true", help="run the firmware even when a targets file exists")
    v.add_argument("--share", type=float, default=0.5,
                   help="a predicted bunch matches a truth bunch holding this share of its visible fruits")
    v.add_argument("--floor", type=int, default=boxes.VISIBLE_FLOOR, help="visible px of a truth fruit")
    v.add_argument("folders", nargs="+")

    args = ap.parse_args()
    return {"generate": cmd_generate, "train": cmd_train, "score": cmd_score, "time": cmd_time,
            "survey": cmd_survey}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Trains, exports, evaluates and times the background / fruit / twig segmentation model that the
firmware's DNN segmenter runs through OpenCV dnn (models/seg/README.md).

  generate   renders the training and held-out replay folders with pickline-scenegen
             (all three crops, both sensors, three lights; seeds listed by `generate --list`)
  train      trains on replay folders and/or LabelMe folders, checkpointing every epoch, then
             exports ONNX, checks OpenCV dnn against PyTorch, writes the card and the fixture
  evaluate   per-class IoU and mIoU of an exported model at colour resolution (the output labels
             upscaled nearest to the colour size) on held-out folders; optionally writes the
             predicted label maps and scores them with pickline-evaluate too
  time       OpenCV dnn forward time on one thread (median of --runs)
  rasterise  writes the label maps of a LabelMe folder as PNGs (to look at them)

  /usr/bin/python3 tools/segtrain/train.py generate --scenegen build/host-release/tools/scenegen/pickline-scenegen --out /tmp/segtrain
  /usr/bin/python3 tools/segtrain/train.py train --train /tmp/segtrain/train-* \
      --val scenes/litchi-kinect-v2 scenes/guava-d435i scenes/citrus-d435i \
      --out models/seg/demo-seg.onnx --fixture tests/data/segmentation/demo-seg-fixture \
      --checkpoint /tmp/segtrain/demo-seg-e48-c80.ckpt --epochs 48 --crop 80
  /usr/bin/python3 tools/segtrain/train.py evaluate --model models/seg/demo-seg.onnx /tmp/segtrain/held-*
"""
import argparse
import json
import os
import shlex
import subprocess
import sys
import time

import cv2
import numpy as np

import card as model_card
import labelme
import samples
from classes import CLASSES

CROPS = ("litchi", "guava", "citrus")
SENSORS = ("kinect-v2", "d435i")
LIGHTS = ("overcast", "sunny", "backlit")
# Seeds no test uses (tests and other models use 1-303, 2024, 5101-5302, 7001, 31337), seed =
# base + 100 * crop + 10 * sensor + light. Training has every crop, sensor and light; held-out
# has every crop and sensor, each under one light (rotating, so all three occur). Validation
# during training (monitoring only) can use the bundled scenes/ folders, seeds of their own.
SPLITS = {"train": 6000, "held": 7500}


def split_folders(root, split):
    out = []
    for c, crop in enumerate(CROPS):
        for s, sensor in enumerate(SENSORS):
            lights = range(len(LIGHTS)) if split == "train" else [(c + s + 1) % len(LIGHTS)]
            for l in lights:
                seed = SPLITS[split] + 100 * c + 10 * s + l
                out.append((os.path.join(root, "%s-%s-%s-%s-s%d" % (split, crop, sensor, LIGHTS[l], seed)),
                            crop, sensor, LIGHTS[l], seed))
    return out


def cmd_generate(args):
    frames = {"train": args.train_frames, "held": args.held_frames}
    for split in SPLITS:
        for folder, crop, sensor, light, seed in split_folders(args.out, split):
            cmd = [args.scenegen, "--crop", crop, "--sensor", sensor, "--light", light, "--seed", str(seed),
                   "--frames", str(frames[split]), "--out", folder, "--quiet"]
            print(" ".join(cmd), flush=True)
            # A folder is complete once its manifest is written: an interrupted run resumes.
            if not args.list and not os.path.exists(os.path.join(folder, "manifest.json")):
                subprocess.run(cmd, check=True)
    return 0


# ---------------------------------------------------------------------------------------------
# Data


def load_sets(replay_folders, labelme_folders, class_map, width, height, keep_full):
    """Network inputs (N x height x width x 3 uint8), class fractions at output size
    (N x C x height x width float16) and, with keep_full, the colour-size label maps."""
    images, targets, full, names = [], [], [], []

    def add(name, colour, labels):
        images.append(samples.network_input(colour, width, height))
        targets.append(samples.class_fractions(labels, width, height).astype(np.float16))
        if keep_full:
            full.append(labels)
        names.append(name)

    for folder in replay_folders:
        for name, colour, labels in samples.replay_frames(folder):
            add(name, colour, labels)
    for folder in labelme_folders:
        for name, colour, labels in samples.labelme_frames(folder, class_map):
            add(name, colour, labels)
    if not images:
        raise SystemExit("segtrain: no labelled frames in %s" % " ".join(replay_folders + labelme_folders))
    return np.stack(images), np.stack(targets), full, names


def normalise(images_uint8):
    """N x H x W x 3 uint8 RGB -> N x 3 x H x W float32 as the card prescribes."""
    x = images_uint8.astype(np.float32) * np.float32(model_card.SCALE)
    x = (x - np.asarray(model_card.MEAN, np.float32)) / np.asarray(model_card.STD, np.float32)
    return np.ascontiguousarray(x.transpose(0, 3, 1, 2))


def random_crops(images, targets, frames, size, rng):
    """One size x size window per listed frame, anywhere in it: the network is fully
    convolutional, and a batch of windows from many frames costs a fraction of whole frames."""
    _, h, w, _ = images.shape
    ys = rng.integers(0, h - size + 1, len(frames))
    xs = rng.integers(0, w - size + 1, len(frames))
    xb = np.stack([images[f, y:y + size, x:x + size] for f, y, x in zip(frames, ys, xs)])
    yb = np.stack([targets[f, :, y:y + size, x:x + size] for f, y, x in zip(frames, ys, xs)])
    return xb, yb


def augment(images, targets, rng):
    """Horizontal flips (trees have no left or right) and a mild per-image gain and offset per
    channel (light varies more in an orchard than between the three generated lights)."""
    images = images.astype(np.float32)
    flip = rng.random(len(images)) < 0.5
    images[flip] = images[flip, :, ::-1]
    targets = targets.copy()
    targets[flip] = targets[flip, :, :, ::-1]
    gain = rng.uniform(0.8, 1.2, (len(images), 1, 1, 3)) * rng.uniform(0.9, 1.1, (len(images), 1, 1, 1))
    offset = rng.uniform(-12.0, 12.0, (len(images), 1, 1, 1))
    images = np.clip(images * gain + offset, 0.0, 255.0)
    return np.round(images).astype(np.uint8), targets


# ---------------------------------------------------------------------------------------------
# Training


def class_weights(targets, power):
    """(1 / class frequency) ** power, scaled so that the pixel-weighted mean weight is 1."""
    freq = targets.astype(np.float64).mean((0, 2, 3))
    freq = np.maximum(freq, 1e-6)
    w = freq ** -power
    return w / float((w * freq).sum()), freq


def loss_fn(torch, logits, target, weights, dice_weight):
    """Class-weighted cross-entropy against the class fractions, plus (1 - soft Dice) of the
    foreground classes over the batch: the Dice term counts a twig's pixels against its own
    size, not against the whole image's, which is what keeps a 2-pixel twig from being dropped."""
    logp = torch.log_softmax(logits, 1)
    ce = -(target * logp * weights[None, :, None, None]).sum(1).mean()
    if dice_weight == 0.0:
        return ce
    p = logp.exp()
    dims = (0, 2, 3)
    inter = (p * target).sum(dims)
    dice = (2.0 * inter + 1.0) / (p.sum(dims) + target.sum(dims) + 1.0)
    return ce + dice_weight * (1.0 - dice[1:].mean())


def evaluate_torch(torch, model, images, full_labels):
    model.eval()
    conf = np.zeros((len(CLASSES), len(CLASSES)), np.int64)
    with torch.no_grad():
        for i in range(len(images)):
            logits = model(torch.from_numpy(normalise(images[i:i + 1])))[0].numpy()
            pred = np.argmax(logits, 0).astype(np.uint8)
            h, w = full_labels[i].shape
            conf += samples.confusion(full_labels[i], samples.labels_at_colour_size(pred, w, h))
    model.train()
    return conf


def iou_text(conf):
    iou = samples.ious(conf)
    parts = ["%s %.4f" % (name, v) for name, v in zip(CLASSES, iou)]
    return "IoU " + " ".join(parts) + " mIoU %.4f" % np.nanmean(iou)


def cmd_train(args):
    import torch
    from net import SegNet, export_onnx, parameter_count

    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    rng = np.random.default_rng(args.seed)
    torch.set_num_threads(args.threads)
    cv2.setNumThreads(1)
    if args.labelme and not args.class_map:
        raise SystemExit("segtrain: --labelme needs --class-map")
    class_map = labelme.parse_class_map(args.class_map) if args.labelme else {}
    w, h = args.width, args.height
    t0 = time.time()
    images, targets, _, _ = load_sets(args.train, args.labelme, class_map, w, h, False)
    val_images, _, val_full, _ = load_sets(args.val, [], {}, w, h, True) if args.val else (None, None, None, None)
    weights, freq = class_weights(targets, args.weight_power)
    print("training frames %d (%.0f s to load); class shares %s; loss weights %s" %
          (len(images), time.time() - t0, " ".join("%.4f" % f for f in freq),
           " ".join("%.3f" % v for v in weights)), flush=True)

    model = SegNet(classes=len(CLASSES)).to(memory_format=torch.channels_last)
    print("parameters %d" % parameter_count(model), flush=True)
    steps_per_epoch = args.steps_per_epoch
    total = args.epochs * steps_per_epoch
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=total, pct_start=0.1)
    epoch = 0
    if args.checkpoint and os.path.exists(args.checkpoint):
        state = torch.load(args.checkpoint)
        if state["argv"] != checkpoint_key(args):
            raise SystemExit("segtrain: %s was written by another command line:\n  %s" %
                             (args.checkpoint, state["argv"]))
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["opt"])
        sched.load_state_dict(state["sched"])
        torch.set_rng_state(state["torch_rng"])
        rng.bit_generator.state = state["numpy_rng"]
        epoch = state["epoch"]
        print("resumed from %s after epoch %d" % (args.checkpoint, epoch), flush=True)

    wt = torch.tensor(weights, dtype=torch.float32)
    model.train()
    while epoch < args.epochs:
        t0 = time.time()
        order = rng.permutation(np.resize(np.arange(len(images)), steps_per_epoch * args.batch))
        running = 0.0
        for step in range(steps_per_epoch):
            xb, yb = random_crops(images, targets, order[step * args.batch:(step + 1) * args.batch],
                                  args.crop, rng)
            xb, yb = augment(xb, yb, rng)
            x = torch.from_numpy(normalise(xb)).contiguous(memory_format=torch.channels_last)
            y = torch.from_numpy(yb.astype(np.float32))
            loss = loss_fn(torch, model(x), y, wt, args.dice_weight)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            running += float(loss)
        epoch += 1
        line = "epoch %d/%d loss %.4f lr %.2e %.0f s" % (epoch, args.epochs, running / steps_per_epoch,
                                                       sched.get_last_lr()[0], time.time() - t0)
        if val_images is not None and (epoch % args.val_every == 0 or epoch == args.epochs):
            line += "; validation " + iou_text(evaluate_torch(torch, model, val_images, val_full))
        print(line, flush=True)
        if args.checkpoint:
            tmp = args.checkpoint + ".tmp"
            torch.save({"argv": checkpoint_key(args), "epoch": epoch, "model": model.state_dict(),
                        "opt": opt.state_dict(), "sched": sched.state_dict(),
                        "torch_rng": torch.get_rng_state(), "numpy_rng": rng.bit_generator.state}, tmp)
            os.replace(tmp, args.checkpoint)

    model.eval()
    export_onnx(model, w, h, args.out, opset=args.opset)
    check_input = images[len(images) // 2:len(images) // 2 + 1] if args.fixture_image is None else \
        samples.network_input(cv2.imread(args.fixture_image)[:, :, ::-1].copy(), w, h)[None]
    with torch.no_grad():
        ref = model(torch.from_numpy(normalise(check_input))).numpy()
    got = dnn_forward(args.out, normalise(check_input))
    diff = float(np.max(np.abs(got - ref)))
    print("OpenCV dnn against PyTorch on one input: largest |difference| %.3g (shape %s)" %
          (diff, "x".join(map(str, got.shape))), flush=True)
    if got.shape != ref.shape or diff > args.tolerance:
        raise SystemExit("segtrain: OpenCV dnn differs from PyTorch by more than %g" % args.tolerance)
    provenance = {"trained_on": trained_on_text(args, len(images)), "command": command_text(), "seed": args.seed}
    print("wrote %s (%d bytes) and %s" % (args.out, os.path.getsize(args.out),
                                          model_card.write_card(args.out, w, h, ref.shape[3], ref.shape[2],
                                                                provenance)), flush=True)
    if args.fixture:
        write_fixture(args.fixture, args.out, check_input[0], ref, diff)
    return 0


def checkpoint_key(args):
    # A checkpoint resumes only the command line that wrote it.
    return [a for a in sys.argv[1:]]


def command_text():
    return "/usr/bin/python3 tools/segtrain/train.py " + " ".join(shlex.quote(a) for a in sys.argv[1:])


def trained_on_text(args, frames):
    parts = []
    if args.train:
        parts.append("generated scenes (pickline-scenegen): %s" %
                     ", ".join(os.path.basename(f.rstrip("/")) for f in args.train))
    if args.labelme:
        parts.append("LabelMe folders: %s" % ", ".join(args.labelme))
    return "%d frames; " % frames + "; ".join(parts)


def write_fixture(folder, model_path, image, logits, diff):
    os.makedirs(folder, exist_ok=True)
    cv2.imwrite(os.path.join(folder, "input.png"), image[:, :, ::-1])
    logits.astype("<f4").tofile(os.path.join(folder, "logits.f32"))
    with open(os.path.join(folder, "logits.txt"), "w") as f:
        f.write("float32 little-endian nchw %s\n" % " ".join(map(str, logits.shape)))
    name = os.path.basename(model_path)
    with open(os.path.join(folder, "README.md"), "w") as f:
        f.write(FIXTURE_README % {"model": name, "sha256": model_card.sha256_of(model_path),
                                  "w": image.shape[1], "h": image.shape[0],
                                  "shape": " x ".join(map(str, logits.shape)), "diff": diff})
    print("wrote the fixture in %s (OpenCV dnn within %.3g of these logits)" % (folder, diff), flush=True)


FIXTURE_README = """# OpenCV dnn against PyTorch: fixture of %(model)s

Written by `tools/segtrain/train.py train --fixture` with the model of sha256
`%(sha256)s`.

- `input.png`: 8-bit RGB, %(w)dx%(h)d, the card's input size (so no resize is involved).
- `logits.f32`: PyTorch's output for it, float32 little-endian, NCHW, shape in `logits.txt`
  (`float32 little-endian nchw 1 C H W`; here %(shape)s), channels in the card's `classes` order.

The network's input is the card's preprocessing of `input.png`: value x scale, then
(v - mean[c]) / std[c] per channel in the card's channel order, NCHW. OpenCV dnn's output for
that input differed from these logits by at most %(diff).3g when they were written; the tests
allow 1e-4 (largest absolute difference).
"""


# ---------------------------------------------------------------------------------------------
# OpenCV dnn: evaluation and timing


def dnn_forward(model_path, blob):
    net = cv2.dnn.readNetFromONNX(model_path)
    net.setInput(blob)
    return net.forward()


def card_input(card, colour_rgb):
    inp = card["input"]
    img = samples.network_input(colour_rgb, inp["width"], inp["height"]).astype(np.float32)
    x = img * np.float32(inp["scale"])
    x = (x - np.asarray(inp["mean"], np.float32)) / np.asarray(inp["std"], np.float32)
    return np.ascontiguousarray(x.transpose(2, 0, 1)[None])


def cmd_evaluate(args):
    cv2.setNumThreads(args.threads)
    card = model_card.read_card(args.model)
    net = cv2.dnn.readNetFromONNX(args.model)
    total = np.zeros((len(CLASSES), len(CLASSES)), np.int64)
    evaluator_total = np.zeros((6, 6), np.int64)
    frames = 0
    for folder in args.folders:
        conf = np.zeros_like(total)
        out_dir = os.path.join(args.pred_out, os.path.basename(folder.rstrip("/"))) if args.pred_out else None
        lines = []
        for name, colour, truth in samples.replay_frames(folder):
            if args.ceiling:
                # What a perfect network at this output size would score: the truth's majority class.
                fr = samples.class_fractions(truth, card["output"]["width"], card["output"]["height"])
                pred = np.argmax(fr, 0).astype(np.uint8)
            else:
                net.setInput(card_input(card, colour))
                pred = np.argmax(net.forward()[0], 0).astype(np.uint8)
            h, w = truth.shape
            full = samples.labels_at_colour_size(pred, w, h)
            conf += samples.confusion(truth, full)
            frames += 1
            if out_dir:
                rel = name.split("/", 1)[1]
                os.makedirs(os.path.dirname(os.path.join(out_dir, rel)), exist_ok=True)
                cv2.imwrite(os.path.join(out_dir, rel), full)
                index = int(os.path.basename(rel).split(".")[0])
                lines.append(json.dumps({"frame": index, "t_us": 0, "status": "ok"}))
        total += conf
        print("%s: %s" % (os.path.basename(folder.rstrip("/")), iou_text(conf)), flush=True)
        if out_dir:
            # A targets file without targets: the evaluator then scores the label maps only.
            targets = os.path.join(out_dir, "no-targets.jsonl")
            with open(targets, "w") as f:
                f.write("\n".join(lines) + "\n")
            if args.evaluator:
                report = os.path.join(out_dir, "evaluation.json")
                subprocess.run([args.evaluator, "--truth", folder, "--targets", targets, "--pred-labels",
                                out_dir, "--json", report], check=True, stdout=subprocess.DEVNULL)
                with open(report) as f:
                    evaluator_total += np.asarray(json.load(f)["segmentation"]["confusion"], np.int64)
    print("held out, %d frames, %d pixels at colour resolution: %s" % (frames, total.sum(), iou_text(total)))
    if args.evaluator and args.pred_out:
        # The evaluator counts leaf as background as this tool does; classes 4 and 5 never occur here.
        mine = np.zeros((6, 6), np.int64)
        mine[:3, :3] = total
        e_iou = samples.ious(evaluator_total[:3, :3])
        print("pickline-evaluate, confusion summed over the folders: IoU %s mIoU %.4f (%s this tool's)" %
              (" ".join("%s %.4f" % (n, v) for n, v in zip(CLASSES, e_iou)), np.nanmean(e_iou),
               "same confusion as" if np.array_equal(mine, evaluator_total) else "DIFFERS from"))
    return 0


def cmd_time(args):
    cv2.setNumThreads(1)
    card = model_card.read_card(args.model)
    net = cv2.dnn.readNetFromONNX(args.model)
    inp = card["input"]
    rng = np.random.default_rng(1)
    colour = rng.integers(0, 256, (args.colour_height, args.colour_width, 3), dtype=np.uint8)
    blob = card_input(card, colour)
    load = os.getloadavg()[0]
    net.setInput(blob)
    for _ in range(args.warmup):
        net.forward()
    # Wall time, and the process's CPU time: on a shared machine the CPU time is what the pass
    # costs one core; the wall time also holds the waits for the other processes.
    forward, forward_cpu, whole, whole_cpu = [], [], [], []
    for _ in range(args.runs):
        t, c = time.perf_counter(), time.process_time()
        net.setInput(blob)
        net.forward()
        forward.append(time.perf_counter() - t)
        forward_cpu.append(time.process_time() - c)
    for _ in range(args.runs):
        t, c = time.perf_counter(), time.process_time()
        net.setInput(card_input(card, colour))
        pred = np.argmax(net.forward()[0], 0).astype(np.uint8)
        samples.labels_at_colour_size(pred, args.colour_width, args.colour_height)
        whole.append(time.perf_counter() - t)
        whole_cpu.append(time.process_time() - c)
    ms = lambda v: "median %.2f ms, min %.2f, max %.2f" % (1e3 * np.median(v), 1e3 * min(v), 1e3 * max(v))
    print("OpenCV %s dnn, 1 thread, input %dx%d, %d runs after %d warm-up; load average %.2f before, %.2f after" %
          (cv2.__version__, inp["width"], inp["height"], args.runs, args.warmup, load, os.getloadavg()[0]))
    print("  forward pass:   wall %s; CPU %s" % (ms(forward), ms(forward_cpu)))
    print("  with the Python preprocessing from %dx%d, argmax and nearest upscaling:" %
          (args.colour_width, args.colour_height))
    print("                  wall %s; CPU %s" % (ms(whole), ms(whole_cpu)))
    return 0


def cmd_rasterise(args):
    class_map = labelme.parse_class_map(args.class_map)
    os.makedirs(args.out, exist_ok=True)
    for path in labelme.annotation_files(args.labelme):
        _, labels = labelme.read_annotation(path, class_map)
        out = os.path.join(args.out, os.path.splitext(os.path.basename(path))[0] + ".labels.png")
        cv2.imwrite(out, labels)
        counts = np.bincount(labels.reshape(-1), minlength=len(CLASSES))
        print("%s: %s" % (out, " ".join("%s %d" % (n, c) for n, c in zip(CLASSES, counts))))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)

    g = sub.add_parser("generate", help="render the replay folders")
    g.add_argument("--scenegen", required=True, help="the pickline-scenegen executable")
    g.add_argument("--out", required=True, help="folder for the replay folders (e.g. under /tmp)")
    g.add_argument("--train-frames", type=int, default=10)
    g.add_argument("--held-frames", type=int, default=4)
    g.add_argument("--list", action="store_true", help="print the commands only")

    t = sub.add_parser("train", help="train, export, check, write card and fixture")
    t.add_argument("--train", nargs="*", default=[], help="replay folders with labels.png")
    t.add_argument("--labelme", nargs="*", default=[], help="LabelMe folders (image + JSON)")
    t.add_argument("--class-map", default="",
                   help="LabelMe label -> class, e.g. 'litchi=fruit,branch=twig,leaf=background'")
    t.add_argument("--val", nargs="*", default=[], help="validation replay folders (monitoring only)")
    t.add_argument("--out", required=True, help="the ONNX file; its card is written beside it")
    t.add_argument("--fixture", help="folder for the OpenCV-vs-PyTorch test fixture")
    t.add_argument("--fixture-image", help="colour image for the fixture (default: a training frame)")
    t.add_argument("--checkpoint", help="saved after every epoch; an existing one is resumed")
    t.add_argument("--width", type=int, default=320, help="network input width (multiple of 16)")
    t.add_argument("--height", type=int, default=192, help="network input height (multiple of 16)")
    t.add_argument("--epochs", type=int, default=48)
    t.add_argument("--steps-per-epoch", type=int, default=25, help="a checkpoint after each epoch")
    t.add_argument("--batch", type=int, default=16, help="windows per step")
    t.add_argument("--crop", type=int, default=80, help="window size (a multiple of 16)")
    t.add_argument("--lr", type=float, default=4e-3, help="peak of the one-cycle schedule")
    t.add_argument("--weight-decay", type=float, default=1e-4)
    t.add_argument("--weight-power", type=float, default=0.5,
                   help="class weight = frequency ** -power (0: unweighted)")
    t.add_argument("--dice-weight", type=float, default=1.0, help="weight of the (1 - soft Dice) term")
    t.add_argument("--val-every", type=int, default=4)
    t.add_argument("--seed", type=int, default=1)
    t.add_argument("--threads", type=int, default=1, help="torch threads")
    t.add_argument("--opset", type=int, default=11)
    t.add_argument("--tolerance", type=float, default=1e-4, help="OpenCV dnn against PyTorch, largest |difference|")

    e = sub.add_parser("evaluate", help="IoU at colour resolution on held-out folders")
    e.add_argument("--model", required=True)
    e.add_argument("folders", nargs="+")
    e.add_argument("--pred-out", help="write the predicted label maps here, one folder per replay folder")
    e.add_argument("--evaluator", help="pickline-evaluate: score the written maps with it too")
    e.add_argument("--threads", type=int, default=1)
    e.add_argument("--ceiling", action="store_true",
                   help="score the truth's majority class per output pixel instead of the model")

    m = sub.add_parser("time", help="OpenCV dnn time per frame on one thread")
    m.add_argument("--model", required=True)
    m.add_argument("--runs", type=int, default=50)
    m.add_argument("--warmup", type=int, default=5)
    m.add_argument("--colour-width", type=int, default=1920)
    m.add_argument("--colour-height", type=int, default=1080)

    r = sub.add_parser("rasterise", help="LabelMe folder -> label PNGs")
    r.add_argument("--labelme", required=True)
    r.add_argument("--class-map", required=True)
    r.add_argument("--out", required=True)

    args = ap.parse_args()
    try:
        return {"generate": cmd_generate, "train": cmd_train, "evaluate": cmd_evaluate, "time": cmd_time,
                "rasterise": cmd_rasterise}[args.command](args)
    except labelme.AnnotationError as e:
        print("segtrain: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())

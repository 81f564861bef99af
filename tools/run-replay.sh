#!/usr/bin/env bash
# The main job: the firmware on the bundled replay scenes (scenes/*), no hardware needed.
# With no arguments it also renders two small litchi scenes of the long/close-range strategy with
# the scene generator (a far survey view and close shots, build/replay/scenes/) and runs the
# survey (bunch_survey) and close-shot (stem_close) profiles on them.
# For each scene: pickline runs the crop's (and view's) profile on every frame and sends its targets to the
# end-effector controller's side over a pseudo-terminal, where pickline-monitor prints them
# decoded; the evaluator scores the targets against the scene's ground truth; the overlay draws
# the first frame's predictions (red) and truth (yellow) into a PNG.
#   tools/run-replay.sh [SCENE_DIR ...]        (default: every folder in scenes/)
# Results: build/replay/<scene>.{targets.jsonl,profile.json,evaluation.json,monitor.txt,overlay.png},
# and <scene>.dnn.* for litchi and guava scenes run again from the DNN segmenter's labels.
set -euo pipefail
cd "$(dirname "$0")/.."

tools/setup/install-deps.sh host
cmake --preset host-release >/dev/null
cmake --build --preset host-release --target pickline pickline-evaluate pickline-overlay pickline-monitor \
  pickline-scenegen

bin=build/host-release
out=build/replay
mkdir -p "$out"
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  scenes=(scenes/*/)
  # The long/close-range views, rendered here rather than bundled (deterministic per seed).
  mkdir -p "$out/scenes"
  "$bin/tools/scenegen/pickline-scenegen" --crop litchi --view far --sensor d435i --seed 8901 --frames 2 \
    --out "$out/scenes/litchi-far-d435i" --quiet
  "$bin/tools/scenegen/pickline-scenegen" --crop litchi --view close --seed 9501 --frames 4 \
    --out "$out/scenes/litchi-close-d435i" --quiet
  scenes+=("$out/scenes/litchi-far-d435i" "$out/scenes/litchi-close-d435i")
fi

# crop view -> profile
profile_for() {
  case "$1 $2" in
    "litchi far") echo bunch_survey ;;
    "litchi close") echo stem_close ;;
    litchi*) echo litchi_branch ;;
    guava*) echo guava_pose ;;
    citrus*) echo citrus_fruit ;;
    *) echo inspect ;;
  esac
}

# The profile's own host configuration when there is one (its working range and parameters).
config_for() {
  case "$1 $2" in
    "litchi far") echo board/host-replay/bunch_survey.toml ;;
    "litchi close") echo board/host-replay/stem-close.toml ;;
    *) if [ -f "board/host-replay/$1.toml" ]; then echo "board/host-replay/$1.toml"; else echo board/host-replay/pickline.toml; fi ;;
  esac
}

for scene in "${scenes[@]}"; do
  scene=${scene%/}
  [ -f "$scene/manifest.json" ] || { echo "run-replay: $scene has no manifest.json" >&2; exit 1; }
  name=$(basename "$scene")
  crop=$(sed -n 's/.*"crop": *"\([a-z]*\)".*/\1/p' "$scene/manifest.json" | head -1)
  view=$(sed -n 's/.*"view": *"\([a-z]*\)".*/\1/p' "$scene/manifest.json" | head -1)
  profile=$(profile_for "$crop" "${view:-canopy}")
  config=$(config_for "$crop" "${view:-canopy}")
  echo
  echo "=== $name: crop $crop, view ${view:-canopy}, profile $profile, $config"

  # The controller's end of the serial link: a pty pair, the monitor on one side.
  socat "pty,raw,echo=0,link=$out/$name.pty-pickline" "pty,raw,echo=0,link=$out/$name.pty-controller" \
    </dev/null >/dev/null 2>&1 &
  socat_pid=$!
  trap 'kill $socat_pid 2>/dev/null || true' EXIT
  for _ in $(seq 50); do [ -e "$out/$name.pty-controller" ] && [ -e "$out/$name.pty-pickline" ] && break; sleep 0.1; done
  "$bin/tools/monitor/pickline-monitor" --serial "$out/$name.pty-controller" --idle-exit-s 3 \
    > "$out/$name.monitor.txt" 2> "$out/$name.monitor.log" &
  monitor_pid=$!

  "$bin/firmware/app/pickline" --config "$config" --replay "$scene" \
    --profile "$profile" --targets-out "$out/$name.targets.jsonl" --profile-out "$out/$name.profile.json" \
    --serial "$out/$name.pty-pickline"

  wait "$monitor_pid" || true
  kill "$socat_pid" 2>/dev/null || true
  wait "$socat_pid" 2>/dev/null || true
  echo "--- what the controller received ($out/$name.monitor.txt), first lines:"
  head -n 8 "$out/$name.monitor.txt"
  echo "    ($(wc -l < "$out/$name.monitor.txt") messages; $(tail -n 1 "$out/$name.monitor.log"))"

  echo "--- evaluation against the ground truth"
  "$bin/tools/evaluate/pickline-evaluate" --truth "$scene" --targets "$out/$name.targets.jsonl" \
    --profile "$out/$name.profile.json" --json "$out/$name.evaluation.json"
  "$bin/tools/overlay/pickline-overlay" --truth "$scene" --targets "$out/$name.targets.jsonl" \
    --frame 0 --out "$out/$name.overlay.png"
  echo "--- overlay of frame 0: $out/$name.overlay.png"
  # Litchi and guava need twigs as well as fruit: the same profile again from the DNN segmenter's
  # labels (colour -> labels -> targets, models/seg/demo-seg.onnx), scored beside the truth labels.
  if [ "$profile" = litchi_branch ] || [ "$profile" = guava_pose ]; then
    echo "--- from predicted labels: --segmenter dnn (models/seg/demo-seg.onnx)"
    "$bin/firmware/app/pickline" --config "$config" --replay "$scene" --profile "$profile" --segmenter dnn \
      --targets-out "$out/$name.dnn.targets.jsonl" --profile-out "$out/$name.dnn.profile.json" \
      > "$out/$name.dnn.console.txt"
    tail -n 2 "$out/$name.dnn.console.txt"
    "$bin/tools/evaluate/pickline-evaluate" --truth "$scene" --targets "$out/$name.dnn.targets.jsonl" \
      --profile "$out/$name.dnn.profile.json" --json "$out/$name.dnn.evaluation.json"
  fi
done

#!/bin/sh
# Regenerates the example replay folders under scenes/ byte for byte from the built tool.
#   tools/scenegen/make-bundled-scenes.sh [path/to/pickline-scenegen]
# Run from anywhere; the default tool path is the host Release build of the scenegen build dir.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
tool=${1:-$root/build/scenegen/tools/scenegen/pickline-scenegen}
overrides=$root/tools/scenegen/scenes/bundled.toml
if [ ! -x "$tool" ]; then
    echo "make-bundled-scenes.sh: $tool is not built (cmake --build ... --target pickline-scenegen)" >&2
    exit 2
fi

render() { # name crop sensor seed frames light
    rm -rf "$root/scenes/$1"
    "$tool" --crop "$2" --sensor "$3" --seed "$4" --frames "$5" --light "$6" \
            --scene "$overrides" --out "$root/scenes/$1" --quiet
}

render litchi-kinect-v2 litchi kinect-v2 101 3 overcast
render guava-d435i      guava  d435i     202 2 sunny
render citrus-d435i     citrus d435i     303 2 backlit
du -sh "$root/scenes"

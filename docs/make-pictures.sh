#!/usr/bin/env bash
# Makes every screenshot and snapshot that README.md and docs/classroom.md
# show, with the flags their captions state: the window and the classroom
# demonstrations under a virtual display (Xvfb, 1280 × 800), the Fig. 1
# snapshots headless. Run from anywhere in a clone after
# `cargo build --release`; takes about 7 minutes on 2 cores (fig1b alone
# about 4). Needs xvfb-run (apt-get install xvfb).
set -euo pipefail
cd "$(dirname "$0")/.."
gg=${GG:-target/release/granular-gas}
if [ ! -x "$gg" ]; then
    cargo build --release
fi
command -v xvfb-run > /dev/null || {
    echo "make-pictures: needs xvfb-run (apt-get install xvfb)" >&2
    exit 2
}

# A window screenshot at a stated simulated time: `shot FILE FLAGS...`.
shot() {
    local out=$1
    shift
    xvfb-run -a -s "-screen 0 1280x800x24" "$gg" "$@" --screenshot "$out" > "$out.json.part"
    python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
r = json.load(open(out + ".json.part"))
def side(s):
    text = f"{s['side']} t = {s['time']:.1f} s"
    if s.get("alpha") is not None:
        a, b = s["distribution_window_s"]
        text += f" (alpha = {s['alpha']:.2f} over t = {a:.1f}-{b:.1f} s)"
    return text
sides = ", ".join(side(s) for s in r["sides"])
print(f"{out}: {sides}, {r['wall_s']:.0f} s wall, {r['fps']:.0f} frames/s")
PY
    rm -f "$out.json.part"
}

# `docs/make-pictures.sh window` makes only the window's pictures,
# `docs/make-pictures.sh snapshots` only the headless ones.
what=${1:-all}
case "$what" in
all | window | snapshots) ;;
*)
    echo "make-pictures: unknown part '$what' (all, window or snapshots)" >&2
    exit 2
    ;;
esac

if [ "$what" != snapshots ]; then
# README: the window on the paper's Fig. 1a gas, coloured by local order
shot docs/window.png --preset fig1a --color structure --until 60
# classroom 1: fig1a beside the same gas driven homogeneously at the same T_mf
shot docs/classroom-clusters.png --preset fig1a --compare same --until 40
# classroom 2: the driving switched off, T on a log axis against Haff's law
shot docs/classroom-cooling.png --preset homogeneous --live h_dr=0 --log-t --speed 1 --until 20
# classroom 3: the tails of f(v_x) after r drops from 0.9 to 0.5
shot docs/classroom-tails.png --preset fig3 --live r=0.5 --until 60
fi

if [ "$what" != window ]; then
# README: the paper's Fig. 1 states, headless
"$gg" snapshot --preset fig1a --size 640 --out docs/fig1a.png
"$gg" snapshot --preset fig1b --size 640 --out docs/fig1b.png
fi

#!/usr/bin/env bash
# Tries every bad input docs/reliability.md lists (flags at and past their
# extremes, files of the wrong kind, truncated, flipped, NaN, zero, huge,
# overlapping) against the program, and writes the table of what it says
# between the markers of docs/reliability.md, so that the table stays true.
# Each case records the exit status, the first line of the message, and
# whether every file that existed before is unchanged afterwards. Run from
# anywhere in a clone after `cargo build --release`; takes about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
gg=${GG:-target/release/granular-gas}
[ -x "$gg" ] || cargo build --release
gg=$(cd "$(dirname "$gg")" && pwd)/$(basename "$gg")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

# --- inputs ------------------------------------------------------------------
"$gg" run --preset fig3 --t-end 1 --dump good.csv --checkpoint good.ckpt \
    --checkpoint-every 0.5 --trajectory good.xyz --every 0.5 > /dev/null
printf 'x,y,vx,vy\n1,2,3,4\n' > kind.ckpt
head -c 2000 good.ckpt > truncated.ckpt
cp good.ckpt flipped.ckpt
printf '\x5a' | dd of=flipped.ckpt bs=1 seek=3000 conv=notrunc 2> /dev/null
head -n 3 good.csv > no-disks.csv
sed '6s/^[^,]*/NaN/' good.csv > nan.csv
sed 's/^# box_side_m = .*/# box_side_m = 0/' good.csv > zero-box.csv
sed 's/^# radius_m = .*/# radius_m = 1e9/' good.csv > huge-radius.csv
sed '6s/^[^,]*/5/' good.csv > beyond.csv
{ head -n 5 good.csv; sed -n 6p good.csv; sed -n 6p good.csv; } > overlap.csv
printf 'no frame here\n' > text.xyz
sed '1s/.*/99999999/' good.xyz > huge-count.xyz
sed '3s/ [^ ]*$/ 0/' good.xyz > zero-radius.xyz
sed '2s/Time=[^ ]*/Time=nan/' good.xyz > nan-time.xyz
head -c $(( $(wc -c < good.xyz) - 100 )) good.xyz > torn.xyz
printf 'not a png' > image.csv

# --- the cases: `case TITLE -- ARGS...` ----------------------------------------
rows=()
case_() {
    local title=$1
    shift 2
    local before after rc msg
    before=$(find . -type f -exec sha256sum {} + | sort)
    set +e
    msg=$("$gg" "$@" 2>&1 > /dev/null)
    rc=$?
    set -e
    after=$(find . -type f -not -name 'out*' -exec sha256sum {} + | sort)
    local kept=yes
    if [ "$(echo "$before" | grep -v ' ./out')" != "$after" ]; then kept=no; fi
    if ls out* > /dev/null 2>&1 && [ "$rc" -ne 0 ]; then kept="$kept, output left"; fi
    rm -rf out*
    msg=$(printf '%s' "$msg" | grep -v '^\s*$' | head -n 1 | cut -c 1-160 | sed 's/|/\\|/g')
    rows+=("| $title | \`granular-gas $*\` | $rc | $kept | $msg |")
}

case_ "restitution above 1" -- run --r 1.5
case_ "restitution below 0" -- run --r -0.1
case_ "restitution NaN" -- run --r nan
case_ "packing denser than disks allow" -- run --nu 0.95
case_ "no disks" -- run --n 1
case_ "more disks than allowed" -- run --n 1000000000
case_ "a box too large for its cell list" -- run --n 100 --nu 1e-12
case_ "driving exponent without a steady state" -- run --delta 2
case_ "driving exponent infinite" -- run --delta inf
case_ "negative driving rate" -- run --h-dr -1
case_ "no kicks" -- run --f-dr 0
case_ "run of no time" -- run --t-end 0
case_ "run of infinite time" -- run --t-end inf
case_ "samples too many to hold" -- run --n 100 --t-end 1 --sample 1e-12
case_ "negative TC duration" -- run --t-c -1
case_ "zero speed floor" -- run --v-floor 0
case_ "figures of more runs than a plan can hold" -- figures --runs 1000000000 --out figs
case_ "picture of 0 pixels" -- snapshot --preset fig3 --size 0 --out out.png
case_ "picture too large" -- snapshot --preset fig3 --size 100000 --out out.png
case_ "output into a missing folder" -- run --t-end 0.1 --dump nowhere/out.csv
case_ "missing checkpoint" -- run --resume absent.ckpt
case_ "checkpoint of the wrong kind" -- run --resume kind.ckpt --dump out.csv
case_ "truncated checkpoint" -- run --resume truncated.ckpt --dump out.csv
case_ "flipped byte in a checkpoint" -- run --resume flipped.ckpt --dump out.csv
case_ "flags that contradict the checkpoint" -- run --resume good.ckpt --r 0.5 --dump out.csv
case_ "trajectory that is other text" -- run --resume good.ckpt --trajectory kind.ckpt --every 0.5
case_ "missing dump" -- snapshot --from absent.csv --out out.png
case_ "dump that is no CSV" -- snapshot --from image.csv --out out.png
case_ "dump without disks" -- snapshot --from no-disks.csv --out out.png
case_ "dump with NaN" -- snapshot --from nan.csv --out out.png
case_ "dump with a box of side 0" -- snapshot --from zero-box.csv --out out.png
case_ "dump with a huge radius" -- snapshot --from huge-radius.csv --out out.png
case_ "dump with a disk outside the box" -- snapshot --from beyond.csv --out out.png
case_ "dump with two disks on top of each other" -- snapshot --from overlap.csv --out out.png
case_ "trajectory with no frame" -- snapshot --from text.xyz --out out.png
case_ "trajectory frame with a huge count" -- snapshot --from huge-count.xyz --frame 0 --out out.png
case_ "trajectory frame with radius 0" -- snapshot --from zero-radius.xyz --frame 0 --out out.png
case_ "trajectory frame with Time=nan" -- snapshot --from nan-time.xyz --frame 0 --out out.png
case_ "trajectory torn in its last frame" -- snapshot --from torn.xyz --out out.png
case_ "frame past the last" -- snapshot --from good.xyz --frame 99 --out out.png
case_ "unknown figure" -- figures --only fig9 --out out
case_ "shard out of range" -- figures --smoke --shard 3/2 --out out

# --- the table into docs/reliability.md --------------------------------------
cd - > /dev/null
table=$(
    echo "| input | command | exit | existing files unchanged | what the program says (first line) |"
    echo "| --- | --- | ---: | --- | --- |"
    printf '%s\n' "${rows[@]}"
)
python3 - docs/reliability.md "$table" <<'PY'
import sys
path, table = sys.argv[1], sys.argv[2]
text = open(path).read()
start, end = "<!-- table: docs/make-reliability.sh -->", "<!-- end of table -->"
a, b = text.index(start) + len(start), text.index(end)
open(path, "w").write(text[:a] + "\n" + table + "\n" + text[b:])
PY
echo "make-reliability: ${#rows[@]} cases into docs/reliability.md"

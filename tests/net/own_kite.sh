# A kite of one's own (issue #35): a player whose asset folder has no such kite joins with a
# design and its picture (kenka bot --kite FILE); the host takes it in the lobby and makes the
# match with it; a spectator, also on that folder, gets the design in the announced config and
# the picture over the kite texture topic, and draws it; the replay, copied to an empty folder,
# verifies and renders the picture it carries. Before that the host refuses, with the reason the
# client prints, each kind of kite a player must not bring: too large, too heavy, too detailed,
# a non-finite number, a design the loader refuses, a name that is no kite's, a picture too
# large, too wide, not a PNG, or with no texture to go with; and it drops an offer whose
# signature is made up. It keeps its lobby through all of them.
TEST=own_kite; D=26
rm -rf "$WORK/own_kite"
source "$(dirname "$0")/common.sh"
K=$KENKA_ASSETS/kites
# Another asset folder: the arenas and the aerodynamics, but of the kites only the rectangle.
mkdir -p other/kites other/aero other/arenas other/dds mine empty
cp "$KENKA_ASSETS"/arenas/* other/arenas/ && cp "$KENKA_ASSETS"/aero/* other/aero/ && cp "$KENKA_ASSETS"/dds/* other/dds/
cp "$K/rectangle.kite" other/kites/
sed 's/^name .*/name sode/' "$K/drawn-wanwan-tuned.kite" > mine/sode.kite
cp "$K/drawn-wanwan.png" mine/
# The hostile kites, each made from the rectangle, and pictures made by Python's zlib (PNG 2nd
# edition: signature, IHDR, IDAT, IEND).
python3 - "$K/rectangle.kite" <<'PY'
import math, os, struct, sys, zlib
base = open(sys.argv[1]).read()
def png(w, h, noise=False):
    raw = b''.join(b'\0' + (os.urandom(4 * w) if noise else b'\x80' * 4 * w) for _ in range(h))
    chunk = lambda t, d: struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    return (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0)) +
            chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b''))
def kite(name, text): open(name, 'w').write(text)
kite('big.kite', base.replace('outline -0.4 0.0   0.4 0.0   0.4 1.2   -0.4 1.2', 'outline -2 0  2 0  2 1.2  -2 1.2'))
kite('heavy.kite', base.replace('sail_density 0.11', 'sail_density 1.2'))
circle = ' '.join('%.4f %.4f' % (0.5 * math.cos(2 * math.pi * i / 100), 0.6 + 0.5 * math.sin(2 * math.pi * i / 100)) for i in range(100))
kite('round.kite', '\n'.join(l for l in base.replace('outline -0.4 0.0   0.4 0.0   0.4 1.2   -0.4 1.2', 'outline ' + circle).replace('0.0   0.0   0.0  1.2', '0.0   0.2   0.0  1.0').split('\n') if not l.startswith('tail')))
kite('nan.kite', base.replace('bridle 0.0 0.75 0.1', 'bridle nan 0.75 0.1'))
kite('nameless.kite', base.replace('name rectangle', ''))
kite('textured.kite', base + 'texture sail.png\n')
open('huge.png', 'wb').write(png(600, 600, noise=True))
open('wide.png', 'wb').write(png(1100, 8))
open('small.png', 'wb').write(png(64, 64))
open('notpng.png', 'wb').write(os.urandom(5000))
kite('long.kite', base + '#' * 20000 + '\n')
PY
[ "$(stat -c %s huge.png)" -gt 1000000 ] || fail "the huge picture is not over 1 MB"
start host.jsonl "$KENKA" host --slots 2 --bots flier --id net-k1 --domain $D --seconds 8 --line 40 --record match.kenkarpl --json
H=$LAST
wait_until 20 "the host announced the match" grep -q '"announced"' host.jsonl
# refused NAME DESIGN PICTURE WORDS: the rogue's join with that kite is refused with WORDS.
refused() { refused_as "$1" "$@"; }
refused_as() {
  local tag=$1 name=$2 design=$3 picture=$4 words=$5
  timeout 60 "$KENKA_ROGUE" $D 0 kite "$name" "$design" $picture > "refused-$tag.json" 2> "refused-$tag.err" ||
    fail "the rogue with $design failed"
  grep -q '"joined":false' "refused-$tag.json" && grep -qF -- "$words" "refused-$tag.json" ||
    fail "$design was not refused with '$words'"
}
refused big big.kite "" "your kite: 4.00 m across; a match allows at most 3 m"
refused heavy heavy.kite "" "kg with its spars and tails; a match allows at most 1 kg"
refused round round.kite "" "your kite: an outline of 100 points; a match allows at most 64"
refused nan nan.kite "" "nan.kite:17: x 'nan' is not a finite number"
refused nameless nameless.kite "" "missing 'name'"
refused_as evil ../x big.kite "" "your kite: the name '../x' is not a kite's"
# Over 1 MB the picture is over the protocol's own bound (the IDL's sequence<octet, 1000000>): the
# client says so before it sends, and a sample over it would not deserialise in the host.
refused huge textured.kite huge.png "your kite's picture is $(stat -c %s huge.png) bytes; a match takes at most 1000000"
refused wide textured.kite wide.png "your kite: a picture of 1100 x 8 px; a match allows at most 1024 x 1024"
refused notpng textured.kite notpng.png "your kite: not a PNG picture"
refused untextured "$K/rectangle.kite" small.png "a picture came with a design that names no texture"
refused long long.kite "" "the protocol carries at most 16384"
timeout 60 "$KENKA_ROGUE" $D 0 forged-offer > forged.json 2> forged.err || fail "the forged offer could not be written"
check "last['acked']" forged.json "the host's reader took the forged offer"
# The spectator first, on the other folder: it has the match's config before the kite comes.
start spectate.json env KENKA_ASSETS="$PWD/other" ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
  "$KENKA" spectate --domain $D --camera follow:1 --out watched.mp4 --size 480x270 --fps 10 --json
S=$LAST
sleep 2
(cd mine && KENKA_ASSETS="$WORK/$TEST/other" "$KENKA" bot --kite ./sode.kite --name maker --domain $D --json) > bot.json 2> bot.err &
B=$!; PIDS+=($B)
wait_for $B 60 || fail "the player with a kite of their own could not play"
wait_for $S 60 || fail "the spectator failed"
wait_for $H 60 || fail "the host failed"
grep -q '"own_kite"' host.jsonl || fail "the host did not take the kite"
check "[l for l in lines if l.get('event') == 'own_kite'][0]['picture_bytes'] == $(stat -c %s mine/drawn-wanwan.png)" host.jsonl "the host took the picture whole"
check "last['event'] == 'result' and last['kite_offers']['forged'] >= 1 and last['kite_offers']['claimed'] == 1" host.jsonl "one kite claimed, the forged offer dropped"
check "last['pictures']['received'] >= 1 and last['pictures']['drawn'] == 1" spectate.json "the spectator drew the kite's picture"
check "last['frames'] > 20" spectate.json "the spectator drew the match"
# The replay, alone in an empty folder, on the other asset folder: it verifies, and its render
# draws the picture it carries.
cp match.kenkarpl empty/
(cd empty && KENKA_ASSETS="$WORK/$TEST/other" "$KENKA" replay verify match.kenkarpl) > verify.log 2>&1 || fail "the replay does not verify away from its folder"
(cd empty && KENKA_ASSETS="$WORK/$TEST/other" ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
  "$KENKA" replay render match.kenkarpl --from 6 --to 7 --size 320x180 --camera follow:1 --out r.mp4) > render.log 2>&1 ||
  fail "the replay does not render away from its folder"
grep -q "1 sail picture the replay carries drawn" render.log || fail "the render did not draw the replay's picture"
echo "ok: 11 hostile kites refused with their reasons and a forged offer dropped; a kite of one's own flown, watched and replayed from another folder"

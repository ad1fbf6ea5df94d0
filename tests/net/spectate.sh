# Spectators (issue #7): `kenka spectate` watches a hosted match over DDS and serves it live over
# HTTP while recording it. A viewer reads /stream.mjpg and decodes JPEG frames that change; a
# stalled viewer (connected, never reading) and a second spectator killed halfway do not slow
# the match or the stream; the page at / loads in headless Chromium and its screenshot shows
# the stream's picture; the recorded video decodes, whole. Where Chromium is not installed the
# rest is still checked, and the test then exits 77 (skipped), saying so.
TEST=spectate; D=17; PORT=18417
source "$(dirname "$0")/common.sh"
start host.jsonl "$KENKA" host --slots 2 --bots fighter,flier --id net-s1 --domain $D --seconds 25 --manja 0 --json
H=$LAST
start spectate.json kenka_render spectate --http 127.0.0.1:$PORT --out watched.mp4 --size 640x360 --fps 20 --domain $D --seconds 18 --json
S=$LAST
start spectate2.json kenka_render spectate --http 127.0.0.1:0 --size 320x180 --fps 10 --domain $D --json
S2=$LAST
# Wait for the stream to be up (the spectator renders once the first snapshot is in).
for i in $(seq 1 60); do "$MJPEG_READER" page $PORT > page.json 2>/dev/null && break; sleep 0.5; done
check "last['page_ok']" page.json "the page at / is served"
start stall.json "$MJPEG_READER" stall $PORT 10
ST=$LAST
sleep 3
"$MJPEG_READER" read $PORT 30 > read.json 2> read.err || fail "the viewer could not read 30 frames"
check "last['frames'] == 30 and last['width'] == 640 and last['height'] == 360 and last['distinct'] >= 20" read.json "30 frames of 640x360 that change"
kill -9 $S2
BROWSER=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$BROWSER" ]; then
  timeout 60 "$BROWSER" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=800,500 \
    --virtual-time-budget=4000 --timeout=6000 --screenshot="$PWD/shot.png" "http://127.0.0.1:$PORT/" > chromium.log 2>&1 || true
  [ -s shot.png ] || fail "headless Chromium wrote no screenshot ($(tail -n 3 chromium.log))"
  "$MJPEG_READER" screenshot shot.png > shot.json || fail "cannot read the screenshot"
  check "last['sky_px'] > 20000" shot.json "the screenshot shows the stream's picture (its sky) on the page"
fi
# The stalled viewer was a viewer: it had asked for the stream and been sent its start (its
# header and the first frames) before it stopped reading.
wait_for $ST 30 || fail "the stalled viewer failed"
check "last['stalled_s'] == 10 and last['stream'] and last['bytes'] > 0" stall.json "the stalled viewer was sent the stream"
wait_for $S 60 || fail "the spectator failed"
wait_for $H 120 || fail "the host failed"
check "last['frames'] > 15 * 16 and last['stream']['viewers'] >= 3" spectate.json "the spectator rendered at its rate and served the viewers"
# The video decodes (OpenCV's VideoCapture) with every frame the spectator drew, at its size,
# and the picture changes.
"$MJPEG_READER" video watched.mp4 > video.json 2> video.err || fail "watched.mp4 does not decode"
check "last['frames'] == $(py "last['frames']" spectate.json) and last['width'] == 640 and last['height'] == 360" video.json "the video holds every frame drawn, at 640x360"
check "last['first_last_diff'] > 3" video.json "the video's picture changes"
# The match's rate is its mean tick period: a host that falls behind catches up, and what it
# cannot make up (a stalled viewer holding it back) shows in the mean. How many single ticks
# ran late says how the two cores were shared by the host, two software-rendering spectators,
# the viewers and a browser (one run on a fresh machine had 308 of 2884 late at a mean of
# 8.334 ms); it is bounded loosely, and bench/spectate_bench.sh measures the cost against the
# host alone.
check "last['event'] == 'result' and abs(last['tick_period_mean_ms'] - 1000 / 120) < 0.25" host.jsonl "the match kept its tick rate (8.33 ms a tick)"
check "last['late_ticks'] < 0.25 * last['ticks']" host.jsonl "no more than a quarter of the ticks ran late"
if [ -z "$BROWSER" ]; then
  echo "SKIP: Chromium is not installed (scripts/install-deps.sh could not install it): the page was not looked at in a browser; the rest passed"
  exit 77
fi
echo "ok: stream read and decoded, a stalled viewer and a killed spectator did not slow the match; video decoded whole"

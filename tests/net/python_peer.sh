# A client written with a different DDS implementation speaks the protocol: Python's
# `cyclonedds` (PyPI, its own libddsc) reads a running match's announcement and snapshots,
# with types made from protocol/kenka.idl (issue #5). Skips (exit 77) only where the package
# cannot be installed.
TEST=python_peer; D=15
source "$(dirname "$0")/common.sh"
need_python_peer
start host.jsonl "$KENKA" host --bots flier,flier,fighter --slots 3 --id net-t5 --domain $D --seconds 25 --json
H=$LAST
# The same loopback-only DDS configuration as kenka uses by default.
export CYCLONEDDS_URI="file://$KENKA_ASSETS/dds/loopback.xml"
"$VENV/bin/python" "$(dirname "$0")/idl_peer.py" "$KENKA_IDL" $D net-t5 > peer.json 2> peer.err || fail "the Python peer failed"
wait_for $H 60 || fail "the host failed"
check "last['announced'] and last['arena'] == 'meadow' and last['slots'] == 3" peer.json "the Python peer read the announcement"
check "last['players'] == ['flier 1', 'flier 2', 'fighter 3']" peer.json "with its players"
check "last['snapshots'] >= 20 and last['ticks_rise'] and last['kites'] == 3" peer.json "and the snapshots"
check "all(h > 5 for h in last['kite_heights_m']) and last['chains_with_shapes'] > 10" peer.json "with kites in the air and line shapes"
echo "ok: a Python cyclonedds peer read the match from the IDL"

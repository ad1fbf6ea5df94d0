"""A rogue written with another DDS implementation (Python's `cyclonedds` from PyPI), its types
made from protocol/kenka.idl and then changed as an attacker would (issue #33):

- a snapshot reader whose `octet`s are `uint8` (XTypes' UINT8 where the IDL says BYTE): the
  type that made Debian's Cyclone DDS 0.10.2 crash in its type lookup (cyclonedds#1554);
- a join request whose name is an unbounded string of a megabyte (the IDL bounds it to 32);
- a thousand more join requests, as fast as it can write them.

usage: python_rogue.py IDL DOMAIN MATCH_ID  -> one JSON object on stdout
"""
import json
import sys
import time

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import idl_peer  # noqa: E402  (the IDL translator)

from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.core import Qos, Policy  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.util import duration  # noqa: E402


def main():
    idl_path, domain, match_id = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    source = idl_peer.translate(open(idl_path).read())
    # The attacker's changes: octet as uint8, the join request's name unbounded.
    source = source.replace("types.byte", "types.uint8")
    head, _, tail = source.partition("class JoinRequest(")
    tail = tail.replace("name: types.bounded_str[32]", "name: str", 1)
    ns = {}
    exec(head + "class JoinRequest(" + tail, ns)
    dp = DomainParticipant(domain)
    reliable = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
                   Policy.History.KeepAll)
    ann_qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.TransientLocal,
                  Policy.History.KeepLast(1))
    ann_r = DataReader(dp, Topic(dp, "kenka_announcement", ns["Announcement"]), qos=ann_qos)
    snap_r = DataReader(dp, Topic(dp, "kenka_snapshot", ns["Snapshot"]),
                        qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1)))
    join_w = DataWriter(dp, Topic(dp, "kenka_join_request", ns["JoinRequest"]), qos=reliable)
    found, snaps, deadline = None, 0, time.time() + 30
    while time.time() < deadline and found is None:
        for a in ann_r.take(N=16):
            if a.match_id == match_id:
                found = a
        time.sleep(0.01)
    zeros32, zeros64 = [0] * 32, [0] * 64

    def request(name, nonce):
        return ns["JoinRequest"](match_id=match_id, nonce=nonce, protocol=found.protocol, name=name,
                                 client_kind="player", incarnation=found.incarnation,
                                 client_sign_key=zeros32, client_kx_key=zeros32, rejoin_player=-1,
                                 challenge=zeros32, kite_offer=0, proof=zeros64)
    sent = 0
    if found is not None:
        time.sleep(1.0)  # let the host's reader match
        join_w.write(request("x" * (1 << 20), 1))
        sent += 1
        for k in range(1000):
            join_w.write(request("flood", 2 + k))
            sent += 1
        end = time.time() + 3
        while time.time() < end:
            snaps += len(snap_r.take(N=16))
            time.sleep(0.01)
    print(json.dumps({"announced": found is not None, "join_requests": sent, "snapshots_read": snaps}))


if __name__ == "__main__":
    main()

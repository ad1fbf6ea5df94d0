"""A client written with another DDS implementation (the `cyclonedds` package from PyPI, which
bundles its own libddsc) reads a running match's announcement and snapshots (issue #5). The
Python types are made from protocol/kenka.idl itself by the small translator below, so the
test reads the published IDL, not a copy of it.

usage: idl_peer.py IDL DOMAIN MATCH_ID  -> one JSON object on stdout
"""
import json
import re
import sys
import time

from cyclonedds.domain import DomainParticipant
from cyclonedds.core import Qos, Policy
from cyclonedds.topic import Topic
from cyclonedds.sub import DataReader
from cyclonedds.util import duration

# IDL's octet is XTypes' BYTE, not UINT8: a type that differs in that makes Cyclone 0.10.2 (the
# Debian host) fetch the peer's type object, and its parser crashes on UINT8 (cyclonedds#1554).
PRIMS = {
    "short": "types.int16", "unsigned short": "types.uint16", "long": "types.int32",
    "unsigned long": "types.uint32", "long long": "types.int64", "unsigned long long": "types.uint64",
    "float": "types.float32", "double": "types.float64", "boolean": "bool", "octet": "types.byte",
    "char": "types.char",
}


def py_type(t, enums):
    t = t.strip()
    m = re.fullmatch(r"string<(\d+)>", t)
    if m:
        return f"types.bounded_str[{m.group(1)}]"
    if t == "string":
        return "str"
    m = re.fullmatch(r"sequence<\s*(.+?)\s*(?:,\s*(\d+))?\s*>", t)
    if m:
        inner = py_type(m.group(1), enums)
        return f"types.sequence[{inner}, {m.group(2)}]" if m.group(2) else f"types.sequence[{inner}]"
    if t in PRIMS:
        return PRIMS[t]
    return t  # a struct or enum of the module


def translate(idl):
    """IDL (the subset kenka.idl uses) to Python source defining the types."""
    text = re.sub(r"//[^\n]*", "", idl)
    out = ["from dataclasses import dataclass", "from cyclonedds.idl import IdlStruct, IdlEnum",
           "import cyclonedds.idl.types as types", "from cyclonedds.idl.annotations import key", ""]
    scope = "kenka::net"
    enums = set()
    for m in re.finditer(r"enum\s+(\w+)\s*\{([^}]*)\}", text):
        enums.add(m.group(1))
        out.append(f"class {m.group(1)}(IdlEnum, typename='{scope}::{m.group(1)}'):")
        for i, name in enumerate(n.strip() for n in m.group(2).split(",") if n.strip()):
            out.append(f"    {name} = {i}")
        out.append("")
    for m in re.finditer(r"struct\s+(\w+)\s*\{([^}]*)\}", text):
        out.append("@dataclass")
        out.append(f"class {m.group(1)}(IdlStruct, typename='{scope}::{m.group(1)}'):")
        for field in (f.strip() for f in m.group(2).split(";") if f.strip()):
            is_key = field.startswith("@key")
            field = field.replace("@key", "").strip()
            fm = re.fullmatch(r"(.+?)\s+(\w+)\s*(?:\[(\d+)\])?", field, re.S)
            t = py_type(" ".join(fm.group(1).split()), enums)
            if fm.group(3):
                t = f"types.array[{t}, {fm.group(3)}]"
            out.append(f"    {fm.group(2)}: {t}")
            if is_key:
                out.append(f"    key('{fm.group(2)}')")
        out.append("")
    return "\n".join(out)


def main():
    idl_path, domain, match_id = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    ns = {}
    exec(translate(open(idl_path).read()), ns)
    dp = DomainParticipant(domain)
    ann_qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.TransientLocal,
                  Policy.History.KeepLast(1))
    snap_qos = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1))
    ann_r = DataReader(dp, Topic(dp, "kenka_announcement", ns["Announcement"]), qos=ann_qos)
    snap_r = DataReader(dp, Topic(dp, "kenka_snapshot", ns["Snapshot"]), qos=snap_qos)
    found, snaps = None, []
    deadline = time.time() + 40
    while time.time() < deadline and (found is None or len(snaps) < 20):
        for a in ann_r.take(N=16):
            if a.match_id == match_id and a.phase.name == "RUNNING":
                found = a
        for s in snap_r.take(N=16):
            if s.match_id == match_id:
                snaps.append(s)
        time.sleep(0.01)
    unit = 0.02  # kPositionUnit_m
    print(json.dumps({
        "announced": found is not None,
        "arena": found.arena if found else None,
        "slots": found.slots if found else 0,
        "players": [p.name for p in found.players] if found else [],
        "snapshots": len(snaps),
        "ticks_rise": all(b.tick > a.tick for a, b in zip(snaps, snaps[1:])),
        "kites": len(snaps[-1].kites) if snaps else 0,
        "kite_heights_m": [k.kite[2] * unit for k in snaps[-1].kites] if snaps else [],
        "chains_with_shapes": sum(1 for s in snaps for c in s.chains if len(c.bend) >= 3 and c.nodes >= 2),
    }))


if __name__ == "__main__":
    main()

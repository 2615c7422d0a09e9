#!/usr/bin/python3
"""Writes small ROS 1 bag v2.0 seeds for fuzz_io_bag_ros1_scan: 2 connections, 6 messages in
3 chunks (none, bz2, lz4 frame via the `lz4` CLI, as roslz4 writes frames), indexed; plus the
same bags with the index cut off (what a power loss leaves). Run: /usr/bin/python3 fuzz/make_ros1_seeds.py"""
import bz2
import os
import struct
import subprocess

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds", "fuzz_io_bag_ros1_scan")


def field(name, value):
    kv = name.encode() + b"=" + value
    return struct.pack("<I", len(kv)) + kv


def record(header_fields, data):
    header = b"".join(header_fields)
    return struct.pack("<I", len(header)) + header + struct.pack("<I", len(data)) + data


def time_bytes(sec, nsec):
    return struct.pack("<II", sec, nsec)


CONNECTIONS = [
    (0, "/imu", "sensor_msgs/Imu", "6a62c6daae103f4ff57a132d6f95cec2", "Header header\n"),
    (1, "/chatter", "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", "string data\n"),
]


def connection_record(conn):
    cid, topic, typ, md5, definition = conn
    data = (field("topic", topic.encode()) + field("type", typ.encode()) +
            field("md5sum", md5.encode()) + field("message_definition", definition.encode()))
    return record([field("op", b"\x07"), field("conn", struct.pack("<I", cid)),
                   field("topic", topic.encode())], data)


def compress(kind, raw):
    if kind == "none":
        return raw
    if kind == "bz2":
        return bz2.compress(raw)
    return subprocess.run(["lz4", "-c", "-q"], input=raw, stdout=subprocess.PIPE, check=True).stdout


def bag(kind):
    out = bytearray(b"#ROSBAG V2.0\n")
    header_at = len(out)
    out += record([field("op", b"\x03"), field("index_pos", struct.pack("<Q", 0)),
                   field("conn_count", struct.pack("<I", 2)),
                   field("chunk_count", struct.pack("<I", 3))], b" " * 64)
    chunk_infos = []
    for c in range(3):
        raw = bytearray()
        offsets = {0: [], 1: []}
        for conn in CONNECTIONS:
            raw += connection_record(conn)
        for m in range(2):
            cid = (c + m) % 2
            sec, nsec = 100 + c, m * 1000
            offsets[cid].append((sec, nsec, len(raw)))
            payload = struct.pack("<I", 5) + b"hello" if cid == 1 else bytes(range(40))
            raw += record([field("op", b"\x02"), field("conn", struct.pack("<I", cid)),
                           field("time", time_bytes(sec, nsec))], payload)
        chunk_pos = len(out)
        out += record([field("op", b"\x05"), field("compression", kind.encode()),
                       field("size", struct.pack("<I", len(raw)))], compress(kind, bytes(raw)))
        for cid, entries in offsets.items():
            if not entries:
                continue
            data = b"".join(time_bytes(s, n) + struct.pack("<I", o) for s, n, o in entries)
            out += record([field("op", b"\x04"), field("ver", struct.pack("<I", 1)),
                           field("conn", struct.pack("<I", cid)),
                           field("count", struct.pack("<I", len(entries)))], data)
        chunk_infos.append((chunk_pos, 100 + c, {k: len(v) for k, v in offsets.items() if v}))
    cut = len(out)
    index_pos = len(out)
    for conn in CONNECTIONS:
        out += connection_record(conn)
    for chunk_pos, sec, counts in chunk_infos:
        data = b"".join(struct.pack("<II", k, v) for k, v in counts.items())
        out += record([field("op", b"\x06"), field("ver", struct.pack("<I", 1)),
                       field("chunk_pos", struct.pack("<Q", chunk_pos)),
                       field("start_time", time_bytes(sec, 0)),
                       field("end_time", time_bytes(sec, 1000)),
                       field("count", struct.pack("<I", len(counts)))], data)
    # index_pos is the first field after op in the bag header: patch it in place.
    at = out.index(b"index_pos=", header_at) + len(b"index_pos=")
    out[at:at + 8] = struct.pack("<Q", index_pos)
    return bytes(out), cut


os.makedirs(OUT, exist_ok=True)
for kind in ("none", "bz2", "lz4"):
    data, cut = bag(kind)
    with open(os.path.join(OUT, kind + ".bag"), "wb") as f:
        f.write(data)
    with open(os.path.join(OUT, kind + "_unindexed.bag"), "wb") as f:
        f.write(data[:cut] + data[cut:cut + 10])

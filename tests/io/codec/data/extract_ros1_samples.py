#!/usr/bin/python3
"""Extracts the first N raw messages per topic from a ROS 1 bag (v2.0, none/bz2 chunks) into a
text fixture: one line per message "topic type md5 hex-bytes". Used once to make
ardrone_ros1_samples.txt from /work/shared/data/real/robot_localization/test3_ardrone_2014-10-02.bag.
Usage: extract_ros1_samples.py BAG N > out.txt"""
import bz2
import struct
import sys


def fields(header):
    out, i = {}, 0
    while i < len(header):
        (n,) = struct.unpack_from("<I", header, i)
        k, v = header[i + 4:i + 4 + n].split(b"=", 1)
        out[k.decode()] = v
        i += 4 + n
    return out


def records(buf, i=0):
    while i + 4 <= len(buf):
        (hl,) = struct.unpack_from("<I", buf, i)
        h = fields(buf[i + 4:i + 4 + hl])
        i += 4 + hl
        (dl,) = struct.unpack_from("<I", buf, i)
        yield h, buf[i + 4:i + 4 + dl]
        i += 4 + dl


def main():
    path, n = sys.argv[1], int(sys.argv[2])
    data = open(path, "rb").read()
    assert data.startswith(b"#ROSBAG V2.0\n")
    conns, count = {}, {}
    for h, d in records(data, 13):
        if h["op"] != b"\x05":
            continue
        comp = h["compression"]
        chunk = bz2.decompress(d) if comp == b"bz2" else d
        assert comp in (b"bz2", b"none"), comp
        for ch, cd in records(chunk):
            op = ch["op"]
            if op == b"\x07":
                c = fields(cd)
                conns[struct.unpack("<I", ch["conn"])[0]] = (ch["topic"].decode(), c["type"].decode(),
                                                             c["md5sum"].decode())
            elif op == b"\x02":
                topic, typ, md5 = conns[struct.unpack("<I", ch["conn"])[0]]
                if count.get(topic, 0) < n:
                    count[topic] = count.get(topic, 0) + 1
                    print(topic, typ, md5, cd.hex())
        if count and all(v >= n for v in count.values()) and len(count) == len(conns):
            break


main()

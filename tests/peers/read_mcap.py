"""Reads a gazegrammar recording with two independent readers and prints what they decoded.

Usage: read_mcap.py FILE

Prints one JSON object: for the PyPI `mcap` reader with `mcap-ros2-support`'s decoder and for
`rosbags`' AnyReader, per topic the schema, the message count, the first and the last message
as plain values, and a digest of every message (the sum of every number, bool and string
length in it, in field order), plus the file's profile, library, attachments and metadata.
"""

import json
import math
import sys
from pathlib import Path


def plain(value):
    """A decoded message (either reader's) as JSON values, fields in definition order."""
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    fields = getattr(value, "__dataclass_fields__", None)
    if fields is not None:
        # rosbags lists the constants too; a message's fields are lower case.
        names = [n for n in fields if n != "__msgtype__" and not n.isupper()]
    else:
        names = list(getattr(value, "__slots__", ()))
    return {n: plain(getattr(value, n)) for n in names}


def digest(value):
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        return float(len(value))
    if isinstance(value, list):
        if all(type(v) is int for v in value):
            # Image bytes: an exact integer sum, fast.
            return float(sum(value))
        return math.fsum(digest(v) for v in value)
    if isinstance(value, dict):
        return math.fsum(digest(v) for v in value.values())
    return 0.0


def add(topics, topic, schema, message):
    entry = topics.setdefault(
        topic, {"schema": schema, "count": 0, "first": None, "last": None, "digest": 0.0}
    )
    value = plain(message)
    entry["count"] += 1
    if entry["first"] is None:
        entry["first"] = value
    entry["last"] = value
    entry["digest"] += digest(value)


def with_mcap(path):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        topics = {}
        for schema, channel, _message, decoded in reader.iter_decoded_messages(log_time_order=False):
            add(topics, channel.topic, schema.name, decoded)
        attachments = {a.name: a.data.decode() for a in reader.iter_attachments()}
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        summary = reader.get_summary()
        chunks = [c.compression for c in summary.chunk_indexes]
        encodings = sorted({c.message_encoding for c in summary.channels.values()})
        schema_encodings = sorted({s.encoding for s in summary.schemas.values()})
    return {
        "profile": header.profile,
        "library": header.library,
        "topics": topics,
        "attachments": attachments,
        "metadata": metadata,
        "chunk_compressions": sorted(set(chunks)),
        "chunks": len(chunks),
        "message_encodings": encodings,
        "schema_encodings": schema_encodings,
    }


def with_rosbags(path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    topics = {}
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        for connection, _time, raw in reader.messages():
            add(topics, connection.topic, connection.msgtype, reader.deserialize(raw, connection.msgtype))
    return {"topics": topics}


if __name__ == "__main__":
    file = sys.argv[1]
    json.dump({"mcap": with_mcap(file), "rosbags": with_rosbags(file)}, sys.stdout)

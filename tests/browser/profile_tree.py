"""The call tree under one function of a `profile-web.mjs` record, in ms per frame (inclusive),
children above a threshold, to a depth.
usage: python3 tests/browser/profile_tree.py RECORD.json FUNCTION_SUBSTRING [DEPTH] [MIN_MS]"""

import json
import sys
from collections import defaultdict


def main() -> None:
    path, needle = sys.argv[1], sys.argv[2]
    depth = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    floor = float(sys.argv[4]) if len(sys.argv) > 4 else 0.05
    record = json.load(open(path))
    profile, frames = record["profile"], max(1, record["frames"])
    nodes = {n["id"]: n for n in profile["nodes"]}
    # Inclusive µs per node: a sample's time is the gap to the next one.
    own = defaultdict(float)
    deltas = profile["timeDeltas"]
    for i, node in enumerate(profile["samples"]):
        own[node] += deltas[i + 1] if i + 1 < len(deltas) else 0.0

    def total(node_id: int) -> float:
        n = nodes[node_id]
        return own[node_id] + sum(total(c) for c in n.get("children", []))

    def name(node_id: int) -> str:
        f = nodes[node_id]["callFrame"]
        short = f["functionName"] or "(anonymous)"
        return short.rsplit("::h", 1)[0][:110]

    # Merge the subtrees of every node whose name matches, by call path below it.
    merged: dict = {}

    def merge(node_id: int, into: dict) -> None:
        key = name(node_id)
        entry = into.setdefault(key, {"us": 0.0, "self": 0.0, "children": {}})
        entry["us"] += total(node_id)
        entry["self"] += own[node_id]
        for c in nodes[node_id].get("children", []):
            merge(c, entry["children"])

    def find(node_id: int) -> None:
        if needle in nodes[node_id]["callFrame"]["functionName"]:
            merge(node_id, merged)
            return
        for c in nodes[node_id].get("children", []):
            find(c)

    find(profile["nodes"][0]["id"])

    def show(tree: dict, level: int) -> None:
        for key, e in sorted(tree.items(), key=lambda kv: -kv[1]["us"]):
            ms = e["us"] / 1000 / frames
            if ms < floor:
                continue
            print(f"{'  ' * level}{ms:7.3f} (self {e['self'] / 1000 / frames:.3f})  {key}")
            if level + 1 < depth:
                show(e["children"], level + 1)

    print(f"{frames} frames; ms per frame under '{needle}':")
    show(merged, 0)


if __name__ == "__main__":
    main()

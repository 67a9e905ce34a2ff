#!/usr/bin/env python3
"""Where a corpus gained coverage: the PCs that the inputs of one corpus reach and those of an
older one do not, counted by the function that holds them.

    python3 fuzz/new_pcs.py BINARY OLD_CONTROL NEW_CONTROL [TOP]

Each control file comes from a merge of one whole corpus into an empty folder with the same
instrumented binary (its COV lines list the PC-table indices each input reaches first, so their
union is what the corpus covers):

    BINARY -merge=1 -use_counters=0 -merge_control_file=OLD_CONTROL empty/ OLD_CORPUS/

Indices are turned into addresses through the relocations of the binary's `__sancov_pcs`
section and into names through its symbol table (`readelf`, `nm`), so no sanitizer runtime or
debug information is needed; inlined code counts towards the function it was inlined into.
"""
import bisect
import collections
import re
import subprocess
import sys


def tool(*args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout.splitlines()


def covered(control):
    indices = set()
    with open(control) as f:
        for line in f:
            if line.startswith("COV "):
                indices.update(map(int, line.split()[2:]))
    return indices


def main():
    binary, old_control, new_control = sys.argv[1:4]
    top = int(sys.argv[4]) if len(sys.argv) > 4 else 30
    # __sancov_pcs holds (PC, flags) pairs of 8 bytes each; in a PIE the PCs are relocations.
    fields = next(l.split() for l in tool("readelf", "-SW", binary) if "__sancov_pcs" in l)
    at = fields.index("__sancov_pcs")
    start, size = int(fields[at + 2], 16), int(fields[at + 4], 16)
    pc_of = {}
    for line in tool("readelf", "-rW", binary):
        p = line.split()
        if len(p) >= 4 and p[2] == "R_X86_64_RELATIVE":
            offset = int(p[0], 16)
            if start <= offset < start + size and (offset - start) % 16 == 0:
                pc_of[(offset - start) // 16] = int(p[3], 16)
    functions = []
    for line in tool("nm", "-n", "-C", binary):
        p = line.split(" ", 2)
        if len(p) == 3 and p[0] and p[1] in "tTwW":
            functions.append((int(p[0], 16), re.sub(r"::h[0-9a-f]{16}$", "", p[2])))
    starts = [a for a, _ in functions]

    def function_of(index):
        i = bisect.bisect_right(starts, pc_of[index]) - 1
        return functions[i][1] if i >= 0 else "?"

    old, new = covered(old_control), covered(new_control)
    gained = new - old
    print(f"old {len(old)} PCs, new {len(new)}, gained {len(gained)}, lost {len(old - new)}")
    for name, count in collections.Counter(map(function_of, gained)).most_common(top):
        print(f"{count:6} {name[:150]}")


if __name__ == "__main__":
    main()

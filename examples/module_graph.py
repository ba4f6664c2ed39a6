#!/usr/bin/env python3
"""The model crate's module graph, room by room, against its floors (docs/architecture.md).

A room is a top-level module of `src/` (`fe`, `de`, `solver`, ...); an arrow A -> B is a `use`
or a path `crate::B::...` in A's code (doc comments and comments do not count). The floors,
bottom up, are `FLOORS`; an arrow may run sideways within a floor only where `SIDEWAYS` allows
it, and down otherwise. The script prints the arrows, the ones that run up a floor, the
sideways ones not allowed, and the cycles between rooms; with `--check` it exits 1 if there is
any. With `--dot` it prints the graph for Graphviz (`dot -Tpng`).

    python examples/module_graph.py            # the arrows and what breaks the floors
    python examples/module_graph.py --dot | dot -Tpng -o graph.png
"""

import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SRC = os.path.join(ROOT, "src")

# Bottom up. A room not listed is reported.
FLOORS = [
    ["exec", "simd"],                      # threads, colouring, SIMD: no physics
    ["material"],                          # material laws and constants
    ["scene"],                             # the description of a run
    ["de", "fe", "coupling", "contact", "injury"],   # the physics rooms
    ["mesh"],                              # scene -> discretisation
    ["solver"],                            # the model and its step
    ["fmi2"],                              # the FMU
]

# Arrows allowed within a floor (from, to).
SIDEWAYS = {("exec", "simd"), ("coupling", "de"), ("contact", "de")}


def rooms():
    out = {}
    for entry in sorted(os.listdir(SRC)):
        path = os.path.join(SRC, entry)
        if entry == "lib.rs":
            continue
        name = entry[:-3] if entry.endswith(".rs") else entry
        files = [path] if entry.endswith(".rs") else [
            os.path.join(d, f) for d, _, fs in os.walk(path) for f in fs if f.endswith(".rs")]
        out[name] = files
    return out


def code(text):
    """The text without comments (line comments, doc comments and block comments)."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(line.split("//")[0] for line in text.splitlines())


def arrows():
    found = {}
    names = rooms()
    for room, files in names.items():
        for f in files:
            text = code(open(f).read())
            for m in re.finditer(r"\bcrate::([a-z_0-9]+)", text):
                other = m.group(1)
                if other != room and other in names:
                    found.setdefault((room, other), set()).add(os.path.relpath(f, ROOT))
            # `use super::super::x` style paths that leave the room are rare; `super::` inside a
            # room stays in it
    return names, found


def floor_of(room):
    for k, floor in enumerate(FLOORS):
        if room in floor:
            return k
    return None


def cycles(edges, nodes):
    """Strongly connected components of more than one room (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for (a, b) in edges:
            if a != v:
                continue
            if b not in index:
                visit(b)
                low[v] = min(low[v], low[b])
            elif b in on:
                low[v] = min(low[v], index[b])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in nodes:
        if v not in index:
            visit(v)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--check", action="store_true", help="exit 1 if an arrow runs up or a cycle exists")
    p.add_argument("--dot", action="store_true", help="print the graph for Graphviz")
    a = p.parse_args(argv)
    names, found = arrows()
    if a.dot:
        print("digraph rooms {\n  rankdir=BT;")
        for k, floor in enumerate(FLOORS):
            print("  { rank=same; " + " ".join(f'"{r}";' for r in floor if r in names) + " }")
        for (x, y) in sorted(found):
            up = (floor_of(x) or 0) < (floor_of(y) or 0)
            print(f'  "{x}" -> "{y}"' + (' [color=red]' if up else '') + ";")
        print("}")
        return 0
    problems = []
    for room in names:
        if floor_of(room) is None:
            problems.append(f"room {room} is on no floor")
    for (x, y), files in sorted(found.items()):
        fx, fy = floor_of(x), floor_of(y)
        kind = ""
        if fx is not None and fy is not None:
            if fy > fx:
                kind = "UP"
            elif fy == fx and (x, y) not in SIDEWAYS:
                kind = "SIDEWAYS"
        print(f"{x:>9} -> {y:<9} {kind:<8} {', '.join(sorted(files))}")
        if kind:
            problems.append(f"{x} -> {y} runs {kind.lower()} ({', '.join(sorted(files))})")
    for comp in cycles(list(found), list(names)):
        problems.append("cycle: " + " <-> ".join(comp))
    print(f"\n{len(found)} arrows between {len(names)} rooms; {len(problems)} against the floors")
    for pr in problems:
        print("  " + pr)
    return 1 if a.check and problems else 0


if __name__ == "__main__":
    sys.exit(main())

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
    ["exec"],                                        # threads, colouring, SIMD: no physics
    ["material"],                                    # material laws and constants
    ["de", "fe", "coupling", "contact", "injury"],   # the physics rooms
    ["scene"],                                       # the description of a run
    ["mesh"],                                        # scene -> discretisation
    ["solver"],                                      # the model and its step
    ["fmi2"],                                        # the FMU
]

# Arrows allowed within a floor (from, to).
SIDEWAYS = {("coupling", "de"), ("contact", "de")}

# Rooms that may depend on these rooms only: the scene is a description, read by the mesher, the
# solver and the FMU, and itself reads only the materials (shared/ARCHITECTURE.md).
ONLY = {"scene": {"material"}}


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


def modules():
    """Every module of the crate that is a file: its path (`de::bond`) and its file."""
    out = {}
    for d, _, fs in os.walk(SRC):
        for f in fs:
            if not f.endswith(".rs"):
                continue
            rel = os.path.relpath(os.path.join(d, f), SRC)[:-3].split(os.sep)
            if rel[-1] == "mod":
                rel = rel[:-1]
            if rel == ["lib"]:
                rel = []
            out["::".join(rel)] = os.path.join(d, f)
    return out


USE = re.compile(r"\b((?:crate|super|self)(?:::super)*)((?:::[a-z_0-9]+)*)(::\{([^}]*)\})?")


def module_arrows():
    """Arrows between modules: a path `crate::a::b`, `super::x` or `self::x` in a module's code,
    resolved to the deepest module it names. A parent's own declarations and re-exports of its
    children (`pub mod x;`, `pub use x::Y;`) are the room's header, not arrows; a child's
    `super::Y` that the parent re-exports from a sibling is an arrow to that sibling."""
    mods = modules()
    reexports = {}
    for m, f in mods.items():
        for line in code(open(f).read()).splitlines():
            r = re.match(r"\s*pub use (?:self::)?([a-z_0-9]+)::(?:\{([^}]*)\}|([A-Za-z_0-9]+))", line)
            if r and (m + "::" + r.group(1) if m else r.group(1)) in mods:
                names = [n.strip().split(" as ")[-1] for n in (r.group(2) or r.group(3)).split(",")]
                for n in names:
                    reexports[(m, n)] = (m + "::" if m else "") + r.group(1)
    edges = {}
    for m, f in mods.items():
        here = m.split("::") if m else []
        for mt in USE.finditer(code(open(f).read())):
            head, tail, items = mt.group(1), [t for t in mt.group(2).split("::") if t], mt.group(4)
            if head.startswith("crate"):
                base = []
            elif head.startswith("self"):
                base = list(here)
            else:
                ups = head.count("super")
                # a file module's `super` is its parent; mod.rs is the module itself
                base = here[: len(here) - ups]
            targets = []
            for extra in ([n.strip().split(" as ")[0].split("::")[0] for n in items.split(",")] if items else [None]):
                path = base + tail + ([extra] if extra else [])
                # the deepest module the path names
                k = len(path)
                while k > 0 and "::".join(path[:k]) not in mods:
                    k -= 1
                target = "::".join(path[:k])
                if k < len(path) and (target, path[k]) in reexports:
                    target = reexports[(target, path[k])]
                targets.append(target)
            for t in targets:
                if t == m or t == "" or (t.startswith(m + "::") if m else True):
                    continue  # itself, the crate root, or its own child
                edges.setdefault((m, t), set()).add(os.path.relpath(f, ROOT))
    return mods, edges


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
    p.add_argument("--modules", action="store_true", help="the arrows between modules, and their cycles")
    a = p.parse_args(argv)
    if a.modules:
        mods, edges = module_arrows()
        found = cycles(list(edges), sorted(mods))
        for (x, y), files in sorted(edges.items()):
            print(f"{x:>28} -> {y}")
        print(f"\n{len(edges)} arrows between {len(mods)} modules; {len(found)} cycles")
        for comp in found:
            print("  cycle: " + " <-> ".join(comp))
        return 1 if a.check and found else 0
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
            elif x in ONLY and y not in ONLY[x]:
                kind = "BEYOND"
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

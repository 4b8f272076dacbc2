#!/usr/bin/env python3
"""The include graph of libscm by module, checked against its layers.

    python3 scripts/include_graph.py [--check] [--dot]

Reads every #include "..." of libscm/include and libscm/src, maps each file
to its module (the folder under scm/ or src/; remesh.h, remesh_to_scm.h and
scm.h are the facade) and prints, per module, the modules it includes. With
--check it exits 1 when a module includes one of its own layer or a higher
one (a back-edge), or when files include each other in a cycle.
"""
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "libscm")

# Lower layers first; a module may include only modules of lower layers.
LAYERS = [
    ["core"],
    ["io", "topology", "metrics"],
    ["param"],
    ["chart"],
    ["base"],
    ["refine"],
    ["atlas"],
    ["lift", "texture", "fit"],
    ["format"],
    ["facade"],
]
RANK = {m: i for i, layer in enumerate(LAYERS) for m in layer}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def module_of(path):
    """Module of a file given relative to include/scm or src (or an include path)."""
    parts = path.replace("\\", "/").split("/")
    if parts[0] == "scm":
        parts = parts[1:]
    return parts[0] if len(parts) > 1 else "facade"


def files():
    for base, prefix in ((os.path.join(ROOT, "include", "scm"), "scm/"), (os.path.join(ROOT, "src"), "")):
        for folder, _, names in os.walk(base):
            for name in names:
                if name.endswith((".h", ".cpp")):
                    full = os.path.join(folder, name)
                    yield full, prefix + os.path.relpath(full, base).replace(os.sep, "/")


def resolve(including, target, known):
    """The key of an included project file, or None for a system/third-party one."""
    if target in known:
        return target
    sibling = os.path.normpath(os.path.join(os.path.dirname(including), target)).replace(os.sep, "/")
    return sibling if sibling in known else None


def main():
    check, dot = "--check" in sys.argv, "--dot" in sys.argv
    text = {key: open(full, encoding="utf-8").read() for full, key in files()}
    edges = {key: set() for key in text}
    for key, body in text.items():
        for target in INCLUDE.findall(body):
            resolved = resolve(key, target, text)
            if resolved and resolved != key:
                edges[key].add(resolved)

    modules = {}
    for key, targets in edges.items():
        src = module_of(key)
        modules.setdefault(src, {})
        for t in targets:
            dst = module_of(t)
            if dst != src:
                modules[src].setdefault(dst, []).append((key, t))

    problems = []
    for src in sorted(modules, key=lambda m: (RANK.get(m, 99), m)):
        if src not in RANK:
            problems.append(f"module {src} has no layer: add it to LAYERS in scripts/include_graph.py")
        deps = sorted(modules[src], key=lambda m: (RANK.get(m, 99), m))
        print(f"{src:9} -> {', '.join(deps) if deps else '(nothing)'}")
        for dst in deps:
            if src in RANK and dst in RANK and RANK[dst] >= RANK[src]:
                for a, b in modules[src][dst]:
                    problems.append(f"back-edge {src} -> {dst}: {a} includes {b}")

    # File-level cycles (depth-first search with colours).
    colour, stack = {}, []

    def visit(node):
        colour[node] = 1
        stack.append(node)
        for nxt in sorted(edges[node]):
            if colour.get(nxt) == 1:
                problems.append("cycle: " + " -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif nxt not in colour:
                visit(nxt)
        stack.pop()
        colour[node] = 2

    for node in sorted(edges):
        if node not in colour:
            visit(node)

    if dot:
        print("digraph libscm {")
        for src, deps in sorted(modules.items()):
            for dst in sorted(deps):
                print(f'  "{src}" -> "{dst}";')
        print("}")
    for p in problems:
        print("include_graph: " + p, file=sys.stderr)
    if check and problems:
        return 1
    if check:
        print(f"include_graph: {len(text)} files, {sum(len(e) for e in edges.values())} includes: "
              "no back-edge, no cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The dependency graph between spacemesh's own libraries and apps, from CMake's --graphviz output.

usage: tools/library_graph.py DEPS.dot [--dot OUT.dot]
Prints one line per library or app: what it links (spacemesh targets first, then the third-party
packages). With --dot, also writes a small Graphviz file of the spacemesh targets alone, which
docs/architecture.md's picture is drawn from (dot -Tpng).
"""
import re
import sys

OURS = re.compile(r"^(spacemesh(_\w+)?|spacetrace|spaceview)$")
SKIP = {"spacemesh_warnings", "spacemesh_tetgen", "spacemesh_openmesh", "spacemesh_walk_kernel"}


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    text = open(sys.argv[1]).read()
    labels = {}
    for node, label in re.findall(r'"(node\d+)" \[ label = "([^"\\]+)', text):
        labels[node] = label
    edges = {}
    for a, b in re.findall(r'"(node\d+)" -> "(node\d+)"', text):
        la, lb = labels.get(a, a), labels.get(b, b)
        if OURS.match(la) and la not in SKIP and not la.endswith("_tests"):
            edges.setdefault(la, set()).add(lb)
    for name in sorted(edges):
        ours = sorted(d for d in edges[name] if OURS.match(d) and d not in SKIP)
        theirs = sorted(d for d in edges[name] if not OURS.match(d))
        print(f"{name}: {' '.join(ours) or '-'}  |  {' '.join(theirs)}")
    if "--dot" in sys.argv:
        out = sys.argv[sys.argv.index("--dot") + 1]
        with open(out, "w") as f:
            f.write("digraph layers {\n  rankdir=BT;\n  node [shape=box, fontname=Helvetica];\n")
            for name in sorted(edges):
                for dep in sorted(edges[name]):
                    if OURS.match(dep) and dep not in SKIP:
                        f.write(f'  "{name}" -> "{dep}";\n')
            f.write("}\n")


if __name__ == "__main__":
    main()

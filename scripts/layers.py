#!/usr/bin/env python3
"""Import cycles of the crate, read from `crate::` and `super::` paths (docs/ARCHITECTURE.md).

Prints the edges between top-level modules and between files of one folder, and every cycle
(strongly connected component with more than one member). `error` is left out: every module
returns its errors, and it names a few of their types. Exit status 1 if there is a cycle.
Comments and `#[cfg(test)]` modules are ignored (a test may use anything).
"""
import os
import re
import sys

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")
IGNORED = {"error"}


def code_of(path):
    text = open(path).read()
    cut = re.search(r"#\[cfg\(test\)\]\s*mod tests", text)
    if cut:
        text = text[: cut.start()]
    return "\n".join(l.split("//")[0] for l in text.splitlines())


def files():
    for root, _, names in os.walk(SRC):
        for n in names:
            if n.endswith(".rs"):
                p = os.path.join(root, n)
                rel = os.path.relpath(p, SRC)[:-3].split(os.sep)
                if rel[-1] == "mod":
                    rel = rel[:-1]
                yield p, rel


def reexports(folder):
    """Item name -> file for the `pub use file::{A, B}` lines of a folder's mod.rs."""
    path = os.path.join(SRC, *folder, "mod.rs")
    out = {}
    if os.path.exists(path):
        for f, items in re.findall(r"pub use ([a-z_0-9]+)::\{?([A-Za-z_0-9, ]+)\}?;", open(path).read()):
            for item in items.split(","):
                out[item.strip()] = f
    return out


def used_files(code, prefix, folder):
    """Files of `folder` that `code` names through `prefix` (`super::` or `crate::a::b::`),
    directly (`prefix file::`) or through an item the folder's mod.rs re-exports."""
    names = set(re.findall(re.escape(prefix) + r"([a-z_0-9]+)::", code))
    names |= set(re.findall(re.escape(prefix) + r"([a-z_0-9]+);", code))
    items = set(re.findall(re.escape(prefix) + r"([A-Z][A-Za-z_0-9]*)", code))
    for group in re.findall(re.escape(prefix) + r"\{([^}]*)\}", code):
        for item in group.split(","):
            item = item.strip().split("::")[0]
            (names if item[:1].islower() else items).add(item)
    exported = reexports(folder)
    names |= {exported[i] for i in items if i in exported}
    return names


def sccs(graph):
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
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

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def main():
    top, inner = {}, {}
    for path, rel in files():
        if not rel or rel[0] in ("main", "lib", "cli") or rel[0] in IGNORED:
            continue
        code = code_of(path)
        for m in re.findall(r"crate::([a-z_0-9]+)", code):
            if m != rel[0] and m not in IGNORED:
                top.setdefault(rel[0], set()).add(m)
        if len(rel) >= 2:
            folder, me = tuple(rel[:-1]), rel[-1]
            prefix = "crate::" + "::".join(folder) + "::"
            for m in used_files(code, "super::", folder) | used_files(code, prefix, folder):
                if m != me:
                    inner.setdefault(folder, {}).setdefault(me, set()).add(m)
    bad = 0
    for m in sorted(top):
        print(f"{m} -> {' '.join(sorted(top[m]))}")
    for c in sccs(top):
        print("CYCLE (top level):", " <-> ".join(c))
        bad += 1
    for folder, graph in sorted(inner.items()):
        names = {f for f in graph} | {w for v in graph.values() for w in v}
        graph = {v: {w for w in ws if w in names and w != "error"} for v, ws in graph.items()}
        for c in sccs(graph):
            print(f"CYCLE (in {'/'.join(folder)}):", " <-> ".join(c))
            bad += 1
    print("cycles:", bad)
    sys.exit(1 if bad else 0)


main()

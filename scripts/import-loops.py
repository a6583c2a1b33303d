#!/usr/bin/env python3
"""Finds import loops between the modules of each crate of the workspace.

A module is a file under src/ (`a.rs` or `a/mod.rs` is `a`, `a/b.rs` is `a::b`). Module A
depends on module B when A's code names `crate::B...`, `super::...` or `self::...` (its
`use` lines and paths in code alike; a file's `#[cfg(test)] mod tests` is its child module `tests`).
A path through a re-export at the crate root (`crate::Config`, where lib.rs says
`pub use config::Config`) counts as naming the module the item is defined in. A parent
declaring its children (`mod b;`) is not a dependency; a parent re-exporting a child's item
is. Prints every loop and exits 1 if there is one.

    scripts/import-loops.py [crate dir...]   default: crates/* and web
"""
import re
import sys
from pathlib import Path

PATH = re.compile(r"\b(crate|super|self)((?:::[A-Za-z_][A-Za-z0-9_]*)+)")
GROUP = re.compile(r"\b(crate|super|self)::\{([^;]*?)\}", re.S)
REEXPORT = re.compile(r"pub use (?:self::|crate::)?([a-z_][a-z0-9_]*)::(\{[^;]*\}|[A-Za-z0-9_]+)\s*;", re.S)


def modules(src: Path) -> dict[tuple[str, ...], Path]:
    found = {}
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src)
        if rel.parts[0] == "bin" or rel.name == "main.rs" and len(rel.parts) == 1:
            continue
        parts = list(rel.with_suffix("").parts)
        if parts[-1] in ("mod", "lib"):
            parts = parts[:-1]
        found[tuple(parts)] = f
    return found


def strip_comments(text: str) -> str:
    text = re.sub(r"//[^\n]*", "", text)
    return re.sub(r'"(?:\\.|[^"\\])*"', '""', text)


def _split_tests(text: str):
    parts = re.split(r"#\[cfg\(test\)\]\s*mod tests\b", text, maxsplit=1)
    return (parts[0], None, parts[1] if len(parts) > 1 else "")


def root_items(lib: str) -> dict[str, str]:
    """Names re-exported at the crate root, and the top-level module each comes from."""
    items = {}
    for module, names in REEXPORT.findall(lib):
        for name in re.findall(r"[A-Za-z_][A-Za-z0-9_]*", names):
            items[name] = module
    return items


def resolve(here, anchor, names, mods, items):
    if anchor == "crate":
        base = ()
    elif anchor == "self":
        base = here
    else:
        base = here[:-1]
    parts = list(names)
    if anchor == "crate" and parts and (parts[0],) not in mods and parts[0] in items:
        return (items[parts[0]],)
    target = base
    for p in parts:
        if target + (p,) in mods:
            target = target + (p,)
        else:
            break
    return target


def edges_of(here, text, mods, items):
    found = set()
    for anchor, group in GROUP.findall(text):
        for entry in re.split(r",(?![^{]*\})", group):
            names = re.findall(r"[A-Za-z_][A-Za-z0-9_]*", entry.split("{")[0])
            found.add(resolve(here, anchor, names, mods, items))
    for anchor, rest in PATH.findall(text):
        found.add(resolve(here, anchor, rest.strip(":").split("::"), mods, items))
    # Neither a module itself nor its own submodules is a dependency.
    return {t for t in found if t != here and t[: len(here)] != here or t == ()} - {here}


def loops(graph):
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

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
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(component)

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def name(m):
    return "::".join(m) or "(crate root)"


def main(dirs):
    failed = False
    for d in dirs:
        src = Path(d) / "src"
        if not src.is_dir():
            continue
        mods = modules(src)
        lib = src / "lib.rs"
        items = root_items(strip_comments(lib.read_text())) if lib.exists() else {}
        graph = {}
        for here, f in mods.items():
            text = strip_comments(f.read_text())
            # A file's unit tests are its child module `tests`, which the file does not use.
            code, _, tests = _split_tests(text)
            graph[here] = edges_of(here, code, mods, items)
            if tests:
                graph[here + ("tests",)] = edges_of(here + ("tests",), tests, mods, items)
        for component in loops(graph):
            failed = True
            print(f"{d}: import loop between {', '.join(sorted(name(m) for m in component))}")
            for m in sorted(component):
                inside = sorted(name(t) for t in graph[m] if t in component)
                print(f"    {name(m)} -> {', '.join(inside)}")
    if not failed:
        print(f"no import loops in {len(dirs)} crates")
    return 1 if failed else 0


if __name__ == "__main__":
    args = sys.argv[1:] or sorted(str(p) for p in Path("crates").iterdir()) + ["web"]
    sys.exit(main(args))

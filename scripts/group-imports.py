#!/usr/bin/env python3
"""Groups each file's top-level `use` block as std, external crates, then this crate, with
a blank line between groups (rustfmt's `group_imports = "StdExternalCrate"`, which stable
rustfmt does not have). Sorting within a group is left to rustfmt.

    scripts/group-imports.py [--check] [folder...]   default: crates and web
"""
import re
import sys
from pathlib import Path

STD = ("std", "core", "alloc")
LOCAL = ("crate", "super", "self")


def group_of(statement: str) -> int:
    m = re.match(r"(?:pub(?:\([^)]*\))?\s+)?use\s+:*(\w+)", statement)
    root = m.group(1) if m else ""
    return 0 if root in STD else 2 if root in LOCAL else 1


def statements(lines, start):
    """The `use` statements (and only them, with no attributes or comments between) from
    `start`, and where the block ends."""
    out, i = [], start
    while i < len(lines):
        line = lines[i]
        if line.strip() == "":
            i += 1
            continue
        if not re.match(r"(pub(\([^)]*\))?\s+)?use\s", line):
            break
        j = i
        while not lines[j].rstrip().endswith(";"):
            j += 1
        out.append("\n".join(lines[i : j + 1]))
        i = j + 1
    # Trailing blank lines belong to what follows.
    while i > start and lines[i - 1].strip() == "":
        i -= 1
    return out, i


def regroup(text: str) -> str:
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        if re.match(r"(pub(\([^)]*\))?\s+)?use\s", lines[i]):
            block, end = statements(lines, i)
            groups = [[s for s in block if group_of(s) == g] for g in range(3)]
            new = "\n\n".join("\n".join(g) for g in groups if g).split("\n")
            lines[i:end] = new
            i += len(new)
        else:
            i += 1
    return "\n".join(lines)


def main(args):
    check = args[:1] == ["--check"]
    folders = args[1:] if check else args
    changed = []
    for folder in folders or ["crates", "web"]:
        for path in sorted(Path(folder).rglob("*.rs")):
            text = path.read_text()
            new = regroup(text)
            if new != text:
                changed.append(path)
                if not check:
                    path.write_text(new)
    for path in changed:
        print(f"{path}: imports {'not grouped' if check else 'grouped'}")
    return 1 if check and changed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

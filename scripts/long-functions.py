#!/usr/bin/env python3
"""Lists the functions longer than a limit (80 lines by default) in the given folders.

A function runs from its `fn` line to its closing brace at the same indentation; a
Leptos `view!` inside counts as it is written. Exits 1 if any is over the limit.

    scripts/long-functions.py [--max N] [folder...]   default: web/src
"""
import re
import sys
from pathlib import Path

FN = re.compile(r"^(\s*)(?:pub(?:\([^)]*\))?\s+)?(?:async\s+)?(?:const\s+)?fn\s+(\w+)")


def long_functions(path: Path, limit: int):
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        m = FN.match(line)
        if not m or line.rstrip().endswith(";"):
            continue
        indent = m.group(1)
        for j in range(i + 1, len(lines)):
            if lines[j] == indent + "}":
                length = j - i + 1
                if length > limit:
                    yield m.group(2), i + 1, length
                break


def main(args):
    limit = 80
    if args[:1] == ["--max"]:
        limit, args = int(args[1]), args[2:]
    found = 0
    for folder in args or ["web/src"]:
        for path in sorted(Path(folder).rglob("*.rs")):
            for name, line, length in long_functions(path, limit):
                found += 1
                print(f"{path}:{line}: fn {name} is {length} lines (limit {limit})")
    if not found:
        print(f"no function over {limit} lines in {', '.join(args or ['web/src'])}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""Checks that every pointer of docs/README.md resolves: each path it names (fem/..., modal/...,
coupling/..., io/..., tests/...) exists, and each `symbol` of a table row, or written right after
a path in the text, is found in one of the files of its row (or in that path). For `Type::member`
both names must be found. Prints every pointer that does not resolve; exits 1 if any.
  tools/check_doc_pointers.py [SOURCE_DIR]"""
import pathlib
import re
import sys

PATH = re.compile(r"\b(?:fem|modal|coupling|io|tests|benchmarks|tools)/[\w/.-]+\.(?:cpp|hpp|py|sh)\b")
SYMBOL = re.compile(r"`([A-Za-z_][\w:]*)`")


def found(symbol: str, texts: list) -> bool:
    return all(any(re.search(r"\b" + re.escape(part) + r"\b", t) for t in texts) for part in symbol.split("::"))


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    readme = (root / "docs/README.md").read_text()
    problems, checked = [], 0

    def texts_of(paths, where):
        texts = []
        for p in paths:
            f = root / p
            if not f.is_file():
                problems.append(f"{where}: {p} does not exist")
            else:
                texts.append(f.read_text(errors="replace"))
        return texts

    for line in readme.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")] if line.startswith("|") else []
        if len(cells) >= 4 and PATH.search(cells[2]):
            # A table row: eq. | label | files | functions; ';' separates groups of files and functions.
            file_groups, symbol_groups = cells[2].split(";"), cells[3].split(";")
            for k, files in enumerate(file_groups):
                paths = PATH.findall(files)
                symbols = SYMBOL.findall(symbol_groups[k] if len(file_groups) == len(symbol_groups) else cells[3])
                texts = texts_of(paths, f"row {cells[0]} {cells[1]}")
                for s in symbols:
                    checked += 1
                    if texts and not found(s, texts):
                        problems.append(f"row {cells[0]} {cells[1]}: `{s}` is not in {', '.join(paths)}")
            continue
        for m in PATH.finditer(line):
            texts = texts_of([m.group(0)], "text")
            after = re.match(r"\s+`([A-Za-z_][\w:]*)`", line[m.end():])
            if after and texts:
                checked += 1
                if not found(after.group(1), texts):
                    problems.append(f"text: `{after.group(1)}` is not in {m.group(0)}")
    for p in problems:
        print(p)
    print(f"docs/README.md: {checked} symbol pointers checked, {len(problems)} unresolved")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

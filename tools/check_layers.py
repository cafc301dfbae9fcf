#!/usr/bin/env python3
"""Checks that every project #include runs downward in the layer order (CONTRIBUTING.md,
"Layers"): fem <- modal <- coupling <- io/formats <- io/pipeline <- io/results <- io/report <-
io/app. A file may include its own layer and any layer below it. Prints each violation as
FILE: includes HEADER and exits 1 when there is any. Usage: tools/check_layers.py [SOURCE_DIR]"""
import pathlib
import re
import sys

LAYERS = ["fem", "modal", "coupling", "io/formats", "io/pipeline", "io/results", "io/report", "io/app"]


def layer_of(path: str) -> int:
    best = -1
    for i, layer in enumerate(LAYERS):
        if path.startswith(layer + "/"):
            best = i
    return best


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
    bad = 0
    for file in sorted(root.glob("**/*.[ch]pp")):
        rel = file.relative_to(root).as_posix()
        own = layer_of(rel)
        if own < 0:
            continue
        for header in include.findall(file.read_text(errors="replace")):
            if layer_of(header) > own:
                print(f"{rel}: includes {header} ({LAYERS[layer_of(header)]} is above {LAYERS[own]})")
                bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

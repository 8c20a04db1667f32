#!/usr/bin/env python3
"""long_functions.py MAX FILE...: the functions of FILEs longer than MAX lines (from
the first line of the signature to the closing brace), one "LINES FILE:LINE NAME" a
line; exit 1 if there is one. Comments and strings are skipped; a function is a
brace at depth 0 after a parenthesis (not an initialiser or a type)."""
import re
import sys


def long_functions(path, most):
    text = open(path, encoding="utf-8", errors="replace").read()
    # comments and strings blanked, newlines kept
    text = re.sub(r'//[^\n]*|/\*.*?\*/|"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'',
                  lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)
    lines = text.split("\n")
    depth, start, head, name = 0, None, None, "?"
    for i, line in enumerate(lines):
        if depth == 0 and re.match(r"^[A-Za-z_]", line) and not line.startswith("#"):
            head = i
        for ch in line:
            if ch == "{":
                if depth == 0:
                    sig = " ".join(lines[head:i + 1]) if head is not None else line
                    before = sig.split("{")[0]
                    is_fn = re.search(r"\)\s*$", before) and "=" not in before.split("(")[0]
                    start = head if is_fn else None
                    names = re.findall(r"(\w+)\s*\(", sig)
                    name = names[0] if names else "?"
                depth += 1
            elif ch == "}":
                depth -= 1
                if depth == 0 and start is not None:
                    if i - start + 1 > most:
                        yield i - start + 1, start + 1, name
                    start = None


def main():
    most, bad = int(sys.argv[1]), 0
    for path in sys.argv[2:]:
        for n, line, name in long_functions(path, most):
            print(f"{n:4d} {path}:{line} {name}")
            bad = 1
    return bad


if __name__ == "__main__":
    sys.exit(main())

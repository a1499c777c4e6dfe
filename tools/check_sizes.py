#!/usr/bin/env python3
"""The size rules of aedem's C++ sources: no file above 600 lines, and no
function above 120 lines in app/, io/ and sim/ (where the run's plumbing
lives; the kernels' loops are measured by their files).

Usage: tools/check_sizes.py [ROOT]. Prints every breach; exit 1 if any.
"""
import pathlib
import re
import sys

MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 120
FUNCTION_FOLDERS = ("app", "io", "sim")
SOURCE_FOLDERS = ("core", "laws", "kernels", "ae", "sim", "io", "app", "mpi", "python", "bench", "tests")


def code_only(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|R"([^(]*)\(.*?\)\1"|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def functions(text):
    """(name, first line, last line) of every function body, lambdas inside counted with their function."""
    code = code_only(text)
    stack = []  # kinds of the open blocks: "scope" (namespace, class, enum, extern) or "function" or "inner"
    head_start = 0  # where the text before the next brace begins
    line = 1
    out = []
    for pos, ch in enumerate(code):
        if ch == "\n":
            line += 1
        elif ch == "{":
            head = code[head_start:pos]
            in_function = any(k in ("function", "inner") for k, _, _ in stack)
            if in_function:
                kind = "inner"
            elif re.search(r"\b(namespace|struct|class|union|enum)\b[^()]*$", head) or re.search(r'extern\s*$', head):
                kind = "scope"
            elif ")" in head:
                kind = "function"
            else:
                kind = "inner"  # an initializer or array at namespace scope
            name = ""
            if kind == "function":
                m = re.search(r"([~\w:]+(?:<[^()]*>)?)\s*\([^;{}]*$", head, re.S)
                name = m.group(1) if m else "?"
                # the line the signature starts on: back over the head's lines, forward over its leading blank ones
                leading = head[: len(head) - len(head.lstrip())]
                first = line - head.count("\n") + leading.count("\n")
            else:
                first = line
            stack.append((kind, name, first))
            head_start = pos + 1
        elif ch == "}":
            if stack:
                kind, name, first = stack.pop()
                if kind == "function":
                    out.append((name, first, line))
            head_start = pos + 1
        elif ch == ";":
            head_start = pos + 1
    return out


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    breaches = []
    for folder in SOURCE_FOLDERS:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".hpp", ".h") or not path.is_file():
                continue
            text = path.read_text(encoding="utf-8", errors="replace")
            rel = path.relative_to(root)
            lines = text.count("\n") + (0 if text.endswith("\n") else 1)
            if lines > MAX_FILE_LINES:
                breaches.append(f"{rel}: {lines} lines (at most {MAX_FILE_LINES})")
            if rel.parts[0] in FUNCTION_FOLDERS:
                for name, first, last in functions(text):
                    if last - first + 1 > MAX_FUNCTION_LINES:
                        breaches.append(f"{rel}:{first}: {name} is {last - first + 1} lines (at most {MAX_FUNCTION_LINES})")
    for b in breaches:
        print(b)
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Functions longer than a limit (default 80 lines) without a stated reason.

A function's length is the number of lines from the first line of its signature to its closing
brace. A long function passes when the comment block right above its signature has a line
starting with `// Long because:` (say why a split would not help, e.g. an option table).

Heuristic, no compiler: comments, string and character literals and preprocessor lines are
blanked, then braces are matched. At namespace or class scope, a `{` whose text since the
previous `;`, `{` or `}` ends in `)` (plus const, noexcept, override, final, mutable or a
trailing return type) opens a function body, as does the `{` after a constructor's initialiser
list; lambdas and blocks inside a function belong to it.

Usage: check_function_length.py [--max-lines N] [--list] ROOT [DIR...]
  DIR defaults to common controller bridge tools (below ROOT); *.cpp, *.h and *.inc are read.
  Exit 0 when every long function states its reason, 1 otherwise (each offender printed as
  path:line: name, N lines), 2 on bad arguments. --list prints the long functions with reasons too.
"""
import argparse
import os
import re
import sys

DEFAULT_DIRS = ["common", "controller", "bridge", "tools"]
EXTENSIONS = (".cpp", ".h", ".inc")
REASON = "// Long because:"
TRAILER = re.compile(r"\)\s*((const|noexcept|override|final|mutable|&|&&)\s*|->[^{;]*)*$")
INIT_LIST = re.compile(r"\)\s*(noexcept\s*)?:(?!:)")
SCOPE = re.compile(r"\b(namespace|class|struct|union|enum|extern)\b")


def blank_code(text):
    """The text with comments, literals and preprocessor lines replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    at_line_start = True
    while i < n:
        c = text[i]
        if at_line_start and c == "#":
            j = i
            while j < n and (text[j] != "\n" or text[j - 1] == "\\"):
                j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == "\n":
            at_line_start = True
            out.append(c)
            i += 1
            continue
        if not c.isspace():
            at_line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator: 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else " ")
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def function_name(header):
    """The name before the parameter list of a signature (`Class::name`, `operator()`, a lambda)."""
    init = INIT_LIST.search(header)
    if init:
        header = header[:init.start() + 1]
    depth = 0
    for k in range(len(header) - 1, -1, -1):
        if header[k] == ")":
            depth += 1
        elif header[k] == "(":
            depth -= 1
            if depth == 0:
                m = re.search(r"([~\w:]+(?:operator\s*[^\s(]+)?|\])\s*$", header[:k])
                if m:
                    return "lambda" if m.group(1) == "]" else m.group(1)
                return "?"
    return "?"


def long_functions(path, max_lines):
    """(line, name, length, reason) of every function in path longer than max_lines."""
    with open(path, encoding="utf-8", errors="replace") as f:
        raw = f.read()
    code = blank_code(raw)
    lines = raw.split("\n")
    line_of = [0] * (len(code) + 1)
    line = 1
    for k, ch in enumerate(code):
        line_of[k] = line
        if ch == "\n":
            line += 1
    line_of[len(code)] = line

    found = []
    stack = []  # per open brace: "scope", "other", or ("function", start_line, name)
    header_start = 0
    function_depth = None  # index in stack of the function being read
    in_init_list = False
    for k, ch in enumerate(code):
        if function_depth is not None:
            if ch == "{":
                stack.append("other")
            elif ch == "}":
                top = stack.pop()
                if len(stack) == function_depth:
                    _, start, name = top
                    length = line_of[k] - start + 1
                    if length > max_lines:
                        found.append((start, name, length, reason_above(lines, start)))
                    function_depth = None
                    header_start = k + 1
            continue
        if ch == ";":
            header_start = k + 1
            in_init_list = False
        elif ch == "{":
            header = code[header_start:k]
            if not in_init_list and INIT_LIST.search(header) and header.count("(") == header.count(")"):
                in_init_list = True
            if in_init_list and k > 0 and (code[k - 1].isalnum() or code[k - 1] == "_"):
                stack.append("other")  # a member initialised with braces: b_{x}
                continue
            stripped = header.strip()
            balanced = header.count("(") == header.count(")")
            if in_init_list or (balanced and TRAILER.search(stripped) and not SCOPE.search(stripped.split("(")[0])
                                and not re.match(r"^(if|for|while|switch|catch)\b", stripped)):
                offset = len(header) - len(header.lstrip())
                start = line_of[header_start + offset]
                stack.append(("function", start, function_name(header)))
                function_depth = len(stack) - 1
                in_init_list = False
            elif SCOPE.search(stripped) or not stripped:
                stack.append("scope")
                header_start = k + 1
            else:
                stack.append("other")
        elif ch == "}":
            if stack:
                stack.pop()
            if not in_init_list:  # the end of a braced member initialiser keeps the signature
                header_start = k + 1
    return found


def reason_above(lines, start_line):
    """The `// Long because:` line in the comment block right above line start_line (1-based), or ""."""
    k = start_line - 2
    while k >= 0 and lines[k].strip().startswith("//"):
        if lines[k].strip().startswith(REASON):
            return lines[k].strip()[len(REASON):].strip()
        k -= 1
    return ""


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--max-lines", type=int, default=80)
    parser.add_argument("--list", action="store_true", help="also print long functions that state a reason")
    parser.add_argument("root")
    parser.add_argument("dirs", nargs="*", default=DEFAULT_DIRS)
    args = parser.parse_args(argv)
    if args.max_lines < 1:
        print("check_function_length: --max-lines must be >= 1", file=sys.stderr)
        return 2
    offenders = reasoned = 0
    for d in args.dirs:
        top = os.path.join(args.root, d)
        if not os.path.isdir(top):
            print(f"check_function_length: no folder {top}", file=sys.stderr)
            return 2
        for folder, subdirs, files in os.walk(top):
            subdirs.sort()
            for name in sorted(files):
                if not name.endswith(EXTENSIONS):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, args.root)
                for start, fname, length, reason in long_functions(path, args.max_lines):
                    if reason:
                        reasoned += 1
                        if args.list:
                            print(f"{rel}:{start}: {fname}, {length} lines (long because: {reason})")
                    else:
                        offenders += 1
                        print(f"{rel}:{start}: {fname}, {length} lines, over {args.max_lines} without a "
                              f"'{REASON}' comment above it")
    print(f"check_function_length: {offenders} function(s) over {args.max_lines} lines without a reason, "
          f"{reasoned} with one")
    return 1 if offenders else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

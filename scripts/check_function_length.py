#!/usr/bin/env python3
"""Finds C++ functions longer than a limit (issue 31: none over 120 lines in
core/ or sweep/).

Usage: check_function_length.py [--limit N] DIR [DIR...]

Scans every *.cpp and *.hpp under the folders. A function's length counts
from the first line of its signature to the line of its closing brace, both
included. Braces are matched on the source with its comments, string and
character literals and preprocessor lines blanked out; a brace opened inside
a function body (a block, a lambda, a local class) belongs to that function.
C++ is parsed only as far as this code base needs (no requires-clauses, no
function-try-blocks). Prints each offender as `path:line: name (N lines)` and
exits 1 if there is any, 0 if there is none (2 if a folder is missing).
"""

import argparse
import os
import re
import sys


def blank_non_code(text):
    """Returns text with comments, literals and preprocessor lines replaced by
    spaces (newlines kept), so that every brace left is a code brace and every
    offset keeps its line."""
    out = list(text)
    n = len(text)
    i = 0
    at_line_start = True  # only whitespace since the last newline

    def blank(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if c == "\n":
            at_line_start = True
            i += 1
            continue
        if c in " \t\r\f\v":
            i += 1
            continue
        if at_line_start and c == "#":
            # A directive runs to the first newline not escaped by a backslash.
            j = i
            while j < n and not (text[j] == "\n" and text[j - 1] != "\\"):
                j += 1
            blank(i, j)
            i = j
            continue
        at_line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            blank(i, j)
            i = j
        elif c == '"':
            if RAW_PREFIX.search(text, max(0, i - 4), i):
                # R"delim( ... )delim": no escapes, ends at )delim"
                paren = text.find("(", i)
                delim = text[i + 1:paren]
                end = text.find(")" + delim + '"', paren)
                j = n if end < 0 else end + len(delim) + 2
            else:
                j = skip_quoted(text, i, '"')
            blank(i, j)
            i = j
        elif c == "'":
            if is_digit_separator(text, i):
                i += 1
                continue
            j = skip_quoted(text, i, "'")
            blank(i, j)
            i = j
        else:
            i += 1
    return "".join(out)


RAW_PREFIX = re.compile(r'(?<![\w])(?:u8|u|U|L)?R$')


def skip_quoted(text, i, quote):
    """Returns the offset just past the literal opened by the quote at i."""
    j = i + 1
    while j < len(text):
        if text[j] == "\\":
            j += 2
            continue
        if text[j] == quote or text[j] == "\n":
            return j + 1
        j += 1
    return j


def is_digit_separator(text, i):
    """True if the ' at i sits inside a number (1'000'000), not a char literal."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_'."):
        j -= 1
    return j < i and text[j].isdigit()


# What comes before a signature's first character: space and access labels.
LEADING = re.compile(r'(?:\s*(?:public|private|protected)\s*:(?!:))*\s*')
CONTAINER = re.compile(r'^(?:template\s*<.*>\s*)?(?:(?:inline\s+)?namespace\b|extern\s*$|'
                       r'(?:typedef\s+)?(?:class|struct|union)\b)', re.S)
ENUM = re.compile(r'^(?:typedef\s+)?enum\b')
NAME = re.compile(r'((?:~\s*)?(?:operator\s*(?:\(\)|[^\s(]+)|[A-Za-z_]\w*)'
                  r'(?:\s*<[^()]*>)?(?:\s*::\s*(?:~\s*)?(?:operator\s*(?:\(\)|[^\s(]+)|[A-Za-z_]\w*)'
                  r'(?:\s*<[^()]*>)?)*)\s*$')


def top_level(header):
    """The header with everything inside parentheses removed, and whether its
    parentheses balance."""
    depth = 0
    kept = []
    for c in header:
        if c == "(":
            depth += 1
            if depth == 1:
                kept.append("(")
        elif c == ")":
            depth -= 1
            if depth == 0:
                kept.append(")")
        elif depth == 0:
            kept.append(c)
    return "".join(kept), depth == 0


def classify(header):
    """What a brace opened at namespace or class scope opens: 'container'
    (namespace, class, extern "C"), 'function' or 'data' (an enum, an
    initializer, a brace inside an expression)."""
    header = header[LEADING.match(header).end():].rstrip()
    flat, balanced = top_level(header)
    if not balanced or ENUM.match(flat):
        return "data"
    if CONTAINER.match(flat) and "()" not in flat:
        return "container"
    # An assignment outside parentheses makes it an initializer; operator=,
    # == and the like are names, not assignments.
    without_ops = re.sub(r'operator\s*[^\s(]*', 'operator', flat)
    if re.search(r'(?<![=!<>])=(?!=)', without_ops) or "()" not in flat:
        return "data"
    if re.search(r'\)\s*(?:const|noexcept|override|final|mutable|volatile|&|\s)*$', flat):
        return "function"  # f(...) const, or a constructor's list ending in b_(b)
    if re.search(r'\)[^()]*->', flat):
        return "function"  # auto f(...) -> T
    if flat.endswith("}"):
        return "function"  # a constructor's list ending in b_{b}
    return "data"  # a member's brace initializer in a constructor's list: a_{


def function_name(header):
    """The (qualified) name before the parameter list."""
    header = header[LEADING.match(header).end():]
    depth = 0
    for k, c in enumerate(header):
        if c == "(":
            if depth == 0:
                m = NAME.search(header[:k])
                if m and m.group(1).split("::")[-1].strip() not in ("decltype", "alignas", "__attribute__"):
                    return re.sub(r'\s+', '', m.group(1))
            depth += 1
        elif c == ")":
            depth -= 1
    return "?"


def find_functions(text):
    """Yields (first line, last line, name) of every function defined in text
    (1-based lines)."""
    code = blank_non_code(text)
    line_of = []
    line = 1
    for c in code:
        line_of.append(line)
        if c == "\n":
            line += 1
    # The open braces: (kind, where its text starts, name). A function's
    # body swallows everything inside it, a data brace everything inside it.
    stack = []
    header_start = 0
    for i, c in enumerate(code):
        at_scope = not stack or stack[-1][0] == "container"
        if c == ";" and at_scope:
            header_start = i + 1
        elif c == "{":
            if not at_scope:
                stack.append(("inner", i, None))
                continue
            header = code[header_start:i]
            kind = classify(header)
            if kind == "function":
                lead = LEADING.match(header).end()
                first = header_start + lead
                stack.append(("function", first, function_name(header)))
            else:
                stack.append((kind, i, None))
                if kind == "container":
                    header_start = i + 1
        elif c == "}" and stack:
            kind, start, name = stack.pop()
            if kind == "function":
                yield line_of[start], line_of[i], name
            # A closed data brace (a member's b_{b} in a constructor's list,
            # an `= {...}`) stays part of the header it is in.
            if kind in ("function", "container"):
                header_start = i + 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="+", help="folders to scan")
    parser.add_argument("--limit", type=int, default=120,
                        help="the longest a function may be, in lines (default 120)")
    args = parser.parse_args()
    offenders = 0
    for folder in args.dirs:
        if not os.path.isdir(folder):
            print(f"{folder}: not a folder", file=sys.stderr)
            return 2
        paths = []
        for dirpath, dirnames, filenames in os.walk(folder):
            dirnames.sort()
            paths += [os.path.join(dirpath, f) for f in sorted(filenames)
                      if f.endswith((".cpp", ".hpp"))]
        for path in paths:
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read()
            for first, last, name in find_functions(text):
                length = last - first + 1
                if length > args.limit:
                    print(f"{path}:{first}: {name} ({length} lines)")
                    offenders += 1
    if offenders:
        print(f"{offenders} function(s) over {args.limit} lines", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

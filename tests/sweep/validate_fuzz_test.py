#!/usr/bin/env python3
"""Fuzz test of `cavopt validate`: a few hundred mutants of a valid study
file (types, ranges, sizes, nesting, includes, encodings, truncations),
reproducible from a fixed seed. Each mutant is made with the verdict it must
get, and must get it: exit 0 (valid) for one that is, exit 2 (invalid) for
one that is not, never a signal and never a hang (20 s bound); an invalid
one's message names the file; and nothing is written next to it. Both
verdicts are expected often, so a validator that accepts everything, or
rejects everything, fails (issue 33: exit 0 or 2 was accepted for every
mutant).

Usage: validate_fuzz_test.py CAVOPT [MUTANTS]"""
import os
import random
import re
import subprocess
import sys
import tempfile

CAVOPT = sys.argv[1]
COUNT = int(sys.argv[2]) if len(sys.argv) > 2 else 300
rng = random.Random(2026)

BASE = """[study]
name = "fuzz"
description = "a valid study to mutate"
seeding = "nearest"

[base]
nodes = 30
k1 = 1.0
k3 = 0.1
verify = true
heat_load_max_mj_m2 = "none"

[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 23.94]
k2 = [0.1, 1]

[[sweep]]
kind = "one_at_a_time"
ld_max = [2.2, 2.5]
nodes = [25, 30]

[[sweep]]
kind = "list"
cases = [ { k1 = 10 }, { q_min_kpa = 20.0, heat_load_max_mj_m2 = 1500 } ]
"""

MC = """
[[sweep]]
kind = "monte_carlo"
runs = 3
seed = 7
q_min_kpa = { distribution = "uniform", min = 12, max = 20 }
"""

ACCEPT, REJECT = "accept", "reject"

# The values a key of BASE may be given, each with the verdict it must get:
# only values whose verdict the study format settles (a wrong type, out of
# range, a TOML syntax error; or a plainly valid one), so that a validator
# accepting, or rejecting, everything fails. Keys by the table they are in.
BAD_ANY = ['"text"', "[]", "{ a = 1 }", "[[1]]", "2026-12-14", "99999999999999999999", "nan", "inf"]
VALUES = {
    "name": ([('"text"', ACCEPT), ("'lit'", ACCEPT), ('"a-b_1"', ACCEPT), ('""', REJECT), ("3", REJECT),
              ("true", REJECT), ("[]", REJECT), ('"a b"', REJECT)]),
    "description": ([('"text"', ACCEPT), ('""', ACCEPT), ("'lit'", ACCEPT), ("3", REJECT), ("[]", REJECT),
                     ("true", REJECT)]),
    "seeding": ([('"cold"', ACCEPT), ('"nearest"', ACCEPT), ('"text"', REJECT), ("3", REJECT), ("[]", REJECT)]),
    "nodes": ([("25", ACCEPT), ("40", ACCEPT), ("100", ACCEPT), ("0", REJECT), ("-1", REJECT), ("true", REJECT),
               ("-inf", REJECT)] + [(v, REJECT) for v in BAD_ANY]),
    "k1": ([("0.5", ACCEPT), ("2", ACCEPT), ("-1", REJECT), ("true", REJECT), ("-inf", REJECT), ('[1, "a"]', REJECT)]
           + [(v, REJECT) for v in BAD_ANY]),
    "verify": ([("false", ACCEPT), ("true", ACCEPT), ("3", REJECT), ('"text"', REJECT), ("[]", REJECT)]),
    "heat_load_max_mj_m2": ([("1500", ACCEPT), ('"none"', ACCEPT), ('"text"', REJECT), ("-1", REJECT),
                             ("true", REJECT), ("nan", REJECT), ("[]", REJECT)]),
    "kind": ([('"text"', REJECT), ("3", REJECT), ("[]", REJECT), ('""', REJECT)]),
    "q_min_kpa": ([("[15.0]", ACCEPT), ("[12, 20.5]", ACCEPT), ('"text"', REJECT), ('[1, "a"]', REJECT),
                   ("[[1]]", REJECT), ("{ a = 1 }", REJECT), ("true", REJECT), ('["a"]', REJECT)]),
    "ld_max": ([("[2.3]", ACCEPT), ('"text"', REJECT), ('["a"]', REJECT), ("[[2.2]]", REJECT), ("true", REJECT)]),
    "nodes[]": ([("[25, 40]", ACCEPT), ("[0]", REJECT), ('["a"]', REJECT), ("true", REJECT), ("[-1]", REJECT)]),
    "cases": ([("[ { k1 = 2 } ]", ACCEPT), ("3", REJECT), ('[1, "a"]', REJECT), ("[ { unknown_key = 1 } ]", REJECT),
               ('[ { k1 = "text" } ]', REJECT)]),
}
VALUES["k3"] = VALUES["k1"]
VALUES["k2"] = VALUES["ld_max"][:1] + [("[0.5, 2]", ACCEPT)] + VALUES["ld_max"][1:]


def key_lines(t):
    """(line index, the VALUES key) of each `key = value` line of t."""
    out = []
    for i, l in enumerate(t.split("\n")):
        if " = " not in l:
            continue
        k = l.split(" = ")[0]
        if k == "nodes" and l.split(" = ")[1].startswith("["):
            k = "nodes[]"
        out.append((i, k))
    return out


def m_value(t):  # a value of the wrong type, out of range, or a valid one
    lines = t.split("\n")
    i, k = rng.choice(key_lines(t))
    value, expect = rng.choice(VALUES[k])
    lines[i] = lines[i].split(" = ")[0] + " = " + value
    return "\n".join(lines), expect


# Lines a table may gain, right under its header, with their verdicts: an
# unknown key, a known one valid or not, and one the table already has
# (a TOML duplicate key).
KEYS = {
    "[study]": [("unknown_key = 1", REJECT), ('name = "again"', REJECT), ("seeding = 3", REJECT),
                ("polish_passes = -5", REJECT)],
    "[base]": [("unknown_key = 1", REJECT), ("mass_kg = 950", ACCEPT), ('branch = "positive"', ACCEPT),
               ("ld_max = 2.3", ACCEPT), ("nodes = 40", REJECT), ("mass_kg = -1", REJECT),
               ('branch = "sideways"', REJECT), ('area_m2 = "text"', REJECT), ("mode = 3", REJECT)],
    "[[sweep]]": [("unknown_key = 1", REJECT), ('kind = "grid"', REJECT), ("mass_kg = [950, 1000]", ACCEPT),
                  ("mass_kg = [-1]", REJECT)],
}


def m_key(t):  # a key added to a table
    lines = t.split("\n")
    headers = [i for i, l in enumerate(lines) if l in KEYS]
    i = rng.choice(headers)
    line, expect = rng.choice(KEYS[lines[i]])
    if lines[i] == "[[sweep]]" and line.startswith("mass_kg = [") and "list" in lines[i + 1]:
        line, expect = "unknown_key = 1", REJECT  # a list sweep takes cases = [...] only
    lines.insert(i + 1, line)
    return "\n".join(lines), expect


def m_truncate(t):
    """Cut inside a string, a list or after `= ` (a TOML syntax error), or
    after a whole block (a smaller valid study)."""
    kind = rng.randrange(4)
    if kind == 0:  # inside a quoted string
        spans = [(m.start() + 1, m.end() - 1) for m in re.finditer(r'"[^"\n]+"', t)]
        a, b = rng.choice(spans)
        return t[: rng.randrange(a, b)], REJECT
    if kind == 1:  # inside a list
        spans = [(m.start() + 1, m.end() - 1) for m in re.finditer(r"\[[^\]\n\[]+\]", t) if " = " in
                 t[t.rfind("\n", 0, m.start()):m.start()]]
        a, b = rng.choice(spans)
        return t[: rng.randrange(a, b + 1)], REJECT
    if kind == 2:  # a value cut off
        ends = [m.end() for m in re.finditer(r" = ", t)]
        return t[: rng.choice(ends)], REJECT
    ends = [m.start() for m in re.finditer(r"\n\n\[\[sweep\]\]", t)]  # before the 2nd or 3rd sweep
    return t[: rng.choice(ends[1:]) + 1], ACCEPT


# Bytes no TOML file may hold anywhere: ASCII control characters (but tab,
# LF and CR) and bytes that never occur in UTF-8.
BAD_BYTES = [b for b in range(0x20) if b not in (0x09, 0x0A, 0x0D)] + [0x7F, 0xC0, 0xC1] + list(range(0xF5, 0x100))


def m_bytes(t):  # bytes replaced: by ones TOML forbids, or letters of the description by letters
    b = bytearray(t.encode())
    if rng.random() < 0.7:
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] = rng.choice(BAD_BYTES)
        return bytes(b), REJECT
    start = t.index('"a valid study to mutate"') + 1
    for _ in range(rng.randint(1, 8)):
        i = start + rng.randrange(len("a valid study to mutate"))
        if chr(b[i]).isalpha():
            b[i] = ord(rng.choice("abcdefghijklmnopqrstuvwxyz"))
    return bytes(b), ACCEPT


def m_encoding(t):
    return rng.choice([
        (b"\xef\xbb\xbf" + t.encode(), ACCEPT),                  # UTF-8 BOM
        (t.encode("utf-16"), REJECT),                            # UTF-16 with BOM
        (t.replace("\n", "\r\n").encode(), ACCEPT),              # CRLF
        (t.encode().replace(b"fuzz", b"f\x00zz"), REJECT),       # a NUL byte
        (t.encode().replace(b"valid", b"\xff\xfe\xc3"), REJECT),  # invalid UTF-8
        (t.replace("fuzz", "f\u00fcz\u00e9").encode(), REJECT),  # a name not of ASCII letters
        (t.replace("valid", "v\u00e4lid \u2713").encode(), ACCEPT),  # a non-ASCII description
    ])


def m_size(t):
    kind = rng.randrange(5)
    if kind == 0:  # a name of 64 characters (the most), or longer; a line over 8192 bytes
        n = rng.choice([64, 65, 5000, 8100, 30000])
        return t.replace('"fuzz"', '"' + "a" * n + '"'), ACCEPT if n <= 64 else REJECT
    if kind == 1:  # a long list on one line (refused over 8192 bytes), or over many (refused over 50000 cases)
        n, sep, expect = rng.choice([(500, ",", ACCEPT), (5000, ",", REJECT), (5000, ",\n", ACCEPT),
                                     (60000, ",\n", REJECT)])
        values = sep.join(f"{10 + i * 0.0001:.4f}" for i in range(n))
        return t.replace("[11.97, 23.94]", "[" + values + "]"), expect
    if kind == 2:  # a huge grid (60^4 cases)
        return t + '\n[[sweep]]\nkind = "grid"\n' + "".join(
            f"{k} = [{', '.join(str(i + 1) for i in range(60))}]\n" for k in ("k1", "k2", "k3", "mass_kg")), REJECT
    if kind == 3:
        runs = rng.choice([0, 3, 50001, 10 ** 9, "guidance"])
        if runs == "guidance":  # a dispersion of guided flights only, in a study of optima
            return t + MC.replace("q_min_kpa = {", "mass_offset = { distribution = \"normal\", sigma = 0.01 }\n#"), REJECT
        return t + MC.replace("runs = 3", "runs = " + str(runs)), ACCEPT if runs == 3 else REJECT
    return t * rng.choice([2, 200]), REJECT  # duplicated tables


def m_nesting(t):  # arrays nested in a list of numbers, up to past the nesting limit
    d = rng.choice([2, 31, 33, 1000, 20000])
    nl = "\n" if rng.random() < 0.5 else ""
    return t.replace("[11.97, 23.94]", ("[" + nl) * d + "1" + ("]" + nl) * d), REJECT


INCLUDES = {"/dev/zero": REJECT, "pipe.toml": REJECT, "missing.toml": REJECT, "self.toml": REJECT,
            "DIR": REJECT, "binary.toml": REJECT, "big.toml": REJECT, "valid_inc.toml": ACCEPT,
            "../" * 40 + "etc/passwd": REJECT}


def m_include(t, dirpath):
    target = rng.choice(sorted(INCLUDES))
    expect = INCLUDES[target]
    target = dirpath if target == "DIR" else target
    return t.replace('seeding = "nearest"', f'seeding = "nearest"\ninclude = ["{target}"]'), expect


MUTATIONS = [m_value, m_key, m_truncate, m_bytes, m_encoding, m_size, m_nesting, "include"]


def listing(d):
    out = {}
    for name in os.listdir(d):
        p = os.path.join(d, name)
        st = os.lstat(p)
        out[name] = (st.st_size, st.st_mtime_ns)
    return out


def main():
    counts = {}
    failures = []
    valid = rejected = 0
    expected = {ACCEPT: 0, REJECT: 0}
    with tempfile.TemporaryDirectory() as d:
        os.mkfifo(os.path.join(d, "pipe.toml"))
        with open(os.path.join(d, "binary.toml"), "wb") as f:
            f.write(bytes(range(256)) * 16)
        with open(os.path.join(d, "big.toml"), "w") as f:
            f.write("#" * (2 << 20))
        with open(os.path.join(d, "valid_inc.toml"), "w") as f:
            f.write('[study]\nname = "inc"\n[base]\nnodes = 25\n')
        for i in range(COUNT):
            mut = MUTATIONS[i % len(MUTATIONS)]
            name = mut if isinstance(mut, str) else mut.__name__
            text, expect = m_include(BASE, d) if mut == "include" else mut(BASE)
            expected[expect] += 1
            if mut == "include" and "self.toml" in text:
                path = os.path.join(d, "self.toml")
            else:
                path = os.path.join(d, f"mutant{i:04d}.toml")
            with open(path, "wb") as f:
                f.write(text if isinstance(text, bytes) else text.encode())
            before = listing(d)
            try:
                r = subprocess.run([CAVOPT, "validate", path], capture_output=True, timeout=20)
            except subprocess.TimeoutExpired:
                failures.append(f"{name} #{i}: hung (killed after 20 s)")
                os.remove(path)
                continue
            out = (r.stdout + r.stderr).decode(errors="replace")
            counts[name] = counts.get(name, 0) + 1
            if r.returncode < 0:
                failures.append(f"{name} #{i}: signal {-r.returncode}: {out[-300:]}")
            elif r.returncode not in (0, 2):
                failures.append(f"{name} #{i}: exit {r.returncode}: {out[-300:]}")
            elif r.returncode != (0 if expect == ACCEPT else 2):
                shown = text if isinstance(text, str) else text.decode(errors="replace")
                failures.append(f"{name} #{i}: expected {expect}, exit {r.returncode}: {out[:300]!r}"
                                f" (mutant: {shown[:400]!r})")
            elif r.returncode == 2 and path not in out:
                failures.append(f"{name} #{i}: the message does not name the file: {out[:300]}")
            if listing(d) != before:
                failures.append(f"{name} #{i}: validate wrote next to the study file")
            if r.returncode == 0:
                valid += 1
            elif r.returncode == 2:
                rejected += 1
            os.remove(path)
    print(f"mutants: {COUNT} ({valid} valid, {rejected} rejected; expected {expected[ACCEPT]} valid,"
          f" {expected[REJECT]} rejected); by kind: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    # Both verdicts are asked for, so neither a constant answer passes.
    if COUNT >= 50 and min(expected.values()) < COUNT // 10:
        failures.append(f"too few mutants of one verdict: {expected}")
    for f in failures:
        print("FAIL:", f)
    print(f"{COUNT - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

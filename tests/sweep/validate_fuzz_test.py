#!/usr/bin/env python3
"""Fuzz test of `cavopt validate`: a few hundred mutants of a valid study
file (types, ranges, sizes, nesting, includes, encodings, truncations),
reproducible from a fixed seed. Each mutant must be answered with exit 0
(valid) or 2 (invalid), never a signal and never a hang (20 s bound); an
invalid one's message names the file; and nothing is written next to it.

Usage: validate_fuzz_test.py CAVOPT [MUTANTS]"""
import os
import random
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
mode = "guidance"
"""

VALUES = ["1e308", "-1e308", "nan", "inf", "-inf", "0", "-0.0", "0x10", "1e-300", "-1",
          "\"text\"", "true", "[]", "[1, \"a\"]", "{ a = 1 }", "\"none\"", "400", "401",
          "3", "99999999999999999999", "1_000", "2026-12-14", "\"\"", "'lit'", "[[1]]"]
KEYS = ["nodes", "k1", "k2", "q_min_kpa", "heat_load_max_mj_m2", "ld_max", "mass_kg",
        "area_m2", "cd0", "rho0_kg_m3", "speed_f_mps", "tf_max_s", "verify_step_s",
        "mode", "branch", "mass_offset", "guidance_cycle_s", "unknown_key", "kind", "runs",
        "name", "include", "seeding"]


def m_value(t):  # a value of the wrong type or out of range
    lines = t.split("\n")
    idx = [i for i, l in enumerate(lines) if " = " in l]
    i = rng.choice(idx)
    k = lines[i].split(" = ")[0]
    lines[i] = k + " = " + rng.choice(VALUES)
    return "\n".join(lines)


def m_key(t):  # a key added anywhere
    lines = t.split("\n")
    i = rng.randrange(len(lines))
    lines.insert(i, rng.choice(KEYS) + " = " + rng.choice(VALUES))
    return "\n".join(lines)


def m_truncate(t):
    return t[: rng.randrange(len(t))]


def m_bytes(t):  # random byte flips, in and out of ASCII
    b = bytearray(t.encode())
    for _ in range(rng.randint(1, 8)):
        b[rng.randrange(len(b))] = rng.randrange(256)
    return bytes(b)


def m_encoding(t):
    return rng.choice([
        b"\xef\xbb\xbf" + t.encode(),                 # UTF-8 BOM
        t.encode("utf-16"),                            # UTF-16 with BOM
        t.replace("\n", "\r\n").encode(),              # CRLF
        t.encode().replace(b"fuzz", b"f\x00zz"),       # a NUL byte
        t.encode().replace(b"valid", b"\xff\xfe\xc3"),  # invalid UTF-8
        t.replace("fuzz", "f\u00fcz\u00e9").encode(),  # non-ASCII name
    ])


def m_size(t):
    kind = rng.randrange(5)
    if kind == 0:
        return t.replace('"fuzz"', '"' + "a" * rng.choice([65, 5000, 8100, 30000]) + '"')
    if kind == 1:  # a long list on one line, or over many
        n = rng.choice([1000, 5000, 60000])
        sep = ",\n" if rng.random() < 0.5 else ","
        return t.replace("[11.97, 23.94]", "[" + sep.join(["12"] * n) + "]")
    if kind == 2:  # a huge grid
        return t + '\n[[sweep]]\nkind = "grid"\n' + "".join(
            f"{k} = [{', '.join(str(i + 1) for i in range(60))}]\n" for k in ("k1", "k2", "k3", "mass_kg"))
    if kind == 3:
        return t + MC.replace("runs = 3", "runs = " + str(rng.choice([0, 50001, 10 ** 9])))
    return t * rng.choice([2, 200])  # duplicated tables


def m_nesting(t):
    d = rng.choice([31, 33, 1000, 20000])
    nl = "\n" if rng.random() < 0.5 else ""
    return t.replace("[11.97, 23.94]", ("[" + nl) * d + "1" + ("]" + nl) * d)


def m_include(t, dirpath):
    target = rng.choice(["/dev/zero", "/dev/null", "pipe.toml", "missing.toml", "self.toml",
                         dirpath, "binary.toml", "big.toml", "valid_inc.toml", "../" * 40 + "etc/passwd"])
    return t.replace('seeding = "nearest"', f'seeding = "nearest"\ninclude = ["{target}"]')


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
            text = m_include(BASE, d) if mut == "include" else mut(BASE)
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
                continue
            out = (r.stdout + r.stderr).decode(errors="replace")
            counts[name] = counts.get(name, 0) + 1
            if r.returncode < 0:
                failures.append(f"{name} #{i}: signal {-r.returncode}: {out[-300:]}")
            elif r.returncode not in (0, 2):
                failures.append(f"{name} #{i}: exit {r.returncode}: {out[-300:]}")
            elif r.returncode == 2 and path not in out:
                failures.append(f"{name} #{i}: the message does not name the file: {out[:300]}")
            if listing(d) != before:
                failures.append(f"{name} #{i}: validate wrote next to the study file")
            if r.returncode == 0:
                valid += 1
            elif r.returncode == 2:
                rejected += 1
            if path.endswith("self.toml"):
                os.remove(path)
            else:
                os.remove(path)
    print(f"mutants: {COUNT} ({valid} valid, {rejected} rejected); by kind: "
          + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    for f in failures:
        print("FAIL:", f)
    print(f"{COUNT - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

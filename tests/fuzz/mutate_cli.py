#!/usr/bin/env python3
"""A mutation campaign over real files, through the CLI (issue 14, "Done when").

Each mutant is a real file of ../shared/data (whole up to 4.5 MB, else its first 4.5 MB), changed
one way: 1 to 16 random bits flipped in the body or in the header, truncated at a random byte, or
its header spliced onto the body of another file of the same format. Every mutant goes through `mscale info` and `mscale normals`;
the mesh formats also through `curvature`, `igss` and `simplify`, the cheapest settings each.

A run passes when it exits 0, 1 or 2 within the time limit and prints no sanitizer report. Exit 2
(the input refused) must come with a message naming the file. A crash, a signal, a hang, a
sanitizer report or a refusal that does not say which file is a finding; the mutant is kept in
OUT/findings/ with the command, to become a regression input.

Only the standard library: usable from ./run test and ./run fuzz.
"""
import argparse
import os
import random
import shutil
import subprocess
import sys
import time

FORMATS = {".ply", ".pcd", ".las", ".obj", ".off", ".xyz", ".pts"}
MESHES = {".ply", ".obj", ".off"}
HEAD = 4608 * 1024


def header_length(data, ext):
    """Bytes of the header: up to end_header/DATA for PLY/PCD, the 375-byte LAS 1.2 block, or a line."""
    if ext == ".ply":
        i = data.find(b"end_header")
        return i + 11 if i >= 0 else min(len(data), 64)
    if ext == ".pcd":
        i = data.find(b"DATA")
        j = data.find(b"\n", i) if i >= 0 else -1
        return j + 1 if j >= 0 else min(len(data), 64)
    if ext == ".las":
        return min(len(data), 375)
    j = data.find(b"\n")
    return j + 1 if j >= 0 else len(data)


def mutate(rng, data, ext, others):
    """One mutant. Flips in the body keep the header valid, so that the run reaches the kernels
    with NaN, huge or duplicated coordinates and broken faces; flips in the header change counts,
    types and encodings; truncations and splices give bodies their header does not describe."""
    kind = rng.choices(["body", "header", "truncate", "splice"], weights=[5, 2, 2, 1])[0]
    h = header_length(data, ext)
    if kind == "splice" and others:
        donor = rng.choice(others)
        return kind, donor[: header_length(donor, ext)] + data[h:]
    if kind in ("truncate", "splice") or len(data) <= h:
        return "truncate", data[: rng.randrange(len(data) + 1)]
    b = bytearray(data)
    lo, hi = (h, len(b)) if kind == "body" else (0, max(h, 1))
    for _ in range(rng.randint(1, 16)):
        b[rng.randrange(lo, hi)] ^= 1 << rng.randrange(8)
    return kind + " flips", bytes(b)


def commands(mscale, path, ext, work):
    out = os.path.join(work, "out")
    yield [mscale, "info", path]
    yield [mscale, "normals", path, "-o", out + ".h5", "--quiet", "--threads", "2"]
    if ext in MESHES:
        yield [mscale, "curvature", path, "-o", out + ".c.h5", "--radii", "0.1", "--voxels-per-radius", "4", "--quiet"]
        yield [mscale, "igss", path, "-o", out + ".i.h5", "--steps", "2", "--save-every", "1", "--quiet"]
        yield [mscale, "simplify", path, "-o", out + ".s.ply", "--faces", "64", "--plain", "--quiet"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mscale", required=True, help="the mscale binary (the sanitizer build's)")
    ap.add_argument("--data", required=True, help="../shared/data")
    ap.add_argument("--out", required=True, help="scratch and findings folder")
    ap.add_argument("--mutants", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=120, help="seconds per run before it counts as a hang")
    a = ap.parse_args()

    files = sorted(
        os.path.join(d, f) for d, _, fs in os.walk(a.data) for f in fs if os.path.splitext(f)[1].lower() in FORMATS)
    if not files:
        print(f"mutate_cli: no scans under {a.data}", file=sys.stderr)
        return 77  # ctest SKIP_RETURN_CODE
    heads = {}
    for f in files:
        with open(f, "rb") as h:
            heads[f] = h.read(HEAD)
    rng = random.Random(a.seed)
    work = os.path.join(a.out, "work")
    findings = os.path.join(a.out, "findings")
    os.makedirs(work, exist_ok=True)
    runs = failures = 0
    exits = {}
    start = time.time()
    for m in range(a.mutants):
        src = rng.choice(files)
        ext = os.path.splitext(src)[1].lower()
        others = [heads[f] for f in files if f != src and os.path.splitext(f)[1].lower() == ext]
        kind, data = mutate(rng, heads[src], ext, others)
        path = os.path.join(work, f"mutant{ext}")
        with open(path, "wb") as h:
            h.write(data)
        for cmd in commands(a.mscale, path, ext, work):
            runs += 1
            problem = None
            try:
                r = subprocess.run(cmd, capture_output=True, timeout=a.timeout,
                                   env=dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1"))
                err = r.stderr.decode(errors="replace")
                exits[r.returncode] = exits.get(r.returncode, 0) + 1
                if r.returncode not in (0, 1, 2):
                    problem = f"exit {r.returncode}"
                elif "Sanitizer" in err or "runtime error:" in err:
                    problem = "sanitizer report"
                elif r.returncode == 2 and path not in err:
                    problem = "refusal does not name the file"
            except subprocess.TimeoutExpired:
                problem, err = f"no exit within {a.timeout:.0f} s", ""
            if problem:
                failures += 1
                os.makedirs(findings, exist_ok=True)
                keep = os.path.join(findings, f"m{m}-{os.path.basename(src)}{ext}")
                shutil.copyfile(path, keep)
                with open(keep + ".txt", "w") as h:
                    h.write(f"{problem}\nsource: {src} ({kind})\ncommand: {' '.join(cmd)}\n\n{err[-4000:]}")
                print(f"FINDING {problem}: {' '.join(cmd[1:2])} on {kind} of {src}, kept as {keep}")
    shutil.rmtree(work, ignore_errors=True)
    codes = ", ".join(f"exit {k}: {v}" for k, v in sorted(exits.items()))
    print(f"mutate_cli: {a.mutants} mutants, {runs} runs in {time.time() - start:.0f} s ({codes}); {failures} findings")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""include_graph.py: the host's include graph runs one way (issue 18).

Each header host/X.h is a module; a .c/.cpp file belongs to the module of
its name (X.c), or of the longest header name it starts with followed by
"_" (program_cache.c -> program, post_lut.c -> post); a file with neither
is a module of its own. An edge A -> B is a file of A including "B.h".
result.h lists the modules lowest first; every edge must go to a module
listed before its own (which also rules out cycles), and every header must
be listed.

The kernel programs are concatenated sources, not includes: each kernels/
file says in its first comment what it uses ("Uses: a.h, b.cl."), and
every program host/program.c lists must compile a file's uses before it.
Prints the offending edges and exits 1 otherwise.
  usage: include_graph.py [HOST_DIR]
"""
import os
import re
import sys

host = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "host")
files = sorted(f for f in os.listdir(host) if re.search(r"\.(c|cpp|h)$", f))
headers = {f[:-2] for f in files if f.endswith(".h") and not f.startswith("kernels_embed")}


def module(name):
    stem = name.rsplit(".", 1)[0]
    if stem in headers:
        return stem
    cands = [h for h in headers if stem.startswith(h + "_")]
    return max(cands, key=len) if cands else stem


order = []
with open(os.path.join(host, "result.h")) as f:
    text = f.read()
block = text[: text.index("*/")]
for line in block.splitlines():
    m = re.match(r"\s*\*\s{3}(\w+)\s{2,}", line)
    if m and m.group(1) in headers:
        order.append(m.group(1))
rank = {m: i for i, m in enumerate(order)}

bad = []
edges = set()
for f in files:
    a = module(f)
    with open(os.path.join(host, f), encoding="utf-8") as src:
        for line in src:
            m = re.match(r'\s*#\s*include\s+"([^"/]+)\.h"', line)
            if not m or m.group(1) not in headers:
                continue
            b = m.group(1)
            if b == a:
                continue
            edges.add((a, b))
            if a in rank and (b not in rank or rank[b] >= rank[a]):
                bad.append("%s (%s) includes %s.h: %s is not below %s" % (f, a, b, b, a))
# kernel programs: each file's uses before it in every program's list
kdir = os.path.join(host, "..", "kernels")
kuses = {}
for k in sorted(os.listdir(kdir)):
    with open(os.path.join(kdir, k), encoding="utf-8") as src:
        text = src.read()
    first = text[: text.index("*/")] if "*/" in text else ""
    m = re.search(r"Uses:\s*([^.]*(?:\.(?:h|cl)[^.]*)*)\.", first.replace("\n *", " "))
    kuses[k] = re.findall(r"[\w]+\.(?:h|cl)", m.group(1)) if m else []
    if k.endswith(".cl") and not m:
        bad.append("kernels/%s: its first comment does not say what it uses (Uses: ...)" % k)
with open(os.path.join(host, "program.c"), encoding="utf-8") as src:
    prog = src.read()
programs = re.findall(r'\[GLINT_PROGRAM_(\w+)\] = \{"\w+",\s*\{([^}]*)\}', prog)
for name, files in programs:
    lst = re.findall(r'"([\w.]+)"', files)
    for i, f in enumerate(lst):
        for u in kuses.get(f, []):
            if u not in lst[:i]:
                bad.append("the %s program compiles %s without %s before it" % (name.lower(), f, u))
if len(programs) < 5:
    bad.append("host/program.c: found %d program file lists, not 5" % len(programs))

missing = sorted(headers - set(order))
for h in missing:
    bad.append("%s.h is not in result.h's list of modules" % h)
if bad:
    print("include graph: %d problem(s)" % len(bad))
    for b in bad:
        print("  " + b)
    print("0 passed, 1 failed")
    sys.exit(1)
print("include graph: %d modules, %d edges, every include to a module below its own; "
      "%d kernel programs, each file after what it uses" % (len(order), len(edges), len(programs)))
print("1 passed, 0 failed")

#!/usr/bin/env python3
"""mix.py: the instruction mix and FLOP count of one OpenCL kernel, from a
callgrind profile taken with --dump-instr=yes (bench/mix.sh).

    mix.py CALLGRIND.OUT FUNCTION_REGEX FRAMES [VERTEX_MS EVALS PEAK_GFLOPS]

Callgrind counts how often each instruction of the kernel's shared object
(PoCL's compiled work-group function) ran; objdump names the instructions.
Each is put in one class, and the FP arithmetic is weighted by its lanes
(8 for ymm, 4 for xmm packed, 1 scalar; a fused multiply-add counts 2).
Compares, blends and logic are not FLOP. With the native vertex time
(best of several runs), the evaluations per frame and the measured ceiling
(bench-peak), it prints the GFLOP/s and the share of the ceiling.
Instruction counts are exact and repeatable: they show what a change to the
kernel removes even where the VM's timing noise hides it."""
import collections
import re
import subprocess
import sys


def self_costs(path, fn_regex):
    """{address: executions} of the instructions of the functions whose name
    matches fn_regex, and the object file they are in"""
    names, objs, costs = {}, {}, collections.Counter()
    cur_fn, cur_ob, obj_of_fn, addr, skip = None, None, None, 0, False
    spec = re.compile(r'^(c?)(ob|fl|fi|fe|fn)=\((\d+)\)(?: (.*))?$')
    cost = re.compile(r'^(0x[0-9a-f]+|[+-]\d+|\*)\s+\S+\s+(\d+)')
    with open(path) as f:
        for line in f:
            m = spec.match(line.rstrip('\n'))
            if m:
                called, kind, idx, name = m.groups()
                table = objs if kind == 'ob' else names
                if name:
                    table[(kind if kind in ('ob', 'fn') else 'fl', idx)] = name
                if not called and kind == 'fn':
                    cur_fn = names.get(('fn', idx))
                if not called and kind == 'ob':
                    cur_ob = objs.get(('ob', idx))
                continue
            if line.startswith('calls='):
                skip = True  # the next cost line is the call's inclusive cost
                continue
            m = cost.match(line)
            if not m:
                continue
            a, n = m.groups()
            if a.startswith('0x'):
                addr = int(a, 16)
            elif a != '*':
                addr += int(a)
            if skip:
                skip = False
                continue
            if cur_fn and re.search(fn_regex, cur_fn):
                costs[addr] += int(n)
                obj_of_fn = cur_ob
    return costs, obj_of_fn


def classify(op, args):
    """(class, FLOP per execution)"""
    lanes = 8 if 'ymm' in args else (4 if 'xmm' in args and op.endswith('ps') else 1)
    if re.match(r'v?f(n)?m(add|sub)', op):
        return 'FP fused multiply-add', 2 * lanes
    if re.match(r'v?(add|sub|mul|div|min|max|sqrt|rsqrt|rcp)(ps|ss)$', op):
        return 'FP add/mul/div/sqrt/min/max', lanes
    if op.startswith('vcmp') or op.startswith('cmpps'):
        return 'FP compare', 0
    if 'broadcast' in op:
        return 'broadcast', 0
    if re.match(r'v?mov(aps|ups|dqu|dqa|ss|d|q)$', op):
        return ('vector move to/from the stack (spill)' if 'rsp' in args
                else 'vector load/store/move'), 0
    if op.startswith('v') or 'xmm' in args or 'ymm' in args:
        return 'vector logic/blend/shuffle/convert', 0
    return 'scalar (integer, address, branch)', 0


def main():
    if len(sys.argv) not in (4, 7):
        sys.exit(__doc__)
    costs, obj = self_costs(sys.argv[1], sys.argv[2])
    frames = int(sys.argv[3])
    if not costs or not obj:
        sys.exit('mix.py: no instruction of %s in %s' % (sys.argv[2], sys.argv[1]))
    dis = subprocess.run(['objdump', '-d', '--no-show-raw-insn', obj], check=True,
                         capture_output=True, text=True).stdout
    ins = {}
    for line in dis.splitlines():
        m = re.match(r'^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$', line)
        if m:
            ins[int(m.group(1), 16)] = (m.group(2), m.group(3))
    classes, flop, total, unknown = collections.Counter(), 0, 0, 0
    for a, n in costs.items():
        if a not in ins:
            unknown += n
            continue
        c, f = classify(*ins[a])
        classes[c] += n
        flop += f * n
        total += n
    per = total / frames
    print('kernel object: %s' % obj)
    print('instructions per frame: %.1f M (%d frames profiled%s)' %
          (per / 1e6, frames, ', %d not in objdump' % unknown if unknown else ''))
    for c, n in classes.most_common():
        print('  %-40s %7.1f M  %5.1f%%' % (c, n / frames / 1e6, 100.0 * n / total))
    print('FLOP per frame: %.3f G' % (flop / frames / 1e9))
    if len(sys.argv) == 7:
        ms, evals, peak = float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
        gflops = flop / frames / (ms * 1e-3) / 1e9
        print('per evaluation: %.1f instructions, %.1f FLOP' % (per / evals, flop / frames / evals))
        print('vertex stage: %.1f ms, %.0f M evaluations/s, %.1f GFLOP/s = %.0f%% of the '
              'measured ceiling (%.1f GFLOP/s)' %
              (ms, evals / (ms * 1e-3) / 1e6, gflops, 100.0 * gflops / peak, peak))


if __name__ == '__main__':
    main()

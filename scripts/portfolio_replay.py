#!/usr/bin/env python3
"""Replays sequential portfolios against the times of their searches run alone.

Each NAME=FILE is one search's times from scripts/portfolio_times.sh on one IPC set. A
portfolio is an order of those names and a weight each, run as `search::portfolio`
runs one under a time limit: a stage gets `left * weight / (its and the later stages'
weights)` of the time left, solves a task if its time alone fits that share, and uses
the whole share when it fails by the time limit (the time it took when it failed
otherwise). The times alone include grounding, which a portfolio does once, so the
replay is on the safe side.

With --fd-log (the stderr of `cargo bench --bench solver_ipc`, one row per task), a
portfolio is also checked against Fast Downward's coverage per domain in that run: its
"parity scale" is how much slower every time may be (in steps of 0.05, up to 2.5)
before some domain falls below Fast Downward's count.

A search's times may come from several sets, NAME=A.tsv,B.tsv (the same sets, in the
same order, for every name): their domains are then told apart by the set's position
(`1:flashfill-sat18-adl`), totals are printed per set, and --fd-log does not apply.

Usage:
  python3 scripts/portfolio_replay.py [--limit 20] [--fd-log BENCH.err]
      NAME=TIMES.tsv[,TIMES.tsv...] ... (--portfolio a,b,c:1,8,2 ... |
      --search [--first NAME] [--top N] [--not-below a,b,c:1,8,2])

--search tries every order of two to four of the searches and weights 1 to 8 (1, 2, 4
or 8 for four), keeps those at or above Fast Downward in every domain (all, without
--fd-log) and, with --not-below, those at or above that portfolio in every domain, and
ranks them by parity scale, then by tasks solved.
"""

import argparse
import collections
import itertools
import math
import sys


def read_times(path, prefix=""):
    times = {}
    with open(path) as f:
        for line in f:
            domain, problem, outcome, _expanded, secs = line.rstrip("\n").split("\t")
            times[(prefix + domain, problem)] = (outcome, float(secs))
    return times


def read_sets(paths):
    """One search's times from one file, or from several sets (domains prefixed `i:`)."""
    files = paths.split(",")
    if len(files) == 1:
        return read_times(files[0])
    times = {}
    for i, path in enumerate(files, 1):
        times.update(read_times(path, f"{i}:"))
    return times


def parse_portfolio(spec, times):
    order, _, weights = spec.partition(":")
    order = order.split(",")
    weights = [int(w) for w in weights.split(",")]
    if len(order) != len(weights) or any(n not in times for n in order):
        sys.exit(f"{spec}: expected NAMES:WEIGHTS of the searches given")
    return order, weights


def per_set(per):
    """Tasks solved per set (`1:`, `2:`... prefixes), or None for one set."""
    sets = collections.Counter()
    for domain, n in per.items():
        head, sep, _ = domain.partition(":")
        if not sep or not head.isdigit():
            return None
        sets[head] += n
    return dict(sorted(sets.items()))


def read_fd(path):
    solved = collections.Counter()
    with open(path) as f:
        for line in f:
            words = line.split()
            if "fd" not in words or len(words) < 2:
                continue
            at = words.index("fd")
            domain = words[0]
            # Every domain gets an entry, those FD solves nothing of too.
            solved[domain] += int(at + 1 < len(words) and words[at + 1] == "ok")
    return solved


def solves(times, order, weights, task, limit, scale):
    elapsed = 0.0
    for i, (name, weight) in enumerate(zip(order, weights)):
        left = limit - elapsed
        if left <= 0:
            return False
        share = left * weight / sum(weights[i:])
        outcome, secs = times[name][task]
        secs *= scale
        if outcome == "solved" and secs <= share:
            return True
        elapsed += share if outcome in ("solved", "time-limit") else min(secs, share)
    return False


def coverage(times, tasks, order, weights, limit, scale=1.0):
    per = collections.Counter()
    for task in tasks:
        if solves(times, order, weights, task, limit, scale):
            per[task[0]] += 1
    return per


def parity_scale(times, tasks, fd, order, weights, limit):
    scale = 1.0
    while scale < 2.5 + 1e-9:
        per = coverage(times, tasks, order, weights, limit, scale)
        if any(per[d] < n for d, n in fd.items()):
            return round(scale - 0.05, 2)
        scale += 0.05
    return 2.5


def describe(times, tasks, fd, order, weights, limit):
    per = coverage(times, tasks, order, weights, limit)
    slower = {s: sum(coverage(times, tasks, order, weights, limit, s).values()) for s in (1.3, 2.0)}
    text = f"{','.join(order)}:{','.join(map(str, weights))}  solved {sum(per.values())}"
    if per_set(per):
        text += f" {per_set(per)}"
    text += f"  (1.3x slower: {slower[1.3]}, 2x: {slower[2.0]})"
    if fd:
        below = [d for d, n in fd.items() if per[d] < n]
        text += f"  parity scale {parity_scale(times, tasks, fd, order, weights, limit)}"
        text += f"  below FD: {', '.join(below) if below else 'none'}"
    return text, per


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("times", nargs="+", help="NAME=TIMES.tsv")
    ap.add_argument("--limit", type=float, default=20.0)
    ap.add_argument("--fd-log")
    ap.add_argument("--portfolio", action="append", default=[])
    ap.add_argument("--search", action="store_true")
    ap.add_argument("--first")
    ap.add_argument("--top", type=int, default=15)
    ap.add_argument("--not-below")
    args = ap.parse_args()
    times = {}
    for spec in args.times:
        name, _, path = spec.partition("=")
        if not path:
            sys.exit(f"{spec}: expected NAME=FILE")
        times[name] = read_sets(path)
    counts = {len(spec.partition("=")[2].split(",")) for spec in args.times}
    if len(counts) > 1:
        sys.exit("every NAME needs the same number of sets (TIMES.tsv files)")
    if args.fd_log and counts != {1}:
        sys.exit("--fd-log compares one set; give one TIMES.tsv per NAME with it")
    names = list(times)
    tasks = sorted(set.intersection(*(set(t) for t in times.values())))
    fd = read_fd(args.fd_log) if args.fd_log else {}
    print(f"{len(tasks)} tasks timed by every search")
    for name in names:
        print(f"  {name} alone: {sum(1 for t in tasks if times[name][t][0] == 'solved')}")
    floor = {}
    if args.not_below:
        order, weights = parse_portfolio(args.not_below, times)
        floor = coverage(times, tasks, order, weights, args.limit)
    for spec in args.portfolio:
        order, weights = parse_portfolio(spec, times)
        text, per = describe(times, tasks, fd, order, weights, args.limit)
        print(text)
        print("  " + ", ".join(f"{d} {per[d]}" + (f"/{fd[d]}" if d in fd else "")
                               for d in sorted({t[0] for t in tasks})))
    if args.search:
        ranked = []
        for n in range(2, min(4, len(names)) + 1):
            for order in itertools.permutations(names, n):
                if args.first and order[0] != args.first:
                    continue
                steps = range(1, 9) if n < 4 else (1, 2, 4, 8)
                for weights in itertools.product(steps, repeat=n):
                    if math.gcd(*weights) > 1:
                        continue
                    per = coverage(times, tasks, order, weights, args.limit)
                    if any(per[d] < c for d, c in fd.items()):
                        continue
                    if any(per[d] < c for d, c in floor.items()):
                        continue
                    scale = parity_scale(times, tasks, fd, order, weights, args.limit) if fd else 0
                    ranked.append((scale, sum(per.values()), order, weights, per_set(per)))
        ranked.sort(key=lambda r: (-r[0], -r[1]))
        for scale, solved, order, weights, sets in ranked[: args.top]:
            by_set = f" {sets}" if sets else ""
            print(f"parity scale {scale}  solved {solved}{by_set}  {','.join(order)}:{','.join(map(str, weights))}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Sorts the goal misses of a `roblm eval --samples` log.

For each sample whose goal read differs from the dataset's (`goal_correct` false), it
compares the two goals' forms (their predicates) and their types (the arguments that
are not the agent, a location or an `*every` term) and counts:

- no goal read (the request named nothing in the scene, or no candidate had a goal);
- the same form with other types (the sentence and the label name different things);
- the same types in another form (a count, a state, a movable receptacle, look/place);
- both different.

Usage: python3 scripts/goal_misses.py SAMPLES.jsonl[.gz] [--examples N]
"""

import argparse
import collections
import gzip
import json
import re
import sys

LITERAL = re.compile(r"^(!?)([A-Za-z_][A-Za-z0-9_-]*)\(([^)]*)\)$")


def form_and_types(goal):
    """The sorted predicates of a goal's literals and the sorted set of its types."""
    predicates, types = [], set()
    for literal in goal.split():
        m = LITERAL.match(literal)
        if not m:
            raise ValueError(f"not a goal literal: {literal!r} in {goal!r}")
        predicates.append(m.group(1) + m.group(2))
        for arg in m.group(3).split(","):
            if arg in ("agent", "location") or arg.startswith("*") or arg.startswith("@"):
                continue
            types.add(arg.split("#")[0])
    return sorted(predicates), sorted(types)


def kind(read, dataset):
    if not read:
        return "no goal read"
    read_form, read_types = form_and_types(read)
    data_form, data_types = form_and_types(dataset)
    if read_form == data_form:
        return "same form, other types"
    if read_types == data_types:
        return "same types, other form"
    return "form and types differ"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("samples")
    parser.add_argument("--examples", type=int, default=3, metavar="N")
    args = parser.parse_args()
    opener = gzip.open if args.samples.endswith(".gz") else open
    counts = collections.Counter()
    examples = collections.defaultdict(list)
    total = labelled = 0
    with opener(args.samples, "rt", encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            try:
                sample = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{args.samples}:{number}: {e}")
            total += 1
            if sample.get("dataset_goal") is None:
                continue
            labelled += 1
            if sample.get("goal_correct"):
                continue
            k = kind(sample.get("read_goal"), sample["dataset_goal"])
            counts[k] += 1
            if len(examples[k]) < args.examples:
                examples[k].append(sample)
    missed = sum(counts.values())
    print(f"{total} samples, {labelled} labelled, {missed} goals missed")
    for k, n in counts.most_common():
        print(f"  {n:5}  {k}")
        for s in examples[k]:
            print(f"         {s['goal']!r}: read {s.get('read_goal')}, label {s['dataset_goal']}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Checks Google Benchmark results against the targets in README.md.

A coarse guard, not a timing test: CI's smoke run uses a very short
--benchmark_min_time, so its figures are noisy, and a benchmark fails only
when it misses its README target by more than a factor (2 by default). The
targets are read from the README's Performance tables (rows whose first cell
is a `BM_...` name and whose Target cell is not empty), so the guard checks
what the README promises and cannot drift from it.

Target cells, comma-separated parts:
  "<= 25 ms", "< 10 s", "<= 1 us"   time per iteration (ns, us, ms, s)
  ">= 25 M"                          throughput, millions of items per second
  ">= 50x"                           times real time: the simulated_s counter per CPU second
                                     (or the real_time_factor counter)
  "~3"                               an approximate count, not a speed: not checked

Times are the benchmark's cpu_time, or its real_time when the benchmark was
registered with UseRealTime (its name ends in /real_time: llvmpipe draws on
threads of its own); with MeasureProcessCPUTime as well (/process_time in the
name) the smaller of the wall time and the CPU time of all threads, since
either bounds the wall time on an idle machine and only the first grows when
other processes load the machine.

Usage:
  check_bench_targets.py README.md RESULTS.json... [--factor 2]
  check_bench_targets.py --self-test README.md
Exit 0 when every target holds within the factor, 1 when one is missed or a
README benchmark has no result, 2 for unreadable input.
"""

import argparse
import json
import re
import sys

TIME_UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
TARGET_RE = re.compile(r"^(<=|>=|<|>)\s*([0-9]*\.?[0-9]+)\s*(ns|us|ms|s|M|x)$")


class Target:
    def __init__(self, benchmark, text, op, value, unit):
        self.benchmark, self.text, self.op, self.value, self.unit = benchmark, text, op, value, unit

    def upper_bound(self):
        return self.op in ("<", "<=")

    def kind(self):
        if self.unit in TIME_UNITS:
            return "time"
        return "throughput" if self.unit == "M" else "real_time_factor"


def readme_targets(readme_text):
    """(targets, skipped): every checkable target of the Performance tables."""
    targets, skipped = [], []
    section = readme_text.split("### Performance", 1)
    if len(section) < 2:
        raise ValueError("README has no '### Performance' section")
    for line in section[1].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not re.fullmatch(r"`BM_\w+`", cells[0]):
            continue
        name, target_cell = cells[0].strip("`"), cells[-1]
        for part in filter(None, (p.strip() for p in target_cell.split(","))):
            m = TARGET_RE.match(part)
            if m:
                targets.append(Target(name, part, m.group(1), float(m.group(2)), m.group(3)))
            elif part.startswith("~"):
                skipped.append((name, part, "an approximate count, not a speed"))
            else:
                raise ValueError(f"README target of {name} not understood: '{part}'")
    if not targets:
        raise ValueError("README's Performance tables list no benchmark targets")
    return targets, skipped


def measured(target, run):
    """The run's figure in the target's unit."""
    kind = target.kind()
    if kind == "time":
        scale = TIME_UNITS[run.get("time_unit", "ns")] / TIME_UNITS[target.unit]
        if not run["name"].endswith("/real_time"):
            return run["cpu_time"] * scale, "cpu_time per iteration"
        if "/process_time" in run["name"]:
            # Wall time on an idle machine is at most both the wall time seen
            # and the CPU time of all the process's threads: a busy machine
            # inflates only the first.
            return min(run["real_time"], run["cpu_time"]) * scale, "min(real_time, process cpu_time) per iteration"
        return run["real_time"] * scale, "real_time per iteration"
    if kind == "throughput":
        if "items_per_second" not in run:
            raise KeyError(f"{run['name']} reports no items_per_second")
        return run["items_per_second"] / 1e6, "M items/s"
    if "simulated_s" in run and run.get("cpu_time", 0) > 0:
        # Simulated seconds per CPU second of an iteration: what real_time_factor
        # measures on an idle machine, without counting other processes' load.
        cpu_s = run["cpu_time"] * TIME_UNITS[run.get("time_unit", "ns")]
        return run["simulated_s"] / cpu_s, "x real time (simulated_s / cpu_time)"
    if "real_time_factor" not in run:
        raise KeyError(f"{run['name']} reports no real_time_factor counter")
    return run["real_time_factor"], "x real time"


def check(target, run, factor):
    """(ok, message) for one target and one benchmark run."""
    value, what = measured(target, run)
    if target.upper_bound():
        ok = value <= factor * target.value
        allowed = f"<= {factor * target.value:g} {target.unit}"
    else:
        ok = value >= target.value / factor
        allowed = f">= {target.value / factor:g} {target.unit}"
    verdict = "ok" if ok else "MISSED"
    return ok, (f"{verdict:6} {run['name']}: {value:.4g} {target.unit} ({what}); README target {target.text}, "
                f"allowed {allowed}")


def runs_by_benchmark(results):
    runs = {}
    for run in results.get("benchmarks", []):
        if run.get("run_type", "iteration") != "iteration" or run.get("error_occurred"):
            continue
        runs.setdefault(run["name"].split("/")[0], []).append(run)
    return runs


def check_all(targets, runs, factor, out):
    failures = 0
    for target in targets:
        matching = runs.get(target.benchmark)
        if not matching:
            print(f"MISSED {target.benchmark}: no result in the benchmark output (README target {target.text})",
                  file=out)
            failures += 1
            continue
        for run in matching:
            ok, message = check(target, run, factor)
            print(message, file=out)
            failures += 0 if ok else 1
    return failures


def self_test(targets, factor):
    """Synthetic results at each target pass, results worse by more than the factor fail."""

    def run_at(target, scale):
        # A figure `scale` times worse than the target (slower, or lower throughput).
        worse = target.value * scale if target.upper_bound() else target.value / scale
        run = {"name": target.benchmark, "run_type": "iteration", "time_unit": "ms", "cpu_time": 0.0}
        if target.kind() == "time":
            run["cpu_time"] = worse * TIME_UNITS[target.unit] / TIME_UNITS["ms"]
        elif target.kind() == "throughput":
            run["items_per_second"] = worse * 1e6
        else:
            run["real_time_factor"] = worse
        return run

    class Null:
        def write(self, _):
            pass

    problems = []
    for target in targets:
        for scale, should_pass in ((1.0, True), (0.99 * factor, True), (1.01 * factor, False)):
            ok, message = check(target, run_at(target, scale), factor)
            if ok != should_pass:
                problems.append(f"{target.benchmark} at {scale:g}x its target: {message}")
    if check_all(targets, {}, factor, Null()) != len(targets):
        problems.append("a missing benchmark result was not reported")
    for p in problems:
        print("self-test: " + p, file=sys.stderr)
    if not problems:
        print(f"self-test: {len(targets)} README targets parsed; each passes at its target and fails beyond "
              f"{factor:g}x")
    return 1 if problems else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("readme")
    parser.add_argument("results", nargs="*", help="Google Benchmark JSON files (--benchmark_out_format=json)")
    parser.add_argument("--factor", type=float, default=2.0, help="how far a figure may miss its target")
    parser.add_argument("--self-test", action="store_true", help="check the guard itself on synthetic results")
    args = parser.parse_args()
    try:
        with open(args.readme, encoding="utf-8") as f:
            targets, skipped = readme_targets(f.read())
        if args.self_test:
            return self_test(targets, args.factor)
        if not args.results:
            parser.error("no benchmark results given")
        runs = {}
        for path in args.results:
            with open(path, encoding="utf-8") as f:
                for name, found in runs_by_benchmark(json.load(f)).items():
                    runs.setdefault(name, []).extend(found)
    except (OSError, ValueError) as e:  # json.JSONDecodeError is a ValueError
        print(f"check_bench_targets: {e}", file=sys.stderr)
        return 2
    for name, part, why in skipped:
        print(f"skip   {name}: target '{part}' is {why}")
    try:
        failures = check_all(targets, runs, args.factor, sys.stdout)
    except KeyError as e:
        print(f"check_bench_targets: {e.args[0]}", file=sys.stderr)
        return 1
    if failures:
        print(f"check_bench_targets: {failures} README target(s) missed by more than {args.factor:g}x",
              file=sys.stderr)
        return 1
    print(f"check_bench_targets: all {len(targets)} README targets within {args.factor:g}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""scripts/soak_trace.py's command line: --help prints the usage and exits 0; no mode, an
unknown mode or a SECONDS that is not a positive number gives the reason and exit 2."""
import subprocess
import sys

script = sys.argv[1]
failed = []


def run(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failed.append(what)


r = run("--help")
check(r.returncode == 0 and "soak_trace.py sample" in r.stdout, "--help: the usage, exit 0")
for args, reason in [((), "expected sample"), (("record", "x"), "expected sample"),
                     (("sample", "out.jsonl", "abc"), "SECONDS: not a number"),
                     (("sample", "out.jsonl", "-1"), "SECONDS: must be above 0")]:
    r = run(*args)
    check(r.returncode == 2 and reason in r.stderr, f"{' '.join(args) or '(nothing)'}: exit 2, '{reason}'")
sys.exit(1 if failed else 0)

#!/usr/bin/env python3
"""test_cli.py PROGRAM USAGE_NAME [SUBCOMMAND]: PROGRAM [SUBCOMMAND] --help exits 0 and prints
"usage: USAGE_NAME" on stdout; PROGRAM [SUBCOMMAND] --no-such-flag exits 2 and names the flag
on stderr. Exit 0 = pass."""
import subprocess
import sys


def main():
    prog, usage_name = sys.argv[1:3]
    sub = sys.argv[3:4]
    failures = []
    p = subprocess.run([prog, *sub, "--help"], capture_output=True, text=True, timeout=60)
    if p.returncode != 0 or f"usage: {usage_name}" not in p.stdout:
        failures.append(f"--help: exit {p.returncode}, stdout {p.stdout[:400]!r}, "
                        f"stderr {p.stderr[:400]!r}")
    p = subprocess.run([prog, *sub, "--no-such-flag"], capture_output=True, text=True, timeout=60)
    if p.returncode != 2 or "--no-such-flag" not in p.stderr:
        failures.append(f"--no-such-flag: exit {p.returncode}, stderr {p.stderr[:400]!r}")
    for f in failures:
        print(f"{usage_name}: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

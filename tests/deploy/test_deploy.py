#!/usr/bin/env python3
"""Checks of what `cmake --install` puts on the robot (run by ctest: NAME BUILD_DIR SOURCE_DIR)."""
import pathlib
import re
import subprocess
import sys
import tempfile


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def unit_lines(text):
    return [l.strip() for l in text.splitlines() if l.strip() and not l.lstrip().startswith("#")]


def install_puts_everything_under_the_prefix(build, source):
    with tempfile.TemporaryDirectory() as tmp:
        prefix = pathlib.Path(tmp) / "robot"
        r = subprocess.run(["cmake", "--install", str(build), "--prefix", str(prefix)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail("cmake --install: " + r.stderr)
        for line in r.stdout.splitlines():
            m = re.match(r"-- (Installing|Up-to-date): (.*)", line)
            if m and not pathlib.Path(m.group(2)).is_relative_to(prefix):
                fail(f"installed outside the prefix: {m.group(2)}")
        unit = prefix / "lib/systemd/system/poised.service"
        if not unit.exists():
            fail(f"no unit at {unit}")
        exec_start = [l for l in unit_lines(unit.read_text()) if l.startswith("ExecStart=")]
        if len(exec_start) != 1:
            fail(f"{unit}: expected one ExecStart, got {exec_start}")
        argv = exec_start[0][len("ExecStart="):].split()
        if pathlib.Path(argv[0]) != prefix / "bin/poised" or not pathlib.Path(argv[0]).exists():
            fail(f"ExecStart runs {argv[0]}, not the installed {prefix / 'bin/poised'}")
        config = pathlib.Path(argv[argv.index("--config") + 1])
        if config != prefix / "etc/poise/tigerbot.yaml" or not config.exists():
            fail(f"ExecStart's --config {config} is not the installed configuration")
        if not (prefix / "lib/udev/rules.d/60-poise.rules").exists():
            fail("no udev rule installed")
        if "@" in unit.read_text():
            fail(f"{unit} has an unfilled @placeholder@")


def device_class(path):
    """The systemd DeviceAllow class(es) a configured device path needs."""
    name = pathlib.PurePath(path).name
    if path.startswith("/dev/serial/by-id/usb-"):
        return {"char-ttyACM", "char-ttyUSB"}  # a USB serial board is one or the other
    for prefix, cls in (("ttyACM", "char-ttyACM"), ("ttyUSB", "char-ttyUSB"),
                        ("ttyS", "char-ttyS"), ("i2c-", "char-i2c")):
        if name.startswith(prefix):
            return {cls}
    fail(f"device {path}: no known device class")


def unit_allows_every_configured_device_class(build, source):
    unit = (source / "deploy/poised.service.in").read_text()
    lines = unit_lines(unit)
    allowed = {l.split("=", 1)[1].split()[0] for l in lines if l.startswith("DeviceAllow=")}
    if any(l.startswith("CPUAffinity=") for l in lines):
        fail("the unit sets CPUAffinity: it would confine the IO threads to the RT CPU")
    configs = sorted((source / "config/hw").glob("*.yaml"))
    if not configs:
        fail("no hardware configurations found")
    seen = 0
    for cfg in configs:
        for m in re.finditer(r"^\s*device:\s*(\S+)", cfg.read_text(), re.M):
            path = m.group(1)
            if not path.startswith("/dev/"):
                continue  # the emulator's configuration names link files, not devices
            seen += 1
            need = device_class(path)
            if not need & allowed:
                fail(f"{cfg.name}: device {path} needs {sorted(need)}; unit allows {sorted(allowed)}")
    if seen == 0:
        fail("no /dev device found in the hardware configurations")


if __name__ == "__main__":
    name, build, source = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    globals()[name](build, source)
    print("ok:", name)

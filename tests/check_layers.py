#!/usr/bin/env python3
"""The layers check: a target may include only its own headers and the headers of the targets
it links, as CMake propagates usage requirements (its direct links, then their PUBLIC and
INTERFACE links, recursively; a static library's PRIVATE links carry no headers).

Inputs: the manifest tests/layers.cmake writes at configure time (targets, their sources and
links) and the compiler's dependency files from the build (the *.o.d files a make build keeps,
or Ninja's own record of them, `ninja -t deps`, as Ninja removes the files), so only the includes a
build really compiled count (an #ifdef'd-out include does not). Two rules, both on project
files (the source tree and generated files in the build tree):

  1. every header a target's object files pull in is owned by the target or by one it sees;
  2. every file's own #include "..." lines name headers its owner sees, so a header-only
     primitive (rt/spsc_ring.hpp) including a driver header fails even when the consumer
     happens to link that driver.

A header's owner: the target that lists it in a header set (target_sources(... FILE_SET
HEADERS ...)); else the target that lists it among its sources; else the target with a source
file of the same stem in the same folder; else the only library defined in that folder. A
header in a folder that defines no library (a test folder's helpers) is private to the targets
of that folder. Exit 0 when clean, 1 listing every violation, 2 on bad input.
"""

import argparse
import os
import re
import subprocess
import sys
from collections import defaultdict

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.MULTILINE)
LIBRARY_TYPES = {"STATIC_LIBRARY", "SHARED_LIBRARY", "OBJECT_LIBRARY", "INTERFACE_LIBRARY"}
HEADER_EXTS = (".hpp", ".h", ".hh", ".hxx", ".inc", ".ipp")


class Target:
    def __init__(self, name, ttype, source_dir, binary_dir):
        self.name = name
        self.type = ttype
        self.source_dir = os.path.realpath(source_dir)
        self.binary_dir = os.path.realpath(binary_dir)
        self.sources = []
        self.headers = []          # header sets: the headers the target declares its own
        self.links = []            # LINK_LIBRARIES: what the target itself sees
        self.interface_links = []  # INTERFACE_LINK_LIBRARIES: what it passes on


def split_list(text):
    return [x for x in text.split(";") if x]


def read_manifest(path):
    targets = {}
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            parts = line.rstrip("\n").split("\t")
            if parts[0] == "target" and len(parts) == 5:
                targets[parts[1]] = Target(*parts[1:])
            elif parts[0] in ("sources", "headers", "links", "interface_links") and len(parts) == 3:
                t = targets.get(parts[1])
                if t is None:
                    raise ValueError(f"{path}:{lineno}: {parts[0]} before target {parts[1]}")
                items = split_list(parts[2])
                if parts[0] in ("sources", "headers"):
                    for s in items:
                        if s.startswith("$<"):
                            continue  # $<TARGET_OBJECTS:...> and the like
                        if not os.path.isabs(s):
                            s = os.path.join(t.source_dir, s)
                        getattr(t, parts[0]).append(os.path.realpath(s))
                elif parts[0] == "links":
                    t.links = [x[len("link-only:"):] if x.startswith("link-only:") else x
                               for x in items]
                else:
                    t.interface_links = items
            elif line.strip():
                raise ValueError(f"{path}:{lineno}: unreadable line")
    return targets


def interface_closure(targets, name, cache):
    """The targets whose headers a consumer of `name` sees (its public face, recursively)."""
    if name in cache:
        return cache[name]
    cache[name] = set()  # cycles (static libraries may link each other) end here
    seen = set()
    t = targets.get(name)
    if t is not None:
        for link in t.interface_links:
            if link.startswith("link-only:"):
                continue
            seen.add(link)
            seen |= interface_closure(targets, link, cache)
    cache[name] = seen
    return seen


def visible(targets, name, cache):
    """The targets whose headers `name`'s own files may include: itself, what it links (an
    INTERFACE library's are its interface links), and the private helpers of its folder."""
    t = targets[name]
    seen = {name, "folder:" + t.source_dir}
    links = t.links
    if t.type == "INTERFACE_LIBRARY":
        links = [x for x in t.interface_links if not x.startswith("link-only:")]
    for link in links:
        seen.add(link)
        seen |= interface_closure(targets, link, cache)
    return seen


class Owners:
    def __init__(self, targets):
        self.by_header_set = defaultdict(set)
        self.by_file = defaultdict(set)
        self.folders = set()  # folders that define some target
        self.stems = defaultdict(set)    # (folder, stem) -> targets with such a source
        self.libraries = defaultdict(set)  # folder -> libraries defined there
        for t in targets.values():
            self.folders.add(t.source_dir)
            for h in t.headers:
                self.by_header_set[h].add(t.name)
            for s in t.sources:
                self.by_file[s].add(t.name)
                stem = os.path.splitext(s)[0]
                self.stems[stem].add(t.name)
            if t.type in LIBRARY_TYPES and t.name != "poise_warnings":
                self.libraries[t.source_dir].add(t.name)
                self.libraries[t.binary_dir].add(t.name)
        self.errors = {}

    def owner(self, path):
        """The owning target's name, or None (the reason is kept in self.errors)."""
        folder = os.path.dirname(path)
        for candidates in (self.by_header_set.get(path), self.by_file.get(path),
                           self.stems.get(os.path.splitext(path)[0]),
                           self.libraries.get(folder)):
            if candidates:
                if len(candidates) == 1:
                    return next(iter(candidates))
                self.errors[path] = ("owned by several targets (" +
                                     ", ".join(sorted(candidates)) +
                                     "): list it in the sources of one")
                return None
        if folder in self.folders:
            return "folder:" + folder  # a helper private to the folder's targets
        self.errors[path] = "owned by no target: list it in the sources of the one it belongs to"
        return None


def read_depfile(path):
    """The files a depfile lists (make syntax: 'out: in in \\' lines)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read().replace("\\\n", " ")
    files = []
    for rule in text.split("\n"):
        if ":" not in rule:
            continue
        _, _, deps = rule.partition(": ")
        for dep in re.split(r"(?<!\\)\s+", deps.strip()):
            if dep:
                files.append(dep.replace("\\ ", " "))
    return files


def object_depfiles(build_dir):
    """{target name: {depfile: [file, ...]}} from build/<dir>/CMakeFiles/<target>.dir/**/*.o.d."""
    found = defaultdict(dict)
    for root, dirs, files in os.walk(build_dir):
        for f in files:
            if not f.endswith(".o.d"):
                continue
            path = os.path.join(root, f)
            m = re.search(r"CMakeFiles/([^/]+)\.dir/", path)
            if m:
                found[m.group(1)][path] = read_depfile(path)
    return found


def parse_ninja_deps(text, build_dir):
    """{target name: {object: [file, ...]}} from the text of `ninja -t deps`: an object's line
    ('OBJ: #deps N, deps mtime T (VALID)'), then its files indented, one a line."""
    found = defaultdict(dict)
    deps = None
    for line in text.splitlines():
        if line and not line[0].isspace():
            deps = None
            obj, sep, _ = line.partition(": #deps")
            m = re.search(r"CMakeFiles/([^/]+)\.dir/", obj) if sep else None
            if m:
                deps = found[m.group(1)].setdefault(os.path.join(build_dir, obj), [])
        elif deps is not None and line.strip():
            deps.append(line.strip())
    return found


def ninja_deps(build_dir):
    """Ninja reads each compiler depfile into its .ninja_deps and deletes it, so a Ninja build
    has no *.o.d to read: its record is asked for instead."""
    out = subprocess.run(["ninja", "-C", build_dir, "-t", "deps"], capture_output=True,
                         text=True, check=True).stdout
    return parse_ninja_deps(out, build_dir)


def check(targets, depfiles, source_dir, build_dir, base_dir_of):
    source_dir = os.path.realpath(source_dir)
    build_dir = os.path.realpath(build_dir)
    owners = Owners(targets)
    cache = {}
    includes_of = {}
    violations = set()

    def in_project(p):
        if p.startswith(build_dir + os.sep):
            return os.sep + "CMakeFiles" + os.sep not in p
        return p.startswith(source_dir + os.sep)

    def direct_includes(path):
        if path not in includes_of:
            try:
                with open(path, encoding="utf-8", errors="replace") as f:
                    includes_of[path] = INCLUDE_RE.findall(f.read())
            except OSError:
                includes_of[path] = []
        return includes_of[path]

    for tname, files in sorted(depfiles.items()):
        if tname not in targets:
            continue
        vis = visible(targets, tname, cache)
        for depfile, listed in sorted(files.items()):
            # Through the include roots' links to the files they stand for.
            deps = [os.path.realpath(os.path.join(base_dir_of(depfile), d)) for d in listed]
            unit = deps[0] if deps else None  # the translation unit: compiled by tname
            if unit is None or not os.path.exists(unit):
                continue  # an object left from a source no longer in the tree
            # (A header no longer in the tree is a stale entry the next build rewrites.)
            used = {d for d in deps if in_project(d) and os.path.exists(d)}
            for f in sorted(used):
                owner = tname if f == unit else owners.owner(f)
                if owner is None:
                    violations.add(f"{os.path.relpath(f, source_dir)}: "
                                   f"{owners.errors[f]}")
                    continue
                if owner not in vis:
                    violations.add(f"{tname}: compiles {os.path.relpath(f, source_dir)} "
                                   f"(of {owner}) but does not link {owner}")
                # A folder's private helper is checked as part of the target compiling it.
                owner_vis = vis if owner.startswith("folder:") else visible(targets, owner, cache)
                for inc in direct_includes(f):
                    # The file this include named: the one the compiler used, among the places
                    # it may resolve to (beside the including file, or under an include root).
                    hit = next((d for d in used if d == os.path.normpath(
                        os.path.join(os.path.dirname(f), inc)) or d.endswith(os.sep + inc)),
                        None)
                    if hit is None:
                        continue  # not compiled in this build (#if'd out) or not ours
                    inc_owner = owners.owner(hit)
                    if inc_owner is not None and inc_owner not in owner_vis:
                        violations.add(f"{os.path.relpath(f, source_dir)} (of {owner}) "
                                       f"includes {inc} (of {inc_owner}), but {owner} does not "
                                       f"link {inc_owner}")
    return sorted(violations)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--build-dir", required=True)
    a = ap.parse_args()
    try:
        targets = read_manifest(a.manifest)
    except (OSError, ValueError) as e:
        print(f"check_layers: {e}", file=sys.stderr)
        return 2
    depfiles = object_depfiles(a.build_dir)
    ninja = not depfiles and os.path.exists(os.path.join(a.build_dir, "build.ninja"))
    if ninja:
        try:
            depfiles = ninja_deps(a.build_dir)
        except (OSError, subprocess.CalledProcessError) as e:
            print(f"check_layers: {a.build_dir}: ninja -t deps: {e}", file=sys.stderr)
            return 2
    if not depfiles:
        print(f"check_layers: no dependency files (*.o.d, or Ninja's record) under "
              f"{a.build_dir}: build first", file=sys.stderr)
        return 2
    # Relative depfile paths (ccache's base_dir makes them so) are relative to where the
    # compiler ran: under make the folder holding CMakeFiles/<target>.dir, under Ninja the
    # build directory. Absolute ones stay as they are.
    def base_dir_of(depfile):
        return a.build_dir if ninja else depfile.split(os.sep + "CMakeFiles" + os.sep)[0]
    violations = check(targets, depfiles, a.source_dir, a.build_dir, base_dir_of)
    for v in violations:
        print(v)
    n_objects = sum(len(v) for v in depfiles.values())
    if violations:
        print(f"check_layers: {len(violations)} violations in {n_objects} objects",
              file=sys.stderr)
        return 1
    print(f"check_layers: {len(targets)} targets, {n_objects} objects: every include is of "
          f"a linked target")
    return 0


if __name__ == "__main__":
    sys.exit(main())

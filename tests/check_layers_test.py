#!/usr/bin/env python3
"""The layers check on small made-up builds: it passes a clean one and names each kind of
violation (an unlinked header pulled in, a header including one its owner does not link, a
header no target owns)."""

import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_layers  # noqa: E402


class Tree:
    """Source files, a manifest and depfiles in a temp dir, laid out as a CMake build is."""

    def __init__(self, root):
        self.src = os.path.join(root, "src")
        self.build = os.path.join(root, "build")
        self.manifest = []
        self.depfiles = {}

    def file(self, rel, text=""):
        path = os.path.join(self.src, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def target(self, name, ttype, folder, sources, links=(), interface_links=()):
        self.manifest += [
            f"target\t{name}\t{ttype}\t{os.path.join(self.src, folder)}\t"
            f"{os.path.join(self.build, folder)}",
            f"sources\t{name}\t{';'.join(sources)}",
            f"links\t{name}\t{';'.join(links)}",
            f"interface_links\t{name}\t{';'.join(interface_links)}"]

    def compiled(self, name, folder, files):
        """A depfile for one object of `name`, its paths relative to where gcc ran."""
        obj_dir = os.path.join(self.build, folder, "CMakeFiles", name + ".dir")
        os.makedirs(obj_dir, exist_ok=True)
        cwd = os.path.join(self.build, folder)
        rel = [os.path.relpath(os.path.join(self.src, f), cwd) for f in files]
        path = os.path.join(obj_dir, os.path.basename(files[0]) + ".o.d")
        with open(path, "w", encoding="utf-8") as f:
            f.write(f"{name}.o: " + " \\\n ".join(rel + ["/usr/include/stdio.h"]) + "\n")

    def run(self):
        mpath = os.path.join(self.build, "manifest.txt")
        os.makedirs(self.build, exist_ok=True)
        with open(mpath, "w", encoding="utf-8") as f:
            f.write("\n".join(self.manifest) + "\n")
        targets = check_layers.read_manifest(mpath)
        deps = check_layers.object_depfiles(self.build)
        return check_layers.check(targets, deps, self.src, self.build,
                                  lambda d: d.split(os.sep + "CMakeFiles" + os.sep)[0])


class LayersCheck(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        t = Tree(self.tmp.name)
        # base: a header-only vocabulary; part: a library over it; app: a program.
        t.file("base/word.hpp", "#pragma once\n")
        t.file("part/part.hpp", '#pragma once\n#include "base/word.hpp"\n')
        t.file("part/part.cpp", '#include "part/part.hpp"\n')
        t.file("app/main.cpp", '#include "part/part.hpp"\n')
        t.target("base", "INTERFACE_LIBRARY", "base", ["word.hpp"])
        t.target("part", "STATIC_LIBRARY", "part", ["part.cpp"], ["base"], ["base"])
        t.compiled("part", "part", ["part/part.cpp", "part/part.hpp", "base/word.hpp"])
        self.t = t

    def tearDown(self):
        self.tmp.cleanup()

    def test_ninjas_record_reads_as_the_depfiles_do(self):
        # The same objects as make's depfiles would list, as `ninja -t deps` prints them:
        # paths relative to the build directory, where Ninja runs the compiler.
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], ["base"])
        rel = lambda f: os.path.relpath(os.path.join(self.t.src, f), self.t.build)
        text = "".join(
            f"{obj}: #deps {len(files)}, deps mtime 1 (VALID)\n" +
            "".join(f"    {rel(f)}\n" for f in files) + "    /usr/include/stdio.h\n\n"
            for obj, files in [
                ("part/CMakeFiles/part.dir/part.cpp.o",
                 ["part/part.cpp", "part/part.hpp", "base/word.hpp"]),
                ("app/CMakeFiles/app.dir/main.cpp.o",
                 ["app/main.cpp", "part/part.hpp", "base/word.hpp"])])
        deps = check_layers.parse_ninja_deps(text, self.t.build)
        self.assertEqual(sorted(deps), ["app", "part"])
        mpath = os.path.join(self.t.build, "manifest.txt")
        os.makedirs(self.t.build, exist_ok=True)
        with open(mpath, "w", encoding="utf-8") as f:
            f.write("\n".join(self.t.manifest) + "\n")
        targets = check_layers.read_manifest(mpath)
        violations = check_layers.check(targets, deps, self.t.src, self.t.build,
                                        lambda d: self.t.build)
        self.assertEqual(violations, [
            "app/main.cpp (of app) includes part/part.hpp (of part), but app does not link part",
            "app: compiles part/part.hpp (of part) but does not link part"])

    def test_a_clean_build_passes(self):
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], ["part"])
        self.t.compiled("app", "app", ["app/main.cpp", "part/part.hpp", "base/word.hpp"])
        self.assertEqual(self.t.run(), [])

    def test_a_header_of_an_unlinked_target_fails(self):
        self.t.file("app/main.cpp", '#include "base/word.hpp"\n')
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], [])
        self.t.compiled("app", "app", ["app/main.cpp", "base/word.hpp"])
        v = self.t.run()
        self.assertIn("app: compiles base/word.hpp (of base) but does not link base", v)

    def test_a_private_link_does_not_pass_headers_on(self):
        # part links base PRIVATE: part's header including base's is seen by app, which
        # links only part.
        self.t.manifest = [m for m in self.t.manifest if not m.startswith("interface_links\tpart")]
        self.t.manifest.append("interface_links\tpart\tlink-only:base")
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], ["part"])
        self.t.compiled("app", "app", ["app/main.cpp", "part/part.hpp", "base/word.hpp"])
        self.assertIn("app: compiles base/word.hpp (of base) but does not link base",
                      self.t.run())

    def test_a_header_including_what_its_owner_does_not_link_fails(self):
        # The consumer links both, so only the header's own include line gives it away.
        self.t.file("base/word.hpp", '#pragma once\n#include "part/part.hpp"\n')
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], ["part", "base"])
        self.t.compiled("app", "app", ["app/main.cpp", "part/part.hpp", "base/word.hpp"])
        self.assertIn("base/word.hpp (of base) includes part/part.hpp (of part), but base "
                      "does not link part", self.t.run())

    def test_a_header_no_target_owns_fails(self):
        self.t.file("stray/loose.hpp", "#pragma once\n")
        self.t.file("app/main.cpp", '#include "stray/loose.hpp"\n')
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], [])
        self.t.compiled("app", "app", ["app/main.cpp", "stray/loose.hpp"])
        v = self.t.run()
        self.assertTrue(any(x.startswith("stray/loose.hpp: owned by no target") for x in v), v)

    def test_a_folder_helper_is_private_to_that_folders_targets(self):
        # app/ defines no library: its helper serves every target of app/, and no other.
        self.t.file("app/helper.hpp", "#pragma once\n")
        self.t.file("app/main.cpp", '#include "app/helper.hpp"\n')
        self.t.file("app/other.cpp", '#include "app/helper.hpp"\n')
        self.t.file("tool/main.cpp", '#include "app/helper.hpp"\n')
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], [])
        self.t.target("app_other", "EXECUTABLE", "app", ["other.cpp"], [])
        self.t.target("tool", "EXECUTABLE", "tool", ["main.cpp"], [])
        self.t.compiled("app", "app", ["app/main.cpp", "app/helper.hpp"])
        self.t.compiled("app_other", "app", ["app/other.cpp", "app/helper.hpp"])
        self.t.compiled("tool", "tool", ["tool/main.cpp", "app/helper.hpp"])
        v = self.t.run()
        self.assertEqual(len(v), 2, v)  # tool's object, and tool/main.cpp's include line
        self.assertTrue(all(x.startswith("tool") for x in v), v)

    def test_an_if_d_out_include_does_not_count(self):
        # main.cpp names base/word.hpp under an #if the build did not take: not in its depfile.
        self.t.file("app/main.cpp", '#include "part/part.hpp"\n#if 0\n#include "x/y.hpp"\n'
                                    '#endif\n')
        self.t.target("app", "EXECUTABLE", "app", ["main.cpp"], ["part"])
        self.t.compiled("app", "app", ["app/main.cpp", "part/part.hpp", "base/word.hpp"])
        self.assertEqual(self.t.run(), [])


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/env python3
"""The dependency rules of docs/architecture.md, checked on every #include of the tree.

Usage: check_includes.py SOURCE_DIR
       check_includes.py --self-test    (the check fails on forbidden includes in a small tree)

Each part may include the seanav headers of the parts it depends on, and only some outside
libraries (in its public headers fewer than in its sources). A forbidden include fails with
file:line, the include, and the rule it breaks. Exit 0 if every include is allowed.
"""
import os
import re
import sys

# Part: (folder, the seanav header folders it may include, outside libraries its public headers
# may include, outside libraries its sources may include). Outside libraries are named by the
# first path component of <...> includes; the C++ standard library (no '/' and no '.h', or the
# C headers) is always allowed.
PARTS = {
    "core": ("core", {"core", "internal"}, {"Eigen"}, {"Eigen", "yaml-cpp"}),
    "factors": ("factors", {"core", "factors"}, {"Eigen", "ceres"}, {"Eigen", "ceres"}),
    # The filters and the RTS pass need no Ceres; a smoother's sources may use the factors and
    # Ceres once listed in EXCEPTIONS below, its public header may not (docs/architecture.md).
    "solvers": ("solvers", {"core", "solvers"}, {"Eigen"},
                {"Eigen", "boost"}),
    "sim": ("benchmarks/sim", {"core", "internal", "sim"}, {"Eigen"}, {"Eigen", "yaml-cpp"}),
    "eval": ("benchmarks/eval", {"core", "eval"}, {"Eigen"}, {"Eigen", "boost"}),
    # Readers of real logs into core's data set, beside the simulator; their YAML files (the IMU
    # mapping, the import config) through core's strict reader.
    "logs": ("benchmarks/logs", {"core", "internal", "logs"}, {"Eigen"}, {"Eigen", "yaml-cpp"}),
    # Suites, results and reports: beside the solvers, on sim, eval and logs (internal, not
    # installed).
    "bench": ("benchmarks/bench", {"core", "internal", "solvers", "sim", "eval", "logs", "bench"},
              {"Eigen", "nlohmann"}, {"Eigen", "nlohmann", "yaml-cpp", "boost"}),
    "tools": ("benchmarks/tools", {"core", "factors", "solvers", "sim", "eval", "bench", "logs"},
              None,
              {"Eigen", "ceres", "boost", "yaml-cpp", "nlohmann"}),
    "perf": ("benchmarks/perf", {"core", "factors", "solvers", "sim", "eval"}, None,
             {"Eigen", "ceres", "benchmark"}),
}
# Sources of a part that may use more than the part's rule allows, with the reason: a file, or
# a folder (ending in '/') for every file under it.
EXCEPTIONS = {
    # The factor-graph smoothers (window, batch, crlb) pose the voyage in Ceres with our factors;
    # their public header (solvers/smoother.h) stays free of both.
    "solvers/src/smoothers/": {"factors", "ceres"},
}


def exceptions_for(rel):
    extra = set(EXCEPTIONS.get(rel, set()))
    for key, libs in EXCEPTIONS.items():
        if key.endswith("/") and rel.startswith(key):
            extra |= libs
    return extra

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
C_HEADERS = {"unistd.h", "math.h", "stdlib.h", "stdio.h", "string.h", "time.h"}


def outside_library(path):
    """The outside library an angle include belongs to, or None for the standard library."""
    first = path.split("/")[0]
    if "/" not in path:
        if path.endswith(".h") and path not in C_HEADERS:
            return path  # a lone header of some library
        if first.startswith("Eigen"):
            return "Eigen"
        return None  # <vector>, <cmath>, ...
    if first.startswith("Eigen") or first == "unsupported":
        return "Eigen"
    return {"yaml-cpp": "yaml-cpp", "ceres": "ceres", "boost": "boost",
            "benchmark": "benchmark"}.get(first, first)


def check(source_dir):
    errors = []
    for part, (folder, seanav_ok, public_libs, source_libs) in PARTS.items():
        root = os.path.join(source_dir, folder)
        for dirpath, _, files in os.walk(root):
            for name in sorted(files):
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, source_dir)
                public = "/include/" in "/" + os.path.relpath(path, root) + "/"
                libs = public_libs if public else source_libs
                if libs is None:
                    libs = source_libs
                extra = exceptions_for(rel)
                with open(path, encoding="utf-8") as f:
                    for lineno, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        quote, inc = m.groups()
                        if inc.startswith("seanav/"):
                            target = inc.split("/")[1]
                            if target not in seanav_ok and target not in extra:
                                errors.append(f"{rel}:{lineno}: #include {quote}{inc}: {part} may "
                                              f"include seanav/{{{', '.join(sorted(seanav_ok))}}}"
                                              f" only")
                            continue
                        if quote == '"':
                            continue  # a header of the same folder (app_common.h, common.h)
                        lib = outside_library(inc)
                        if lib is not None and lib not in libs and lib not in extra:
                            where = "public headers" if public else "sources"
                            allowed = ", ".join(sorted(libs)) or "none"
                            errors.append(f"{rel}:{lineno}: #include <{inc}>: {part}'s {where} "
                                          f"may use {allowed} (and the standard library) only")
    return errors


def self_test():
    """A tree with one allowed and three forbidden includes: the check must find exactly those."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        def write(rel, text):
            os.makedirs(os.path.dirname(os.path.join(d, rel)), exist_ok=True)
            with open(os.path.join(d, rel), "w", encoding="utf-8") as f:
                f.write(text)
        write("core/include/seanav/core/a.h",
              '#include <vector>\n#include "seanav/core/b.h"\n'   # allowed
              '#include "seanav/sim/truth.h"\n'                     # core may not use the simulator
              '#include <ceres/ceres.h>\n')                         # nor Ceres
        write("core/src/a.cc", '#include <yaml-cpp/yaml.h>\n')      # allowed in core's sources
        write("benchmarks/eval/include/seanav/eval/e.h",
              '#include <boost/math/distributions.hpp>\n')         # not in eval's public headers
        errors = check(d)
    expected = ["core/include/seanav/core/a.h:3", "core/include/seanav/core/a.h:4",
                "benchmarks/eval/include/seanav/eval/e.h:1"]
    found = sorted(e.split(": ")[0] for e in errors)
    if found != sorted(expected):
        print("check_includes --self-test: expected errors at", expected, "got", errors,
              file=sys.stderr)
        return 1
    print("check_includes --self-test: the 3 forbidden includes were found, the allowed ones "
          "passed")
    return 0


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    errors = check(sys.argv[1])
    for e in errors:
        print(e, file=sys.stderr)
    if errors:
        print(f"check_includes: {len(errors)} forbidden include(s); the rules are in "
              "docs/architecture.md", file=sys.stderr)
        return 1
    print("check_includes: every include follows docs/architecture.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Checks that every dependency of the tree points down its layers (docs/ARCHITECTURE.md).

Reads every `#include "..."` (and `#include <...>` of a project folder) in the C++ sources and
headers of hal/, firmware/, plant_sim/, tools/ and tests/, and every add_library /
add_executable / target_sources / target_link_libraries of the CMakeLists.txt files of hal/,
firmware/, plant_sim/ and tools/. Prints one line per violation and exits 1 when there is any:

  FILE:LINE: <layer> includes <higher layer> (<header>)
  FILE:LINE: <layer> includes a header that does not exist (<header>)
  FILE:LINE: <layer> target <name> links <higher layer> target <name>

Exits 0 when the tree is clean, 2 on bad usage (a --root that is not a directory, or a tree
with no C++ file at all: nothing would have been checked).

Usage: check_layers.py [--root DIR] [--quiet]
"""

import argparse
import os
import re
import sys

# The layer table: a file belongs to the layer of the longest folder prefix of its path, and
# may include (a target may link) only the layers listed for it. The same table is the one of
# docs/ARCHITECTURE.md; change both together.
FIRMWARE_CORE = ("firmware/model", "firmware/control", "firmware/app", "firmware/config")
HAL_ALL = ("hal/protocol", "hal/can", "hal/io", "hal/link", "hal/os")
FIRMWARE_ALL = FIRMWARE_CORE + ("firmware/program", "firmware/linux")
LAYER_RULES = {
    # layer                may include / link
    "hal/protocol":        ("hal/protocol",),
    "hal/can":             ("hal/can",),
    "hal/io":              ("hal/io", "hal/protocol"),
    "hal/link":            ("hal/link", "hal/io", "hal/can", "hal/protocol"),
    "hal/os":              ("hal/os", "hal/io"),
    # The controller proper sees the hardware through the ports only (hal/io, which brings the
    # node states generated into hal/protocol with it). config/config_file.* is start-up code,
    # but it too builds only on the firmware and the ports.
    "firmware/model":      FIRMWARE_CORE + ("hal/io",),
    "firmware/control":    FIRMWARE_CORE + ("hal/io",),
    "firmware/app":        FIRMWARE_CORE + ("hal/io",),
    "firmware/config":     FIRMWARE_CORE + ("hal/io",),
    "firmware/program":    FIRMWARE_ALL + HAL_ALL,
    "firmware/linux":      FIRMWARE_ALL + HAL_ALL,
    "plant_sim":           ("plant_sim",) + FIRMWARE_ALL + HAL_ALL,
    "tools":               ("tools", "plant_sim") + FIRMWARE_ALL + HAL_ALL,
    "tests":               ("tests", "tools", "plant_sim") + FIRMWARE_ALL + HAL_ALL,
}

# Headers the build generates (they live in the build tree, never in the sources), with the
# layer they belong to. Paths as they are included, relative to the project root.
GENERATED_HEADERS = {
    "hal/protocol/excavator_messages.hpp": "hal/protocol",  # from hal/excavator.dbc
    "tests/hal_protocol/codec_features_messages.hpp": "tests",  # from codec_features.dbc
    "tests/fuzz/codec_features_messages.hpp": "tests",  # the same, as tests/fuzz includes it
}

SOURCE_FOLDERS = ("hal", "firmware", "plant_sim", "tools", "tests")
CMAKE_FOLDERS = ("hal", "firmware", "plant_sim", "tools")
# The planted violations that prove this check; they are checked only with --root on them.
EXCLUDED_FOLDERS = ("tests/architecture/fixtures",)
CXX_SUFFIXES = (".hpp", ".cpp", ".h", ".hh", ".cc", ".ipp", ".inl", ".cpp.in", ".hpp.in")

# The coarse order of the top folders, for targets whose layer only their folder tells (an
# INTERFACE library without sources): such a target may link nothing of a higher top folder.
TOP_FOLDER_RANK = {"hal": 0, "firmware": 1, "plant_sim": 2, "tools": 3}

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*(?:"([^"]+)"|<([^>]+)>)')


def layer_of(path):
    """The layer of a root-relative path (longest matching folder prefix), or None."""
    best = None
    for layer in LAYER_RULES:
        if path == layer or path.startswith(layer + "/"):
            if best is None or len(layer) > len(best):
                best = layer
    return best


def is_excluded(path):
    return any(path == f or path.startswith(f + "/") for f in EXCLUDED_FOLDERS)


def cxx_files(root):
    """Root-relative paths of every C++ file under the source folders, sorted."""
    found = []
    for folder in SOURCE_FOLDERS:
        top = os.path.join(root, folder)
        for directory, subdirs, files in os.walk(top):
            subdirs.sort()
            rel_dir = os.path.relpath(directory, root).replace(os.sep, "/")
            if is_excluded(rel_dir):
                subdirs[:] = []
                continue
            for name in sorted(files):
                if name.endswith(CXX_SUFFIXES):
                    found.append(f"{rel_dir}/{name}")
    return found


def resolve_include(root, including_file, header, quoted):
    """The root-relative path an include names, or None when it names no project file.

    A quoted include is looked up beside the including file, then from the project root (the
    include directory every target has), then among the generated headers. An angle include
    counts as a project include only when it starts with a project folder.
    """
    candidates = []
    if quoted:
        here = os.path.dirname(including_file)
        candidates.append(os.path.normpath(os.path.join(here, header)).replace(os.sep, "/"))
    candidates.append(os.path.normpath(header).replace(os.sep, "/"))
    for candidate in candidates:
        if candidate.startswith("../"):
            continue
        if os.path.isfile(os.path.join(root, candidate)):
            return candidate
        if candidate in GENERATED_HEADERS:
            return candidate
    return None


def check_includes(root, files):
    violations = []
    for path in files:
        layer = layer_of(path)
        if layer is None:
            violations.append(f"{path}:1: file is in no layer of the table in {sys.argv[0]}")
            continue
        allowed = LAYER_RULES[layer]
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as source:
            for number, line in enumerate(source, start=1):
                match = INCLUDE_RE.match(line)
                if not match:
                    continue
                quoted = match.group(1) is not None
                header = match.group(1) if quoted else match.group(2)
                if not quoted and header.split("/")[0] not in SOURCE_FOLDERS:
                    continue  # a system or third-party header
                target = resolve_include(root, path, header, quoted)
                if target is None:
                    violations.append(
                        f"{path}:{number}: {layer} includes a header that does not exist ({header})")
                    continue
                target_layer = GENERATED_HEADERS.get(target) or layer_of(target)
                if target_layer is None:
                    violations.append(
                        f"{path}:{number}: {layer} includes a header in no layer ({header})")
                elif target_layer not in allowed:
                    violations.append(
                        f"{path}:{number}: {layer} includes {target_layer} ({header})")
    return violations


# --- CMake -----------------------------------------------------------------------------------

COMMAND_RE = re.compile(r"\b([A-Za-z_][A-Za-z0-9_]*)\s*\(")
LINK_KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "LINK_PUBLIC", "LINK_PRIVATE",
                 "LINK_INTERFACE_LIBRARIES", "debug", "optimized", "general"}
LIBRARY_KEYWORDS = {"STATIC", "SHARED", "MODULE", "OBJECT", "INTERFACE", "UNKNOWN",
                    "EXCLUDE_FROM_ALL", "IMPORTED", "GLOBAL", "ALIAS", "WIN32", "MACOSX_BUNDLE"}
SOURCE_KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "FILE_SET", "TYPE", "BASE_DIRS", "FILES"}


def strip_cmake_comments(text):
    """The text with every # comment blanked (not inside quotes); line numbers are kept."""
    out = []
    in_quote = False
    i = 0
    while i < len(text):
        c = text[i]
        if c == '"' and (i == 0 or text[i - 1] != "\\"):
            in_quote = not in_quote
        if c == "#" and not in_quote:
            while i < len(text) and text[i] != "\n":
                i += 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def cmake_commands(text):
    """(name, [arguments], line) of each command call, arguments split on white space."""
    commands = []
    for match in COMMAND_RE.finditer(text):
        depth = 1
        i = match.end()
        while i < len(text) and depth:
            if text[i] == "(":
                depth += 1
            elif text[i] == ")":
                depth -= 1
            i += 1
        body = text[match.end():i - 1]
        line = text.count("\n", 0, match.start()) + 1
        arguments = [a.strip('"') for a in re.findall(r'"[^"]*"|[^\s"]+', body)]
        commands.append((match.group(1).lower(), arguments, line))
    return commands


def source_path(cmake_dir, argument):
    """Root-relative path of a source argument, or None for what cannot be resolved here
    (a variable, a generator expression, a file in the build tree)."""
    for prefix in ("${CMAKE_CURRENT_SOURCE_DIR}/", "${CMAKE_CURRENT_LIST_DIR}/"):
        if argument.startswith(prefix):
            argument = argument[len(prefix):]
    if argument.startswith("${PROJECT_SOURCE_DIR}/"):
        return argument[len("${PROJECT_SOURCE_DIR}/"):]
    if "$" in argument or os.path.isabs(argument):
        return None
    return os.path.normpath(os.path.join(cmake_dir, argument)).replace(os.sep, "/")


def cmake_files(root):
    found = []
    for folder in CMAKE_FOLDERS:
        for directory, subdirs, files in os.walk(os.path.join(root, folder)):
            subdirs.sort()
            if "CMakeLists.txt" in files:
                found.append(os.path.relpath(os.path.join(directory, "CMakeLists.txt"), root)
                             .replace(os.sep, "/"))
    return sorted(found)


def check_cmake(root):
    targets = {}  # name -> {"file", "dir", "sources": set of layers}
    links = []    # (file, line, target, linked)
    for cmake_file in cmake_files(root):
        cmake_dir = os.path.dirname(cmake_file)
        with open(os.path.join(root, cmake_file), encoding="utf-8") as f:
            text = strip_cmake_comments(f.read())
        for name, args, line in cmake_commands(text):
            if name in ("add_library", "add_executable") and args:
                if "ALIAS" in args or "IMPORTED" in args:
                    continue
                target = targets.setdefault(args[0], {"file": cmake_file, "dir": cmake_dir,
                                                      "layers": set()})
                sources = [a for a in args[1:] if a not in LIBRARY_KEYWORDS]
                for s in sources:
                    path = source_path(cmake_dir, s)
                    if path and layer_of(path):
                        target["layers"].add(layer_of(path))
            elif name == "target_sources" and args:
                target = targets.setdefault(args[0], {"file": cmake_file, "dir": cmake_dir,
                                                      "layers": set()})
                for s in args[1:]:
                    if s in SOURCE_KEYWORDS:
                        continue
                    path = source_path(cmake_dir, s)
                    if path and layer_of(path):
                        target["layers"].add(layer_of(path))
            elif name == "target_link_libraries" and args:
                for linked in args[1:]:
                    if linked not in LINK_KEYWORDS:
                        links.append((cmake_file, line, args[0], linked))

    def layers_of(name):
        """The fine layers of a target (those of its sources), else that of its folder."""
        target = targets[name]
        if target["layers"]:
            return target["layers"]
        folder_layer = layer_of(target["dir"])
        return {folder_layer} if folder_layer else set()

    def top_of(name):
        return targets[name]["dir"].split("/")[0]

    violations = []
    for cmake_file, line, name, linked in links:
        if name not in targets or linked not in targets:
            continue  # a third-party target (Eigen3::Eigen, Threads::Threads, ...)
        mine, theirs = layers_of(name), layers_of(linked)
        if mine and theirs:
            for my_layer in sorted(mine):
                for their_layer in sorted(theirs):
                    if their_layer not in LAYER_RULES[my_layer]:
                        violations.append(f"{cmake_file}:{line}: {my_layer} target {name} links "
                                          f"{their_layer} target {linked}")
        elif TOP_FOLDER_RANK[top_of(linked)] > TOP_FOLDER_RANK[top_of(name)]:
            violations.append(f"{cmake_file}:{line}: {top_of(name)} target {name} links "
                              f"{top_of(linked)} target {linked}")
    return violations, len(targets)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    default_root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    parser.add_argument("--root", default=default_root,
                        help="the project tree to check (default: this script's project)")
    parser.add_argument("--quiet", action="store_true", help="print violations only")
    options = parser.parse_args()
    root = os.path.abspath(options.root)
    if not os.path.isdir(root):
        print(f"check_layers.py: --root {options.root}: not a directory", file=sys.stderr)
        return 2
    files = cxx_files(root)
    if not files:
        print(f"check_layers.py: no C++ file under {root}/{{{','.join(SOURCE_FOLDERS)}}}: "
              "nothing to check", file=sys.stderr)
        return 2
    violations = check_includes(root, files)
    cmake_violations, target_count = check_cmake(root)
    violations += cmake_violations
    for v in violations:
        print(v)
    if violations:
        print(f"check_layers.py: {len(violations)} dependencies against the layers "
              "(docs/ARCHITECTURE.md)", file=sys.stderr)
        return 1
    if not options.quiet:
        print(f"check_layers.py: {len(files)} files and {target_count} CMake targets, "
              "every dependency points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())

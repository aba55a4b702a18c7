#!/usr/bin/env python3
"""Package an FMI 2.0 co-simulation FMU (stdlib only); called by CMake's add_fmu().

    package_fmu.py --xml modelDescription.xml --binary linux64=build/lib/Model.so
                   [--binary win64=build/win64/lib/Model.dll] --out build/Model.fmu file.c ...

`--binary PATH` alone (the platform from --platform, default linux64) still works. The zip
holds modelDescription.xml, binaries/<platform>/<modelIdentifier>.<so|dll|dylib> for each
--binary and every
listed source FLATTENED into sources/ (the project includes headers by bare file name), so
it is also a source FMU, and the licence as documentation/LICENSE.txt. It fails loudly if two sources share a file name, or if the XML's
<SourceFiles> does not list exactly the .c files packaged: the source FMU must compile.
"""
import argparse
import os
import sys
import zipfile

from t4ws.model_description import ModelDescriptionError, load_model_description

from gen_fmu_doc import index_html   # beside this script

#: The repository's licence, shipped in every FMU as documentation/LICENSE.txt.
LICENSE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "LICENSE")

#: FMI 2.0 platform folders (FMI 2.0.x standard, section 2.1) and their binaries' suffix
PLATFORM_EXT = {"linux64": ".so", "linux32": ".so", "win64": ".dll", "win32": ".dll",
                "darwin64": ".dylib"}


def _binaries(specs, default_platform, md):
    """platform -> binary path from the [PLATFORM=]PATH arguments; ValueError (the message)
    for two binaries of one platform, a binary not named after the modelIdentifier or with the
    wrong extension for its platform."""
    binaries = {}
    for arg in specs:
        platform, sep, path = arg.partition("=")
        if not sep or platform not in PLATFORM_EXT:
            platform, path = default_platform, arg
        if platform in binaries:
            raise ValueError(f"two binaries for {platform}")
        stem, ext = os.path.splitext(os.path.basename(path))
        if stem != md["identifier"]:
            raise ValueError(f"binary {path} is not named after the "
                             f"modelIdentifier {md['identifier']}")
        want = PLATFORM_EXT.get(platform)
        if want is None or ext != want:
            raise ValueError(f"binary {path} for platform {platform}: FMI 2.0 "
                             f"platforms here are {sorted(PLATFORM_EXT)} ({want or '?'} files)")
        binaries[platform] = path
    return binaries


def _sources(paths, xml, md):
    """file name -> path of the sources; ValueError (the message) for two different files of
    one name or .c files that are not the ones the XML's <SourceFiles> lists."""
    names = {}
    for path in paths:
        base = os.path.basename(path)
        if base in names and os.path.realpath(names[base]) != os.path.realpath(path):
            raise ValueError(f"two sources named {base}: {names[base]} and {path} "
                             "(file names in sources/ must be unique)")
        names[base] = path
    c_files = sorted(n for n in names if n.endswith(".c"))
    listed = sorted(md["source_files"])
    if c_files != listed:
        raise ValueError(f"{xml}: <SourceFiles> lists {listed} but the FMU is "
                         f"built from {c_files}; make them agree")
    return names


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--xml", required=True)
    ap.add_argument("--binary", required=True, action="append",
                    help="[PLATFORM=]PATH of a binary (repeatable: one per platform)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--platform", default="linux64",
                    help="platform of a --binary given without PLATFORM=")
    ap.add_argument("sources", nargs="+")
    args = ap.parse_args(argv)

    try:
        md = load_model_description(args.xml)
    except ModelDescriptionError as e:
        print(f"package_fmu.py: error: {e}", file=sys.stderr)
        return 1

    try:
        binaries = _binaries(args.binary, args.platform, md)
        names = _sources(args.sources, args.xml, md)
    except ValueError as e:
        print(f"package_fmu.py: error: {e}", file=sys.stderr)
        return 1

    tmp = args.out + ".tmp"
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(args.xml, "modelDescription.xml")
        for platform in sorted(binaries):
            z.write(binaries[platform],
                    f"binaries/{platform}/{md['identifier']}{PLATFORM_EXT[platform]}")
        for base in sorted(names):
            z.write(names[base], f"sources/{base}")
        # BSD-2-Clause asks that binary redistributions carry the notice: it travels inside
        z.write(LICENSE, "documentation/LICENSE.txt")
        # the page Modelica tools show: summary and variable table (scripts/gen_fmu_doc.py)
        z.writestr("documentation/index.html", index_html(args.xml, sorted(binaries)))
    os.replace(tmp, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/bin/sh
# The compiler and linker launcher of the linux64 FMU binaries (cmake/glibc_baseline.cmake):
#   zig_cc.sh ZIG TARGET CACHE_DIR <the compiler CMake chose> ARGS...
# runs `ZIG cc -target TARGET ARGS...` in place of that compiler, with zig's local cache in
# CACHE_DIR (its global cache, which holds the glibc stubs of TARGET, is zig's default one,
# ~/.cache/zig, shared by every build tree).
zig=$1 target=$2 cache=$3
shift 4
ZIG_LOCAL_CACHE_DIR=$cache exec "$zig" cc -target "$target" "$@"

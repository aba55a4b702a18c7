#!/bin/sh
# The compiler and linker launcher of the linux64 FMU binaries (cmake/glibc_baseline.cmake):
#   zig_cc.sh ZIG TARGET CACHE_DIR <the compiler CMake chose> ARGS...
# runs `ZIG cc -target TARGET ARGS...` in place of that compiler, zig's caches in CACHE_DIR.
zig=$1 target=$2 cache=$3
shift 4
ZIG_GLOBAL_CACHE_DIR=$cache ZIG_LOCAL_CACHE_DIR=$cache exec "$zig" cc -target "$target" "$@"

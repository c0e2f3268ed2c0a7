#!/usr/bin/env bash
# Installs what the opt-in fuzz build needs (`make fuzz`, CMake preset `fuzz`)
# on Debian 12, on top of scripts/install-deps.sh (the default build does not
# need these):
#   clang-14               the compiler; libFuzzer comes with it (-fsanitize=fuzzer)
#   libclang-rt-14-dev     clang's runtimes: libFuzzer, AddressSanitizer, UBSan
#   clang                  the unversioned clang / clang++ names the preset uses
set -euo pipefail
exec bash "$(dirname "$0")/install-deps.sh" clang-14 libclang-rt-14-dev clang

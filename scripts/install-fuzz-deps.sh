#!/usr/bin/env bash
# Installs what the opt-in fuzz build needs (`make fuzz`, CMake preset `fuzz`)
# on Debian 12, on top of scripts/install-deps.sh (the default build does not
# need these):
#   clang-14               the compiler; libFuzzer comes with it (-fsanitize=fuzzer)
#   libclang-rt-14-dev     clang's runtimes: libFuzzer, AddressSanitizer, UBSan
#   clang                  the unversioned clang / clang++ names the preset uses
set -euo pipefail
bash "$(dirname "$0")/install-deps.sh"
PKGS=(clang-14 libclang-rt-14-dev clang)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "install-fuzz-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# Installs the Debian 12 packages mubench builds with (run as root, or with sudo).
set -euo pipefail
PKGS=(build-essential cmake ninja-build pkg-config git
      libeigen3-dev libceres-dev libnlopt-cxx-dev libbenchmark-dev libgtest-dev libgmock-dev
      libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libfmt-dev
      libsqlite3-dev  # the run history (docs/history.md)
      clang)  # clang: the libFuzzer targets (tests/fuzz, scripts/fuzz.sh)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

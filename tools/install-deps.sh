#!/bin/sh
# Installs the Debian packages libeom needs to build and test.
# Run as root, or as a user with sudo.  Safe to run again.
set -e
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
PACKAGES="build-essential cmake pkg-config gfortran liblapacke-dev libopenblas-dev \
libcjson-dev libslicot-dev libsuitesparse-dev libmatio-dev python3 python3-numpy locales libc-l10n"
# Optional extras for the report, VRML checks, fuzzing and memory checks.
[ -n "$EOM_EXTRA_PACKAGES" ] && PACKAGES="$PACKAGES $EOM_EXTRA_PACKAGES"
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  # shellcheck disable=SC2086
  $SUDO apt-get install -y -qq $missing
fi
# The tests check that output does not follow a decimal-comma locale:
# they need de_DE.UTF-8 generated (and libc-l10n, whose German system
# messages show tests/cli/test_cli_integrity.py that eom runs in it).
if ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
  $SUDO sed -i 's/^# *\(de_DE.UTF-8 UTF-8\)/\1/' /etc/locale.gen
  grep -q '^de_DE.UTF-8 UTF-8' /etc/locale.gen || echo 'de_DE.UTF-8 UTF-8' | $SUDO tee -a /etc/locale.gen >/dev/null
  $SUDO locale-gen >/dev/null
fi

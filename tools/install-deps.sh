#!/bin/sh
# Installs the Debian packages libeom needs to build and test.
# Run as root, or as a user with sudo.  Safe to run again.
set -e
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
PACKAGES="build-essential cmake pkg-config gfortran liblapacke-dev libopenblas-dev \
libcjson-dev libslicot-dev libsuitesparse-dev python3 python3-numpy"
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

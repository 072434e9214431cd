#!/bin/sh
# ABI: a shared library of libeom exports eom_ symbols only, has the soname
# lib<name>.so.MAJOR, and exports every function its headers declare.
#   check_exports.sh MAJOR LIBRARY [HEADER...]
# SPDX-License-Identifier: GPL-2.0-or-later
set -u
major=$1
lib=$2
shift 2
fail=0
NM=${NM:-nm}
READELF=${READELF:-readelf}

syms=$("$NM" -D --defined-only "$lib" | awk 'NF >= 3 { print $3 }' | sed 's/@.*//' | sort -u)
count=$(printf '%s\n' "$syms" | grep -c '^eom_' || true)
other=$(printf '%s\n' "$syms" | grep -v '^eom_' | grep -v '^$' || true)
if [ -n "$other" ]; then
  echo "FAIL: $lib exports symbols outside the eom_ prefix:"
  printf '  %s\n' $other
  fail=1
fi
if [ "$count" -lt 1 ]; then
  echo "FAIL: $lib exports no eom_ symbol"
  fail=1
fi

base=$(basename "$lib" | sed 's/\.so.*$//')
soname=$("$READELF" -d "$lib" | sed -n 's/.*(SONAME).*\[\(.*\)\].*/\1/p')
if [ "$soname" != "$base.so.$major" ]; then
  echo "FAIL: $lib has soname '$soname', expected $base.so.$major"
  fail=1
fi

# Every plain EOM_API function declaration of the headers is exported, and
# so is every one declared with its name in parentheses (the *_init
# functions that a macro of the same name stands in front of).  The
# descriptor functions eom_<type>_init_size / eom_<type>_init /
# eom_add_<type> come from a macro and are checked by name below.
for h in "$@"; do
  decls=$(tr '\n' ' ' < "$h")
  plain=$(printf '%s' "$decls" | grep -o 'EOM_API[^;(]*(' | grep -o 'eom_[A-Za-z0-9_]*[ ]*($' | tr -d ' (')
  paren=$(printf '%s' "$decls" | grep -o 'EOM_API[^;(]*(eom_[A-Za-z0-9_]*)' | grep -o 'eom_[A-Za-z0-9_]*')
  for f in $plain $paren; do
    printf '%s\n' "$syms" | grep -qx "$f" || { echo "FAIL: $f declared in $(basename "$h") is not exported"; fail=1; }
  done
done
case "$base" in
  libeom)
    for t in body load weight spring link rigid_point flex_point nh_point beam triangle_3 \
             triangle_5 actuator sensor tyre coordinate; do
      for f in eom_${t}_init_size eom_${t}_init eom_add_${t}; do
        printf '%s\n' "$syms" | grep -qx "$f" || { echo "FAIL: $f is not exported"; fail=1; }
      done
    done ;;
esac

[ $fail -eq 0 ] && echo "$lib: $count eom_ symbols, soname $soname, nothing else exported"
exit $fail

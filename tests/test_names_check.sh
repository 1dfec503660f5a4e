#!/bin/sh
# CMake splits a test name at ';', and ctest then runs a filter that matches
# no test case, which passes: fail if any test case name holds one.
list=$("$1" --list-test-cases) || exit 1
if printf '%s\n' "$list" | grep -F ';'; then
  echo "test case names must not contain ';': ctest would run none of these" >&2
  exit 1
fi

#!/usr/bin/env bash
# Usage: . "$(dirname "$0")/cli_help.sh" "$@"   (at the top of a script in tools/)
# The command line the scripts in tools/ answer alike, as tools/cli_help.hpp does for the
# programs. Sourced before anything is installed or built, it answers --help or -h as the first
# argument with the script's header comment (the comment block under its first line: its
# usage) on stdout and exit 0. dem_usage_error MESSAGE is a wrong command line's one line on
# stderr, naming the script and pointing at --help, and exit 2.
dem_usage_error() {
  echo "$(basename "$0"): $1 (see $0 --help)" >&2
  exit 2
}
case "${1:-}" in
  -h | --help)
    sed -n '2,/^\([^#]\|$\)/s/^# \{0,1\}//p' "$0"
    exit 0
    ;;
esac

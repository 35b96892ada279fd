#!/usr/bin/env bash
# `vfit --version` names the commit the binary was built from (generated at build time, with
# "-dirty" when tracked files differ), not the one the build was configured at (issue 18).
# Usage: version_revision.sh VFIT SOURCE_DIR
set -euo pipefail
VFIT=$1
SRC=$2
if ! head=$(git -C "$SRC" rev-parse --short=7 HEAD 2>/dev/null); then
  echo "not a git checkout: skipped"
  exit 0
fi
ver=$("$VFIT" --version | head -1)
echo "$ver (HEAD $head)"
case "$ver" in
  *"(git $head)"* | *"(git $head-dirty)"*) echo "ok" ;;
  *) echo "FAIL: vfit --version does not name HEAD $head"; exit 1 ;;
esac

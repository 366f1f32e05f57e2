#!/usr/bin/env bash
# core/'s folders form layers, lowest first; a file may include its own folder and those below it,
# never one above (ARCHITECTURE.md: dependencies flow downward only). Prints every upward include.
# usage: tests/core_layers.sh CORE_DIR
set -euo pipefail
layers=(base image segmentation io surface volmesh export phantom pipeline document)
cd "$1"
rank() { local i; for i in "${!layers[@]}"; do [ "${layers[$i]}" = "$1" ] && { echo "$i"; return; }; done; echo -1; }
status=0
for dir in */; do
  dir=${dir%/}
  own=$(rank "$dir")
  [ "$own" -ge 0 ] || { echo "core/$dir is in no layer: add it to tests/core_layers.sh"; status=1; continue; }
  while IFS=: read -r file line target; do
    theirs=$(rank "$target")
    if [ "$theirs" -gt "$own" ]; then echo "core/$file:$line includes $target/, a higher layer than $dir/"; status=1; fi
  done < <(grep -rnoE '#include "[a-z]+/' "$dir" | sed -E 's|#include "([a-z]+)/|\1|')
done
[ $status -eq 0 ] && echo "core's ${#layers[@]} layers include only downward: ${layers[*]}"
exit $status

#!/bin/sh
# The man page documents every recipe stage parameter that `osteomesh-cli stages` lists (STAGE.FIELD).
# usage: docs_stages.sh OSTEOMESH_CLI MAN_PAGE
cli=$1
man=$2
params=$("$cli" stages | sed -n 's/^  \([a-z0-9_]*\.[a-z0-9_]*\) = .*/\1/p')
n=0
status=0
for p in $params; do
  if ! grep -qF -- "$p" "$man"; then echo "$p is not in $man"; status=1; fi
  n=$((n + 1))
done
echo "$n stage parameters, each in the man page"
[ "$n" -gt 50 ] || { echo "too few parameters listed"; exit 1; }
exit $status

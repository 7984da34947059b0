#!/usr/bin/env bash
# Usage: check_heldout_objects.sh SCRIPT CLI WORKDIR SET — runs scripts/heldout_objects --set SET
# (1 to 6) into WORKDIR and plans each of the 8 objects it writes with `medial_grasp plan` at 2 cm
# and d_back 0 alone (half the evaluations: the check is that they load and plan, not their numbers):
# every file must load without a warning (the loader reports open, non-manifold or duplicated
# geometry) and plan with exit 0. The script itself refuses to write a mesh that is open,
# inconsistently wound or inside out.
set -euo pipefail
script=$1 cli=$2 work=$3 set=$4
rm -rf "$work"
mkdir -p "$work"
"$script" --set "$set" "$work/objects"
count=0
for obj in "$work"/objects/*.obj; do
  name=$(basename "$obj" .obj)
  if ! "$cli" plan "$obj" --resolution 0.02 --d-back 0 --jobs 1 --out "$work/$name.json" >"$work/$name.out" 2>"$work/$name.err"; then
    echo "$name: plan failed"; cat "$work/$name.err"; exit 1
  fi
  if grep -qi "warning" "$work/$name.err"; then
    echo "$name: the loader warned"; cat "$work/$name.err"; exit 1
  fi
  count=$((count + 1))
done
if ((count != 8)); then
  echo "expected 8 held-out objects in set $set, got $count"; exit 1
fi
echo "held-out objects: $count closed meshes that load and plan"
rm -rf "$work"

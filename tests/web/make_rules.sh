#!/usr/bin/env bash
# CTest fixture of the web tests: every size of the dress trained on 6 bodies at 5 cm into
# OUT/rules (kept between runs; made again when vfit is newer). Usage: make_rules.sh VFIT SRC OUT
# The web tests need rules of every size, not converged drapes: a drape still creeping at up to
# 10 mm/s is accepted (the XL dress on a medium body still slides at 7-9 mm/s after 20 s, and with
# 3 training bodies one exclusion leaves too few to train).
set -euo pipefail
VFIT=$1 SRC=$2 OUT=$3
if [ -f "$OUT/rules/dress-XL.rule" ] && [ "$OUT/rules/dress-XL.rule" -nt "$VFIT" ]; then exit 0; fi
rm -rf "$OUT"
"$VFIT" bodies --per-class 2 --test-per-class 1 -o "$OUT/bodies" --no-sheet -q >/dev/null
for s in S M L XL; do
  "$VFIT" dataset --pattern "$SRC/patterns/dress.json" --size "$s" --bodies "$OUT/bodies" --edge-cm 5 -j 2 --rest-speed-mm-s 10 -o "$OUT/drapes/dress-$s" -q >/dev/null
  "$VFIT" train --drapes "$OUT/drapes/dress-$s" -o "$OUT/rules/dress-$s.rule" --hidden 4 --folds 2 >/dev/null
done
echo "rules in $OUT/rules"

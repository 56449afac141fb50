#!/usr/bin/env bash
# Our team (blue) against the baseline (yellow) over a range of seeds, two matches at a time:
# one `tikitaka match --seconds 300 --seed S --json` per seed, a line per seed, then the sums.
#
#   S0=41 S1=400 scripts/eval_matches.sh            # ≈ 7 min on 2 cores
#   BIN=/tmp/old/tikitaka OUT=/tmp/ev_old S0=41 S1=400 scripts/eval_matches.sh
#   YELLOW=press S0=1 S1=40 scripts/eval_matches.sh   # against another sparring team
#
# Matches are deterministic per seed but chaotic: compare variants over hundreds of seeds.
set -euo pipefail
cd "$(dirname "$0")/.."
export S0="${S0:-1}" S1="${S1:-20}" OUT="${OUT:-/tmp/tikitaka-eval}"
BIN="${BIN:-target/release/tikitaka}"
YELLOW="${YELLOW:-baseline}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/tikitaka-xdg}"
mkdir -p "$OUT" "$XDG_RUNTIME_DIR"
for s in $(seq "$S0" "$S1"); do
  ("$BIN" match --seconds 300 --seed "$s" --yellow "$YELLOW" --json > "$OUT/$s.json" 2>/dev/null) &
  if (( (s - S0) % 2 == 1 )); then wait; fi
done
wait
python3 - <<'PY'
import json, os
W = D = L = gf = ga = fouls = shots = attempted = completed = 0
for s in range(int(os.environ["S0"]), int(os.environ["S1"]) + 1):
    r = json.load(open(f'{os.environ["OUT"]}/{s}.json'))
    b, y = r["score"]["blue"], r["score"]["yellow"]
    res = "W" if b > y else ("D" if b == y else "L")
    W += res == "W"; D += res == "D"; L += res == "L"
    gf += b; ga += y
    fb = r["fouls"]["blue"]; fouls += fb["total"]
    p = r["passes"]["blue"]; attempted += p["attempted"]; completed += p["completed"]
    shots += r["shots"]["blue"]
    kinds = {k: v for k, v in fb["by_kind"].items() if v}
    print(s, res, f"{b}:{y}", "shots", r["shots"]["blue"], "fouls", kinds,
          "passes", p["completed"], "/", p["attempted"])
print(f"won {W} drew {D} lost {L}  goals {gf}:{ga}  shots {shots}  fouls {fouls}  passes {completed}/{attempted}")
PY

#!/usr/bin/env bash
# A move in CiA 402 Profile Position over Modbus TCP, as a PLC programmer writes it (mbpoll
# here; any Modbus master sends the same requests). Against `servopneu serve`:
#
#   docs/examples/plc_move.sh [TARGET_MM] [VELOCITY_MM_S]
#   HOST=127.0.0.1 PORT=1502 TIMEOUT_S=20 WINDOW_UM=100 WINDOW_MS=50 \
#     docs/examples/plc_move.sh 150 50
#
# Sets the PLC's tolerance for target reached (position window and time), enables the unit
# (0x06, wait for Ready to switch on; 0x0F, wait for Operation enabled), sets the mode (1,
# profile position) and the profile velocity, writes the target, raises
# controlword bit 4 (new set-point), waits for the acknowledge (statusword bit 12), clears
# bit 4 and waits for target reached (bit 10). Prints the actual position; exits 0 at target
# reached, 1 on a fault or a timeout (with the error code), 2 on bad arguments.
set -euo pipefail
HOST=${HOST:-127.0.0.1}
PORT=${PORT:-1502}
TIMEOUT_S=${TIMEOUT_S:-20}
WINDOW_UM=${WINDOW_UM:-100}  # target reached: within this of the target ...
WINDOW_MS=${WINDOW_MS:-50}   # ... for this long
target_mm=${1:-150}
velocity_mm_s=${2:-50}
number='^[0-9]+([.][0-9]+)?$'
if ! [[ $target_mm =~ $number && $velocity_mm_s =~ $number && $WINDOW_UM =~ $number &&
  $WINDOW_MS =~ ^[0-9]+$ ]]; then
  echo "usage: $0 [TARGET_MM] [VELOCITY_MM_S] (non-negative numbers; WINDOW_MS an integer)" >&2
  exit 2
fi
# Registers in nm and um/s (docs/plc.md "Holding registers 0-17").
target_nm=$(awk -v x="$target_mm" 'BEGIN { printf "%d", x * 1e6 }')
velocity_um_s=$(awk -v x="$velocity_mm_s" 'BEGIN { printf "%d", x * 1e3 }')
window_nm=$(awk -v x="$WINDOW_UM" 'BEGIN { printf "%d", x * 1e3 }')

# mbpoll with 0-based protocol addresses (-0), one request (-1), 32-bit values high word
# first (-B), unit id 1.
mb() { mbpoll -m tcp -p "$PORT" -a 1 -0 -1 -B "$@"; }
write() {  # write TYPE ADDRESS VALUE...
  local type=$1 address=$2
  shift 2
  mb -t "$type" -r "$address" "$HOST" -- "$@" >/dev/null
}
read_input() {  # read_input TYPE ADDRESS -> the value
  mb -t "$1" -r "$2" -c 1 "$HOST" | sed -n 's/^\[[0-9]*\]:[[:space:]]*//p'
}

statusword=0
fail() {
  local code
  code=$(read_input 3 8 || echo "?")
  printf 'plc_move: %s (statusword 0x%04x, error code 0x%04x)\n' "$1" "$statusword" "$code" >&2
  exit 1
}
# Polls the statusword (input 0) until (statusword & MASK) == VALUE; a fault ends the wait.
wait_status() {  # wait_status MASK VALUE WHAT
  local deadline=$((SECONDS + TIMEOUT_S))
  while :; do
    statusword=$(read_input 3 0)
    (((statusword & $1) == $2)) && return 0
    (((statusword & 0x08) != 0)) && fail "fault while waiting for $3"
    ((SECONDS < deadline)) || fail "no $3 within $TIMEOUT_S s"
    sleep 0.02
  done
}

write 4:int 10 "$window_nm"                  # position window, nm (holding 10-11)
write 4 12 "$WINDOW_MS"                      # position window time, ms (holding 12)
write 4 0 6                                  # controlword 0x06: shutdown
wait_status 0x6F 0x21 "Ready to switch on"
write 4 0 15                                 # 0x0F: switch on + enable operation
wait_status 0x6F 0x27 "Operation enabled"
write 4 1 1                                  # modes of operation: 1 profile position
write 4:int 4 "$velocity_um_s"               # profile velocity, um/s (holding 4-5)
write 4:int 2 "$target_nm"                   # target position, nm (holding 2-3)
write 4 0 31                                 # 0x1F: bit 4 new set-point (absolute)
wait_status 0x1000 0x1000 "set-point acknowledge (bit 12)"
write 4 0 15                                 # clear bit 4: ready for the next set-point
wait_status 0x1000 0 "bit 12 to clear"
wait_status 0x0400 0x0400 "target reached (bit 10)"
position_nm=$(read_input 3:int 2)            # position actual value, nm (input 2-3)
awk -v p="$position_nm" -v t="$target_nm" \
  'BEGIN { printf "target reached: position %.3f mm (target %.3f mm)\n", p / 1e6, t / 1e6 }'

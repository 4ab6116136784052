#!/usr/bin/env bash
# Fetches from the JPL HORIZONS API the two vector tables that `report --ephemeris horizons:DIR` reads
# (src/ephemeris_io/horizons.rs): DIR/janus.txt (NAIF 610) and DIR/epimetheus.txt (NAIF 611).
#
#   scripts/fetch-horizons.sh DIR                  fetch, chunk by chunk, and join into DIR/janus.txt, DIR/epimetheus.txt
#   scripts/fetch-horizons.sh --print-request      print the requests (one line per chunk, tab-separated: body, file, then
#                                                  KEY=VALUE pairs), fetch nothing
#
# What is asked for (and why, as the reader and the report need it):
#   - geometric state vectors (VEC_TABLE=2, VEC_CORR=NONE) in km and km/s (OUT_UNITS=KM-S);
#   - relative to Saturn's body centre (CENTER=500@699; the reader refuses the system barycentre, NAIF 6, which is
#     about 290 km away, mostly because of Titan);
#   - on the ICRF axes (REF_PLANE=FRAME, REF_SYSTEM=ICRF: header `Reference frame : ICRF`; the reader rotates the
#     states to Saturn's equator of J2000);
#   - on a TDB grid (TIME_TYPE=TDB: column JDTDB) from 1950-01-01 00:00 to 2050-01-01 00:00 TDB (JD 2433282.5 to
#     2469807.5, the report's span, EphemerisConfig::default) every hour (the report's ephemeris step,
#     EPHEMERIS_STEP_DAYS), in the CSV layout (CSV_FORMAT=YES).
# HORIZONS caps one table at 90 024 lines, and 100 years hourly are 876 601 epochs, so the span is asked for in
# chunks of CHUNK_DAYS (default 3 000 d = 72 000 epochs); the chunks are joined into one table (the header of the
# first, every chunk's records without the epoch it shares with the previous chunk, the footer of the last), written
# atomically (a temporary file renamed). Needs curl and network access to ssd.jpl.nasa.gov; about 2 × 13 requests
# and 2 × 190 MB.
#
# Options: --start-jd JD, --stop-jd JD, --step STEP (HORIZONS' syntax, default "1 h"), --chunk-days N.
set -euo pipefail

api="https://ssd.jpl.nasa.gov/api/horizons.api"
start_jd="2433282.5"
stop_jd="2469807.5"
step="1 h"
chunk_days="3000"
print_only=false
out_dir=""
while [ $# -gt 0 ]; do
    case "$1" in
        --print-request) print_only=true; shift ;;
        --start-jd) start_jd="$2"; shift 2 ;;
        --stop-jd) stop_jd="$2"; shift 2 ;;
        --step) step="$2"; shift 2 ;;
        --chunk-days) chunk_days="$2"; shift 2 ;;
        -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
        -*) echo "fetch-horizons: unknown option $1 (see --help)" >&2; exit 2 ;;
        *) out_dir="$1"; shift ;;
    esac
done
if ! $print_only && [ -z "$out_dir" ]; then
    echo "fetch-horizons: name the output folder (scripts/fetch-horizons.sh DIR), or --print-request" >&2
    exit 2
fi

# The chunk boundaries: start, start + chunk, ..., stop (JD, exact decimal arithmetic by awk's doubles is enough
# for multiples of 0.5 d).
chunk_bounds() {
    awk -v a="$start_jd" -v b="$stop_jd" -v c="$chunk_days" 'BEGIN {
        if (!(b > a) || !(c > 0)) { print "bad span" > "/dev/stderr"; exit 1 }
        for (t = a; t < b; t += c) { u = t + c; if (u > b) u = b; printf "%.6f %.6f\n", t, u }
    }'
}

# The request of one chunk, as KEY=VALUE pairs (values as HORIZONS reads them, quoted).
request_pairs() {
    local command="$1" start="$2" stop="$3"
    printf '%s\n' \
        "format=text" \
        "COMMAND='$command'" \
        "OBJ_DATA='NO'" \
        "MAKE_EPHEM='YES'" \
        "EPHEM_TYPE='VECTORS'" \
        "CENTER='500@699'" \
        "REF_PLANE='FRAME'" \
        "REF_SYSTEM='ICRF'" \
        "VEC_TABLE='2'" \
        "VEC_CORR='NONE'" \
        "OUT_UNITS='KM-S'" \
        "TIME_TYPE='TDB'" \
        "CSV_FORMAT='YES'" \
        "VEC_LABELS='NO'" \
        "START_TIME='JD $start'" \
        "STOP_TIME='JD $stop'" \
        "STEP_SIZE='$step'"
}

# Percent-encodes a query value (spaces, quotes, @ and the other reserved characters).
url_encode() {
    local text="$1" out="" c i
    for ((i = 0; i < ${#text}; i++)); do
        c="${text:i:1}"
        case "$c" in
            [A-Za-z0-9.~_-]) out+="$c" ;;
            *) out+="$(printf '%%%02X' "'$c")" ;;
        esac
    done
    printf '%s' "$out"
}

bodies=("610 janus.txt" "611 epimetheus.txt")

if $print_only; then
    for body in "${bodies[@]}"; do
        read -r id file <<< "$body"
        while read -r a b; do
            printf '%s\t%s' "$id" "$file"
            while IFS= read -r pair; do printf '\t%s' "$pair"; done < <(request_pairs "$id" "$a" "$b")
            printf '\n'
        done < <(chunk_bounds)
    done
    exit 0
fi

command -v curl >/dev/null || { echo "fetch-horizons: curl is needed" >&2; exit 2; }
mkdir -p "$out_dir"
for body in "${bodies[@]}"; do
    read -r id file <<< "$body"
    target="$out_dir/$file"
    tmp="$(mktemp "$out_dir/.$file.XXXXXX")"
    trap 'rm -f "$tmp" "$tmp".chunk' EXIT
    first=true
    while read -r a b; do
        query=""
        while IFS= read -r pair; do
            query+="${query:+&}${pair%%=*}=$(url_encode "${pair#*=}")"
        done < <(request_pairs "$id" "$a" "$b")
        echo "fetch-horizons: $file JD $a – $b" >&2
        curl --fail --silent --show-error --retry 3 -o "$tmp.chunk" "$api?$query"
        if ! grep -q '^\$\$SOE' "$tmp.chunk"; then
            echo "fetch-horizons: HORIZONS answered without a table for $file JD $a – $b:" >&2
            head -n 40 "$tmp.chunk" >&2
            exit 1
        fi
        if $first; then
            # Header and records; the footer waits for the last chunk.
            sed -n '1,/^\$\$EOE/p' "$tmp.chunk" | sed '$d' > "$tmp"
            first=false
        else
            # Records only, without the first epoch (the previous chunk's last).
            sed -n '/^\$\$SOE/,/^\$\$EOE/p' "$tmp.chunk" | sed '1,2d;$d' >> "$tmp"
        fi
        footer="$(sed -n '/^\$\$EOE/,$p' "$tmp.chunk")"
    done < <(chunk_bounds)
    printf '%s\n' "$footer" >> "$tmp"
    rm -f "$tmp.chunk"
    mv "$tmp" "$target"
    trap - EXIT
    echo "fetch-horizons: wrote $target ($(grep -c '' "$target") lines)" >&2
done
echo "fetch-horizons: now run: cargo run --release --bin report -- --ephemeris horizons:$out_dir" >&2

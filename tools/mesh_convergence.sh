#!/bin/sh
# Mesh convergence of the static figures of the default tyre (docs/calibration.md):
# runs `rotyre static` at 4000 N on the shipped mesh and on refinements by 1.5 around
# (NC) and across (all NL_* counts), and prints a table (Markdown) of vertical stiffness
# and footprint. Usage: tools/mesh_convergence.sh [build dir] [output dir]
set -eu
cd "$(dirname "$0")/.."
BUILD=${1:-build}
OUT=${2:-out/mesh_convergence}
mkdir -p "$OUT"
TIR=data/tyres/205_55R16.tir
# nc  bead sidewall shoulder crown   (the shipped mesh is 72 2 6 3 12)
MESHES=${MESHES:-"48 1 3 1 6
72 1 4 2 8
108 1 4 2 8
72 2 6 3 12
108 2 6 3 12
72 3 9 5 18"}
echo "| nc | NL (bead/sidewall/shoulder/crown) | nodes | k [N/mm] | deflection [mm] | footprint L x W [mm] | wall [s] |"
echo "|---|---|---|---|---|---|---|"
echo "$MESHES" | while read -r nc b s sh c; do
    f="$OUT/mesh_${nc}_${b}_${s}_${sh}_${c}.tir"
    sed -e "s/^NC .*/NC = $nc/" -e "s/^NL_BEAD .*/NL_BEAD = $b/" -e "s/^NL_SIDEWALL .*/NL_SIDEWALL = $s/" \
        -e "s/^NL_SHOULDER .*/NL_SHOULDER = $sh/" -e "s/^NL_CROWN .*/NL_CROWN = $c/" "$TIR" > "$f"
    d="$OUT/static_${nc}_${b}_${s}_${sh}_${c}"
    "$BUILD/cli/rotyre" static --tyre "$f" --load 4000 --out "$d" > /dev/null
    nl=$((2 * (b + s + sh) + c + 1))
    awk -v nc="$nc" -v nl="$nl" -v mesh="$b/$s/$sh/$c" -F': ' '
        /"vertical_stiffness_N_per_mm"/ {k=$2+0} /"deflection_m"/ {dd=$2*1000}
        /"footprint_length_m"/ {L=$2*1000} /"footprint_width_m"/ {W=$2*1000} /"wall_s"/ {w=$2+0}
        END {printf "| %d | %s | %d | %.1f | %.2f | %.1f x %.1f | %.0f |\n", nc, mesh, nc*nl, k, dd, L, W, w}' \
        "$d/summary.json"
done

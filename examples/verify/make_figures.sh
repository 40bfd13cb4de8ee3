#!/usr/bin/env bash
# The paper's figures from the runs of examples/verify/verify.py (docs/accuracy.md):
#   examples/verify/make_figures.sh [VERIFY_OUT] [DOCS_DIR]     (default output/verify, docs)
# Figure 1 (Brio-Wu, brio_wu/plot.py), Figures 2, 3 and 5 (Orszag-Tang 2D maps at t = 0.5 and 1,
# orszag_tang_2d/plot.py, with the zoomed centre beside the mesh reference's), Figure 7 (Orszag-Tang 3D slices, orszag_tang_3d/plot.py) and the
# energies / div B of the Orszag-Tang runs (common/energy_plot.py). A figure whose runs are
# missing is skipped with a note (exit status 1 at the end).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$here/output/verify}"
docs="${2:-$here/docs}"
py=/usr/bin/python3
runs="$out/runs"
status=0
figs="$out/figures"   # the plot scripts write their JSON beside the PNG: keep both there
mkdir -p "$figs"

have() {  # every named run finished (run.json present)
  for r in "$@"; do
    if [[ ! -f "$runs/$r/run.json" ]]; then echo "skipped: $r not run" >&2; return 1; fi
  done
}
dirs() { for r in "$@"; do printf '%s ' "$runs/$r"; done; }

bw=(brio_wu_r64_direct_mfm brio_wu_r64_direct_mfv brio_wu_r64_vp_mfm brio_wu_r64_vp_mfv)
if have "${bw[@]}"; then
  # shellcheck disable=SC2046
  $py "$here/examples/brio_wu/plot.py" $(dirs "${bw[@]}") --out "$figs/verify_fig1_brio_wu_r64.png" \
    || status=1
else status=1; fi

ot=(orszag_tang_2d_r128_direct_mfm orszag_tang_2d_r128_vp_mfm)
if have "${ot[@]}"; then
  # shellcheck disable=SC2046
  # With the 512^2 mesh reference at t = 1, also the zoomed centre (..._centre.png).
  ref1="$here/output/references/orszag_tang_2d_r512_t1.h5"
  centre_args=()
  [[ -f "$ref1" ]] && centre_args=(--reference "$ref1")
  $py "$here/examples/orszag_tang_2d/plot.py" $(dirs "${ot[@]}") --times 0.5,1.0 \
    --out "$figs/verify_fig2_3_5_ot2d_r128.png" "${centre_args[@]}" || status=1
  # shellcheck disable=SC2046
  $py "$here/examples/common/energy_plot.py" $(dirs "${ot[@]}") \
    --out "$figs/verify_ot2d_r128_energy.png" || status=1
else status=1; fi

ot3=(orszag_tang_3d_t4_r16_direct_mfm orszag_tang_3d_t4_r16_vp_mfm)
if have "${ot3[@]}"; then
  # shellcheck disable=SC2046
  $py "$here/examples/orszag_tang_3d/plot.py" $(dirs "${ot3[@]}") --times 2.0,4.0 \
    --out "$figs/verify_fig7_ot3d_r16.png" || status=1
else status=1; fi
for f in "$figs"/*.png; do
  [[ -e "$f" ]] && cp "$f" "$docs/" && echo "copied $(basename "$f") to $docs"
done
exit $status

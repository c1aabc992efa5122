#!/bin/sh
# Regenerates the template-transferred paper31 landmarks of the real meshes (see
# docs/landmarks.md, "Landmarks on the real meshes"). Needs the built binary and
# ../shared/data/real beside the repository. Usage: data/real-study/make.sh [path/to/gnathos]
#
# Two "sessions" of the one observer "transfer" (the study needs a spread to compute precision
# on): session 1 = similarity + affine ICP, session 2 = similarity ICP only, same template.
# (A second template, synthetic S2 of seed 7, moved single landmarks by up to 14 mm, so their
# consensus left the surface by > 5 mm; see docs/landmarks.md.)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
gnathos=${1:-"$here/../../target/release/gnathos"}
case "$gnathos" in /*) ;; *) gnathos="$PWD/$gnathos" ;; esac
# Paths are given relative to this folder so the JSON reports hold no absolute paths.
cd "$here"
real="../../../shared/data/real"
tmp=template
rm -rf "$tmp"
trap 'rm -rf "$tmp"' EXIT
# Template: synthetic mandible S1 of seed 1 (10k vertices); its truth landmarks are RAS, mm.
"$gnathos" synth --out "$tmp" --specimens 1 --observers 1 --sessions 1 --vertices 10000 --seed 1 --quiet >/dev/null
mkdir -p landmarks transfer
t() { # t SPECIMEN MESH EXTENSION
  for s in 1 2; do
    tm="$tmp/meshes/S1.ply"; tl="$tmp/landmarks/S1.truth.json"; extra=""
    if [ "$s" = 2 ]; then extra="--no-affine"; fi
    # shellcheck disable=SC2086
    "$gnathos" transfer-landmarks --template-mesh "$tm" --template-landmarks "$tl" $extra \
      --mesh "$real/$2" -o "landmarks/$1.s$s.$3" --name "$1" --declare-frame RAS \
      --json > "transfer/$1.s$s.json"
    echo "$1 s$s: $(grep -E '"(residual_rms|residual_max|final_rms|runner_up_ratio)"' "transfer/$1.s$s.json" | tr -d ' \n')"
  done
}
t Sapien PROJ2020_jaws/Sapien.off mrk.json
t Arago13 PROJ2020_jaws/Arago13.off fcsv
t Mauer PROJ2020_jaws/Mauer.off pts
t Bone_A csg-mandible-test/Bone_A.stl json
t CorticalBone OpenMandible/CorticalBone.1.boundary.ply morphologika.txt

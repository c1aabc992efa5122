#!/bin/sh
# Regenerates the automatic paper31 landmarks of the real meshes (see docs/landmarks.md,
# "Landmarks on the real meshes"). Needs the built binary and ../shared/data/real beside the
# repository. Usage: data/real-study/make.sh [path/to/gnathos]
#
# Engine: `gnathos landmark` (FPFH + RANSAC similarity, scaled ICP, two-stage CPD template to
# mesh and mesh to template with the midpoint of the two, projection, normal-matching
# refinement, geometric median over the templates). Two "sessions" of the one
# observer "transfer" (the study needs a spread to compute precision on), with independent
# templates: session 1 = 4 synthetic mandibles of class seed 1, session 2 = 4 of class seed 2
# (10k vertices each; truth landmarks RAS, mm). transfer/X.sN.json is the --json report,
# landmarks/X.sN.EXT.provenance.json the provenance sidecar.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
gnathos=${1:-"$here/../../target/release/gnathos"}
case "$gnathos" in /*) ;; *) gnathos="$PWD/$gnathos" ;; esac
# Paths are given relative to this folder so the JSON reports hold no absolute paths.
cd "$here"
real="../../../shared/data/real"
rm -rf templates1 templates2
trap 'rm -rf templates1 templates2' EXIT
for s in 1 2; do
  "$gnathos" synth --out "templates$s" --specimens 4 --observers 1 --sessions 1 --vertices 10000 --seed "$s" --quiet >/dev/null
done
rm -rf landmarks transfer
mkdir -p landmarks transfer
t() { # t SPECIMEN MESH EXTENSION
  for s in 1 2; do
    "$gnathos" landmark "$real/$2" --templates "templates$s" -o "landmarks/$1.s$s.$3" \
      --name "$1" --declare-frame RAS --json > "transfer/$1.s$s.json"
    echo "$1 s$s: $(grep -E '"mean_spread"' "transfer/$1.s$s.json" | tr -d ' \n')"
  done
}
t Sapien PROJ2020_jaws/Sapien.off mrk.json
t Arago13 PROJ2020_jaws/Arago13.off fcsv
t Mauer PROJ2020_jaws/Mauer.off pts
t Bone_A csg-mandible-test/Bone_A.stl json
t CorticalBone OpenMandible/CorticalBone.1.boundary.ply morphologika.txt

# Configuration of workflow/Snakefile (docs/cluster.md). Paths are relative to the folder
# snakemake runs in (the repository root by default); override any key on the command line:
#   snakemake --cores 2 --config study=my/study.toml out=my-cohort validate_chunk=200

# The study manifest (docs/study-manifest.md); its own paths are relative to it.
study: "class/study.toml"
# Output folder: parts/, study/, validation/, report.html, logs/.
out: "cohort"
# The gnathos command (a path, or a name on PATH on every node).
gnathos: "target/release/gnathos"

# --- per-specimen measurement (`gnathos study --shard K/N`) ---------------------------------
# Specimens per study job. 1 = one job per specimen; raise it when specimens take seconds.
study_chunk: 1
# Pair lengths: exact | heat | graph | euclidean.
study_method: "exact"
# Also the geodesic EDMA mean form (a landmark x landmark geodesic matrix per specimen).
geodesic_edma: true

# --- validation over ordered pairs (`gnathos validate --shard K/N`) -------------------------
# Run the validation at all.
validate: true
# Ordered pairs per validation job (each pair runs every method). Size a job to 10-60 min:
# docs/cluster.md has the per-pair cost at 3k and 23k vertices.
validate_chunk: 50
# Scaling methods, comma-separated, in output order (gnathos validate's default list: the
# `unscaled` baseline first).
validate_methods: "unscaled,uniform,growth,similarity,affine,tps"
# Registration after scaling: paper (chin-axis protocol) | fit (each fit's own pose) | icp.
registration: "paper"
# Tolerance of the within-tolerance percentage, mm.
tolerance: 3.0
# Refine the registration by ICP (the same as registration: icp; kept for older configs).
icp: false
# Landmarks standing for each specimen: consensus | truth.
landmarks: "consensus"

# Threads per job (RAYON_NUM_THREADS); 1 keeps one job per core.
threads: 1

//! Sharded study and validation runs merged back (`run_shard` × N, then `merge`) write the same
//! files, byte for byte, as the unsharded run; a missing, duplicated or foreign part is an
//! error naming it; part files keep every f64 bit for bit.
//!
//! The truth is the unsharded run: it measures every specimen in one process and computes the
//! study-wide statistics (global ratios over every specimen pair, summaries, EDMA mean forms,
//! per-method means) in memory; the sharded path measures slices in separate calls, goes
//! through the part files and computes those statistics at the merge.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gnathos_pipeline::measure::DistanceMethod;
use gnathos_pipeline::scale::ScaleMethod;
use gnathos_pipeline::shard::{
    decode_part, merge, part_file_name, read_part, write_part, PartKind, Shard,
};
use gnathos_pipeline::study::StudyRunOptions;
use gnathos_pipeline::synth::{write_class, SynthOptions};
use gnathos_pipeline::validate::{pair_count, pair_items, rows_csv, work_items, ValidateOptions};
use gnathos_pipeline::{study, validate, NoProgress};

fn files(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(root).unwrap() {
        let p = entry.unwrap().path();
        assert!(p.is_file(), "{}", p.display());
        out.insert(
            p.strip_prefix(root).unwrap().to_path_buf(),
            std::fs::read(&p).unwrap(),
        );
    }
    out
}

fn assert_same_files(unsharded: &Path, merged: &Path) {
    let (a, b) = (files(unsharded), files(merged));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same files"
    );
    for (name, bytes) in &a {
        assert!(
            bytes == &b[name],
            "{} differs between the unsharded and the merged run",
            name.display()
        );
    }
}

fn class(dir: &Path, specimens: usize) -> PathBuf {
    let report = write_class(
        &SynthOptions {
            specimens,
            vertices: 2000,
            seed: 11,
            ..SynthOptions::new(dir.join("class"))
        },
        &NoProgress,
    )
    .unwrap();
    PathBuf::from(report.manifest)
}

#[test]
fn work_list_slices_are_the_pairs_in_order() {
    let methods = [ScaleMethod::Uniform, ScaleMethod::Tps];
    for n in [2usize, 3, 5] {
        let all = work_items(n, &methods);
        assert_eq!(all.len(), pair_count(n) * methods.len());
        for count in [1, 2, 3, 7] {
            let mut joined = Vec::new();
            for s in Shard::all(count) {
                joined.extend(pair_items(n, &methods, s.range(pair_count(n))));
            }
            assert_eq!(joined, all, "n {n}, {count} shards");
        }
    }
}

#[test]
fn sharded_study_merges_to_the_unsharded_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = class(dir.path(), 4);
    let options = |out: PathBuf| StudyRunOptions {
        manifest: manifest.clone(),
        out,
        method: DistanceMethod::Exact,
        geodesic_edma: true,
        allow_missing: false,
    };
    let unsharded = dir.path().join("unsharded");
    let report = study::run(&options(unsharded.clone()), &NoProgress).unwrap();
    // 3 shards over 4 specimens (slices of 1, 1, 2) and 5 shards (one empty).
    for count in [3usize, 5] {
        let parts = dir.path().join(format!("parts{count}"));
        for s in Shard::all(count) {
            let r = study::run_shard(&options(parts.clone()), s, &NoProgress).unwrap();
            assert_eq!(r.results, s.range(4).len());
            assert!(r.file.ends_with(&part_file_name(PartKind::Study, s)));
        }
        let merged = dir.path().join(format!("merged{count}"));
        let m = merge(&[parts], &merged, &NoProgress).unwrap();
        assert_same_files(&unsharded, &merged);
        let gnathos_pipeline::shard::MergeReport::Study(m) = m else {
            panic!("a study report")
        };
        assert_eq!(m.summaries, report.summaries);
        assert_eq!(m.reference_pair, report.reference_pair);
    }
    let results = std::fs::read_to_string(unsharded.join("results.json")).unwrap();
    assert!(
        results.contains("\"geodesic_mean_form\": ["),
        "EDMA computed"
    );
    assert!(
        files(&unsharded).len() >= 9,
        "tables and figures: {:?}",
        files(&unsharded).keys()
    );
}

#[test]
fn sharded_validation_merges_to_the_unsharded_bytes_and_refuses_bad_sets() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = class(dir.path(), 3);
    let options = ValidateOptions {
        methods: vec![ScaleMethod::Uniform, ScaleMethod::Affine, ScaleMethod::Tps],
        ..ValidateOptions::new(&manifest)
    };
    let unsharded = dir.path().join("unsharded");
    let report = validate::validate(&options, &unsharded, &NoProgress).unwrap();
    assert_eq!(report.rows.len(), 6 * 3);
    let parts = dir.path().join("parts");
    for s in Shard::all(4) {
        validate::run_shard(&options, &parts, s, &NoProgress).unwrap();
    }
    let merged = dir.path().join("merged");
    merge(std::slice::from_ref(&parts), &merged, &NoProgress).unwrap();
    assert_same_files(&unsharded, &merged);

    // The parts given as files, in any order, merge the same.
    let mut listed: Vec<PathBuf> = Shard::all(4)
        .map(|s| parts.join(part_file_name(PartKind::Validate, s)))
        .collect();
    listed.reverse();
    let again = dir.path().join("again");
    merge(&listed, &again, &NoProgress).unwrap();
    assert_same_files(&unsharded, &again);

    // A missing shard is named, with the file expected.
    let without: Vec<PathBuf> = listed
        .iter()
        .filter(|p| !p.ends_with("validate.part-2-of-4.cbor"))
        .cloned()
        .collect();
    let e = merge(&without, &dir.path().join("x"), &NoProgress).unwrap_err();
    assert_eq!(e.kind(), "part");
    assert!(e.to_string().contains("missing: 2/4"), "{e}");
    assert!(e.to_string().contains("validate.part-2-of-4.cbor"), "{e}");
    assert!(!dir.path().join("x").exists(), "nothing written");

    // A shard given twice names both files.
    let copy = dir.path().join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    let dup = copy.join("validate.part-3-of-4.cbor");
    std::fs::copy(parts.join("validate.part-3-of-4.cbor"), &dup).unwrap();
    let mut twice = listed.clone();
    twice.push(dup.clone());
    let e = merge(&twice, &dir.path().join("x"), &NoProgress).unwrap_err();
    assert!(e.to_string().contains("shard 3/4 is given twice"), "{e}");
    assert!(e.to_string().contains(&dup.display().to_string()), "{e}");

    // Parts of another run (other options) are refused, naming the file.
    let other = dir.path().join("other");
    let tighter = ValidateOptions {
        tolerance: 2.0,
        ..options.clone()
    };
    validate::run_shard(&tighter, &other, Shard::new(1, 4).unwrap(), &NoProgress).unwrap();
    let mut mixed = listed[..3].to_vec();
    mixed.push(other.join("validate.part-1-of-4.cbor"));
    let e = merge(&mixed, &dir.path().join("x"), &NoProgress).unwrap_err();
    assert!(e.to_string().contains("other options"), "{e}");
    let foreign = other.join("validate.part-1-of-4.cbor");
    assert!(
        e.to_string().contains(&foreign.display().to_string()),
        "{e}"
    );

    // Study and validation parts do not mix.
    let sparts = dir.path().join("sparts");
    study::run_shard(
        &StudyRunOptions {
            manifest: manifest.clone(),
            out: sparts.clone(),
            method: DistanceMethod::Euclidean,
            geodesic_edma: false,
            allow_missing: false,
        },
        Shard::new(1, 4).unwrap(),
        &NoProgress,
    )
    .unwrap();
    let mut kinds = listed[..1].to_vec();
    kinds.push(sparts.join("study.part-1-of-4.cbor"));
    let e = merge(&kinds, &dir.path().join("x"), &NoProgress).unwrap_err();
    assert!(
        e.to_string().contains("merge the parts of one command"),
        "{e}"
    );

    // A truncated part names the file; a file that is not a part too.
    let bytes = std::fs::read(&listed[0]).unwrap();
    let e = decode_part(&bytes[..bytes.len() / 2], Path::new("cut.cbor")).unwrap_err();
    assert!(e.to_string().starts_with("cut.cbor:"), "{e}");
    assert_eq!(e.file(), Some(Path::new("cut.cbor")));
    let e = decode_part(b"{\"json\": true}", Path::new("x.json")).unwrap_err();
    assert_eq!(e.kind(), "part");
    let e = merge(
        &[dir.path().join("class")],
        &dir.path().join("x"),
        &NoProgress,
    )
    .unwrap_err();
    assert!(e.to_string().contains("no part files"), "{e}");
}

#[test]
fn part_files_keep_every_float_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = class(dir.path(), 2);
    let options = ValidateOptions {
        methods: vec![ScaleMethod::Uniform],
        ..ValidateOptions::new(&manifest)
    };
    let parts = dir.path().join("parts");
    let shard = Shard::new(1, 1).unwrap();
    validate::run_shard(&options, &parts, shard, &NoProgress).unwrap();
    let path = parts.join(part_file_name(PartKind::Validate, shard));
    let mut part = read_part(&path).unwrap();
    // Values JSON cannot carry: NaN (a failed pair), infinities, -0.0, Some(NaN) vs None.
    let rows = &mut part.validate.as_mut().unwrap().rows;
    rows[0].max = f64::NAN;
    rows[0].mean = f64::INFINITY;
    rows[0].sd = f64::NEG_INFINITY;
    rows[0].signed_mean = -0.0;
    rows[0].scale = Some(f64::NAN);
    rows[0].true_scale = None;
    rows[1].rms = 1.0 + f64::EPSILON;
    rows[1].hausdorff = 5e-324;
    rows[1].error = Some("a \"quoted\"\nmessage".into());
    let before = part.validate.as_ref().unwrap().rows.clone();
    let written = write_part(&dir.path().join("edited"), &part).unwrap();
    let back = read_part(Path::new(&written.file)).unwrap();
    let after = &back.validate.as_ref().unwrap().rows;
    let bits = |r: &gnathos_pipeline::validate::Row| {
        [
            r.max,
            r.mean,
            r.sd,
            r.rms,
            r.hausdorff,
            r.signed_mean,
            r.fre,
            r.tre,
        ]
        .map(f64::to_bits)
    };
    for (a, b) in before.iter().zip(after) {
        assert_eq!(bits(a), bits(b));
        assert_eq!(a.scale.map(f64::is_nan), b.scale.map(f64::is_nan));
        assert_eq!(
            a.true_scale.map(f64::to_bits),
            b.true_scale.map(f64::to_bits)
        );
        assert_eq!(a.error, b.error);
    }
    assert_eq!(rows_csv(&before), rows_csv(after));
    assert!(
        rows_csv(after).contains(",NaN,inf,-inf,"),
        "{}",
        rows_csv(after)
    );
}

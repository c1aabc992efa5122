//! No landmark reader panics on any input: random text, and valid files with random edits
//! (byte deletions, insertions of format-significant characters, truncations).

use std::path::Path;

use gnathos_io::landmarks::{parse_landmarks, LandmarkFormat};
use proptest::prelude::*;

const FORMATS: [LandmarkFormat; 8] = [
    LandmarkFormat::GnathosJson,
    LandmarkFormat::CsvLong,
    LandmarkFormat::CsvWide,
    LandmarkFormat::SlicerMarkupsJson,
    LandmarkFormat::Fcsv,
    LandmarkFormat::Pts,
    LandmarkFormat::Morphologika,
    LandmarkFormat::Tps,
];

fn seeds() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/landmarks");
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect();
    v.push("id,x,y,z\n1,2,3,4\n".into());
    v.push("specimen,1_X,1_Y,1_Z\nS,1,2,3\n".into());
    v.push("[\n]\n[individuals]\n1\n[landmarks]\n1\n[rawpoints]\n1 2 3\n".into());
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(s in "[\\[\\]'#=,.0-9a-zA-Z_ \\n\"{}:-]{0,200}") {
        for f in FORMATS {
            let _ = parse_landmarks(&s, f, Path::new("fuzz"));
        }
    }

    #[test]
    fn edited_valid_files_never_panic(seed in 0usize..9, edits in proptest::collection::vec((0usize..4000, 0u8..6), 1..6)) {
        let seeds = seeds();
        let mut text: Vec<char> = seeds[seed % seeds.len()].chars().collect();
        for (pos, what) in edits {
            if text.is_empty() { break; }
            let p = pos % text.len();
            match what {
                0 => { text.remove(p); }
                1 => text.insert(p, '['),
                2 => text.insert(p, '\n'),
                3 => text.insert(p, ','),
                4 => text.truncate(p),
                _ => text.insert(p, '9'),
            }
        }
        let s: String = text.into_iter().collect();
        for f in FORMATS {
            let _ = parse_landmarks(&s, f, Path::new("fuzz"));
        }
    }
}

//! Fuzz the pts landmark reader: any text must give landmark sets or a typed error, never a
//! panic or an unbounded allocation; a successful read must hold only finite coordinates
//! within the reader's bound, and writing it back in the same format must not panic.
#![no_main]

use gnathos_io::landmarks::{format_landmarks, parse_landmarks, LandmarkFormat, MAX_COORDINATE};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(sets) = parse_landmarks(text, LandmarkFormat::Pts, "fuzz.pts".as_ref()) {
        for s in &sets {
            for l in &s.set.landmarks {
                if let Some(p) = l.position {
                    assert!(p.iter().all(|c| c.is_finite()));
                    // TPS SCALE= may enlarge a bounded value; everything else stays bounded.
                    if !matches!(LandmarkFormat::Pts, LandmarkFormat::Tps) {
                        assert!(p.iter().all(|c| c.abs() <= MAX_COORDINATE));
                    }
                }
                assert!(l.place.is_some(), "every landmark read from a file has a place");
            }
        }
        let _ = format_landmarks(&sets, LandmarkFormat::Pts);
    }
});

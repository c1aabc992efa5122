//! Colour ramps for distance fields written by the CLI.

/// Green (0) → yellow → red (`max`) ramp; non-finite values are grey.
pub fn sequential(values: &[f64], max: f64) -> Vec<[u8; 3]> {
    values
        .iter()
        .map(|&v| {
            if !v.is_finite() {
                return [128, 128, 128];
            }
            let t = if max > 0.0 {
                (v / max).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if t < 0.5 {
                [(510.0 * t).round() as u8, 200, 0]
            } else {
                [255, (200.0 * (2.0 - 2.0 * t)).round() as u8, 0]
            }
        })
        .collect()
}

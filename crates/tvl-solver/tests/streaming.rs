//! The streaming band path (what `tvl solve --format table` uses) gives the
//! band values of the full solve, on every example, on 1 and 2 threads.

use std::path::Path;

use tvl_parser::{check_in, Plugins, Registry};
use tvl_solver::{solve_model_bands, solve_model_floor, SolveOptions};

#[test]
fn streaming_bands_equal_the_full_solve() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "tvl") {
            continue;
        }
        // Read in the examples' folder: an example may read a data file.
        let c =
            check_in(&std::fs::read_to_string(&path).unwrap(), &Registry::builtin(), Plugins::Unsupported, Some(&dir));
        let Some(model) = c.model else { continue };
        let full = solve_model_floor(&model, SolveOptions::threads(1)).unwrap();
        for threads in [1, 2] {
            let streamed = solve_model_bands(&model, SolveOptions::threads(threads)).unwrap();
            let mut worst = 0.0f64;
            for (a, b) in full.tracks.iter().zip(&streamed.tracks) {
                assert_eq!(a.bands.layout.nominal_hz, b.bands.layout.nominal_hz);
                assert_eq!(a.footprint_area_m2, b.footprint_area_m2);
                for (x, y) in a.bands.floor_velocity_db.iter().zip(&b.bands.floor_velocity_db) {
                    worst = worst.max((x - y).abs());
                }
                for (x, y) in a.bands.floor_force_db.iter().zip(&b.bands.floor_force_db) {
                    worst = worst.max((x - y).abs());
                }
            }
            for (a, b) in full.comparisons.iter().zip(&streamed.comparisons) {
                for (x, y) in a.bands.il_acceleration_db.iter().zip(&b.bands.il_acceleration_db) {
                    worst = worst.max((x - y).abs());
                }
                for (x, y) in a.bands.il_force_db.iter().zip(&b.bands.il_force_db) {
                    worst = worst.max((x - y).abs());
                }
            }
            assert!(worst < 1e-9, "{}: {worst} dB", path.display());
        }
        n += 1;
    }
    assert!(n >= 4);
}

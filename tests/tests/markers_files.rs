//! The marker readers on real files: OpenSim's TRC walk and static trial, the c3d.org sample in
//! all six processor and number formats, and the Vicon and Qualisys captures.

use e2e::fixture;
use markers::{read_file, Markers, UpAxis};

fn read(relative: &str, up: Option<UpAxis>) -> Option<Markers> {
    let path = fixture(relative)?;
    Some(read_file(&path, up).unwrap_or_else(|e| panic!("{e}")))
}

#[test]
fn opensim_walk_reads_in_metres_y_up() {
    let Some(walk) = read("markers/subject01_walk1.trc", None) else {
        return;
    };
    assert_eq!(walk.names.len(), 41);
    assert_eq!(walk.frame_count(), 151);
    assert_eq!(walk.rate, 60.0);
    assert_eq!(walk.names[0], "R.ASIS");
    let top = walk.index_of("Top.Head").expect("Top.Head");
    let heel = walk.index_of("R.Heel").expect("R.Heel");
    let frame = walk.frame(0);
    // The first value of the file: R.ASIS x = 617.24762 mm.
    assert!((frame[0].x - 0.617_247_6).abs() < 1e-6);
    // Y-up: the head is well above the heel, at a person's height.
    assert!((1.4..2.0).contains(&frame[top].y), "{}", frame[top].y);
    assert!(frame[heel].y < 0.2);
}

#[test]
fn static_trial_has_the_knee_and_ankle_markers() {
    let Some(trial) = read("markers/subject01_static.trc", None) else {
        return;
    };
    assert_eq!(trial.names.len(), 49);
    assert!(trial.index_of("R.Knee.Med").is_some());
}

#[test]
fn c3d_reads_the_same_in_all_six_formats() {
    let formats = [
        "pc_real", "pc_int", "dec_real", "dec_int", "sgi_real", "sgi_int",
    ];
    let mut first: Option<Markers> = None;
    for format in formats {
        let Some(file) = read(&format!("markers/c3d-formats/{format}.c3d"), None) else {
            return;
        };
        assert_eq!((file.names.len(), file.frame_count()), (36, 89), "{format}");
        assert_eq!(file.rate, 50.0, "{format}");
        match &first {
            None => first = Some(file),
            Some(reference) => {
                assert_eq!(file.names, reference.names, "{format}");
                let mut worst = 0f32;
                for f in 0..file.frame_count() {
                    for (a, b) in file.frame(f).iter().zip(reference.frame(f)) {
                        assert_eq!(
                            a.is_finite(),
                            b.is_finite(),
                            "{format} frame {f}: gaps agree"
                        );
                        if a.is_finite() {
                            worst = worst.max(a.distance(*b));
                        }
                    }
                }
                // Integer files hold the points to their scale factor (a tenth of a millimetre
                // or so): the formats agree to a millimetre.
                assert!(worst < 1e-3, "{format}: {worst} m from pc_real");
            }
        }
    }
}

#[test]
fn lab_c3d_files_are_z_up_and_gaps_are_kept() {
    for (file, points, frames) in [("Qualisys.c3d", 55, 340), ("Vicon.c3d", 51, 580)] {
        let Some(capture) = read(&format!("markers/{file}"), None) else {
            return;
        };
        assert_eq!(
            (capture.names.len(), capture.frame_count()),
            (points, frames),
            "{file}"
        );
        // Turned to Y-up: the seen markers stand above the floor, none a kilometre away.
        let seen: Vec<f32> = (0..capture.frame_count())
            .flat_map(|f| {
                capture
                    .frame(f)
                    .iter()
                    .filter(|p| p.is_finite())
                    .map(|p| p.y)
                    .collect::<Vec<_>>()
            })
            .collect();
        let mean = seen.iter().sum::<f32>() / seen.len() as f32;
        assert!(mean > 0.0, "{file}: mean height {mean}");
        if file == "Vicon.c3d" {
            // Its residual words mark some points as not seen.
            assert!(capture.gap_count() > 0);
        }
        let kept_z = read(&format!("markers/{file}"), Some(UpAxis::Y)).expect("read");
        assert_eq!(kept_z.frame_count(), frames);
    }
}

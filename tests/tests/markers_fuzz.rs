//! A short deterministic fuzz pass over the marker readers (the long ones are
//! `tools/fuzz-readers.sh read_trc` and `read_c3d`, libFuzzer in crates/mocap/fuzz): seeded byte and field mutations of real TRC and C3D
//! files, and hostile inputs built by hand. Each case gives trajectories or an error naming the
//! file, never a panic; a TRC that reads writes back to one that reads.

use e2e::{fixture, Rng};
use std::path::Path;

fn check(bytes: &[u8]) {
    let path = Path::new("case");
    let outcome = if markers::c3d::looks_like_c3d(bytes) {
        markers::c3d::parse(bytes, path, None)
    } else {
        match std::str::from_utf8(bytes) {
            Ok(text) => markers::trc::parse(text, path, None),
            Err(_) => return,
        }
    };
    match outcome {
        Ok(read) => {
            assert!(read.frame_count() > 0);
            if !markers::c3d::looks_like_c3d(bytes) {
                let again = markers::trc::parse(&markers::trc::write(&read, "again"), path, None);
                assert!(again.is_ok(), "{:?}", again.err());
            }
        }
        Err(e) => assert!(e.to_string().starts_with("case"), "{e}"),
    }
}

fn mutate(rng: &mut Rng, original: &[u8], tokens: &[&[u8]]) -> Vec<u8> {
    let mut bytes = original.to_vec();
    for _ in 0..1 + rng.next_u64() % 4 {
        let at = (rng.next_u64() as usize) % bytes.len().max(1);
        match rng.next_u64() % 4 {
            0 if !bytes.is_empty() => bytes[at] = rng.next_u64() as u8,
            1 => {
                let token = tokens[(rng.next_u64() as usize) % tokens.len()];
                bytes.splice(at..at, token.iter().copied());
            }
            2 if !bytes.is_empty() => {
                let end = (at + (rng.next_u64() as usize % 64)).min(bytes.len());
                bytes.drain(at..end);
            }
            _ => bytes.truncate(at),
        }
    }
    bytes
}

#[test]
fn mutated_trc_files_never_panic() {
    let Some(walk) = fixture("markers/subject01_walk1.trc") else {
        return;
    };
    let text = std::fs::read_to_string(walk).expect("read");
    // The header and 5 frames, so that each case takes microseconds.
    let short: String = text.lines().take(11).map(|l| format!("{l}\n")).collect();
    check(short.as_bytes());
    let tokens: &[&[u8]] = &[
        b"\t", b"\n", b"\r\n", b"NaN", b"inf", b"-1e300", b"1e4", b"mm", b"m", b"", b"Frame#",
        b"\xff", b"0",
    ];
    let mut rng = Rng::seeded(17);
    for _ in 0..3000 {
        check(&mutate(&mut rng, short.as_bytes(), tokens));
    }
}

#[test]
fn mutated_c3d_files_never_panic() {
    let mut rng = Rng::seeded(23);
    let tokens: &[&[u8]] = &[
        b"\xff\xff",
        b"\0\0\0\0",
        b"\x7f\x7f\x7f\x7f",
        b"POINT",
        b"\x50",
        b"\xff",
    ];
    for format in ["pc_int", "dec_real", "sgi_int"] {
        let Some(path) = fixture(&format!("markers/c3d-formats/{format}.c3d")) else {
            return;
        };
        let original = std::fs::read(path).expect("read");
        check(&original);
        for _ in 0..300 {
            // Mutations in the header and parameter blocks, where the counts are.
            let mut bytes = original.clone();
            let at = (rng.next_u64() as usize) % 1536;
            bytes[at] = rng.next_u64() as u8;
            check(&bytes);
            check(&mutate(&mut rng, &original, tokens));
        }
    }
}

#[test]
fn hostile_c3d_headers_are_refused() {
    // A header that promises 65535 points over 65535 frames in a file of two blocks.
    let mut bytes = vec![0u8; 1024];
    bytes[0] = 2;
    bytes[1] = 0x50;
    bytes[2..4].copy_from_slice(&u16::MAX.to_le_bytes());
    bytes[6..8].copy_from_slice(&1u16.to_le_bytes());
    bytes[8..10].copy_from_slice(&u16::MAX.to_le_bytes());
    bytes[12..16].copy_from_slice(&(-1.0f32).to_le_bytes());
    bytes[16..18].copy_from_slice(&3u16.to_le_bytes());
    bytes[20..24].copy_from_slice(&100.0f32.to_le_bytes());
    bytes[512 + 1] = 0x50;
    bytes[512 + 2] = 1;
    bytes[512 + 3] = 84;
    let error = markers::c3d::parse(&bytes, Path::new("case.c3d"), None)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(error.contains("promises frames 1 to 65535"), "{error}");
    // A group record whose id is −128 (its parameters' id would be 128): found by cargo fuzz.
    let mut group = bytes.clone();
    group[512 + 4..512 + 12].copy_from_slice(&[5, 0x80, b'P', b'O', b'I', b'N', b'T', 0]);
    assert!(markers::c3d::parse(&group, Path::new("case.c3d"), None).is_err());
    bytes[512 + 3] = 99;
    let error = markers::c3d::parse(&bytes, Path::new("case.c3d"), None)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(error.contains("processor type 99"), "{error}");
}

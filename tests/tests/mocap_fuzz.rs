//! A short deterministic fuzz pass over the BVH reader (the long one is `cargo fuzz`, see
//! docs/BENCHMARKS.md): seeded byte and line mutations of the real fixtures (cut to a few
//! frames so the pass takes seconds) and of a file written here, plus hostile inputs built by
//! hand. Each case must give an error that says where, or a file that writes back to itself.

use e2e::fixture;
use mocap::{read, Bvh, ReadError};

const FIXTURES: [&str; 6] = [
    "mocap/cmu-07_01-walk.bvh",
    "mocap/cmu-64_01-golf-swing-daz-skeleton.bvh",
    "mocap/cmu-64_04-golf-swing.bvh",
    "mocap/mixamo-test_freebvh.bvh",
    "mocap/bvh_anim-test_simple.bvh",
    "mocap/bvh_anim-test_mocapbank.bvh",
];

const OWN: &str = "HIERARCHY\r\nROOT Hips\r\n{\n\tOFFSET 1 2 3\r\n\tCHANNELS 6 Yrotation Xposition Zrotation Zposition Xrotation Yposition\n\tJOINT arm:upper\r\n\t{\r\n\t\tOFFSET\t0\t10\t0\n\t\tCHANNELS 6 Zposition Yposition Xposition Yrotation Zrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 2.5 0\n\t\t}\n\t}\n}\nMOTION\r\nFrames: 2\nFrame Time: 0.04\n1 2 3 4 5 6 7 8 9 10 11 12\n-1.5e1 .25 3E-1 0 \r\n 80 7 -95 10 \t 0 1e-3 1 -1\n";

/// xorshift64*: the same cases on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// The hierarchy and the first `frames` frames, with the count fixed to match.
fn shortened(text: &[u8], frames: usize) -> Vec<u8> {
    let text = String::from_utf8_lossy(text);
    let Some(motion) = text.find("MOTION") else {
        return text.into_owned().into_bytes();
    };
    let (hierarchy, rest) = text.split_at(motion);
    let mut lines = rest.lines().skip(1);
    lines.next(); // Frames:
    let time = lines.next().unwrap_or("Frame Time: 0.01");
    let data: Vec<&str> = lines.take(frames).collect();
    format!(
        "{hierarchy}MOTION\r\nFrames: {}\n{time}\n{}\n",
        data.len(),
        data.join("\n")
    )
    .into_bytes()
}

const INTERESTING: &[&[u8]] = &[
    b"{",
    b"}",
    b"\n",
    b"\r\n",
    b"\t",
    b" ",
    b"-",
    b".",
    b"e",
    b"E+38",
    b"1e39",
    b"nan",
    b"inf",
    b"\xff",
    b"\0",
    b"JOINT x\n{\n",
    b"End Site",
    b"OFFSET",
    b"CHANNELS 6",
    b"CHANNELS 7",
    b"Xrotation",
    b"MOTION",
    b"Frames: 1000000000000",
    b"999999999999999999999",
    b":",
];

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut bytes = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(7) {
            0 if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] ^= 1 << rng.below(8);
            }
            1 => {
                let insert = INTERESTING[rng.below(INTERESTING.len())];
                bytes.splice(at..at, insert.iter().copied());
            }
            2 => {
                let end = (at + 1 + rng.below(16)).min(bytes.len());
                bytes.drain(at..end);
            }
            3 => bytes.truncate(at),
            _ => {
                // Line surgery: drop, repeat or swap whole lines.
                let mut lines: Vec<Vec<u8>> =
                    bytes.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
                let i = rng.below(lines.len());
                let j = rng.below(lines.len());
                match rng.below(3) {
                    0 => {
                        lines.remove(i);
                    }
                    1 => {
                        let line = lines[i].clone();
                        lines.insert(j, line);
                    }
                    _ => lines.swap(i, j),
                }
                bytes = lines.join(&b'\n');
            }
        }
    }
    bytes
}

/// An error names `file:line:column`; a file read is whole and writes back to itself.
fn check(input: &[u8]) {
    match read(input, "fuzz.bvh") {
        Ok(bvh) => {
            assert_eq!(bvh.motion().len(), bvh.frame_count() * bvh.channel_count());
            assert!(bvh.motion().iter().all(|v| v.is_finite()));
            let again: Bvh = read(bvh.to_bytes().as_slice(), "again.bvh")
                .unwrap_or_else(|e| panic!("written text does not read back: {e}"));
            assert_eq!(again, bvh);
        }
        Err(ReadError::Syntax { at, .. }) => {
            assert!(at.line >= 1 && at.column >= 1);
        }
        Err(e) => panic!("reading bytes from memory failed with {e}"),
    }
}

#[test]
fn mutated_files_give_an_error_or_a_valid_file() {
    let mut seeds = vec![OWN.as_bytes().to_vec()];
    for relative in FIXTURES {
        if let Some(path) = fixture(relative) {
            seeds.push(shortened(&std::fs::read(path).unwrap(), 8));
        }
    }
    let mut rng = Rng(0x5eed_b0a7_2026_0001);
    let mut valid = 0;
    for seed in &seeds {
        check(seed);
        for _ in 0..3000 / seeds.len() {
            let input = mutate(&mut rng, seed);
            check(&input);
            valid += usize::from(read(input.as_slice(), "").is_ok());
        }
    }
    // Some mutations (a digit changed) keep the file valid: both paths of `check` ran.
    assert!(valid > 0);
}

#[test]
fn hostile_inputs_are_refused() {
    let head =
        "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\n";
    let mut cases: Vec<Vec<u8>> = vec![
        Vec::new(),
        b"\xef\xbb\xbf".to_vec(),
        vec![0; 100_000],
        (0..200_000u32)
            .map(|i| (i.wrapping_mul(2_654_435_761) >> 11) as u8)
            .collect(),
        format!("{head}Frames: 1000000000000\nFrame Time: 0.01\n1 2 3").into_bytes(),
        format!("{head}Frames: 1\nFrame Time: 1e400\n1 2 3").into_bytes(),
        format!(
            "{head}Frames: 1\nFrame Time: 0.01\n1 2 {}",
            "9".repeat(60_000)
        )
        .into_bytes(),
        format!("{head}Frames: 1\nFrame Time: 0.01\n1 NaN 3").into_bytes(),
        "HIERARCHY\nROOT a\n{\n".repeat(50_000).into_bytes(),
        format!(
            "HIERARCHY\nROOT a\n{{\nOFFSET 0 0 0\n{}",
            "JOINT b\n{\nOFFSET 0 0 0\n".repeat(50_000)
        )
        .into_bytes(),
        format!("{head}Frames: 1\nFrame Time: 0.01\n").into_bytes(),
        head.as_bytes().to_vec(),
    ];
    cases.push(
        [
            head.as_bytes(),
            b"Frames: 2\nFrame Time: 0.01\n1 2 3\n\xff\xfe",
        ]
        .concat(),
    );
    for case in &cases {
        assert!(
            read(case.as_slice(), "hostile.bvh").is_err(),
            "{:?}",
            String::from_utf8_lossy(&case[..case.len().min(80)])
        );
    }
}

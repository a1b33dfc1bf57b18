//! The driver end to end through the recording seam.
//!
//! These machines are virtual and now and then lose their CPU for tens of milliseconds, so
//! timing checks demand that nothing happens early and that most actions are on time; order
//! and eyes are checked exactly.

use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::recording::{LinkEvent, Recorded, Recording};
use crate::{
    frame, BytesProtocol, Config, Driver, DriverReport, EmitterError, Eye, Line, LinesProtocol,
    ModemLines, Protocol, VesaProtocol, VsyncReport, VsyncSource,
};
use Eye::{Left, Right};

const PERIOD: Duration = Duration::from_micros(5000);
/// "On time" for a loaded test machine; the benchmark measures the real figures.
const SLACK: Duration = Duration::from_millis(2);

fn start(config: Config, recording: &Recording) -> Driver {
    Driver::start_with(config, Arc::new(recording.connector("/dev/recorded"))).unwrap()
}

/// Runs the presenter-fed driver over `eyes`, one refresh per PERIOD from 20 ms on, all
/// reported ahead; returns the first vblank and the summary.
fn run_presented(config: Config, recording: &Recording, eyes: &[Eye]) -> (Instant, DriverReport) {
    let driver = start(config, recording);
    let first = Instant::now() + Duration::from_millis(20);
    for (refresh, &eye) in eyes.iter().enumerate() {
        driver.reporter().report(VsyncReport {
            at: first + PERIOD * refresh as u32,
            eye,
            refresh: refresh as u64,
        });
    }
    std::thread::sleep(Duration::from_millis(40) + PERIOD * eyes.len() as u32);
    wait_until_quiet(recording);
    (first, driver.stop().unwrap())
}

/// Every action is due by now; give a stalled machine up to a second to catch up.
fn wait_until_quiet(recording: &Recording) {
    let give_up = Instant::now() + Duration::from_secs(1);
    let mut count = recording.events().len();
    while Instant::now() < give_up {
        std::thread::sleep(Duration::from_millis(50));
        let now = recording.events().len();
        if now == count {
            return;
        }
        count = now;
    }
}

/// Left, right, … with the refreshes in `repeats` showing the previous eye again.
fn eyes_with_repeats(count: usize, repeats: &[usize]) -> Vec<Eye> {
    let mut eyes = vec![Left];
    for refresh in 1..count {
        let previous = eyes[refresh - 1];
        eyes.push(if repeats.contains(&refresh) {
            previous
        } else {
            previous.other()
        });
    }
    eyes
}

fn assert_on_time(actual_and_due: &[(Instant, Instant)]) {
    assert!(!actual_and_due.is_empty());
    for (index, &(actual, due)) in actual_and_due.iter().enumerate() {
        assert!(
            actual >= due,
            "action {index} came {:?} early",
            due - actual
        );
    }
    let on_time = actual_and_due
        .iter()
        .filter(|&&(actual, due)| actual - due < SLACK)
        .count();
    // A quarter: survives the stalls, still catches an offset or a refresh late every time.
    assert!(
        on_time * 4 >= actual_and_due.len(),
        "only {on_time} of {} actions within {SLACK:?}",
        actual_and_due.len()
    );
}

fn writes(events: &[Recorded]) -> Vec<(Instant, Vec<u8>)> {
    events
        .iter()
        .filter_map(|recorded| match &recorded.event {
            LinkEvent::Bytes(bytes) => Some((recorded.at, bytes.clone())),
            _ => None,
        })
        .collect()
}

/// The line states that show an eye or `idle`, each with the time it was reached, repeats
/// merged. (The transient states between two line changes are neither: see the protocol's
/// own tests.)
fn settled_states(events: &[Recorded], meaningful: &[ModemLines]) -> Vec<(Instant, ModemLines)> {
    let mut levels = ModemLines::default();
    let mut states: Vec<(Instant, ModemLines)> = Vec::new();
    for recorded in events {
        match recorded.event {
            LinkEvent::Dtr(level) => levels.dtr = level,
            LinkEvent::Rts(level) => levels.rts = level,
            _ => continue,
        }
        let new = states.last().is_none_or(|&(_, last)| last != levels);
        if meaningful.contains(&levels) && new {
            states.push((recorded.at, levels));
        }
    }
    states
}

#[test]
fn lines_follow_the_reported_eye_at_vblank_plus_phase() {
    let recording = Recording::new();
    let mut config = Config::new("/dev/recorded", Protocol::Lines(LinesProtocol::default()));
    config.timing.phase_offset = Duration::from_micros(700);
    // Refresh 4 repeats the right eye: the presenter missed a vblank.
    let eyes = eyes_with_repeats(30, &[4, 17]);
    let (first, report) = run_presented(config, &recording, &eyes);

    let meka = LinesProtocol::default();
    let states = settled_states(&recording.events(), &[meka.left, meka.right, meka.idle]);
    // Idle after opening, one state per change of eye, idle again after stopping.
    let changes: Vec<usize> = (0..eyes.len())
        .filter(|&r| r == 0 || eyes[r] != eyes[r - 1])
        .collect();
    assert_eq!(states.len(), changes.len() + 2, "{states:?}");
    assert_eq!(states[0].1, meka.idle);
    assert_eq!(states.last().unwrap().1, meka.idle);
    let shown = &states[1..states.len() - 1];
    let mut timing = Vec::new();
    for (&(at, levels), &refresh) in shown.iter().zip(&changes) {
        assert_eq!(levels, meka.levels(eyes[refresh]), "refresh {refresh}");
        timing.push((
            at,
            first + PERIOD * refresh as u32 + Duration::from_micros(700),
        ));
    }
    assert_on_time(&timing);
    assert_eq!(report.refreshes, 30);
    assert_eq!(report.eyes_sent, 30);
}

#[test]
fn dark_gap_closes_both_shutters_before_the_next_eye() {
    let recording = Recording::new();
    let mut config = Config::new("/dev/recorded", Protocol::Lines(LinesProtocol::default()));
    config.timing.dark_gap = Duration::from_micros(1500);
    let eyes = eyes_with_repeats(30, &[]);
    let (first, _) = run_presented(config, &recording, &eyes);
    let meka = LinesProtocol::default();
    let states = settled_states(&recording.events(), &[meka.left, meka.right, meka.idle]);
    // Idle, left (the period is not known yet at refresh 0), then each eye followed by idle.
    assert_eq!(states[1].1, meka.left);
    let mut timing = Vec::new();
    for (refresh, pair) in states[2..].chunks(2).enumerate().map(|(i, p)| (i + 1, p)) {
        assert_eq!(pair[0].1, meka.levels(eyes[refresh]), "refresh {refresh}");
        assert_eq!(pair[1].1, meka.idle, "refresh {refresh}");
        let vblank = first + PERIOD * refresh as u32;
        timing.push((pair[0].0, vblank));
        timing.push((pair[1].0, vblank + PERIOD - Duration::from_micros(1500)));
    }
    assert_eq!(timing.len(), 2 * (eyes.len() - 1));
    assert_on_time(&timing);
}

#[test]
fn vesa_puts_the_eye_on_one_line_with_the_chosen_polarity() {
    let recording = Recording::new();
    let vesa = VesaProtocol {
        line: Line::Dtr,
        left_high: false,
    };
    let config = Config::new("/dev/recorded", Protocol::Vesa(vesa));
    let eyes = eyes_with_repeats(6, &[3]);
    run_presented(config, &recording, &eyes);
    let idle = ModemLines::default();
    let left = ModemLines {
        dtr: false,
        rts: true,
    };
    let right = ModemLines {
        dtr: true,
        rts: true,
    };
    assert_eq!((vesa.levels(Left), vesa.levels(Right)), (left, right));
    let states: Vec<ModemLines> = settled_states(&recording.events(), &[left, right, idle])
        .into_iter()
        .map(|(_, levels)| levels)
        .collect();
    // Eyes L R L L R L: the repeat at refresh 3 changes nothing.
    assert_eq!(states, [idle, left, right, left, right, left, idle]);
}

#[test]
fn bytes_name_the_eye_once_per_refresh_and_repeat_on_a_miss() {
    let recording = Recording::new();
    let mut config = Config::new("/dev/recorded", Protocol::Bytes(BytesProtocol::default()));
    config.timing.phase_offset = Duration::from_micros(300);
    let eyes = eyes_with_repeats(40, &[5, 10, 11, 23]);
    let (first, report) = run_presented(config, &recording, &eyes);
    let writes = writes(&recording.events());
    let sent: Vec<u8> = writes.iter().flat_map(|(_, bytes)| bytes.clone()).collect();
    let expected: Vec<u8> = eyes
        .iter()
        .map(|&eye| if eye == Left { b'L' } else { b'R' })
        .collect();
    assert_eq!(
        String::from_utf8_lossy(&sent),
        String::from_utf8_lossy(&expected)
    );
    assert_eq!(
        writes.len(),
        eyes.len(),
        "one write of one byte per refresh"
    );
    assert_eq!(report.eyes_sent, 40);
    let timing: Vec<(Instant, Instant)> = writes
        .iter()
        .enumerate()
        .map(|(refresh, (at, _))| {
            (
                *at,
                first + PERIOD * refresh as u32 + Duration::from_micros(300),
            )
        })
        .collect();
    assert_on_time(&timing);
}

#[test]
fn swap_eyes_sends_the_other_eye() {
    let recording = Recording::new();
    let mut config = Config::new(
        "/dev/recorded",
        Protocol::Bytes(BytesProtocol { left: 1, right: 2 }),
    );
    config.timing.swap_eyes = true;
    run_presented(config, &recording, &[Left, Right, Right, Left]);
    let sent: Vec<u8> = writes(&recording.events())
        .into_iter()
        .flat_map(|(_, b)| b)
        .collect();
    assert_eq!(sent, [2, 1, 1, 2]);
}

/// The eye of refresh `refresh` from the simulated presenter that misses every `n`-th.
fn simulated_eye(refresh: u64, miss_every: Option<u64>) -> Eye {
    let presents = refresh - miss_every.map_or(0, |n| refresh / n);
    if presents.is_multiple_of(2) {
        Left
    } else {
        Right
    }
}

/// (refresh, eye flag, whole write) of every framed write.
fn eye_frames(events: &[Recorded]) -> Vec<(Instant, u32, Eye, Vec<u8>)> {
    let eye_frame = frame::EYE_LENGTH as usize + 4;
    writes(events)
        .into_iter()
        .map(|(at, bytes)| {
            let eye = &bytes[bytes.len() - eye_frame..];
            assert_eq!(
                &eye[..3],
                &[frame::START, frame::TYPE_EYE, frame::EYE_LENGTH]
            );
            assert_eq!(eye[10], frame::crc8(&eye[1..10]));
            let refresh = u32::from_le_bytes([eye[4], eye[5], eye[6], eye[7]]);
            (
                at,
                refresh,
                if eye[3] & 1 == 0 { Left } else { Right },
                bytes,
            )
        })
        .collect()
}

#[test]
fn simulated_framed_sends_config_and_the_eye_of_every_refresh() {
    let recording = Recording::new();
    let mut config = Config::new("/dev/recorded", Protocol::Framed);
    config.vsync = VsyncSource::Simulated { hz: 200.0 };
    config.miss_every = Some(5);
    config.timing.phase_offset = Duration::from_micros(500);
    let driver = start(config, &recording);
    std::thread::sleep(Duration::from_millis(500));
    let report = driver.stop().unwrap();

    let frames = eye_frames(&recording.events());
    assert!(frames.len() > 70, "{} frames", frames.len());
    assert_eq!(frames.len() as u64, report.eyes_sent);
    let config_frame = frame::CONFIG_LENGTH as usize + 4;
    let mut since_config = 0;
    for (index, (_, refresh, eye, bytes)) in frames.iter().enumerate() {
        assert_eq!(
            *eye,
            simulated_eye(u64::from(*refresh), Some(5)),
            "refresh {refresh}"
        );
        if index > 0 {
            assert!(*refresh > frames[index - 1].1, "refresh numbers go up");
        }
        let with_config = bytes.len() > frame::EYE_LENGTH as usize + 4;
        if with_config {
            assert_eq!(
                &bytes[..3],
                &[frame::START, frame::TYPE_CONFIG, frame::CONFIG_LENGTH]
            );
            assert_eq!(
                bytes[config_frame - 1],
                frame::crc8(&bytes[1..config_frame - 1])
            );
            assert_eq!(u32::from_le_bytes(bytes[7..11].try_into().unwrap()), 500);
            // 0 while unknown: at the start, and after a stall made the estimate reset.
            let period_ns = u32::from_le_bytes(bytes[3..7].try_into().unwrap());
            assert!(
                period_ns == 0 || period_ns.abs_diff(5_000_000) < 1000,
                "period {period_ns} ns"
            );
            since_config = 0;
        } else {
            since_config += 1;
        }
        assert!(
            index > 0 || with_config,
            "the first write starts with the config"
        );
        assert!(
            since_config < frame::CONFIG_EVERY,
            "config repeated every 64 refreshes"
        );
    }
}

#[test]
fn an_unplugged_port_is_retried_and_resumes_with_the_right_eye() {
    let recording = Recording::new();
    let mut config = Config::new("/dev/recorded", Protocol::Framed);
    config.vsync = VsyncSource::Simulated { hz: 200.0 };
    let driver = start(config, &recording);
    std::thread::sleep(Duration::from_millis(100));
    recording.unplug();
    std::thread::sleep(Duration::from_millis(300));
    let plugged_at = Instant::now();
    recording.plug();
    std::thread::sleep(Duration::from_millis(800));
    let report = driver.stop().unwrap();

    assert_eq!(report.disconnects, 1);
    assert_eq!(report.reconnects, 1);
    assert!(report.skipped_while_disconnected > 20);
    let events = recording.events();
    let reopened = events
        .iter()
        .rposition(|recorded| recorded.event == LinkEvent::Opened)
        .unwrap();
    assert!(reopened > 0, "the port was never reopened");
    let before = eye_frames(&events[..reopened]);
    let after = eye_frames(&events[reopened..]);
    let (resumed_at, refresh, eye, bytes) = &after[0];
    assert!(*resumed_at - plugged_at < Duration::from_millis(600));
    assert_eq!(*eye, simulated_eye(u64::from(*refresh), None));
    assert_eq!(
        bytes[1],
        frame::TYPE_CONFIG,
        "a reopened port hears the timing first"
    );
    // The clock ran on while the port was gone: about 0.3 s of refreshes passed.
    let last_before = before.last().unwrap().1;
    assert!(refresh - last_before >= 50, "{last_before} then {refresh}");
    for (_, refresh, eye, _) in &after {
        assert_eq!(*eye, simulated_eye(u64::from(*refresh), None));
    }
}

#[test]
fn reporting_never_blocks_the_render_loop() {
    let recording = Recording::new();
    let config = Config::new("/dev/recorded", Protocol::Bytes(BytesProtocol::default()));
    let driver = start(config, &recording);
    let reporter = driver.reporter();
    let started = Instant::now();
    for refresh in 0..20_000u64 {
        reporter.report(VsyncReport {
            at: Instant::now() + Duration::from_secs(1),
            eye: if refresh % 2 == 0 { Left } else { Right },
            refresh,
        });
    }
    let took = started.elapsed();
    let report = driver.stop().unwrap();
    // A blocking send would wait for the thread instead of dropping; the time bound is loose
    // because these machines stall now and then.
    assert!(report.dropped_reports > 0);
    assert!(took < Duration::from_secs(2), "20000 reports took {took:?}");
}

#[test]
fn a_late_report_is_acted_on_at_once_and_counted() {
    let recording = Recording::new();
    let config = Config::new("/dev/recorded", Protocol::Bytes(BytesProtocol::default()));
    let driver = start(config, &recording);
    let sent = Instant::now();
    let report = VsyncReport {
        at: sent - Duration::from_millis(100),
        eye: Right,
        refresh: 7,
    };
    driver.reporter().report(report);
    // The same refresh again changes nothing.
    driver.reporter().report(report);
    std::thread::sleep(Duration::from_millis(100));
    let summary = driver.stop().unwrap();
    let writes = writes(&recording.events());
    assert_eq!(writes.len(), 1);
    assert_eq!(writes[0].1, b"R");
    assert_eq!(summary.late_reports, 1);
    assert_eq!(summary.timing.count(), 0);
}

#[test]
fn a_pty_cannot_drive_modem_lines_and_says_so() {
    let (_master, slave) = serialport::TTYPort::pair().unwrap();
    let path = serialport::SerialPort::name(&slave).unwrap();
    let config = Config::new(&path, Protocol::Lines(LinesProtocol::default()));
    let error = Driver::start(config).err().unwrap();
    assert!(
        matches!(error, EmitterError::NoModemLines { .. }),
        "{error}"
    );
    let message = error.to_string();
    assert!(
        message.contains(&path) && message.contains("DTR/RTS"),
        "{message}"
    );
}

#[test]
fn a_port_nobody_reads_times_out_writes_without_holding_up_the_refreshes() {
    let (_master, slave) = serialport::TTYPort::pair().unwrap();
    let path = serialport::SerialPort::name(&slave).unwrap();
    let mut config = Config::new(&path, Protocol::Framed);
    config.vsync = VsyncSource::Simulated { hz: 1000.0 };
    assert_eq!(config.write_budget(), Duration::from_micros(500));
    let driver = Driver::start(config).unwrap();
    // 11 bytes a refresh fill the pty's 16 KiB within about 1.5 s; nobody reads them.
    std::thread::sleep(Duration::from_millis(2500));
    let report = driver.stop().unwrap();
    assert!(report.write_timeouts > 50, "{report}");
    assert_eq!(report.disconnects, 0, "a full buffer is not a lost port");
    // Were writes holding the thread up, most actions would be late by a refresh or more.
    assert!(
        report.timing.percentile(0.5) < Duration::from_micros(500),
        "{report}"
    );
}

#[test]
fn a_presenter_that_counts_again_from_zero_is_followed() {
    let recording = Recording::new();
    let config = Config::new("/dev/recorded", Protocol::Bytes(BytesProtocol::default()));
    let driver = start(config, &recording);
    let first = Instant::now() + Duration::from_millis(20);
    // Six refreshes, then the counter restarts (a new swapchain) with the right eye first.
    for index in 0..12u32 {
        let refresh = u64::from(index % 6);
        let eye = if (index % 6) % 2 == 0 { Left } else { Right };
        driver.reporter().report(VsyncReport {
            at: first + PERIOD * index,
            eye: if index >= 6 { eye.other() } else { eye },
            refresh,
        });
    }
    std::thread::sleep(Duration::from_millis(20) + PERIOD * 12);
    wait_until_quiet(&recording);
    let report = driver.stop().unwrap();
    let sent: Vec<u8> = writes(&recording.events())
        .into_iter()
        .flat_map(|(_, b)| b)
        .collect();
    assert_eq!(String::from_utf8_lossy(&sent), "LRLRLRRLRLRL");
    assert_eq!(report.model_resets, 1);
}

/// The presenter's eye of refresh `refresh`: images alternate from the left.
fn alternating_eye(refresh: u64) -> Eye {
    if refresh.is_multiple_of(2) {
        Left
    } else {
        Right
    }
}

/// Ten alternating refreshes, a hold from refresh 10 lasting `hold` (the screen showing both
/// eyes, its refreshes not reported), then ten more from where the presenter's count has got to.
/// Returns the recorded events and the vblanks of the hold and of the first refresh after it.
fn run_with_hold(config: Config, hold: Duration) -> (Vec<Recorded>, Instant, Instant, u64) {
    let recording = Recording::new();
    let driver = start(config, &recording);
    let reporter = driver.reporter();
    let first = Instant::now() + Duration::from_millis(20);
    let vblank = |refresh: u64| first + PERIOD * refresh as u32;
    let report = |refresh: u64| {
        reporter.report(VsyncReport {
            at: vblank(refresh),
            eye: alternating_eye(refresh),
            refresh,
        })
    };
    (0..10).for_each(report);
    reporter.hold(vblank(10));
    let resumed = 10 + (hold.as_micros() / PERIOD.as_micros()) as u64;
    // A presenter reports a refresh about when it is presented, not the whole hold ahead.
    std::thread::sleep(vblank(resumed).saturating_duration_since(Instant::now()) / 2);
    (resumed..resumed + 10).for_each(report);
    std::thread::sleep(vblank(resumed + 12).saturating_duration_since(Instant::now()));
    wait_until_quiet(&recording);
    driver.stop().unwrap();
    (recording.events(), vblank(10), vblank(resumed), resumed)
}

#[test]
fn lines_hold_both_shutters_open_and_resume_with_the_eye_on_screen() {
    let lines = LinesProtocol {
        open: ModemLines {
            dtr: false,
            rts: true,
        },
        ..LinesProtocol::default()
    };
    let config = Config::new("/dev/recorded", Protocol::Lines(lines));
    let (events, hold_at, resumed_at, resumed) = run_with_hold(config, Duration::from_millis(100));
    // Idle is left out: right to open passes through it (never through the left eye).
    // The first idle → left passes through RTS alone, these open levels: not a hold.
    let states: Vec<(Instant, ModemLines)> =
        settled_states(&events, &[lines.left, lines.right, lines.open])
            .into_iter()
            .skip_while(|&(_, levels)| levels == lines.open)
            .collect();
    let levels: Vec<ModemLines> = states.iter().map(|&(_, levels)| levels).collect();
    let mut expected: Vec<ModemLines> = (0..10).map(|r| lines.levels(alternating_eye(r))).collect();
    expected.push(lines.open);
    expected.extend((resumed..resumed + 10).map(|r| lines.levels(alternating_eye(r))));
    assert_eq!(levels, expected);
    let opened = states[10].0;
    let back = states[11].0;
    assert!(opened >= hold_at && back >= resumed_at, "nothing early");
    assert!(
        back - opened >= Duration::from_millis(90),
        "held for the hold"
    );
}

/// The framed stream cut into frames by their length bytes.
fn split_frames(mut bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut frames = Vec::new();
    while bytes.len() >= 4 {
        assert_eq!(
            bytes[0],
            frame::START,
            "a frame starts at every frame's end"
        );
        let length = bytes[2] as usize + 4;
        frames.push(bytes[..length].to_vec());
        bytes = &bytes[length..];
    }
    assert!(bytes.is_empty(), "no partial frame");
    frames
}

#[test]
fn framed_says_hold_repeats_it_and_resumes_with_timing_then_the_eye() {
    let (events, _, _, resumed) = run_with_hold(
        Config::new("/dev/recorded", Protocol::Framed),
        Duration::from_millis(700),
    );
    let bytes: Vec<u8> = writes(&events).into_iter().flat_map(|(_, b)| b).collect();
    let frames = split_frames(&bytes);
    let kinds: Vec<u8> = frames.iter().map(|f| f[1]).collect();
    let holds = kinds.iter().filter(|&&k| k == frame::TYPE_HOLD).count();
    // Said at once and again every 500 ms while it lasts.
    assert!((2..=3).contains(&holds), "{holds} holds in 700 ms");
    let mut expected = vec![frame::TYPE_CONFIG];
    expected.extend([frame::TYPE_EYE; 10]);
    expected.extend(vec![frame::TYPE_HOLD; holds]);
    expected.push(frame::TYPE_CONFIG);
    expected.extend([frame::TYPE_EYE; 10]);
    assert_eq!(kinds, expected);
    assert!(frames
        .iter()
        .filter(|f| f[1] == frame::TYPE_HOLD)
        .all(|f| *f == frame::encode_hold()));
    let first_back = &frames[12 + holds];
    assert_eq!(
        first_back[3] & 1,
        u8::from(alternating_eye(resumed) == Right),
        "the eye on screen"
    );
    assert_eq!(
        &first_back[4..8],
        &(resumed as u32).to_le_bytes(),
        "the first refresh after the hold"
    );
}

#[test]
fn bytes_and_vesa_go_quiet_during_a_hold() {
    let (events, hold_at, resumed_at, resumed) = run_with_hold(
        Config::new("/dev/recorded", Protocol::Bytes(BytesProtocol::default())),
        Duration::from_millis(100),
    );
    let writes = writes(&events);
    assert!(writes
        .iter()
        .all(|(at, _)| *at < hold_at + PERIOD || *at >= resumed_at));
    let sent: Vec<u8> = writes.into_iter().flat_map(|(_, b)| b).collect();
    let expected: Vec<u8> = (0..10)
        .chain(resumed..resumed + 10)
        .map(|r| {
            if alternating_eye(r) == Left {
                b'L'
            } else {
                b'R'
            }
        })
        .collect();
    assert_eq!(sent, expected);

    let vesa = VesaProtocol::default();
    let (events, _, _, resumed) = run_with_hold(
        Config::new("/dev/recorded", Protocol::Vesa(vesa)),
        Duration::from_millis(100),
    );
    let off = ModemLines::default();
    let states: Vec<ModemLines> =
        settled_states(&events, &[vesa.levels(Left), vesa.levels(Right), off])
            .into_iter()
            .map(|(_, levels)| levels)
            .collect();
    assert_eq!(states[11], off, "unpowered during the hold: {states:?}");
    assert_eq!(states[12], vesa.levels(alternating_eye(resumed)));
}

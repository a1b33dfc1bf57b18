//! Eye bookkeeping for frame-sequential stereo: which eye's image is on screen at each refresh.
//!
//! Images alternate left, right, left, … one per present, and that order is never disturbed.
//! What can go wrong is the display: when a present misses its vertical blank, the previous
//! image stays up for a second refresh. A listener that blindly toggles its shutter every
//! refresh is then out of step for good. This book turns presentation feedback into one
//! report per refresh saying which eye is really on screen, and declares a repeated refresh as
//! soon as its vertical blank has passed without the expected image, so a listener that follows
//! the reports is wrong for at most that one refresh.
//!
//! Without feedback (lavapipe, most X11 drivers), every present is assumed to take exactly one
//! refresh; the reports say so (`observed: false`).

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// How many refreshes `eye_sequence` keeps (the stats show the start of the run).
pub const SEQUENCE_LENGTH: usize = 64;

pub use crate::stereo::Eye;

/// The other eye.
pub fn other(eye: Eye) -> Eye {
    match eye {
        Eye::Left => Eye::Right,
        Eye::Right => Eye::Left,
    }
}

/// `L` or `R`, as in the stats' eye sequence.
pub fn letter(eye: Eye) -> char {
    match eye {
        Eye::Left => 'L',
        Eye::Right => 'R',
    }
}

/// Where the knowledge of what is on screen comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimingSource {
    /// `VK_KHR_present_id` + `VK_KHR_present_wait`: a wait returns once a present is on screen.
    PresentWait,
    /// `VK_GOOGLE_display_timing`: past presents' actual times.
    DisplayTiming,
    /// No feedback: presents are counted and the eye on screen is assumed.
    None,
}

impl TimingSource {
    /// The name used in logs and stats.
    pub fn name(self) -> &'static str {
        match self {
            TimingSource::PresentWait => "present_wait",
            TimingSource::DisplayTiming => "display_timing",
            TimingSource::None => "none",
        }
    }

    /// Whether reports come from the display rather than from counting.
    pub fn is_observed(self) -> bool {
        self != TimingSource::None
    }
}

/// What was on screen during one refresh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RefreshReport {
    /// Refresh number since the book started (or was reset), from 0.
    pub refresh: u64,
    /// When the refresh began (observed or estimated).
    pub at: Instant,
    /// The eye whose image was on screen.
    pub eye: Eye,
    /// That image's present id (from [`EyeBook::presented`]): tells what the image showed.
    pub image: u64,
    /// The image of the previous refresh stayed up: its present missed this vertical blank.
    pub repeated: bool,
    /// False when the eye is assumed from counting presents.
    pub observed: bool,
}

/// Totals for the stats file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EyeStats {
    pub presents: u64,
    pub refreshes: u64,
    pub repeated_refreshes: u64,
    /// Feedback that arrived after its refresh had already been declared a repeat.
    pub late_feedback: u64,
    /// The eyes of the first refreshes, `L` and `R`.
    pub eye_sequence: String,
    pub timing_source: TimingSource,
}

#[derive(Clone, Copy, Debug)]
struct OnScreen {
    image: u64,
    eye: Eye,
    refresh: u64,
    at: Instant,
}

/// Present ids start at 1: `VK_KHR_present_id` reserves 0 for "no id".
const FIRST_PRESENT_ID: u64 = 1;

/// The bookkeeping itself; see the module comment.
#[derive(Debug)]
pub struct EyeBook {
    source: TimingSource,
    /// Nominal refresh period; without it repeats cannot be told from timestamps.
    period: Option<Duration>,
    next_present_id: u64,
    /// Presented, not yet seen on screen: (present id, eye).
    pending: VecDeque<(u64, Eye)>,
    on_screen: Option<OnScreen>,
    /// The next refresh number a report will carry.
    next_refresh: u64,
    repeated_refreshes: u64,
    late_feedback: u64,
    eye_sequence: String,
}

impl EyeBook {
    pub fn new(source: TimingSource, period: Option<Duration>) -> Self {
        EyeBook {
            source,
            period,
            next_present_id: FIRST_PRESENT_ID,
            pending: VecDeque::new(),
            on_screen: None,
            next_refresh: 0,
            repeated_refreshes: 0,
            late_feedback: 0,
            eye_sequence: String::with_capacity(SEQUENCE_LENGTH),
        }
    }

    pub fn timing_source(&self) -> TimingSource {
        self.source
    }

    /// The eye the next image must show: images alternate, starting with the left.
    pub fn next_eye(&self) -> Eye {
        if (self.next_present_id - FIRST_PRESENT_ID).is_multiple_of(2) {
            Eye::Left
        } else {
            Eye::Right
        }
    }

    /// The id the next present will carry (for `VK_KHR_present_id`).
    pub fn next_present_id(&self) -> u64 {
        self.next_present_id
    }

    /// Records a present that the driver accepted, with eye [`Self::next_eye`]. Without feedback
    /// it counts as on screen for exactly one refresh from `at`, and that report is written out.
    pub fn presented(&mut self, at: Instant, out: &mut Vec<RefreshReport>) -> u64 {
        let id = self.next_present_id;
        let eye = self.next_eye();
        self.next_present_id += 1;
        if self.source.is_observed() {
            self.pending.push_back((id, eye));
        } else {
            self.emit(id, eye, at, false, false, out);
        }
        id
    }

    /// Feedback: present `present_id` was on screen from `at`. Refreshes in between that showed
    /// the previous image again are reported as repeats. Presents reach the screen in order
    /// (FIFO), so earlier presents whose own feedback was missed are reported first, one refresh
    /// each, at estimated times.
    pub fn displayed(&mut self, present_id: u64, at: Instant, out: &mut Vec<RefreshReport>) {
        if !self.pending.iter().any(|&(id, _)| id == present_id) {
            return;
        }
        let before = self.on_screen;
        let timed_refresh = match (before, self.period) {
            (Some(previous), Some(period)) => {
                previous.refresh + refreshes_between(previous.at, at, period).max(1)
            }
            (Some(previous), None) => previous.refresh + 1,
            (None, _) => self.next_refresh,
        };
        let mut inferred = false;
        while let Some((id, eye)) = self.pending.pop_front() {
            if id != present_id {
                inferred = true;
                let refresh = self.next_refresh;
                let estimated = before.map_or(at, |p| self.estimated_start(p, refresh));
                self.emit(id, eye, estimated, false, true, out);
                self.on_screen = Some(OnScreen {
                    image: id,
                    eye,
                    refresh,
                    at: estimated,
                });
                continue;
            }
            if let Some(previous) = self.on_screen {
                while self.next_refresh < timed_refresh {
                    let repeat_at = self.estimated_start(previous, self.next_refresh);
                    self.repeated_refreshes += 1;
                    self.emit(previous.image, previous.eye, repeat_at, true, true, out);
                }
            }
            if timed_refresh < self.next_refresh && !inferred {
                // Already declared a repeat by `tick`: the feedback came too late to be used.
                self.late_feedback += 1;
            }
            let refresh = self.next_refresh;
            self.emit(id, eye, at, false, true, out);
            self.on_screen = Some(OnScreen {
                image: id,
                eye,
                refresh,
                at,
            });
            return;
        }
    }

    /// Declares a repeated refresh once a vertical blank plus three quarters of a period has
    /// passed with no feedback for a newer image: the listener hears of it before the next blank.
    pub fn tick(&mut self, now: Instant, out: &mut Vec<RefreshReport>) {
        let (Some(previous), Some(period)) = (self.on_screen, self.period) else {
            return;
        };
        let slack = period * 3 / 4;
        loop {
            let start = self.estimated_start(previous, self.next_refresh);
            if now < start + slack {
                return;
            }
            self.repeated_refreshes += 1;
            self.emit(previous.image, previous.eye, start, true, true, out);
        }
    }

    /// Forgets what is on screen (the swapchain was recreated); the image order carries on.
    pub fn reset_screen(&mut self) {
        self.pending.clear();
        self.on_screen = None;
    }

    pub fn stats(&self) -> EyeStats {
        EyeStats {
            presents: self.next_present_id - FIRST_PRESENT_ID,
            refreshes: self.next_refresh,
            repeated_refreshes: self.repeated_refreshes,
            late_feedback: self.late_feedback,
            eye_sequence: self.eye_sequence.clone(),
            timing_source: self.source,
        }
    }

    fn estimated_start(&self, previous: OnScreen, refresh: u64) -> Instant {
        let period = self.period.unwrap_or_default();
        let steps = u32::try_from(refresh.saturating_sub(previous.refresh)).unwrap_or(u32::MAX);
        previous.at + period.saturating_mul(steps)
    }

    fn emit(
        &mut self,
        image: u64,
        eye: Eye,
        at: Instant,
        repeated: bool,
        observed: bool,
        out: &mut Vec<RefreshReport>,
    ) {
        if self.eye_sequence.len() < SEQUENCE_LENGTH {
            self.eye_sequence.push(letter(eye));
        }
        out.push(RefreshReport {
            refresh: self.next_refresh,
            at,
            eye,
            image,
            repeated,
            observed,
        });
        self.next_refresh += 1;
    }
}

/// Whole refresh periods from `from` to `to`, rounded to the nearest.
fn refreshes_between(from: Instant, to: Instant, period: Duration) -> u64 {
    let elapsed = to.saturating_duration_since(from).as_secs_f64();
    let periods = elapsed / period.as_secs_f64().max(f64::MIN_POSITIVE);
    periods.round() as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERIOD_US: u64 = 8_333;

    fn us(origin: Instant, micros: u64) -> Instant {
        origin + Duration::from_micros(micros)
    }

    #[test]
    fn without_feedback_every_present_is_one_assumed_refresh() {
        let origin = Instant::now();
        let mut book = EyeBook::new(TimingSource::None, None);
        let mut out = Vec::new();
        for i in 0..100 {
            book.presented(us(origin, i * PERIOD_US), &mut out);
        }
        assert_eq!(out.len(), 100);
        assert!(out.iter().all(|r| !r.observed && !r.repeated));
        let stats = book.stats();
        assert_eq!(stats.eye_sequence, "LR".repeat(32));
        assert_eq!(stats.repeated_refreshes, 0);
        assert_eq!(stats.refreshes, 100);
    }

    #[test]
    fn a_late_image_is_reported_as_a_repeat_of_the_previous_eye() {
        let origin = Instant::now();
        let mut book = EyeBook::new(
            TimingSource::PresentWait,
            Some(Duration::from_micros(PERIOD_US)),
        );
        let mut out = Vec::new();
        let first = book.presented(origin, &mut out);
        let second = book.presented(origin, &mut out);
        book.displayed(first, us(origin, 0), &mut out);
        // The second image shows two refreshes later: refresh 1 repeats the left image.
        book.displayed(second, us(origin, 2 * PERIOD_US + 100), &mut out);
        let eyes: Vec<(u64, Eye, bool)> =
            out.iter().map(|r| (r.refresh, r.eye, r.repeated)).collect();
        assert_eq!(
            eyes,
            vec![
                (0, Eye::Left, false),
                (1, Eye::Left, true),
                (2, Eye::Right, false)
            ]
        );
        assert_eq!(book.stats().repeated_refreshes, 1);
        assert_eq!(book.stats().eye_sequence, "LLR");
    }

    #[test]
    fn presents_whose_feedback_was_missed_are_reported_in_order() {
        let origin = Instant::now();
        let mut book = EyeBook::new(
            TimingSource::PresentWait,
            Some(Duration::from_micros(PERIOD_US)),
        );
        let mut out = Vec::new();
        let ids: Vec<u64> = (0..4).map(|_| book.presented(origin, &mut out)).collect();
        book.displayed(ids[0], origin, &mut out);
        // The wait for the second timed out; the third's returned: both are on screen by now.
        book.displayed(ids[2], us(origin, 2 * PERIOD_US), &mut out);
        let seen: Vec<(u64, Eye, bool)> =
            out.iter().map(|r| (r.refresh, r.eye, r.repeated)).collect();
        assert_eq!(
            seen,
            vec![
                (0, Eye::Left, false),
                (1, Eye::Right, false),
                (2, Eye::Left, false)
            ]
        );
        assert_eq!(book.stats().repeated_refreshes, 0);
        // An id never presented, or already reported, changes nothing.
        book.displayed(ids[1], us(origin, 3 * PERIOD_US), &mut out);
        book.displayed(99, us(origin, 3 * PERIOD_US), &mut out);
        assert_eq!(out.len(), 3);
    }

    #[test]
    fn tick_declares_a_repeat_before_the_next_blank() {
        let origin = Instant::now();
        let mut book = EyeBook::new(
            TimingSource::PresentWait,
            Some(Duration::from_micros(PERIOD_US)),
        );
        let mut out = Vec::new();
        let first = book.presented(origin, &mut out);
        book.displayed(first, origin, &mut out);
        book.tick(us(origin, PERIOD_US / 2), &mut out);
        assert_eq!(out.len(), 1, "half a period in, nothing is late yet");
        book.tick(us(origin, PERIOD_US * 19 / 10), &mut out);
        assert_eq!(out.len(), 2);
        assert!(out[1].repeated && out[1].eye == Eye::Left && out[1].refresh == 1);
    }

    /// A display simulation: FIFO queue of images, one vertical blank per period, some
    /// presents arriving late. Feedback comes `latency` after each blank; the listener models
    /// an emitter that follows the reports: for a refresh it opens the shutter opposite to the
    /// last reported eye, advanced by the refreshes since that report.
    struct Simulation {
        late_presents: Vec<u64>,
        refreshes: u64,
        latency_us: u64,
    }

    struct Outcome {
        /// Refreshes where the shutter open was not the eye on screen.
        swapped: Vec<u64>,
        /// Refreshes that repeated the previous image.
        repeats: Vec<u64>,
        /// The same display, with a shutter that toggles every blank regardless.
        swapped_when_blindly_toggling: usize,
        book: EyeBook,
    }

    impl Simulation {
        fn run(&self) -> Outcome {
            let origin = Instant::now();
            let period = Duration::from_micros(PERIOD_US);
            let mut book = EyeBook::new(TimingSource::PresentWait, Some(period));
            let mut reports = Vec::new();
            let mut last_report: Option<RefreshReport> = None;
            let mut queue: VecDeque<(u64, Eye)> = VecDeque::new();
            let mut on_screen: Option<Eye> = None;
            let mut outcome = Outcome {
                swapped: Vec::new(),
                repeats: Vec::new(),
                swapped_when_blindly_toggling: 0,
                book: EyeBook::new(TimingSource::None, None),
            };
            for blank in 0..self.refreshes {
                let blank_at = blank * PERIOD_US;
                // The application presents one image per refresh, just before the blank,
                // except that a late present arrives just after it.
                let present_index = book.stats().presents;
                let eye = book.next_eye();
                let late = self.late_presents.contains(&present_index);
                if !late {
                    let id = book.presented(us(origin, blank_at.saturating_sub(500)), &mut reports);
                    queue.push_back((id, eye));
                }
                // Vertical blank: FIFO takes the next image, or the old one stays up.
                let shown = queue.pop_front();
                let screen_eye = match shown {
                    Some((_, eye)) => eye,
                    None => {
                        outcome.repeats.push(blank);
                        on_screen.unwrap_or(Eye::Left)
                    }
                };
                // The shutter was decided before the blank, from the reports so far.
                let shutter = match last_report {
                    Some(report) if (blank - report.refresh) % 2 == 1 => other(report.eye),
                    Some(report) => report.eye,
                    None => Eye::Left,
                };
                if shutter != screen_eye {
                    outcome.swapped.push(blank);
                }
                let blind = if blank % 2 == 0 {
                    Eye::Left
                } else {
                    Eye::Right
                };
                if blind != screen_eye {
                    outcome.swapped_when_blindly_toggling += 1;
                }
                on_screen = Some(screen_eye);
                if late {
                    let id = book.presented(us(origin, blank_at + 300), &mut reports);
                    queue.push_back((id, eye));
                }
                // Feedback and the repeat check run between blanks.
                if let Some((id, _)) = shown {
                    book.displayed(id, us(origin, blank_at + self.latency_us), &mut reports);
                }
                book.tick(us(origin, blank_at + PERIOD_US * 9 / 10), &mut reports);
                if let Some(&report) = reports.last() {
                    last_report = Some(report);
                }
            }
            outcome.book = book;
            outcome
        }
    }

    #[test]
    fn a_repeated_refresh_leaves_the_eyes_swapped_for_that_refresh_only() {
        let simulation = Simulation {
            late_presents: vec![7, 30, 31, 100, 203],
            refreshes: 400,
            latency_us: 300,
        };
        let outcome = simulation.run();
        assert!(!outcome.repeats.is_empty());
        assert_eq!(outcome.swapped, outcome.repeats);
        assert_eq!(
            outcome.book.stats().repeated_refreshes,
            outcome.repeats.len() as u64
        );
        // A blind toggle stays swapped after the first repeat: the test can tell them apart.
        assert!(outcome.swapped_when_blindly_toggling > 100);
    }

    #[test]
    fn the_eye_sequence_records_what_was_on_screen() {
        let simulation = Simulation {
            late_presents: vec![3],
            refreshes: 80,
            latency_us: 300,
        };
        let outcome = simulation.run();
        let stats = outcome.book.stats();
        // Refresh 3 repeated the left image of refresh 2; then alternation resumes.
        assert_eq!(&stats.eye_sequence[..8], "LRLLRLRL");
        assert_eq!(stats.eye_sequence.len(), SEQUENCE_LENGTH);
    }

    #[test]
    fn late_feedback_is_counted_not_double_reported() {
        let origin = Instant::now();
        let mut book = EyeBook::new(
            TimingSource::PresentWait,
            Some(Duration::from_micros(PERIOD_US)),
        );
        let mut out = Vec::new();
        let first = book.presented(origin, &mut out);
        let second = book.presented(origin, &mut out);
        book.displayed(first, origin, &mut out);
        // The repeat check runs before the (on time but slow) feedback arrives.
        book.tick(us(origin, PERIOD_US * 18 / 10), &mut out);
        book.displayed(second, us(origin, PERIOD_US), &mut out);
        let refreshes: Vec<u64> = out.iter().map(|r| r.refresh).collect();
        assert_eq!(refreshes, vec![0, 1, 2]);
        assert_eq!(book.stats().late_feedback, 1);
    }
}

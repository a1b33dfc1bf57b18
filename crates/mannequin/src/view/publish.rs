//! Hands each refresh's (time, eye on screen) to whoever listens — the emitter driver, tests —
//! without ever blocking the render loop: listeners get bounded queues and `try_send`.
//!
//! The emitter hears only refreshes of frame-sequential images: from the first refresh of an
//! image that shows both eyes at once (anaglyph, side by side, mono) it is told to hold the
//! shutters open, and the first frame-sequential refresh after that resumes it with its own eye.

use std::collections::VecDeque;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};

use render::present::{Eye, RefreshReport};

/// Reports a listener may fall behind by before new ones are dropped (about a second at 240 Hz).
const QUEUE: usize = 256;

/// One refresh as listeners hear it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Refresh {
    pub report: RefreshReport,
    /// The image on screen was one eye's (frame-sequential), not both eyes' at once.
    pub frame_sequential: bool,
}

/// The render loop's end of the listeners.
#[derive(Default)]
pub struct Publisher {
    queues: Vec<SyncSender<Refresh>>,
    emitter: Option<emitter::Reporter>,
    /// Where the images' kind changed: (first present id, frame-sequential), oldest first.
    changes: VecDeque<(u64, bool)>,
    /// The emitter is holding its shutters open (it alternates until told otherwise).
    holding: bool,
    /// Reports dropped because a listener's queue was full.
    pub dropped: u64,
}

impl Publisher {
    /// A new listener: reports arrive on the returned receiver.
    pub fn subscribe(&mut self) -> Receiver<Refresh> {
        let (sender, receiver) = sync_channel(QUEUE);
        self.queues.push(sender);
        receiver
    }

    /// The emitter driver's reporter (never blocks, by its own contract).
    pub fn attach_emitter(&mut self, reporter: emitter::Reporter) {
        self.emitter = Some(reporter);
    }

    /// Image `image` (a present id) was presented, one eye's or both eyes' at once. Call before
    /// publishing the reports of the same frame: they may already be about it.
    pub fn presented(&mut self, image: u64, frame_sequential: bool) {
        if self
            .changes
            .back()
            .is_none_or(|&(_, fs)| fs != frame_sequential)
        {
            self.changes.push_back((image, frame_sequential));
        }
    }

    /// Whether image `image` showed one eye, forgetting changes older than the one in effect
    /// (reports come in image order).
    fn frame_sequential(&mut self, image: u64) -> bool {
        while self
            .changes
            .get(1)
            .is_some_and(|&(first, _)| first <= image)
        {
            self.changes.pop_front();
        }
        self.changes.front().is_none_or(|&(_, fs)| fs)
    }

    pub fn publish(&mut self, report: &RefreshReport) {
        let frame_sequential = self.frame_sequential(report.image);
        if let Some(reporter) = &self.emitter {
            if frame_sequential {
                self.holding = false;
                reporter.report(emitter::VsyncReport {
                    at: report.at,
                    eye: match report.eye {
                        Eye::Left => emitter::Eye::Left,
                        Eye::Right => emitter::Eye::Right,
                    },
                    refresh: report.refresh,
                });
            } else if !self.holding {
                self.holding = true;
                reporter.hold(report.at);
            }
        }
        let refresh = Refresh {
            report: *report,
            frame_sequential,
        };
        let mut dropped = 0;
        self.queues.retain(|queue| match queue.try_send(refresh) {
            Ok(()) => true,
            Err(TrySendError::Full(_)) => {
                dropped += 1;
                true
            }
            // The listener went away: forget it.
            Err(TrySendError::Disconnected(_)) => false,
        });
        self.dropped += dropped;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    fn report(refresh: u64) -> RefreshReport {
        RefreshReport {
            refresh,
            at: Instant::now(),
            eye: if refresh.is_multiple_of(2) {
                Eye::Left
            } else {
                Eye::Right
            },
            image: refresh + 1,
            repeated: false,
            observed: false,
        }
    }

    #[test]
    fn a_slow_listener_loses_reports_but_never_blocks_the_loop() {
        let mut publisher = Publisher::default();
        let slow = publisher.subscribe();
        let started = Instant::now();
        for refresh in 0..(QUEUE as u64 + 100) {
            publisher.publish(&report(refresh));
        }
        assert!(started.elapsed().as_secs() < 1);
        assert_eq!(publisher.dropped, 100);
        let received: Vec<u64> = slow.try_iter().map(|r| r.report.refresh).collect();
        assert_eq!(received, (0..QUEUE as u64).collect::<Vec<_>>());
    }

    #[test]
    fn a_listener_that_went_away_is_forgotten() {
        let mut publisher = Publisher::default();
        drop(publisher.subscribe());
        let kept = publisher.subscribe();
        publisher.publish(&report(0));
        assert_eq!(publisher.queues.len(), 1);
        assert_eq!(kept.try_recv().map(|r| r.report.eye), Ok(Eye::Left));
    }

    #[test]
    fn each_report_is_told_by_the_kind_of_its_own_image() {
        let mut publisher = Publisher::default();
        let listener = publisher.subscribe();
        // Images 1–3 frame-sequential, 4–5 anaglyph, 6 on frame-sequential again; the reports
        // lag the presents by two images (presentation feedback), and image 3 stays up twice.
        for image in 1..=6 {
            publisher.presented(image, !(4..=5).contains(&image));
        }
        for (refresh, image) in [1, 2, 3, 3, 4, 5, 6].into_iter().enumerate() {
            publisher.publish(&RefreshReport {
                image,
                ..report(refresh as u64)
            });
        }
        let kinds: Vec<bool> = listener.try_iter().map(|r| r.frame_sequential).collect();
        assert_eq!(kinds, [true, true, true, true, false, false, true]);
        assert_eq!(publisher.changes.len(), 1, "old changes forgotten");
    }
}

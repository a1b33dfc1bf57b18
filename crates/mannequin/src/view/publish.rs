//! Hands each refresh's (time, eye on screen) to whoever listens — the emitter driver, tests —
//! without ever blocking the render loop: listeners get bounded queues and `try_send`.

use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};

use render::present::{Eye, RefreshReport};

/// Reports a listener may fall behind by before new ones are dropped (about a second at 240 Hz).
const QUEUE: usize = 256;

/// The render loop's end of the listeners.
#[derive(Default)]
pub struct Publisher {
    queues: Vec<SyncSender<RefreshReport>>,
    emitter: Option<emitter::Reporter>,
    /// Reports dropped because a listener's queue was full.
    pub dropped: u64,
}

impl Publisher {
    /// A new listener: reports arrive on the returned receiver.
    pub fn subscribe(&mut self) -> Receiver<RefreshReport> {
        let (sender, receiver) = sync_channel(QUEUE);
        self.queues.push(sender);
        receiver
    }

    /// The emitter driver's reporter (never blocks, by its own contract).
    pub fn attach_emitter(&mut self, reporter: emitter::Reporter) {
        self.emitter = Some(reporter);
    }

    pub fn publish(&mut self, report: &RefreshReport) {
        if let Some(reporter) = &self.emitter {
            reporter.report(emitter::VsyncReport {
                at: report.at,
                eye: match report.eye {
                    Eye::Left => emitter::Eye::Left,
                    Eye::Right => emitter::Eye::Right,
                },
                refresh: report.refresh,
            });
        }
        let mut dropped = 0;
        self.queues.retain(|queue| match queue.try_send(*report) {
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
        let received: Vec<u64> = slow.try_iter().map(|r| r.refresh).collect();
        assert_eq!(received, (0..QUEUE as u64).collect::<Vec<_>>());
    }

    #[test]
    fn a_listener_that_went_away_is_forgotten() {
        let mut publisher = Publisher::default();
        drop(publisher.subscribe());
        let kept = publisher.subscribe();
        publisher.publish(&report(0));
        assert_eq!(publisher.queues.len(), 1);
        assert_eq!(kept.try_recv().map(|r| r.eye), Ok(Eye::Left));
    }
}

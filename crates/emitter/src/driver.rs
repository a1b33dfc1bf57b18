//! The driver: a timing thread that puts the eye on screen on the wire at vblank + phase,
//! and the never-blocking handle the render loop reports through.

use std::collections::VecDeque;
use std::fmt;
use std::io;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::config::{Config, VsyncSource};
use crate::protocol::{Output, Show};
use crate::serial::{Connect, SerialLink, SerialPortConnector};
use crate::stats::TimingStats;
use crate::vsync::{Update, VsyncModel};
use crate::wait::{raise_priority, sleep_then_spin, Priority};
use crate::{EmitterError, Eye, VsyncReport};

/// Reports the presenter may be ahead of the timing thread before new ones are dropped.
const REPORT_QUEUE: usize = 64;
/// Pending actions beyond this mean a presenter reporting absurdly far ahead: drop the excess.
const MAX_PENDING: usize = 4 * REPORT_QUEUE;
/// How often a lost port is looked for again.
const RETRY_EVERY: Duration = Duration::from_millis(500);
/// The longest the timing thread waits without checking for stop and reconnects.
const IDLE_WAIT: Duration = Duration::from_millis(20);
/// The simulated clock's first vblank, after the thread has settled.
const SIMULATED_START: Duration = Duration::from_millis(20);

/// The running emitter driver. Dropping it stops the timing thread and idles the port.
pub struct Driver {
    reporter: Reporter,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<DriverReport>>,
}

/// The render loop's handle: cheap to clone, and neither of its calls ever blocks.
#[derive(Clone)]
pub struct Reporter {
    sender: SyncSender<Message>,
    dropped: Arc<AtomicU64>,
    /// A hold the full queue turned away: sent ahead of the next report, or picked up by the
    /// timing thread once it has drained the queue.
    held_back: Arc<Mutex<Option<Instant>>>,
}

/// What the presenter tells the timing thread, in order.
enum Message {
    Refresh(VsyncReport),
    /// From this vblank on the screen shows both eyes at once.
    Hold(Instant),
}

impl Reporter {
    /// Hands one refresh to the timing thread. When the thread is behind by a full queue the
    /// report is dropped and counted ([`DriverReport::dropped_reports`]); it never waits.
    /// After a [`Reporter::hold`], the next report resumes the shutters with its own eye.
    pub fn report(&self, report: VsyncReport) {
        if !self.send_held_back() {
            self.dropped.fetch_add(1, Ordering::Relaxed);
            return;
        }
        if let Err(TrySendError::Full(_)) = self.sender.try_send(Message::Refresh(report)) {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// From the vblank at `at`, the screen shows both eyes' images at once (anaglyph,
    /// side by side, mono): the shutters stop alternating and stay open where the protocol
    /// can say so, or go quiet so the glasses clear. Never lost to a full queue.
    pub fn hold(&self, at: Instant) {
        if !self.send_held_back() {
            *lock(&self.held_back) = Some(at);
            return;
        }
        if let Err(TrySendError::Full(_)) = self.sender.try_send(Message::Hold(at)) {
            *lock(&self.held_back) = Some(at);
        }
    }

    /// Sends a hold the queue turned away earlier; false while the queue is still full.
    fn send_held_back(&self) -> bool {
        let mut held_back = lock(&self.held_back);
        let Some(at) = *held_back else {
            return true;
        };
        match self.sender.try_send(Message::Hold(at)) {
            Err(TrySendError::Full(_)) => false,
            _ => {
                *held_back = None;
                true
            }
        }
    }
}

/// The held-back hold stays usable even if a holder panicked: it is a plain value.
fn lock(held_back: &Mutex<Option<Instant>>) -> std::sync::MutexGuard<'_, Option<Instant>> {
    held_back
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// What the driver did, returned by [`Driver::stop`].
#[derive(Clone, Debug)]
pub struct DriverReport {
    /// Refreshes the driver learned of (reported or simulated).
    pub refreshes: u64,
    /// Refreshes whose eye went out on the wire.
    pub eyes_sent: u64,
    /// Scheduled vs. actual time of every action (eye changes, shutter closes), except those
    /// of late reports.
    pub timing: TimingStats,
    /// Presenter reports that arrived after their action was due; acted on at once, not in
    /// `timing`.
    pub late_reports: u64,
    /// Reports whose time was off the fit (timed by the fit instead).
    pub outliers: u64,
    /// Restarts of the vsync estimate (a gap in the refresh counter or a change of timing).
    pub model_resets: u64,
    pub write_timeouts: u64,
    pub disconnects: u64,
    pub reconnects: u64,
    /// Refreshes that passed while the port was gone.
    pub skipped_while_disconnected: u64,
    /// Reports dropped because the queue (or the timing thread's schedule) was full.
    pub dropped_reports: u64,
    pub priority: Priority,
}

impl fmt::Display for DriverReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let micros = |duration: Duration| duration.as_micros();
        writeln!(f, "refreshes: {}", self.refreshes)?;
        writeln!(f, "eyes sent: {}", self.eyes_sent)?;
        writeln!(
            f,
            "timing error: p50 {} µs, p99 {} µs, max {} µs over {} actions",
            micros(self.timing.percentile(0.5)),
            micros(self.timing.percentile(0.99)),
            micros(self.timing.max()),
            self.timing.count()
        )?;
        writeln!(f, "late reports: {}", self.late_reports)?;
        writeln!(f, "outliers: {}", self.outliers)?;
        writeln!(f, "estimate resets: {}", self.model_resets)?;
        writeln!(f, "write timeouts: {}", self.write_timeouts)?;
        writeln!(f, "disconnects: {}", self.disconnects)?;
        writeln!(f, "reconnects: {}", self.reconnects)?;
        writeln!(
            f,
            "skipped while disconnected: {}",
            self.skipped_while_disconnected
        )?;
        writeln!(f, "dropped reports: {}", self.dropped_reports)?;
        write!(f, "priority: {}", self.priority)
    }
}

impl Driver {
    /// Opens `config.port` (errors name the port and the fix) and starts the timing thread.
    pub fn start(config: Config) -> Result<Driver, EmitterError> {
        let connector =
            SerialPortConnector::new(config.port.clone(), config.baud, config.write_budget());
        Driver::start_with(config, Arc::new(connector))
    }

    /// As [`Driver::start`], with links from `connector` (a [`crate::Recording`], say);
    /// `config.port` and `config.baud` are then the connector's business.
    pub fn start_with(config: Config, connector: Arc<dyn Connect>) -> Result<Driver, EmitterError> {
        config.validate()?;
        let mut output = Output::new(config.protocol, config.timing);
        let link = open_link(&*connector, &mut output)?;
        let (sender, receiver) = mpsc::sync_channel(REPORT_QUEUE);
        let dropped = Arc::new(AtomicU64::new(0));
        let held_back = Arc::new(Mutex::new(None));
        let stop = Arc::new(AtomicBool::new(false));
        let source = match config.vsync {
            VsyncSource::Presenter => Source::Presenter(receiver),
            VsyncSource::Simulated { hz } => {
                tracing::info!(
                    "emitter vsync is simulated at {hz} Hz: no display feedback, the eyes follow \
                     the simulated presenter"
                );
                Source::Simulated(SimulatedVsync::new(hz, config.miss_every))
            }
        };
        let thread = TimingThread {
            connector,
            link: Some(link),
            reconnect: None,
            lost_at: None,
            output,
            model: VsyncModel::new(),
            queue: VecDeque::new(),
            source,
            stop: Arc::clone(&stop),
            spin_margin: config.spin_margin,
            shown: None,
            holding: false,
            next_sequence: 0,
            dropped: Arc::clone(&dropped),
            held_back: Arc::clone(&held_back),
            report: DriverReport {
                refreshes: 0,
                eyes_sent: 0,
                timing: TimingStats::default(),
                late_reports: 0,
                outliers: 0,
                model_resets: 0,
                write_timeouts: 0,
                disconnects: 0,
                reconnects: 0,
                skipped_while_disconnected: 0,
                dropped_reports: 0,
                priority: Priority::Normal("not started".into()),
            },
        };
        let realtime = config.realtime;
        let handle = std::thread::Builder::new()
            .name("emitter-timing".into())
            .spawn(move || thread.run(realtime))
            .map_err(EmitterError::Thread)?;
        Ok(Driver {
            reporter: Reporter {
                sender,
                dropped,
                held_back,
            },
            stop,
            thread: Some(handle),
        })
    }

    /// The handle the render loop reports each refresh through.
    pub fn reporter(&self) -> Reporter {
        self.reporter.clone()
    }

    /// Stops the timing thread, leaves the port idle, and says what happened.
    pub fn stop(mut self) -> Result<DriverReport, EmitterError> {
        self.stop.store(true, Ordering::Relaxed);
        let handle = self.thread.take().ok_or(EmitterError::ThreadPanicked)?;
        handle.join().map_err(|_| EmitterError::ThreadPanicked)
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(handle) = self.thread.take() {
            // A panicked thread has nothing left to clean up.
            let _ = handle.join();
        }
    }
}

fn open_link(
    connector: &dyn Connect,
    output: &mut Output,
) -> Result<Box<dyn SerialLink>, EmitterError> {
    let mut link = connector.connect()?;
    output
        .setup(&mut *link)
        .map_err(|error| EmitterError::NoModemLines {
            path: connector.path().to_path_buf(),
            protocol: output.protocol_name(),
            error,
        })?;
    Ok(link)
}

enum Source {
    Presenter(Receiver<Message>),
    Simulated(SimulatedVsync),
}

/// A presenter on a perfect clock: refresh k starts at start + k / hz; the eye alternates,
/// except that every `miss_every`-th refresh repeats the previous eye (a missed vblank).
struct SimulatedVsync {
    start: Instant,
    hz: f64,
    next: u64,
    eye: Eye,
    miss_every: Option<u64>,
}

impl SimulatedVsync {
    fn new(hz: f64, miss_every: Option<u64>) -> Self {
        SimulatedVsync {
            start: Instant::now() + SIMULATED_START,
            hz,
            next: 0,
            eye: Eye::Right,
            miss_every,
        }
    }

    fn vblank(&self, refresh: u64) -> Instant {
        self.start + Duration::from_nanos((refresh as f64 * 1e9 / self.hz).round() as u64)
    }

    /// Reports go to the timing thread half a refresh ahead, as a presenter that knows its
    /// image's vblank would send them.
    fn due(&self) -> Instant {
        let lead = Duration::from_secs_f64(0.5 / self.hz);
        let vblank = self.vblank(self.next);
        vblank.checked_sub(lead).unwrap_or(vblank)
    }

    fn next_if_due(&mut self, now: Instant) -> Option<VsyncReport> {
        if now < self.due() {
            return None;
        }
        // A thread held up past whole refreshes skips them rather than sending them late.
        while self.vblank(self.next + 1) <= now {
            self.advance();
        }
        Some(self.advance())
    }

    fn advance(&mut self) -> VsyncReport {
        let refresh = self.next;
        let missed = refresh > 0 && self.miss_every.is_some_and(|n| refresh.is_multiple_of(n));
        if !missed {
            self.eye = self.eye.other();
        }
        self.next += 1;
        VsyncReport {
            at: self.vblank(refresh),
            eye: self.eye,
            refresh,
        }
    }
}

struct Action {
    at: Instant,
    /// Which accepted report or hold it belongs to, counting from 0 (refresh numbers may
    /// restart).
    sequence: u64,
    /// From a presenter report that came after its time: not a measure of the thread.
    late: bool,
    kind: ActionKind,
}

enum ActionKind {
    Show(Show),
    Close,
    /// Both shutters open (or quiet) until the next report's show.
    Hold,
}

struct Reconnect {
    links: Receiver<Box<dyn SerialLink>>,
    handle: JoinHandle<()>,
}

struct TimingThread {
    connector: Arc<dyn Connect>,
    link: Option<Box<dyn SerialLink>>,
    reconnect: Option<Reconnect>,
    lost_at: Option<Instant>,
    output: Output,
    model: VsyncModel,
    /// Pending actions in time order.
    queue: VecDeque<Action>,
    source: Source,
    stop: Arc<AtomicBool>,
    spin_margin: Duration,
    /// The sequence number of the last report shown or hold begun.
    shown: Option<u64>,
    /// The last action shown was a hold: a reopened port is put back in it.
    holding: bool,
    next_sequence: u64,
    dropped: Arc<AtomicU64>,
    held_back: Arc<Mutex<Option<Instant>>>,
    report: DriverReport,
}

impl TimingThread {
    fn run(mut self, realtime: bool) -> DriverReport {
        self.report.priority = raise_priority(realtime);
        while !self.stop.load(Ordering::Relaxed) {
            self.poll_reconnect();
            self.take_reports();
            match self.queue.front().map(|action| action.at) {
                Some(at) if at <= Instant::now() + self.spin_margin => {
                    sleep_then_spin(at, self.spin_margin);
                    if let Some(action) = self.queue.pop_front() {
                        self.perform(action);
                    }
                }
                next => self.wait_for_input(next),
            }
        }
        self.finish()
    }

    fn take_reports(&mut self) {
        loop {
            let message = match &mut self.source {
                Source::Presenter(receiver) => receiver.try_recv().ok(),
                Source::Simulated(simulated) => {
                    simulated.next_if_due(Instant::now()).map(Message::Refresh)
                }
            };
            match message {
                Some(message) => self.take(message),
                None => break,
            }
        }
        // The queue is drained: a hold it turned away comes after everything in it.
        let held_back = lock(&self.held_back).take();
        if let Some(at) = held_back {
            self.hold(at);
        }
    }

    fn take(&mut self, message: Message) {
        match message {
            Message::Refresh(report) => self.accept(report),
            Message::Hold(at) => self.hold(at),
        }
    }

    fn hold(&mut self, at: Instant) {
        let sequence = self.next_sequence;
        self.next_sequence += 1;
        self.schedule(Action {
            at: at + self.output.show_delay(),
            sequence,
            late: at < Instant::now(),
            kind: ActionKind::Hold,
        });
    }

    /// Waits for a report (or the simulated clock), but no later than the spin before the
    /// next action.
    fn wait_for_input(&mut self, next_action: Option<Instant>) {
        let now = Instant::now();
        let mut until = now + IDLE_WAIT;
        if let Some(at) = next_action {
            until = until.min(at.checked_sub(self.spin_margin).unwrap_or(at));
        }
        let message = match &mut self.source {
            Source::Presenter(receiver) => {
                match receiver.recv_timeout(until.saturating_duration_since(now)) {
                    Ok(message) => Some(message),
                    Err(RecvTimeoutError::Timeout) => None,
                    // The driver keeps a sender, so this only happens while it is dropped.
                    Err(RecvTimeoutError::Disconnected) => {
                        std::thread::sleep(until.saturating_duration_since(now));
                        None
                    }
                }
            }
            Source::Simulated(simulated) => {
                std::thread::sleep(until.min(simulated.due()).saturating_duration_since(now));
                None
            }
        };
        if let Some(message) = message {
            self.take(message);
        }
    }

    fn accept(&mut self, report: VsyncReport) {
        if self.queue.len() >= MAX_PENDING {
            self.dropped.fetch_add(1, Ordering::Relaxed);
            return;
        }
        match self.model.update(report.refresh, report.at) {
            Update::Repeat => return,
            Update::Outlier => self.report.outliers += 1,
            Update::Reset => {
                self.report.model_resets += 1;
                self.output.timing_changed();
            }
            Update::Accepted => {}
        }
        let sequence = self.next_sequence;
        self.next_sequence += 1;
        self.report.refreshes += 1;
        let vblank = self.model.vblank(report.refresh).unwrap_or(report.at);
        let period = self.model.period();
        let show_at = vblank + self.output.show_delay();
        // A presenter's report that comes after its time is the presenter's lateness; the
        // simulated clock's reports are the thread's own, so its delays stay in the figures.
        let late = show_at < Instant::now() && matches!(self.source, Source::Presenter(_));
        if late {
            self.report.late_reports += 1;
        }
        let show = Show {
            eye: report.eye,
            refresh: report.refresh,
            vblank,
            period,
            locked: self.model.locked(),
        };
        self.schedule(Action {
            at: show_at,
            sequence,
            late,
            kind: ActionKind::Show(show),
        });
        if let Some(window) = self.output.open_window(period) {
            self.schedule(Action {
                at: show_at + window,
                sequence,
                late,
                kind: ActionKind::Close,
            });
        }
    }

    fn schedule(&mut self, action: Action) {
        let index = self.queue.partition_point(|queued| queued.at <= action.at);
        self.queue.insert(index, action);
    }

    fn perform(&mut self, action: Action) {
        let error = Instant::now().saturating_duration_since(action.at);
        let result = match action.kind {
            ActionKind::Show(show) => {
                if self.shown.is_some_and(|shown| shown >= action.sequence) {
                    return;
                }
                self.shown = Some(action.sequence);
                self.holding = false;
                let Some(link) = self.link.as_mut() else {
                    self.report.skipped_while_disconnected += 1;
                    return;
                };
                let result = self.output.show(&mut **link, &show);
                if result.is_ok() {
                    self.report.eyes_sent += 1;
                }
                result
            }
            ActionKind::Close => {
                // A later eye has already taken over.
                if self.shown != Some(action.sequence) {
                    return;
                }
                let Some(link) = self.link.as_mut() else {
                    return;
                };
                self.output.close(&mut **link)
            }
            ActionKind::Hold => {
                // A later report has taken over.
                if self.shown.is_some_and(|shown| shown > action.sequence) {
                    return;
                }
                self.shown = Some(action.sequence);
                self.holding = true;
                if let Some(every) = self.output.hold_repeat() {
                    self.schedule(Action {
                        at: action.at.max(Instant::now()) + every,
                        sequence: action.sequence,
                        late: false,
                        kind: ActionKind::Hold,
                    });
                }
                let Some(link) = self.link.as_mut() else {
                    return;
                };
                self.output.hold(&mut **link)
            }
        };
        if !action.late {
            self.report.timing.record(error);
        }
        match result {
            Ok(()) => {}
            Err(error) if error.kind() == io::ErrorKind::TimedOut => {
                self.report.write_timeouts += 1;
            }
            Err(error) => self.lose(error),
        }
    }

    fn lose(&mut self, error: io::Error) {
        tracing::warn!(
            "emitter port {} lost ({error}); rendering goes on, looking for it again every {} ms",
            self.connector.path().display(),
            RETRY_EVERY.as_millis()
        );
        self.link = None;
        self.lost_at = Some(Instant::now());
        self.report.disconnects += 1;
        self.start_reconnect();
    }

    /// Reopens the port by path on a helper thread, so a slow open never holds up a toggle.
    fn start_reconnect(&mut self) {
        let (sender, links) = mpsc::channel();
        let connector = Arc::clone(&self.connector);
        let stop = Arc::clone(&self.stop);
        let spawned = std::thread::Builder::new()
            .name("emitter-reconnect".into())
            .spawn(move || loop {
                let retry_at = Instant::now() + RETRY_EVERY;
                while Instant::now() < retry_at {
                    if stop.load(Ordering::Relaxed) {
                        return;
                    }
                    std::thread::sleep(IDLE_WAIT);
                }
                match connector.connect() {
                    Ok(link) => {
                        // The timing thread may be gone already; then the link just closes.
                        let _ = sender.send(link);
                        return;
                    }
                    Err(error) => tracing::debug!("emitter port still missing: {error}"),
                }
            });
        match spawned {
            Ok(handle) => self.reconnect = Some(Reconnect { links, handle }),
            Err(error) => tracing::error!(
                "could not start the emitter reconnect thread ({error}): the port stays lost"
            ),
        }
    }

    fn poll_reconnect(&mut self) {
        let Some(reconnect) = &self.reconnect else {
            return;
        };
        let mut link = match reconnect.links.try_recv() {
            Ok(link) => link,
            Err(mpsc::TryRecvError::Empty) => return,
            Err(mpsc::TryRecvError::Disconnected) => {
                self.join_reconnect();
                return;
            }
        };
        self.join_reconnect();
        let setup = self.output.setup(&mut *link).and_then(|()| {
            if self.holding {
                self.output.hold(&mut *link)
            } else {
                Ok(())
            }
        });
        match setup {
            Ok(()) => {
                let away = self.lost_at.map_or(Duration::ZERO, |lost| lost.elapsed());
                tracing::info!(
                    "emitter port {} is back after {:.1} s",
                    self.connector.path().display(),
                    away.as_secs_f64()
                );
                self.link = Some(link);
                self.report.reconnects += 1;
            }
            Err(error) => {
                tracing::debug!("reopened emitter port refused its setup: {error}");
                self.start_reconnect();
            }
        }
    }

    fn join_reconnect(&mut self) {
        if let Some(reconnect) = self.reconnect.take() {
            // The helper has sent its link or seen stop; a panic there leaves nothing to undo.
            let _ = reconnect.handle.join();
        }
    }

    fn finish(mut self) -> DriverReport {
        if let Some(link) = self.link.as_mut() {
            if let Err(error) = self.output.idle(&mut **link) {
                tracing::warn!("could not leave the emitter port idle: {error}");
            }
        }
        self.join_reconnect();
        self.report.dropped_reports = self.dropped.load(Ordering::Relaxed);
        self.report
    }
}

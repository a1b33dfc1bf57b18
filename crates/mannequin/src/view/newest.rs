//! Work done on a thread of its own so the render loop never waits for it: the loop asks and
//! goes on; a later frame takes what is finished. Requests that pile up while the thread is
//! busy are folded into the newest, so a slider dragged through many sizes costs one more
//! make, not one per size. The viewer makes its skin this way.

use std::sync::mpsc::{channel, Receiver, Sender, TryRecvError};
use std::thread::JoinHandle;

use anyhow::Context as _;

/// A worker thread that makes a `Made` from each newest `Request`.
pub struct Newest<Request, Made> {
    /// `None` only while dropping: closing it ends the thread.
    requests: Option<Sender<Request>>,
    made: Receiver<Made>,
    thread: Option<JoinHandle<()>>,
    name: &'static str,
}

impl<Request: Send + 'static, Made: Send + 'static> Newest<Request, Made> {
    pub fn start(
        name: &'static str,
        mut make: impl FnMut(Request) -> Made + Send + 'static,
    ) -> anyhow::Result<Self> {
        let (requests, asked) = channel::<Request>();
        let (done, made) = channel();
        let thread = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                while let Ok(first) = asked.recv() {
                    let newest = asked.try_iter().last().unwrap_or(first);
                    if done.send(make(newest)).is_err() {
                        break;
                    }
                }
            })
            .with_context(|| format!("starting the {name} thread"))?;
        Ok(Newest {
            requests: Some(requests),
            made,
            thread: Some(thread),
            name,
        })
    }

    /// Asks for `request` to be made; returns at once.
    pub fn request(&self, request: Request) -> anyhow::Result<()> {
        let sent = self.requests.as_ref().map(|r| r.send(request).is_ok());
        anyhow::ensure!(sent == Some(true), "the {} thread stopped", self.name);
        Ok(())
    }

    /// The newest finished result not taken yet, if any; returns at once.
    pub fn take(&self) -> anyhow::Result<Option<Made>> {
        let mut newest = None;
        loop {
            match self.made.try_recv() {
                Ok(made) => newest = Some(made),
                Err(TryRecvError::Empty) => return Ok(newest),
                Err(TryRecvError::Disconnected) if newest.is_some() => return Ok(newest),
                Err(TryRecvError::Disconnected) => {
                    anyhow::bail!("the {} thread stopped (it panicked)", self.name)
                }
            }
        }
    }
}

impl<Request, Made> Drop for Newest<Request, Made> {
    fn drop(&mut self) {
        // Closing the requests ends the thread once it finishes what it is making.
        self.requests = None;
        if let Some(thread) = self.thread.take() {
            if thread.join().is_err() {
                tracing::warn!("the {} thread panicked", self.name);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::mpsc::{sync_channel, SyncSender};
    use std::sync::{Arc, Mutex};

    /// The maker, the requests it starts, its gate, and what it made.
    type Gated = (
        Newest<u32, u32>,
        Receiver<u32>,
        SyncSender<()>,
        Arc<Mutex<Vec<u32>>>,
    );

    /// A maker that says when it starts each request and finishes only when the test lets it,
    /// recording what it made.
    fn gated() -> Gated {
        let (started_tx, started) = channel();
        let (release, gate) = sync_channel::<()>(0);
        let made = Arc::new(Mutex::new(Vec::new()));
        let record = made.clone();
        let newest = Newest::start("test maker", move |n| {
            started_tx.send(n).expect("the test listens");
            gate.recv().expect("the test releases the maker");
            record.lock().expect("not poisoned").push(n);
            n * 10
        })
        .expect("a thread");
        (newest, started, release, made)
    }

    fn next_result(newest: &Newest<u32, u32>) -> u32 {
        loop {
            if let Some(made) = newest.take().expect("the maker runs") {
                return made;
            }
            std::thread::yield_now();
        }
    }

    #[test]
    fn asking_and_taking_never_wait_for_the_maker_and_the_newest_request_wins() {
        let (newest, started, release, made) = gated();
        newest.request(1).expect("sent");
        assert_eq!(started.recv().expect("started"), 1);
        // The maker is held inside request 1: asking and taking still return at once.
        newest.request(2).expect("sent");
        newest.request(3).expect("sent");
        assert_eq!(
            newest.take().expect("running"),
            None,
            "nothing finished yet"
        );
        release.send(()).expect("released");
        assert_eq!(next_result(&newest), 10);
        // 2 was overtaken by 3 while 1 was being made: the maker goes straight to 3.
        assert_eq!(started.recv().expect("started"), 3);
        release.send(()).expect("released");
        assert_eq!(next_result(&newest), 30);
        assert_eq!(*made.lock().expect("not poisoned"), vec![1, 3]);
    }

    #[test]
    fn take_gives_the_newest_of_several_finished_results() {
        let (newest, started, release, _) = gated();
        for n in [4, 5, 6] {
            newest.request(n).expect("sent");
            assert_eq!(started.recv().expect("started"), n);
            if n != 6 {
                release.send(()).expect("released");
            }
        }
        // The maker is on 6, so 4 and 5 were handed back before: only the newer is taken.
        assert_eq!(newest.take().expect("running"), Some(50));
        assert_eq!(newest.take().expect("running"), None);
        release.send(()).expect("released");
        assert_eq!(next_result(&newest), 60);
    }

    #[test]
    fn a_maker_that_panics_is_reported_not_waited_for() {
        let newest: Newest<u32, u32> =
            Newest::start("panicking maker", |_| panic!("cannot make it")).expect("a thread");
        newest.request(1).expect("sent");
        let error = loop {
            match newest.take() {
                Ok(None) => std::thread::yield_now(),
                Ok(Some(_)) => panic!("nothing can be made"),
                Err(error) => break error,
            }
        };
        assert!(error.to_string().contains("panicking maker"), "{error}");
    }
}

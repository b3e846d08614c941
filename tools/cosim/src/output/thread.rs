//! A writer thread: blocks of rows go to another thread through a bounded channel and come
//! back empty, so that formatting and compression overlap the stepping.

use super::{ResultSink, RowBlock, Schema};
use std::io;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

/// CPU time the calling thread has run (Linux: `/proc/thread-self/schedstat`), for benchmarks.
#[must_use]
pub fn thread_cpu_time() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = s.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// Full blocks in flight at most (besides the one being filled and the one being written).
const IN_FLIGHT: usize = 2;

enum Msg {
    Begin(Schema),
    Block(RowBlock),
    Finish,
}

/// Runs a sink on its own thread. Errors of the sink are reported by the next call.
pub struct Threaded {
    to: Option<SyncSender<Msg>>,
    back: Receiver<io::Result<RowBlock>>,
    /// Empty blocks ready to be swapped in.
    spare: Vec<RowBlock>,
    handle: Option<JoinHandle<()>>,
    /// CPU time of the writer thread in ns, set when it ends.
    cpu_ns: Arc<AtomicU64>,
}

impl Threaded {
    pub fn new(mut sink: Box<dyn ResultSink + Send>) -> Threaded {
        let (to, from) = sync_channel::<Msg>(IN_FLIGHT);
        let (give, back) = sync_channel::<io::Result<RowBlock>>(IN_FLIGHT + 2);
        let cpu_ns = Arc::new(AtomicU64::new(0));
        let cpu = Arc::clone(&cpu_ns);
        let handle = std::thread::spawn(move || {
            let start = thread_cpu_time().unwrap_or_default();
            let _on_exit = CpuOnExit(cpu, start);
            for m in from {
                let r = match m {
                    Msg::Begin(s) => sink.begin(&s).map(|()| RowBlock::default()),
                    Msg::Block(mut b) => sink.write(&mut b).map(|()| b),
                    Msg::Finish => sink.finish().map(|()| RowBlock::default()),
                };
                if give.send(r).is_err() {
                    return;
                }
            }
        });
        Threaded {
            to: Some(to),
            back,
            spare: Vec::new(),
            handle: Some(handle),
            cpu_ns,
        }
    }

    /// CPU time the writer thread used (after `finish`).
    #[must_use]
    pub fn writer_cpu_time(&self) -> Duration {
        Duration::from_nanos(self.cpu_ns.load(Ordering::SeqCst))
    }

    fn send(&mut self, m: Msg) -> io::Result<()> {
        let gone = || io::Error::other("the writer thread stopped");
        self.to.as_ref().ok_or_else(gone)?.send(m).map_err(|_| gone())
    }

    /// Takes the writer's answer to one message: an empty block to reuse, or its error.
    fn answer(&mut self) -> io::Result<()> {
        let b = self
            .back
            .recv()
            .map_err(|_| io::Error::other("the writer thread stopped"))??;
        if b.time.capacity() > 0 {
            self.spare.push(b);
        }
        Ok(())
    }
}

/// Stores the thread's CPU time when the writer thread ends.
struct CpuOnExit(Arc<AtomicU64>, Duration);

impl Drop for CpuOnExit {
    fn drop(&mut self) {
        let used = thread_cpu_time().unwrap_or_default().saturating_sub(self.1);
        self.0.store(used.as_nanos() as u64, Ordering::SeqCst);
    }
}

impl ResultSink for Threaded {
    fn begin(&mut self, schema: &Schema) -> io::Result<()> {
        for _ in 0..IN_FLIGHT + 1 {
            self.spare.push(RowBlock::new(schema, super::BLOCK_ROWS));
        }
        self.send(Msg::Begin(schema.clone()))?;
        self.answer()
    }

    fn write(&mut self, block: &mut RowBlock) -> io::Result<()> {
        // Answers that are already there give back their blocks without waiting.
        while let Ok(r) = self.back.try_recv() {
            let b = r?;
            if b.time.capacity() > 0 {
                self.spare.push(b);
            }
        }
        if self.spare.is_empty() {
            self.answer()?;
        }
        let mut fresh = self.spare.pop().expect("a spare block");
        debug_assert!(fresh.time.capacity() >= block.time.capacity());
        std::mem::swap(block, &mut fresh);
        self.send(Msg::Block(fresh))
    }

    fn finish(&mut self) -> io::Result<()> {
        self.send(Msg::Finish)?;
        // Every block sent before Finish is answered first, in order.
        loop {
            let r = self
                .back
                .recv()
                .map_err(|_| io::Error::other("the writer thread stopped"))?;
            let b = r?;
            if b.time.capacity() == 0 {
                break;
            }
            self.spare.push(b);
        }
        self.to = None;
        if let Some(h) = self.handle.take() {
            h.join().map_err(|_| io::Error::other("the writer thread panicked"))?;
        }
        Ok(())
    }
}

impl Drop for Threaded {
    fn drop(&mut self) {
        self.to = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

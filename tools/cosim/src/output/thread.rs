//! A writer thread: blocks of rows go to another thread through a bounded channel and come
//! back empty, so that formatting and compression overlap the stepping.

use super::{ResultSink, RowBlock, Schema};
use std::io;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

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
}

impl Threaded {
    pub fn new(mut sink: Box<dyn ResultSink + Send>) -> Threaded {
        let (to, from) = sync_channel::<Msg>(IN_FLIGHT);
        let (give, back) = sync_channel::<io::Result<RowBlock>>(IN_FLIGHT + 2);
        let handle = std::thread::spawn(move || {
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
        }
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

//! Rank 0 of a distributed run: hands out chunks, puts results in particle order, feeds the
//! sink, tells every rank how the run ended.

use super::*;

/// How long rank 0 waits, after an interrupt, for the other ranks' chunks in progress.
const INTERRUPT_GRACE: Duration = Duration::from_millis(500);

/// The hand-out and the reordering of results (no MPI in here).
struct Board<T> {
    next: u64,
    total: u64,
    size: u64,
    window: u64,
    /// No more hand-outs (interrupt, failure, sink error).
    stopping: bool,
    /// Chunks handed out and not returned: start → (end, rank).
    out: BTreeMap<u64, (u64, usize)>,
    /// Chunks returned and not yet given to the sink: start → (positions, results).
    back: BTreeMap<u64, (Range<u64>, Vec<T>)>,
}

impl<T> Board<T> {
    fn new(total: u64, chunk: usize, ranks: usize) -> Self {
        let size = chunk.max(1) as u64;
        Self {
            next: 0,
            total,
            size,
            window: size * WINDOW_PER_RANK * ranks as u64,
            stopping: false,
            out: BTreeMap::new(),
            back: BTreeMap::new(),
        }
    }

    /// The answer to a request of `rank`: `Some(None)` = no more work, `Some(Some(r))` = a
    /// chunk, `None` = ask again later (the window is full).
    fn hand_out(&mut self, rank: usize) -> Option<Option<Range<u64>>> {
        if self.stopping || self.next >= self.total {
            return Some(None);
        }
        let oldest = [self.out.keys().next(), self.back.keys().next()]
            .into_iter()
            .flatten()
            .copied()
            .min()
            .unwrap_or(self.next);
        if self.next - oldest >= self.window {
            return None;
        }
        let r = self.next..(self.next + self.size).min(self.total);
        self.next = r.end;
        self.out.insert(r.start, (r.end, rank));
        Some(Some(r))
    }

    /// A chunk came back.
    fn returned(&mut self, r: Range<u64>, results: Vec<T>) {
        self.out.remove(&r.start);
        self.back.insert(r.start, (r, results));
    }

    /// `rank` stopped: what it was given and did not return will not come.
    fn abandon(&mut self, rank: usize) {
        self.out.retain(|_, (_, owner)| *owner != rank);
    }

    /// The next chunk in particle order, if no earlier chunk is still out.
    fn pop_ready(&mut self) -> Option<(Range<u64>, Vec<T>)> {
        let first = *self.back.keys().next()?;
        if self.out.keys().next().is_some_and(|&o| o < first) {
            return None;
        }
        self.back.remove(&first)
    }
}

/// What the coordinator keeps besides the board.
struct State<'s, 'p, S: Sink<T>, T> {
    board: Board<T>,
    sink: &'s mut S,
    sink_error: Option<S::Error>,
    failure: Option<(usize, String)>,
    interrupted: bool,
    done: u64,
    /// Latest impact count reported by each rank (progress display).
    impacts: Vec<u64>,
    progress: &'p mut dyn super::super::Progress,
}

impl<S: Sink<T>, T> State<'_, '_, S, T> {
    fn fail(&mut self, rank: usize, message: String) {
        self.board.stopping = true;
        self.failure.get_or_insert((rank, message));
    }

    /// Give the sink every chunk that is next in order.
    fn flush(&mut self, total: u64) {
        while let Some((r, results)) = self.board.pop_ready() {
            if self.sink_error.is_some() {
                continue;
            }
            self.done += r.end - r.start;
            if let Err(e) = self.sink.accept(r, results) {
                self.sink_error = Some(e);
                self.board.stopping = true;
            }
            self.progress.update(&ProgressReport {
                done: self.done,
                total,
                impacts: self.impacts.iter().sum(),
            });
        }
    }
}

/// Rank 0: the engine on a second thread, this thread talks to every rank.
///
/// Longer than 100 lines on purpose: it is one polling loop over the protocol's states (chunk
/// requests, results, faults, the interrupt, the orderly end), and every branch reads and
/// updates the same hand-out and reorder state; split into functions, each would take all of it.
pub(super) fn coordinate<P, M, F, S>(
    comm: &SimpleCommunicator,
    world: &World,
    particles: &P,
    chunk: usize,
    exec: Execution<'_>,
    observer: F,
    sink: &mut S,
) -> Result<Distributed, MapError<S::Error>>
where
    P: Particles + ?Sized,
    M: Finish,
    M::Output: Send + Wire,
    F: Fn(&ParticleInit) -> M + Sync,
    S: Sink<M::Output>,
{
    let size = comm.size() as usize;
    let total = particles.len();
    let (pool, interrupt) = (exec.pool, exec.interrupt);
    let (ask_tx, ask_rx) = mpsc::channel::<()>();
    let (answer_tx, answer_rx) = mpsc::channel::<Option<Range<u64>>>();
    let (res_tx, res_rx) = mpsc::channel::<(Range<u64>, Vec<M::Output>)>();
    let local_impacts = AtomicU64::new(0);
    let fail = fails_on_purpose(0);
    exec.progress.start(total);
    let mut st = State {
        board: Board::new(total, chunk, size),
        sink,
        sink_error: None,
        failure: None,
        interrupted: false,
        done: 0,
        impacts: vec![0; size],
        progress: exec.progress,
    };
    let mut work = vec![RankWork::default(); size];
    let mut finished = vec![false; size];
    std::thread::scope(|scope| {
        let (observer, local_impacts) = (&observer, &local_impacts);
        let engine = scope.spawn(move || {
            let clock = Busy::default();
            let mut source = Local {
                ask: ask_tx,
                answer: answer_rx,
                clock: &clock,
            };
            let mut to_coordinator = |r: Range<u64>, v: Vec<M::Output>| {
                clock.stop();
                res_tx.send((r, v))
            };
            let counted = |init: &ParticleInit| Counted {
                inner: observer(init),
                impacts: local_impacts,
                fail,
            };
            let exec = Execution {
                pool,
                interrupt,
                progress: &mut (),
            };
            let ran = catch_unwind(AssertUnwindSafe(|| {
                map_particles(
                    world,
                    particles,
                    &mut source,
                    exec,
                    counted,
                    &mut to_coordinator,
                )
            }));
            (ran.map_err(|p| panic_text(p.as_ref())), clock.seconds())
        });
        let mut engine = Some(engine);
        let mut waiting: VecDeque<usize> = VecDeque::new();
        let mut interrupted_at: Option<Instant> = None;
        while finished.iter().any(|f| !f) {
            let mut idle = true;
            if interrupt.load(Ordering::SeqCst) && interrupted_at.is_none() {
                interrupted_at = Some(Instant::now());
                st.board.stopping = true;
                st.interrupted = true;
            }
            // `mpirun` kills every rank soon after its SIGTERM (and at once when a rank died):
            // the files are closed without the ranks that have not answered by then.
            if interrupted_at.is_some_and(|t| t.elapsed() > INTERRUPT_GRACE) {
                let mut silent = Vec::new();
                for (r, f) in finished.iter_mut().enumerate().skip(1) {
                    if !*f {
                        st.board.abandon(r);
                        *f = true;
                        silent.push(r.to_string());
                        ABANDONED.store(true, Ordering::SeqCst);
                    }
                }
                if !silent.is_empty() {
                    eprintln!(
                        "rank 0: rank(s) {} did not answer after the stop (killed or lost?); the files are closed without their chunks in progress",
                        silent.join(", ")
                    );
                }
            }
            // The local engine: its end first, so that nothing it sent is missed below.
            let local_end = engine.as_ref().is_some_and(|e| e.is_finished());
            while ask_rx.try_recv().is_ok() {
                waiting.push_back(0);
                idle = false;
            }
            while let Ok((r, v)) = res_rx.try_recv() {
                work[0].particles += r.end - r.start;
                st.board.returned(r, v);
                idle = false;
            }
            if local_end {
                let (ran, busy) = engine.take().expect("joined once").join().expect("caught");
                work[0].busy_s = busy;
                match ran {
                    Ok(Ok(Completion::Interrupted)) => st.interrupted = true,
                    Ok(_) => {}
                    Err(message) => st.fail(0, message),
                }
                st.board.abandon(0);
                finished[0] = true;
                idle = false;
            }
            st.impacts[0] = local_impacts.load(Ordering::Relaxed);
            while let Some(m) = comm.any_process().immediate_matched_probe() {
                idle = false;
                let (bytes, status) = m.matched_receive_vec::<u8>();
                let from = status.source_rank() as usize;
                match status.tag() {
                    TAG_REQUEST => waiting.push_back(from),
                    TAG_RESULTS => match results_of::<M::Output>(&bytes) {
                        Ok((r, impacts, v)) => {
                            work[from].particles += r.end - r.start;
                            st.impacts[from] = impacts;
                            st.board.returned(r, v);
                        }
                        Err(e) => st.fail(from, e.to_string()),
                    },
                    TAG_DONE => {
                        let [status, particles, impacts, busy] =
                            read_u64s::<4>(&bytes).unwrap_or([1, 0, 0, 0]);
                        work[from] = RankWork {
                            rank: from,
                            particles,
                            impacts,
                            busy_s: f64::from_bits(busy),
                        };
                        match status {
                            0 => {}
                            2 => {
                                // One rank's interrupt stops the hand-out for all.
                                st.interrupted = true;
                                st.board.stopping = true;
                            }
                            _ => {
                                let text = bytes.get(32..).unwrap_or_default();
                                st.fail(from, String::from_utf8_lossy(text).into())
                            }
                        }
                        st.board.abandon(from);
                        finished[from] = true;
                    }
                    _ => st.fail(from, format!("unexpected message tag {}", status.tag())),
                }
            }
            // Answer the requests the window allows, in the order they came.
            while let Some(&who) = waiting.front() {
                let Some(answer) = st.board.hand_out(who) else {
                    break;
                };
                waiting.pop_front();
                if who == 0 {
                    let _ = answer_tx.send(answer);
                } else {
                    let r = answer.unwrap_or(0..0);
                    comm.process_at_rank(who as i32)
                        .send_with_tag(&u64s(&[r.start, r.end])[..], TAG_CHUNK);
                }
            }
            st.flush(total);
            if idle {
                std::thread::sleep(POLL);
            }
        }
    });
    // Every rank has stopped: what is left comes in order (abandoned chunks leave gaps).
    st.board.out.clear();
    st.flush(total);
    st.progress.finish();
    work[0].rank = 0;
    work[0].impacts = local_impacts.load(Ordering::Relaxed);
    // Rank 0 could not write (a full disk): the other ranks stop with an error too.
    if st.sink_error.is_some() && st.failure.is_none() {
        st.failure = Some((
            0,
            "it could not write the output files (its message says why)".into(),
        ));
    }
    let end = match &st.failure {
        Some((rank, message)) => {
            let mut b = u64s(&[1, *rank as u64]);
            b.extend(message.as_bytes());
            b
        }
        None => u64s(&[if st.interrupted { 2 } else { 0 }, 0]),
    };
    for r in 1..size {
        comm.process_at_rank(r as i32)
            .send_with_tag(&end[..], TAG_END);
    }
    if let Some(e) = st.sink_error {
        return Err(MapError::Sink(e));
    }
    end_of_run(&end, work).map_err(MapError::Cluster)
}

/// Positions, the sender's impact count and the results of a results message.
fn results_of<T: Wire>(b: &[u8]) -> Result<(Range<u64>, u64, Vec<T>), WireError> {
    let [lo, hi, impacts] = read_u64s::<3>(b).ok_or(WireError("short results message"))?;
    let v = wire::decode::<T>(&b[24..])?;
    if v.len() as u64 != hi.saturating_sub(lo) {
        return Err(WireError("result count differs from the chunk"));
    }
    Ok((lo..hi, impacts, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Chunks come back in any order; the sink sees them in particle order, and a full window
    /// makes a request wait.
    #[test]
    fn the_board_reorders_and_bounds_what_it_holds() {
        let mut b: Board<u64> = Board::new(10, 2, 1); // window: 4 chunks of 2
        let chunks: Vec<Range<u64>> = (0..4).map(|k| b.hand_out(k).unwrap().unwrap()).collect();
        assert_eq!(chunks, vec![0..2, 2..4, 4..6, 6..8]);
        assert_eq!(b.hand_out(0), None, "window full");
        b.returned(2..4, vec![2, 3]);
        assert!(b.pop_ready().is_none(), "0..2 is still out");
        b.returned(0..2, vec![0, 1]);
        assert_eq!(b.pop_ready().map(|c| c.1), Some(vec![0, 1]));
        assert_eq!(b.pop_ready().map(|c| c.1), Some(vec![2, 3]));
        assert_eq!(b.hand_out(1), Some(Some(8..10)));
        assert_eq!(b.hand_out(1), Some(None), "no more work");
        // Rank 2 stops with 4..6 untracked: the gap is skipped, later chunks still come.
        b.abandon(2);
        b.returned(6..8, vec![6, 7]);
        assert_eq!(b.pop_ready().map(|c| c.0), Some(6..8));
        assert!(b.pop_ready().is_none(), "8..10 is still out");
    }
}

//! Running cases: each on a worker thread with the CLI's stack size, panics caught (message,
//! location and the innermost dynsym frame recorded), a limit on the case's CPU time (a hang is
//! a failure), and the proptest loop that generates, shrinks and records failures.
//!
//! The limit is the worker thread's own CPU time, not the clock: a loaded machine slows a case
//! without making it use more CPU, so it cannot turn a slow case into a hang. A case that uses no
//! CPU and never answers (a deadlock) is stopped after [`STALL_FACTOR`] times the limit of
//! waiting.

use super::check::Outcome;
use proptest::strategy::Strategy;
use proptest::test_runner::{
    Config, FileFailurePersistence, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner,
};
use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::Once;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

/// A property of one target.
pub(crate) type Check = fn(&str) -> Result<Outcome, String>;

/// Why a case failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Failure {
    /// A panic: its message, where it was raised, and the innermost dynsym frame.
    Panic {
        message: String,
        location: String,
        frame: String,
    },
    /// No answer within the CPU-time limit (or, using none, within [`STALL_FACTOR`] times it).
    Hang(Duration),
    /// A property did not hold.
    Property(String),
}

impl Failure {
    /// What makes two failures the same bug: the panic's location, or the property's first
    /// words with numbers blanked.
    pub(crate) fn key(&self) -> String {
        match self {
            Failure::Panic { location, .. } => format!("panic at {location}"),
            Failure::Hang(_) => "hang".into(),
            Failure::Property(m) => {
                // Names (`link1`) and numbers vary between seeds; the values after `[` or `(`
                // are data.
                let head = [" by ", " (", " [", ": ["]
                    .iter()
                    .filter_map(|cut| m.find(cut))
                    .min()
                    .map_or(m.as_str(), |k| &m[..k]);
                let mut key = String::new();
                let mut quoted = false;
                for c in head.chars() {
                    if c == '`' {
                        quoted = !quoted;
                        key.push(c);
                    } else if quoted {
                    } else if c.is_ascii_digit() {
                        if !key.ends_with('#') {
                            key.push('#');
                        }
                    } else if c == '[' || c == '(' || c == '\n' {
                        break;
                    } else {
                        key.push(c);
                    }
                }
                key.trim().chars().take(70).collect()
            }
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Panic {
                message,
                location,
                frame,
            } => write!(f, "panic at {location} (in {frame}): {message}"),
            Failure::Hang(d) => write!(f, "hang: no answer within {d:?} of CPU time"),
            Failure::Property(m) => write!(f, "{m}"),
        }
    }
}

thread_local! {
    /// Whether panics on this thread are recorded instead of printed.
    static QUIET: Cell<bool> = const { Cell::new(false) };
    /// The last recorded panic of this thread.
    static CAUGHT: RefCell<Option<Failure>> = const { RefCell::new(None) };
}

fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                return default(info);
            }
            let payload = info.payload();
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "(non-string payload)".into());
            let location = info
                .location()
                .map_or("?".into(), |l| format!("{}:{}", l.file(), l.line()));
            let frame = innermost_dynsym_frame();
            CAUGHT.with(|c| {
                *c.borrow_mut() = Some(Failure::Panic {
                    message,
                    location,
                    frame,
                })
            });
        }));
    });
}

/// The dynsym-core source lines of the current backtrace, innermost first (up to four).
fn innermost_dynsym_frame() -> String {
    let bt = std::backtrace::Backtrace::force_capture().to_string();
    let mut out: Vec<String> = Vec::new();
    for l in bt.lines() {
        let l = l.trim();
        if let Some(at) = l.strip_prefix("at ")
            && let Some((_, path)) = at.split_once("dynsym-core/src/")
        {
            let path = path.rsplit_once(':').map_or(path, |(p, _col)| p);
            if out.last().is_none_or(|x| x != path) {
                out.push(path.to_string());
            }
            if out.len() == 4 {
                break;
            }
        }
    }
    if out.is_empty() {
        "no dynsym-core frame".into()
    } else {
        out.join(" < ")
    }
}

type Job = (Check, String);
type Answer = Result<Outcome, Failure>;

/// A worker thread with the main thread's stack size (8 MiB, what the CLI runs with).
struct Worker {
    jobs: Sender<Job>,
    answers: Receiver<Answer>,
    /// Its CPU-time clock.
    clock: CpuClock,
}

/// How many times the CPU-time limit a case may wait without an answer while using no CPU.
pub(crate) const STALL_FACTOR: u32 = 30;

/// How often a waiting case's CPU time is read.
const POLL: Duration = Duration::from_millis(20);

/// A thread's CPU time (Linux: `pthread_getcpuclockid`; elsewhere the time since the case
/// started, the clock as before).
#[derive(Clone, Copy)]
struct CpuClock(#[cfg(target_os = "linux")] libc::clockid_t);

impl CpuClock {
    #[cfg(target_os = "linux")]
    fn of<T>(thread: &std::thread::JoinHandle<T>) -> CpuClock {
        use std::os::unix::thread::JoinHandleExt;
        let mut clock: libc::clockid_t = 0;
        // SAFETY: the thread is alive (its handle is held until the clock is read), and
        // `clock` is a valid place for the result.
        let rc = unsafe { libc::pthread_getcpuclockid(thread.as_pthread_t(), &mut clock) };
        assert_eq!(rc, 0, "the fuzz worker's CPU clock");
        CpuClock(clock)
    }

    #[cfg(not(target_os = "linux"))]
    fn of<T>(_: &std::thread::JoinHandle<T>) -> CpuClock {
        CpuClock()
    }

    /// The thread's CPU time so far (elsewhere than Linux: `since.elapsed()`).
    #[cfg(target_os = "linux")]
    fn time(self, _since: Instant) -> Duration {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `t` is a valid place; a clock of an exited thread gives an error, read as 0
        // (the case has answered by then).
        if unsafe { libc::clock_gettime(self.0, &mut t) } != 0 {
            return Duration::ZERO;
        }
        Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
    }

    #[cfg(not(target_os = "linux"))]
    fn time(self, since: Instant) -> Duration {
        since.elapsed()
    }
}

impl Worker {
    fn spawn() -> Worker {
        install_hook();
        let (jobs, job_rx) = mpsc::channel::<Job>();
        let (answer_tx, answers) = mpsc::channel::<Answer>();
        let thread = std::thread::Builder::new()
            .name("fuzz-case".into())
            .stack_size(8 << 20)
            .spawn(move || {
                QUIET.with(|q| q.set(true));
                while let Ok((check, text)) = job_rx.recv() {
                    let answer =
                        match catch_unwind(AssertUnwindSafe(|| check(&text))) {
                            Ok(Ok(o)) => Ok(o),
                            Ok(Err(m)) => Err(Failure::Property(m)),
                            Err(_) => Err(CAUGHT.with(|c| c.borrow_mut().take()).unwrap_or(
                                Failure::Panic {
                                    message: "(unrecorded)".into(),
                                    location: "?".into(),
                                    frame: "?".into(),
                                },
                            )),
                        };
                    if answer_tx.send(answer).is_err() {
                        break;
                    }
                }
            })
            .expect("spawn the fuzz worker");
        let clock = CpuClock::of(&thread);
        // Detached: a hung worker is abandoned, never joined.
        drop(thread);
        Worker {
            jobs,
            answers,
            clock,
        }
    }
}

/// Runs cases one at a time under a time limit.
pub(crate) struct Cases {
    worker: Option<Worker>,
    timeout: Duration,
    /// Set after a hang: the hung thread is abandoned, and the rest of the round is skipped.
    pub(crate) hung: bool,
}

impl Cases {
    /// A runner with a per-case CPU-time limit.
    pub(crate) fn new(timeout: Duration) -> Cases {
        Cases {
            worker: None,
            timeout,
            hung: false,
        }
    }

    /// Runs `check` on `text`.
    pub(crate) fn run(&mut self, check: Check, text: &str) -> Answer {
        let worker = self.worker.get_or_insert_with(Worker::spawn);
        worker
            .jobs
            .send((check, text.to_string()))
            .expect("the worker is alive");
        let start = Instant::now();
        let used = worker.clock.time(start);
        loop {
            match worker.answers.recv_timeout(POLL) {
                Ok(a) => return a,
                Err(RecvTimeoutError::Timeout) => {
                    let cpu = worker.clock.time(start).saturating_sub(used);
                    if cpu > self.timeout || start.elapsed() > self.timeout * STALL_FACTOR {
                        // The thread cannot be stopped: leave it, start another for later
                        // cases.
                        self.worker = None;
                        self.hung = true;
                        return Err(Failure::Hang(self.timeout));
                    }
                }
                Err(RecvTimeoutError::Disconnected) => panic!("the fuzz worker died"),
            }
        }
    }
}

/// How long one case may take: `DYNSYM_FUZZ_TIMEOUT` seconds, default 10.
pub(crate) fn case_timeout() -> Duration {
    Duration::from_secs_f64(
        std::env::var("DYNSYM_FUZZ_TIMEOUT")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(10.0),
    )
}

/// One target of the harness.
pub(crate) struct Target<S> {
    /// Its name (the regressions folder, the persistence file).
    pub(crate) name: &'static str,
    /// The file extension of its inputs.
    pub(crate) ext: &'static str,
    /// The property.
    pub(crate) check: Check,
    /// The inputs.
    pub(crate) strategy: S,
    /// Cases of the short run in `cargo test`.
    pub(crate) short_cases: u32,
}

/// A distinct failure: the first (shrunk) input that showed it.
#[derive(Debug)]
pub(crate) struct Finding {
    pub(crate) failure: String,
    pub(crate) saved: PathBuf,
    pub(crate) count: u64,
}

/// What a run did.
#[derive(Debug, Default)]
pub(crate) struct Report {
    pub(crate) executions: u64,
    pub(crate) loaded: u64,
    pub(crate) refused: u64,
    pub(crate) elapsed: Duration,
    pub(crate) findings: BTreeMap<String, Finding>,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let secs = self.elapsed.as_secs_f64();
        write!(
            f,
            "{} executions in {secs:.1} s ({:.0}/s): {} loaded, {} refused; {} distinct failures",
            self.executions,
            self.executions as f64 / secs.max(1e-9),
            self.loaded,
            self.refused,
            self.findings.len()
        )?;
        for (key, finding) in &self.findings {
            write!(
                f,
                "\n  [{key}] x{}: {}\n    input saved as {}",
                finding.count,
                finding.failure.lines().next().unwrap_or(""),
                finding.saved.display()
            )?;
        }
        Ok(())
    }
}

/// Where a run saves the inputs of its failures (`target/fuzz-findings/TARGET/`).
fn findings_dir(target: &str) -> PathBuf {
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../target")));
    target_dir.join("fuzz-findings").join(target)
}

fn slug(key: &str) -> String {
    let mut s: String = key
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    while s.contains("--") {
        s = s.replace("--", "-");
    }
    s.trim_matches('-').chars().take(60).collect()
}

/// Runs a target: `rounds` of `cases` generated cases each, seeded from `seed`, until
/// `deadline` (if any). Every failure is shrunk by proptest, recorded once per
/// [`Failure::key`] and its input saved.
pub(crate) fn fuzz<S>(t: &Target<S>, cases: u32, seed: u64, deadline: Option<Instant>) -> Report
where
    S: Strategy<Value = String>,
{
    let start = Instant::now();
    let mut report = Report::default();
    let runner_cases = RefCell::new(Cases::new(case_timeout()));
    let persistence: &'static str =
        Box::leak(format!("tests/fuzz/proptest-regressions/{}.txt", t.name).into_boxed_str());
    let mut round = 0u64;
    loop {
        let config = Config {
            cases,
            failure_persistence: Some(Box::new(FileFailurePersistence::Direct(persistence))),
            max_shrink_iters: 4096,
            max_shrink_time: 60_000,
            max_global_rejects: 1 << 20,
            ..Config::default()
        };
        let seed_bytes: Vec<u8> = (seed ^ round.wrapping_mul(0x9e37_79b9_7f4a_7c15))
            .to_le_bytes()
            .repeat(4);
        let mut runner = TestRunner::new_with_rng(
            config,
            TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
        );
        let last: RefCell<Option<Failure>> = RefCell::new(None);
        // Failures already recorded are counted and passed over, so that one frequent bug does
        // not end every round (and shrinking moves away from it, towards new ones).
        let repeats: RefCell<BTreeMap<String, u64>> = RefCell::new(BTreeMap::new());
        let stats = RefCell::new((0u64, 0u64, 0u64));
        let result = runner.run(&t.strategy, |text| {
            let mut cases = runner_cases.borrow_mut();
            if cases.hung || deadline.is_some_and(|d| Instant::now() > d) {
                return Ok(());
            }
            let answer = cases.run(t.check, &text);
            let mut s = stats.borrow_mut();
            s.0 += 1;
            match answer {
                Ok(Outcome::Loaded) => s.1 += 1,
                Ok(Outcome::Refused) => s.2 += 1,
                Err(f) => {
                    let key = f.key();
                    if report.findings.contains_key(&key) {
                        *repeats.borrow_mut().entry(key).or_default() += 1;
                        return Ok(());
                    }
                    let message = f.to_string();
                    *last.borrow_mut() = Some(f);
                    return Err(TestCaseError::fail(message));
                }
            }
            Ok(())
        });
        let (executions, loaded, refused) = stats.into_inner();
        report.executions += executions;
        report.loaded += loaded;
        report.refused += refused;
        let last = last.into_inner();
        for (key, n) in repeats.into_inner() {
            if let Some(f) = report.findings.get_mut(&key) {
                f.count += n;
            }
        }
        if let Err(TestError::Fail(reason, input)) = result {
            let failure = last.clone().map_or(reason.to_string(), |f| f.to_string());
            let key = last.map_or_else(|| reason.to_string(), |f| f.key());
            let dir = findings_dir(t.name);
            std::fs::create_dir_all(&dir).expect("create the findings folder");
            let entry = report.findings.entry(key.clone()).or_insert_with(|| {
                let tag = super::check::hash(&key) % 0x10000;
                let saved = dir.join(format!("{}-{tag:04x}.{}", slug(&key), t.ext));
                std::fs::write(&saved, &input).expect("save the failing input");
                Finding {
                    failure,
                    saved,
                    count: 0,
                }
            });
            entry.count += 1;
        }
        runner_cases.borrow_mut().hung = false;
        round += 1;
        match deadline {
            None => break,
            Some(d) if Instant::now() > d => break,
            Some(_) => {}
        }
    }
    report.elapsed = start.elapsed();
    report
}

/// Set to let [`spin`] return.
static STOP_SPINNING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// A case that computes until told to stop: a hang.
fn spin(_: &str) -> Result<Outcome, String> {
    let mut x = 0u64;
    while !STOP_SPINNING.load(std::sync::atomic::Ordering::Relaxed) {
        x = std::hint::black_box(x.wrapping_add(1));
    }
    Ok(Outcome::Refused)
}

/// A case that waits without computing longer than the CPU-time limit, as a case does on a
/// loaded machine, then answers.
fn wait(_: &str) -> Result<Outcome, String> {
    std::thread::sleep(Duration::from_millis(600));
    Ok(Outcome::Loaded)
}

#[test]
fn a_case_is_a_hang_by_its_cpu_time_not_by_the_clock() {
    let mut cases = Cases::new(Duration::from_millis(150));
    assert_eq!(cases.run(wait, "").ok(), Some(Outcome::Loaded));
    assert!(!cases.hung);
    let answer = cases.run(spin, "");
    STOP_SPINNING.store(true, std::sync::atomic::Ordering::Relaxed);
    assert!(
        matches!(answer, Err(Failure::Hang(_))),
        "{:?}",
        answer.map(|_| ())
    );
    assert!(cases.hung);
}

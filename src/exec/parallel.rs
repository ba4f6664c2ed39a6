//! The threads of one model: a fork-join team owned by the instance, and the scatter targets
//! that let the chunks of one colour accumulate into shared arrays.
//!
//! # Why a team of our own
//! The FMU lives in a host process that may `dlclose` it: no thread of ours may outlive
//! `fmi2FreeInstance`, so the team joins its threads when it is dropped (a global pool, or one
//! whose threads end "eventually", can still be running code of the library when it is
//! unmapped). A step forks and joins a few times (the hexahedra, colour by colour, the bonds, the
//! integration), each a few hundred microseconds of work at most, so a fork must cost well under
//! a microsecond and allocate nothing: the team publishes a borrowed job with one atomic store,
//! its workers spin briefly on it and then sleep on a condition variable between runs. The
//! calling thread runs a share of every job itself, so host callbacks (logging) stay on the
//! host's thread; work items are handed out one by one, and a worker that is asleep or
//! descheduled when the job starts simply does not join it, so an oversubscribed host (several
//! instances side by side) costs the caller no waiting.
//!
//! # Determinism
//! [`Team::for_each`] hands out work items in any order to any thread; callers make the result
//! independent of that by writing each item's output to its own place (per-chunk partial sums,
//! summed afterwards in item order; chunks of one colour touch disjoint entities), so results
//! are bit-identical for every thread count.

use crate::exec::simd::Lanes;
use std::marker::PhantomData;
use std::ops::{AddAssign, SubAssign};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;

/// A job as the workers see it: a borrowed closure with its lifetime erased (valid while
/// [`Team::for_each`] waits for every worker that joined it).
#[derive(Clone, Copy)]
struct JobRef(*const (dyn Fn() + Sync));

// SAFETY: the job pointer is only dereferenced by a worker that joined the job, and
// `Team::for_each` keeps the closure alive until every such worker has left it; the closure is
// `Sync`.
unsafe impl Send for JobRef {}
unsafe impl Sync for JobRef {}

/// Bits of [`Shared::state`]: the job's epoch above, a closed flag and the count of workers in
/// the job below.
const CLOSED: u64 = 1 << 15;
const ACTIVE: u64 = CLOSED - 1;

/// What the calling thread and the workers share.
struct Shared {
    /// Epoch of the current job (incremented when one is published, and at shutdown).
    epoch: AtomicU64,
    /// epoch << 16 | CLOSED | workers in the job: a worker joins the job of its epoch only while
    /// it is open, so the caller never waits for a worker that is asleep or descheduled; it
    /// closes the job when its own share is done and waits only for those inside.
    state: AtomicU64,
    /// The current job (written only while no worker is inside one).
    job: Mutex<Option<JobRef>>,
    /// Set when a worker's share of a job panicked.
    panicked: AtomicBool,
    shutdown: AtomicBool,
    /// Workers asleep (the caller wakes them only if there are any).
    sleepers: AtomicUsize,
    /// Sleeping workers wait here for the next epoch.
    sleep: Mutex<()>,
    wake: Condvar,
}

/// A fork-join team of `threads` threads: the caller plus `threads - 1` workers.
pub struct Team {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
    /// Held while a job runs: a second caller (a clone of the model on another thread) runs
    /// its job alone instead of sharing the job slot.
    busy: Mutex<()>,
}

/// The team of a model, shared by its clones (FMU states), or none.
#[derive(Clone, Default)]
pub struct Threads(Option<Arc<Team>>);

impl Threads {
    /// A team of `threads` threads (none for 1).
    pub fn new(threads: usize) -> std::io::Result<Threads> {
        Ok(Threads(if threads > 1 { Some(Arc::new(Team::new(threads)?)) } else { None }))
    }

    /// The team, if any.
    pub fn get(&self) -> Option<&Team> {
        self.0.as_deref()
    }
}

impl std::fmt::Debug for Threads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Threads({})", self.get().map_or(1, |t| t.threads()))
    }
}

/// The environment variable that sets what a thread count of 0 means (like `OMP_NUM_THREADS` or
/// `RAYON_NUM_THREADS`): a host that runs several instances side by side, a container with a
/// core quota, a test suite that runs several tests at once.
pub const THREADS_ENV: &str = "LAMINATED_GLASS_THREADS";

/// The thread count that `threads = 0` stands for: [`THREADS_ENV`] if it holds a whole number in
/// 1..=256, else the cores available to this process (`available_parallelism`: its affinity
/// mask and cgroup quota). Any other value of the variable is ignored.
pub fn default_threads() -> usize {
    std::env::var(THREADS_ENV)
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|n| (1..=256).contains(n))
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// How long a worker spins for the next job before it sleeps (a step's forks follow each other
/// within microseconds; between communication steps the host may do anything). Not at all in a
/// team larger than the host's cores.
const SPIN: std::time::Duration = std::time::Duration::from_micros(200);

impl Team {
    /// A team of `threads` threads (at least 1; 1 = no worker, everything on the caller).
    /// Fails if the system refuses a thread.
    pub fn new(threads: usize) -> std::io::Result<Team> {
        let shared = Arc::new(Shared {
            epoch: AtomicU64::new(0),
            state: AtomicU64::new(CLOSED),
            job: Mutex::new(None),
            panicked: AtomicBool::new(false),
            shutdown: AtomicBool::new(false),
            sleepers: AtomicUsize::new(0),
            sleep: Mutex::new(()),
            wake: Condvar::new(),
        });
        let mut team = Team { shared, workers: Vec::new(), busy: Mutex::new(()) };
        // more threads than cores: a spinning worker would take a core from one with work
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let spin = if threads <= cores { SPIN } else { std::time::Duration::ZERO };
        for id in 1..threads.clamp(1, ACTIVE as usize) {
            let shared = Arc::clone(&team.shared);
            let handle = std::thread::Builder::new()
                .name(format!("laminated-glass-{id}"))
                .spawn(move || worker(&shared, spin))?;
            team.workers.push(handle);
        }
        Ok(team)
    }

    /// Threads of the team (the caller included).
    pub fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Calls `f(item)` for every item in `0..n`, spread over the caller and the workers that
    /// are awake (each item once, in no particular order or thread), and returns when all are
    /// done. A panic in any item is re-raised here.
    pub fn for_each(&self, n: usize, f: &(dyn Fn(usize) + Sync)) {
        let busy = self.busy.try_lock().ok().filter(|_| !self.workers.is_empty() && n > 1);
        let Some(_busy) = busy else {
            // no workers, or the team is running another caller's job: all here
            (0..n).for_each(f);
            return;
        };
        // the caller takes items from the front, the workers from the back: each thread keeps
        // to one end of the item range in every call, so consecutive stages (and the colours of
        // one stage) find their neighbouring data in the same core's cache instead of moving
        // it from one core to the other
        let ends = AtomicU64::new(n as u64); // (front << 32) | back
        let take = |front: bool| {
            let mut e = ends.load(Ordering::Relaxed);
            loop {
                let (lo, hi) = (e >> 32, e & 0xffff_ffff);
                if lo >= hi {
                    return None;
                }
                let (next, item) = if front { (e + (1 << 32), lo) } else { (e - 1, hi - 1) };
                match ends.compare_exchange_weak(e, next, Ordering::Relaxed, Ordering::Relaxed) {
                    Ok(_) => return Some(item as usize),
                    Err(now) => e = now,
                }
            }
        };
        let back = || {
            while let Some(k) = take(false) {
                f(k);
            }
        };
        let share = || {
            while let Some(k) = take(true) {
                f(k);
            }
        };
        assert!(n < 1 << 32, "{n} items");
        let s = &*self.shared;
        let job: &(dyn Fn() + Sync) = &back;
        // SAFETY (lifetime erasure): workers dereference the job only after joining it, and we
        // close it and wait for every worker inside before returning, so `share` outlives every
        // use.
        let job = JobRef(unsafe {
            std::mem::transmute::<*const (dyn Fn() + Sync + '_), *const (dyn Fn() + Sync + 'static)>(job)
        });
        *s.job.lock().unwrap_or_else(|e| e.into_inner()) = Some(job);
        let epoch = s.epoch.load(Ordering::Relaxed) + 1;
        s.state.store(epoch << 16, Ordering::SeqCst);
        s.epoch.store(epoch, Ordering::SeqCst);
        if s.sleepers.load(Ordering::SeqCst) > 0 {
            let _guard = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        let mine = std::panic::catch_unwind(std::panic::AssertUnwindSafe(share));
        // close the job and wait for the workers inside it
        let mut spins = 0u32;
        while s.state.fetch_or(CLOSED, Ordering::AcqRel) & ACTIVE != 0 {
            spins += 1;
            if spins < 4096 {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
        if let Err(p) = mine {
            std::panic::resume_unwind(p);
        }
        if s.panicked.swap(false, Ordering::AcqRel) {
            panic!("a worker thread of the model panicked");
        }
    }
}

impl Drop for Team {
    /// Stops and joins every worker: no thread of the team outlives it.
    fn drop(&mut self) {
        let s = &*self.shared;
        s.shutdown.store(true, Ordering::SeqCst);
        s.epoch.fetch_add(1, Ordering::SeqCst);
        {
            let _guard = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Team({} threads)", self.threads())
    }
}

fn worker(s: &Shared, spin: std::time::Duration) {
    let mut seen = 0u64;
    loop {
        // wait for the next epoch: spin, then sleep
        let spin_start = std::time::Instant::now();
        let mut spins = 0u32;
        let epoch = loop {
            let e = s.epoch.load(Ordering::SeqCst);
            if e != seen {
                break e;
            }
            spins += 1;
            if spins.is_multiple_of(1024) && spin_start.elapsed() >= spin {
                let guard = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
                s.sleepers.fetch_add(1, Ordering::SeqCst);
                if s.epoch.load(Ordering::SeqCst) == seen {
                    let _unused = s.wake.wait_timeout(guard, std::time::Duration::from_millis(100));
                }
                s.sleepers.fetch_sub(1, Ordering::SeqCst);
            } else {
                std::hint::spin_loop();
            }
        };
        seen = epoch;
        if s.shutdown.load(Ordering::SeqCst) {
            return;
        }
        // join the job if it is still open
        let mut st = s.state.load(Ordering::Acquire);
        let joined = loop {
            if st >> 16 != epoch || st & CLOSED != 0 {
                break false;
            }
            match s.state.compare_exchange_weak(st, st + 1, Ordering::AcqRel, Ordering::Acquire) {
                Ok(_) => break true,
                Err(now) => st = now,
            }
        };
        if !joined {
            continue;
        }
        let job = *s.job.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(JobRef(f)) = job {
            // SAFETY: see `Team::for_each`: the closure lives until this worker leaves the job.
            let f = unsafe { &*f };
            if std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).is_err() {
                s.panicked.store(true, Ordering::Release);
            }
        }
        s.state.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Runs `f(k)` for every chunk k of `colour_start`'s colours (chunks of colour c:
/// `colour_start[c]..colour_start[c + 1]`), colour after colour, on `team` or on the caller, and
/// returns the sum of the results taken in chunk order (so the same for every team). `partial`
/// holds at least as many values as there are chunks.
pub fn colour_sum(
    team: Option<&Team>,
    colour_start: &[u32],
    partial: &mut [f64],
    f: &(dyn Fn(usize) -> f64 + Sync),
) -> f64 {
    let chunks = colour_start.last().map_or(0, |&c| c as usize);
    match team.filter(|t| t.threads() > 1) {
        None => {
            let mut sum = 0.0;
            for k in 0..chunks {
                sum += f(k);
            }
            sum
        }
        Some(team) => {
            let p = SyncPtr::new(&mut partial[..chunks]);
            for c in colour_start.windows(2) {
                let first = c[0] as usize;
                team.for_each(c[1] as usize - first, &|i| {
                    // SAFETY: each chunk writes its own partial
                    unsafe { Scatter::from_raw(p) }.set(first + i, f(first + i));
                });
            }
            let mut sum = 0.0;
            for v in &partial[..chunks] {
                sum += v;
            }
            sum
        }
    }
}

/// A raw pointer to an array that may cross threads; it can only be turned back into access
/// through the `unsafe` [`Scatter::from_raw`].
#[derive(Clone, Copy, Debug)]
pub struct SyncPtr<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: a plain address; dereferencing it is `unsafe` and argued at each use.
unsafe impl<T> Send for SyncPtr<T> {}
unsafe impl<T> Sync for SyncPtr<T> {}

impl<T> SyncPtr<T> {
    /// The address of `s`, valid while `s` is borrowed by the caller.
    pub fn new(s: &mut [T]) -> SyncPtr<T> {
        SyncPtr { ptr: s.as_mut_ptr(), len: s.len() }
    }

    /// Elements `start..start + len` of the array.
    ///
    /// # Safety
    /// The array must outlive the result, and no one else may access these elements while it
    /// lives.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn slice_mut<'a>(&self, start: usize, len: usize) -> &'a mut [T] {
        assert!(start + len <= self.len, "elements {start}..{} out of {}", start + len, self.len);
        // SAFETY: in bounds; exclusive by the contract.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), len) }
    }
}

/// Write access to elements of an array by index through a shared reference: the kernels'
/// accumulation target. Made from a `&mut` slice (one thread) or, for concurrent chunks that
/// write disjoint elements, from a [`SyncPtr`].
pub struct Scatter<'a, T> {
    ptr: *mut T,
    len: usize,
    _borrow: PhantomData<&'a mut [T]>,
}

impl<'a, T: Copy> Scatter<'a, T> {
    /// Exclusive access to `s`.
    pub fn new(s: &'a mut [T]) -> Scatter<'a, T> {
        Scatter { ptr: s.as_mut_ptr(), len: s.len(), _borrow: PhantomData }
    }

    /// Access to the array behind `p`.
    ///
    /// # Safety
    /// The array must outlive the result, and no two threads may access the same element
    /// through it (or otherwise) at the same time.
    pub unsafe fn from_raw(p: SyncPtr<T>) -> Scatter<'a, T> {
        Scatter { ptr: p.ptr, len: p.len, _borrow: PhantomData }
    }

    /// Elements it addresses.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` if none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// a[i] += v.
    #[inline(always)]
    pub fn add(&self, i: usize, v: T)
    where
        T: AddAssign,
    {
        assert!(i < self.len, "scatter index {i} out of {}", self.len);
        // SAFETY: in bounds; exclusive per element by the constructors' contracts.
        unsafe { *self.ptr.add(i) += v }
    }

    /// a[i] += v, unchecked.
    ///
    /// # Safety
    /// `i < len`.
    #[inline(always)]
    pub unsafe fn add_unchecked(&self, i: usize, v: T)
    where
        T: AddAssign,
    {
        debug_assert!(i < self.len);
        // SAFETY: in bounds by the contract; exclusive per element by the constructors'.
        unsafe { *self.ptr.add(i) += v }
    }

    /// a[i] -= v.
    #[inline(always)]
    pub fn sub(&self, i: usize, v: T)
    where
        T: SubAssign,
    {
        assert!(i < self.len, "scatter index {i} out of {}", self.len);
        // SAFETY: as for `add`.
        unsafe { *self.ptr.add(i) -= v }
    }

    /// a[i].
    #[inline(always)]
    pub fn get(&self, i: usize) -> T {
        assert!(i < self.len, "scatter index {i} out of {}", self.len);
        // SAFETY: as for `add`.
        unsafe { *self.ptr.add(i) }
    }

    /// a[i] = v.
    #[inline(always)]
    pub fn set(&self, i: usize, v: T) {
        assert!(i < self.len, "scatter index {i} out of {}", self.len);
        // SAFETY: as for `add`.
        unsafe { *self.ptr.add(i) = v }
    }
}

impl Scatter<'_, f64> {
    /// a[i..i + L] += v: one vector read-modify-write.
    ///
    /// # Safety
    /// `i + L <= len`.
    #[inline(always)]
    pub unsafe fn add_lanes_unchecked<const L: usize>(&self, i: usize, v: Lanes<L>) {
        debug_assert!(i + L <= self.len);
        // SAFETY: in bounds by the contract; exclusive per element by the constructors'.
        unsafe {
            let p = self.ptr.add(i) as *mut [f64; L];
            p.write_unaligned((Lanes(p.read_unaligned()) + v).0);
        }
    }

    /// a[i..i + L] -= v.
    ///
    /// # Safety
    /// `i + L <= len`.
    #[inline(always)]
    pub unsafe fn sub_lanes_unchecked<const L: usize>(&self, i: usize, v: Lanes<L>) {
        debug_assert!(i + L <= self.len);
        // SAFETY: as for `add_lanes_unchecked`.
        unsafe {
            let p = self.ptr.add(i) as *mut [f64; L];
            p.write_unaligned((Lanes(p.read_unaligned()) - v).0);
        }
    }
}

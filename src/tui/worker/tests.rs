use super::*;
use crate::solve::Context;
use crate::solve::bfd::Bfd;
use crate::tui::testutil::two_days;

const WAIT: Duration = Duration::from_secs(60);

fn request(solver: &str) -> Request {
    Request {
        trip: two_days(),
        solver: solver.into(),
        stop: StopRule::iterations(5),
        seed: 1,
        reuse: None,
    }
}

/// Every message until job `job` is done; its outcome.
fn until_done(w: &Worker, job: u64) -> (Vec<Update>, Outcome) {
    let mut seen = Vec::new();
    while let Some(u) = w.recv_timeout(WAIT) {
        if let Update::Done { job: j, outcome } = &u
            && *j == job
        {
            return (seen, outcome.clone());
        }
        seen.push(u);
    }
    panic!("job {job} did not finish");
}

struct Panics;

impl Solver for Panics {
    fn name(&self) -> String {
        "panics".into()
    }
    fn solve(&self, _inst: &Instance, _ctx: &mut Context) -> Solution {
        panic!("boom")
    }
}

/// Spins until cancelled, then returns the BFD plan.
struct UntilCancelled;

impl Solver for UntilCancelled {
    fn name(&self) -> String {
        "spin".into()
    }
    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        while !ctx.cancelled() {
            std::thread::yield_now();
        }
        Bfd.solve(inst, ctx)
    }
}

fn lookup(name: &str) -> Option<Box<dyn Solver + Send + Sync>> {
    match name {
        "panics" => Some(Box::new(Panics)),
        "spin" => Some(Box::new(UntilCancelled)),
        other => solve::by_name(other),
    }
}

#[test]
fn solves_and_reports_progress() {
    let mut w = Worker::spawn().expect("thread");
    let job = w.submit(request("bfd"));
    let (seen, outcome) = until_done(&w, job);
    assert!(seen.iter().any(|u| matches!(
        u,
        Update::Progress {
            event: ProgressEvent::NewBest { .. },
            ..
        }
    )));
    let Outcome::Solved(s) = outcome else {
        panic!("not solved: {outcome:?}")
    };
    assert_eq!(s.report.stops.len(), 5);
    assert!(!s.cancelled);
}

#[test]
fn latest_request_wins_and_cancels_the_running_one() {
    let mut w = Worker::spawn_with(lookup).expect("thread");
    let first = w.submit(request("spin"));
    // Wait until the spinning job runs, then replace it.
    let t0 = Instant::now();
    while w.shared.lock().running.is_none() {
        assert!(t0.elapsed() < WAIT, "the worker never started");
        std::thread::yield_now();
    }
    let second = w.submit(request("bfd"));
    let third = w.submit(request("bfd"));
    let mut done = Vec::new();
    while done.len() < 3 {
        match w.recv_timeout(WAIT) {
            Some(Update::Done { job, outcome }) => done.push((job, outcome)),
            Some(_) => {}
            None => panic!("timed out: {done:?}"),
        }
    }
    done.sort_by_key(|(j, _)| *j);
    assert!(matches!(&done[0], (j, Outcome::Solved(s)) if *j == first && s.cancelled));
    // Replaced while pending (the usual case), or started and cancelled at once.
    assert!(matches!(&done[1], (j, Outcome::Cancelled | Outcome::Solved(_)) if *j == second));
    assert!(matches!(&done[2], (j, Outcome::Solved(s)) if *j == third && !s.cancelled));
}

#[test]
fn a_panicking_solver_is_reported_and_the_thread_lives_on() {
    let mut w = Worker::spawn_with(lookup).expect("thread");
    let job = w.submit(request("panics"));
    let (_, outcome) = until_done(&w, job);
    assert_eq!(outcome, Outcome::Failed("the solver panicked: boom".into()));
    let job = w.submit(request("bfd"));
    assert!(matches!(until_done(&w, job).1, Outcome::Solved(_)));
}

#[test]
fn unknown_solver_and_cancel_of_a_pending_job() {
    let mut w = Worker::spawn_with(lookup).expect("thread");
    let job = w.submit(request("nope"));
    assert_eq!(
        until_done(&w, job).1,
        Outcome::Failed("unknown solver `nope`".into())
    );
    let spin = w.submit(request("spin"));
    w.cancel();
    let (_, outcome) = until_done(&w, spin);
    assert!(
        matches!(outcome, Outcome::Cancelled | Outcome::Solved(_)),
        "{outcome:?}"
    );
}

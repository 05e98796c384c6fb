//! Independent jobs shared by the caller's thread and one helper where asked (`parallel`, as
//! `osc_opt::Settings::parallel`): a measurement's feet (a foot's samples read only its own
//! measurement and contact points), the halves of a sample range, or of the coordinates a filter
//! processes, so that a machine with two cores does two in about the time of one. Not for the
//! algorithms of one step, which allocate nothing and stay on the caller's thread.

use std::panic::resume_unwind;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};
use std::thread;

/// `job` applied to every item, results in item order. With `parallel` and more than one item,
/// the caller and one helper thread (the machines this runs on have two cores) take the items
/// in turn; else, or where the system gives no thread, the caller takes them all. The results
/// do not depend on which thread ran a job. The first error in item order is returned, as the
/// sequential loop would return it; a job's panic is resumed on the caller's thread.
pub fn map_in_parallel<T, R, E>(parallel: bool, items: impl IntoIterator<Item = T>, job: impl Fn(T) -> Result<R, E> + Sync) -> Result<Vec<R>, E>
where
    T: Send,
    R: Send,
    E: Send,
{
    let items: Vec<T> = items.into_iter().collect();
    if !parallel || items.len() < 2 {
        return items.into_iter().map(job).collect();
    }
    let slots: Vec<Mutex<Option<T>>> = items.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let next = AtomicUsize::new(0);
    // Each thread takes the next index until none is left, and keeps its results by index.
    let work = || {
        let mut done = Vec::new();
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(slot) = slots.get(k) else { return done };
            // `next` hands each index out once; a poisoned lock only means another job
            // panicked, which is resumed below.
            if let Some(item) = slot.lock().unwrap_or_else(PoisonError::into_inner).take() {
                done.push((k, job(item)));
            }
        }
    };
    let mut done = thread::scope(|scope| {
        let helper = thread::Builder::new().spawn_scoped(scope, work).ok();
        let mut done = work();
        if let Some(joined) = helper.map(|h| h.join()) {
            done.extend(joined.unwrap_or_else(|panic| resume_unwind(panic)));
        }
        done
    });
    done.sort_unstable_by_key(|(k, _)| *k);
    done.into_iter().map(|(_, r)| r).collect()
}

/// `side` beside `main`: with `parallel`, `side` on a helper thread while the caller runs
/// `main`; else, or where the system gives no thread, `side` after `main` on the caller's
/// thread. A panic of `side` is resumed on the caller's thread once `main` is done.
pub fn beside<A, B>(parallel: bool, main: impl FnOnce() -> A, side: impl Fn() -> B + Sync) -> (A, B)
where
    B: Send,
{
    if !parallel {
        let a = main();
        return (a, side());
    }
    thread::scope(|scope| {
        // By reference, so that `side` is still here to run where no thread is made.
        let helper = thread::Builder::new().spawn_scoped(scope, &side).ok();
        let a = main();
        let b = match helper {
            Some(h) => h.join().unwrap_or_else(|panic| resume_unwind(panic)),
            None => side(),
        };
        (a, b)
    })
}

/// `items` as the parts [`map_in_parallel`] shares out: two halves with `parallel` and at least
/// two items, else all of them as one part.
pub fn halves<T>(parallel: bool, items: &[T]) -> Vec<&[T]> {
    if parallel && items.len() > 1 {
        let (first, second) = items.split_at(items.len() / 2);
        vec![first, second]
    } else {
        vec![items]
    }
}

#[cfg(test)]
mod tests {
    use super::{beside, halves, map_in_parallel};

    #[test]
    fn results_keep_the_item_order_on_threads_and_in_sequence() {
        for parallel in [false, true] {
            let out: Result<Vec<usize>, ()> = map_in_parallel(parallel, [3usize, 1, 2], |x| Ok(10 * x));
            assert_eq!(out, Ok(vec![30, 10, 20]), "parallel = {parallel}");
        }
    }

    #[test]
    fn more_items_than_threads_all_run_once_in_order() {
        let out: Result<Vec<usize>, ()> = map_in_parallel(true, 0..57usize, |x| Ok(x * x));
        assert_eq!(out, Ok((0..57).map(|x| x * x).collect()));
    }

    #[test]
    fn the_first_error_in_item_order_is_returned() {
        for parallel in [false, true] {
            let out: Result<Vec<usize>, String> =
                map_in_parallel(parallel, [0usize, 1, 2], |x| if x == 0 { Ok(x) } else { Err(format!("foot {x}")) });
            assert_eq!(out, Err("foot 1".to_string()), "parallel = {parallel}");
        }
    }

    #[test]
    fn jobs_may_mutate_their_own_item() {
        let mut feet = vec![vec![1.0], vec![2.0]];
        let lens: Result<Vec<usize>, ()> = map_in_parallel(true, feet.iter_mut(), |v| {
            v.push(0.5);
            Ok(v.len())
        });
        assert_eq!(lens, Ok(vec![2, 2]));
        assert_eq!(feet, vec![vec![1.0, 0.5], vec![2.0, 0.5]]);
    }

    #[test]
    fn beside_runs_both_and_returns_both_results() {
        for parallel in [false, true] {
            let mut log = Vec::new();
            let (a, b) = beside(parallel, || {
                log.push("main");
                1
            }, || 2.5);
            assert_eq!((a, b, log), (1, 2.5, vec!["main"]), "parallel = {parallel}");
        }
    }

    #[test]
    fn a_panicking_side_job_panics_the_caller() {
        let caught = std::panic::catch_unwind(|| beside(true, || (), || -> () { panic!("side") }));
        assert!(caught.is_err());
    }

    #[test]
    fn halves_split_only_what_can_be_split() {
        let items = [1, 2, 3, 4, 5];
        assert_eq!(halves(true, &items), vec![&items[..2], &items[2..]]);
        assert_eq!(halves(false, &items), vec![&items[..]]);
        assert_eq!(halves(true, &items[..1]), vec![&items[..1]]);
        let none: [i32; 0] = [];
        assert_eq!(halves(true, &none), vec![&none[..]]);
    }

    #[test]
    fn a_panicking_job_panics_the_caller() {
        let caught = std::panic::catch_unwind(|| {
            let _: Result<Vec<()>, ()> = map_in_parallel(true, [0, 1], |x| if x == 1 { panic!("foot {x}") } else { Ok(()) });
        });
        assert!(caught.is_err());
    }
}
